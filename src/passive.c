/* passive: joint moments of soft tissue (A2). */
#include "passive.h"

#include <math.h>

/* A exp(x), continued along its tangent beyond xc, where it reaches NMS_PASSIVE_CAP_NM
 * (passive.h): the same value and slope there, linear after it. */
static inline double capped_exp(double A, double x, double xc) {
  return x <= xc ? A * exp(x) : NMS_PASSIVE_CAP_NM * (1.0 + (x - xc));
}

void passive_cap_points(const double k[7], double xc[2]) {
  xc[0] = k[0] > 0.0 ? log(NMS_PASSIVE_CAP_NM / k[0]) : INFINITY;
  xc[1] = k[3] > 0.0 ? log(NMS_PASSIVE_CAP_NM / k[3]) : INFINITY;
}

/* the slope of capped_exp with respect to x: A exp(x), then the cap's */
static inline double capped_exp_slope(double A, double x, double xc) {
  return x <= xc ? A * exp(x) : NMS_PASSIVE_CAP_NM;
}

double passive_moment_capped(const double k[7], const double xc[2], double tau_s, double q,
                             double qd) {
  const double x1 = -k[1] * (q - k[2]), x2 = -k[4] * (k[5] - q);
  double n = capped_exp(k[0], x1, xc[0]) - capped_exp(k[3], x2, xc[1]) - k[6] * qd; /* A2 */
  if (tau_s > 0.0) {
    /* the limits' tissue damping: tau times the elastic terms' stiffness -dn/dq */
    const double k_el = k[1] * capped_exp_slope(k[0], x1, xc[0]) + k[4] * capped_exp_slope(k[3], x2, xc[1]);
    n -= tau_s * k_el * qd;
  }
  return n;
}

double passive_moment(const double k[7], double q, double qd) {
  double xc[2];
  passive_cap_points(k, xc);
  return passive_moment_capped(k, xc, 0.0, q, qd);
}

double passive_limit_load(const nms_model *m, const double *q) {
  double sum = 0.0;
  for (int i = 0; i < NMS_NQ; i++) {
    const nms_coord *c = &m->coord[i];
    if (c->paper_index >= 4 && c->paper_index <= 22)
      sum += fabs(passive_moment_capped(c->passive, c->passive_xcap, 0.0, q[c->qpos], 0.0));
  }
  return sum / (m->mass_kg * NMS_GRAVITY);
}

void passive_moments(const nms_model *m, const double *q, const double *qd, double *n) {
  for (int i = 0; i < NMS_NQ; i++) {
    const nms_coord *c = &m->coord[i];
    n[c->qpos] = (c->paper_index >= 4 && c->paper_index <= 22)
                     ? passive_moment_capped(c->passive, c->passive_xcap, c->limit_tau_s, q[c->qpos],
                                             qd[c->qpos])
                     : 0.0;
  }
}
