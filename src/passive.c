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

double passive_moment_capped(const double k[7], const double xc[2], double q, double qd) {
  return capped_exp(k[0], -k[1] * (q - k[2]), xc[0]) - capped_exp(k[3], -k[4] * (k[5] - q), xc[1]) -
         k[6] * qd;
}

double passive_moment(const double k[7], double q, double qd) {
  double xc[2];
  passive_cap_points(k, xc);
  return passive_moment_capped(k, xc, q, qd);
}

double passive_limit_load(const nms_model *m, const double *q) {
  double sum = 0.0;
  for (int i = 0; i < NMS_NQ; i++) {
    const nms_coord *c = &m->coord[i];
    if (c->paper_index >= 4 && c->paper_index <= 22)
      sum += fabs(passive_moment_capped(c->passive, c->passive_xcap, q[c->qpos], 0.0));
  }
  return sum / (m->mass_kg * NMS_GRAVITY);
}

void passive_moments(const nms_model *m, const double *q, const double *qd, double *n) {
  for (int i = 0; i < NMS_NQ; i++) {
    const nms_coord *c = &m->coord[i];
    n[c->qpos] = (c->paper_index >= 4 && c->paper_index <= 22)
                     ? passive_moment_capped(c->passive, c->passive_xcap, q[c->qpos], qd[c->qpos])
                     : 0.0;
  }
}
