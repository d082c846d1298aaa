/* cpg: Matsuoka oscillators (A6) and the combined stimuli (A7) of Hase & Yamazaki (2002).
 * The oscillator map (which pair drives which DOF, which distinct parameters it uses) lives
 * in cpg.h; this file only applies it. */
#include "cpg.h"

#include <math.h>
#include <string.h>

/* max(x, 0): the firing rate of a Matsuoka neuron, the only nonlinearity of A6 and A7. */
static inline double pos(double x) { return x > 0.0 ? x : 0.0; }

int cpg_expand(nms_cpg *c, const double tau22[NMS_NOSC_DISTINCT],
               const double tau2_22[NMS_NOSC_DISTINCT],
               const double lambda22[NMS_NOSC_DISTINCT], double beta, double u0,
               const double delta[NMS_NOSC + 1][NMS_NOSC + 1]) {
  int rc = 0;
  memset(c, 0, sizeof *c);
  c->beta = beta;
  c->u0 = u0;
  for (int n = 1; n <= NMS_NOSC; n++) {
    int k = nms_osc_distinct(n); /* the symmetry of A.9: both legs share k */
    c->tau[n] = tau22[k - 1];
    c->tau2[n] = tau2_22[k - 1];
    c->lambda[n] = lambda22[k - 1];
    /* A time constant <= 0 has no meaning and would make the derivative blow up; report it
     * and leave that oscillator frozen (1/tau = 0) rather than divide by it. */
    if (isfinite(c->tau[n]) && c->tau[n] > 0.0) c->inv_tau[n] = 1.0 / c->tau[n];
    else rc = -1;
    if (isfinite(c->tau2[n]) && c->tau2[n] > 0.0) c->inv_tau2[n] = 1.0 / c->tau2[n];
    else rc = -1;
  }
  /* Compact list of the nonzero delta_nm, row by row (CSR).  A zero weight contributes
   * nothing to the sum of A6, so leaving it out changes no result. */
  int nc = 0;
  for (int n = 1; n <= NMS_NOSC; n++) {
    c->conn_start[n] = nc;
    for (int m = 1; m <= NMS_NOSC; m++) {
      c->delta[n][m] = delta[n][m];
      if (delta[n][m] != 0.0) {
        c->conn_from[nc] = m;
        c->conn_w[nc] = delta[n][m];
        nc++;
      }
    }
  }
  c->conn_start[NMS_NOSC + 1] = nc;
  c->nconn = nc;
  return rc;
}

void cpg_delta_pairs(double delta[NMS_NOSC + 1][NMS_NOSC + 1], double w) {
  for (int n = 0; n <= NMS_NOSC; n++)
    for (int m = 0; m <= NMS_NOSC; m++) delta[n][m] = 0.0;
  for (int n = 1; n < NMS_NOSC; n += 2) {
    delta[n][n + 1] = w; /* extensor inhibits flexor */
    delta[n + 1][n] = w; /* and the other way round */
  }
}

void cpg_derivative(const nms_cpg *c, const double *u, const double *z, const double *feed,
                    double *du, double *dz) {
  du[0] = dz[0] = 0.0;
  for (int n = 1; n <= NMS_NOSC; n++) {
    /* A6: tau_n du_n/dt = -u_n + sum_m delta_nm max(u_m, 0) - beta z_n + u0 + feed_n */
    double s = -u[n] - c->beta * z[n] + c->u0;
    for (int j = c->conn_start[n]; j < c->conn_start[n + 1]; j++)
      s += c->conn_w[j] * pos(u[c->conn_from[j]]);
    if (feed) s += feed[n];
    du[n] = s * c->inv_tau[n];
    /* A6: tau'_n dz_n/dt = -z_n + max(u_n, 0) */
    dz[n] = (-z[n] + pos(u[n])) * c->inv_tau2[n];
  }
}

void cpg_output(const nms_cpg *c, const double *u, double feed_elbow_r, double feed_elbow_l,
                double c_joint[NMS_NJOINT + 1]) {
  /* The pelvis (q1..q3) has no actuator, and a joint no pair drives gets no stimulus. */
  for (int i = 0; i <= NMS_NJOINT; i++) c_joint[i] = 0.0;
  /* A7: c_i = sum_n lambda_in max(u_n, 0).  lambda_in is nonzero only for the two
   * oscillators of the pair that drives i, so the sum has two terms per DOF:
   * c_i = lambda_odd [u_odd]+ + lambda_even [u_even]+.  The signs are in lambda (flexor
   * positive, extensor negative in the default parameters), not imposed here. */
  for (int n = 1; n < NMS_NOSC; n += 2) {
    int i = nms_osc_joint(n);
    c_joint[i] = c->lambda[n] * pos(u[n]) + c->lambda[n + 1] * pos(u[n + 1]);
  }
  /* The pair 31/32 drives both shoulders in antiphase (arm swing): lambda_{21,n} =
   * -lambda_{19,n}.  nms_osc_joint(31) = 19, so c_19 is set above. */
  c_joint[21] = -c_joint[19];
  /* The elbows have no oscillator: A8's elbow feedback is the combined stimulus. */
  c_joint[20] = feed_elbow_r;
  c_joint[22] = feed_elbow_l;
}
