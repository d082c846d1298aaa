/* Tests of cpg: the oscillator map, the A6 derivative, the A7 output, and the rhythm of a
 * Matsuoka pair against an independent integration and the LINEAGE.md figures. */
#include "testutil.h"

#include <string.h>

#include "cpg.h"

static double posf(double x) { return x > 0.0 ? x : 0.0; }

/* --- the maps ------------------------------------------------------------------------ */

static void test_distinct_map(void **state) {
  (void)state;
  /* the rule of the brief / READING-NOTES, written out independently of cpg.h's table */
  for (int n = 1; n <= 10; n++) assert_int_equal(nms_osc_distinct(n), n);
  for (int n = 11; n <= 16; n++) assert_int_equal(nms_osc_distinct(n), n);
  for (int n = 17; n <= 22; n++) assert_int_equal(nms_osc_distinct(n), n - 6);
  assert_int_equal(nms_osc_distinct(23), 17);
  assert_int_equal(nms_osc_distinct(24), 18);
  assert_int_equal(nms_osc_distinct(25), 17);
  assert_int_equal(nms_osc_distinct(26), 18);
  assert_int_equal(nms_osc_distinct(27), 19);
  assert_int_equal(nms_osc_distinct(28), 20);
  assert_int_equal(nms_osc_distinct(29), 19);
  assert_int_equal(nms_osc_distinct(30), 20);
  assert_int_equal(nms_osc_distinct(31), 21);
  assert_int_equal(nms_osc_distinct(32), 22);
  assert_int_equal(nms_osc_distinct(0), 0);
  assert_int_equal(nms_osc_distinct(33), 0);
  /* every k is used, flexor k odd on odd n */
  int used[NMS_NOSC_DISTINCT + 1] = {0};
  for (int n = 1; n <= NMS_NOSC; n++) {
    int k = nms_osc_distinct(n);
    used[k]++;
    assert_int_equal(k % 2, n % 2);
  }
  for (int k = 1; k <= NMS_NOSC_DISTINCT; k++) assert_true(used[k] >= 1);
}

static void test_joint_map(void **state) {
  (void)state;
  static const int want[17] = {0, 4, 5, 6, 7, 8, 11, 12, 13, 16, 17, 18, 10, 15, 9, 14, 19};
  int driven[NMS_NJOINT + 1] = {0};
  for (int n = 1; n <= NMS_NOSC; n++) {
    assert_int_equal(nms_osc_joint(n), want[(n + 1) / 2]);
    driven[nms_osc_joint(n)]++;
  }
  /* pelvis 1-3 and the elbows 20, 22 and the left shoulder 21 have no pair of their own */
  for (int i = 1; i <= NMS_NJOINT; i++) {
    int none = i <= 3 || i == 20 || i == 21 || i == 22;
    assert_int_equal(driven[i], none ? 0 : 2);
  }
}

/* --- expansion, derivative ------------------------------------------------------------ */

static void distinct_params(double tau[22], double tau2[22], double lambda[22]) {
  for (int k = 1; k <= 22; k++) {
    tau[k - 1] = 0.01 * k;
    tau2[k - 1] = 0.1 * k;
    lambda[k - 1] = (k % 2) ? k : -k; /* flexor positive, extensor negative */
  }
}

static void test_expand(void **state) {
  (void)state;
  double tau[22], tau2[22], lambda[22];
  distinct_params(tau, tau2, lambda);
  static double delta[NMS_NOSC + 1][NMS_NOSC + 1];
  cpg_delta_pairs(delta, -2.0);
  delta[11][17] = -1.0; /* one connection between pairs (left hip flexor -> right) */
  static nms_cpg c;
  assert_int_equal(cpg_expand(&c, tau, tau2, lambda, 2.5, 5.5, delta), 0);
  assert_int_equal(c.nconn, 33);
  for (int n = 1; n <= NMS_NOSC; n++) {
    int k = nms_osc_distinct(n);
    assert_close(c.tau[n], 0.01 * k, 0);
    assert_close(c.tau2[n], 0.1 * k, 0);
    assert_close(c.lambda[n], (k % 2) ? k : -k, 0);
  }
  /* row 11 receives from 12 (pair) and 17, in column order */
  assert_int_equal(c.conn_start[12] - c.conn_start[11], 2);
  assert_int_equal(c.conn_from[c.conn_start[11]], 12);
  assert_int_equal(c.conn_from[c.conn_start[11] + 1], 17);
  assert_close(c.conn_w[c.conn_start[11] + 1], -1.0, 0);
  /* a bad time constant is reported */
  tau[4] = 0.0;
  assert_int_equal(cpg_expand(&c, tau, tau2, lambda, 2.5, 5.5, delta), -1);
}

static void test_derivative_hand(void **state) {
  (void)state;
  double tau[22], tau2[22], lambda[22];
  distinct_params(tau, tau2, lambda);
  static double delta[NMS_NOSC + 1][NMS_NOSC + 1];
  cpg_delta_pairs(delta, -2.0);
  delta[11][17] = -1.0;
  static nms_cpg c;
  cpg_expand(&c, tau, tau2, lambda, 2.5, 5.5, delta);
  double u[33] = {0}, z[33] = {0}, feed[33] = {0}, du[33], dz[33];
  u[11] = 1; u[12] = 2; u[17] = 3; u[18] = -1;
  z[11] = 0.4; z[18] = 0.2;
  feed[11] = 0.5; feed[18] = -0.5;
  cpg_derivative(&c, u, z, feed, du, dz);
  /* n = 11 (k 11: tau 0.11, tau' 1.1):
   *   du = (-1 + (-2)(2) + (-1)(3) - 2.5(0.4) + 5.5 + 0.5) / 0.11 = -3 / 0.11
   *   dz = (-0.4 + 1) / 1.1 = 0.6 / 1.1 */
  assert_close(du[11], -3.0 / 0.11, 1e-12);
  assert_close(dz[11], 0.6 / 1.1, 1e-12);
  /* n = 18 (k 12: tau 0.12, tau' 1.2), u18 < 0 so it does not excite z18:
   *   du = (1 + (-2)(3) - 2.5(0.2) + 5.5 - 0.5) / 0.12 = -0.5 / 0.12
   *   dz = (-0.2 + 0) / 1.2 */
  assert_close(du[18], -0.5 / 0.12, 1e-12);
  assert_close(dz[18], -0.2 / 1.2, 1e-12);
  /* every oscillator against the dense sum of A6 */
  for (int n = 1; n <= NMS_NOSC; n++) {
    double s = -u[n] - 2.5 * z[n] + 5.5 + feed[n];
    for (int m = 1; m <= NMS_NOSC; m++) s += delta[n][m] * posf(u[m]);
    assert_close(du[n], s / c.tau[n], 1e-12);
    assert_close(dz[n], (-z[n] + posf(u[n])) / c.tau2[n], 1e-12);
  }
  /* feed = NULL is no feedback */
  double du0[33], dz0[33], zero[33] = {0}, du1[33], dz1[33];
  cpg_derivative(&c, u, z, NULL, du0, dz0);
  cpg_derivative(&c, u, z, zero, du1, dz1);
  assert_memory_equal(du0, du1, sizeof du0);
  assert_memory_equal(dz0, dz1, sizeof dz0);
}

/* --- output (A7) --------------------------------------------------------------------- */

static void test_output_hand(void **state) {
  (void)state;
  double tau[22], tau2[22], lambda[22];
  distinct_params(tau, tau2, lambda); /* lambda_k = +k (k odd), -k (k even) */
  static double delta[NMS_NOSC + 1][NMS_NOSC + 1];
  cpg_delta_pairs(delta, -2.0);
  static nms_cpg c;
  cpg_expand(&c, tau, tau2, lambda, 2.5, 5.5, delta);
  double u[33] = {0};
  /* pair (u_odd, u_even) -> joint: hand computation with lambda_k = +-k */
  u[1] = 2;    u[2] = -1;   /* c4  = 1(2) - 2(0)            =   2   */
  u[3] = -1;   u[4] = 3;    /* c5  = 3(0) - 4(3)            = -12   */
  u[5] = 1;    u[6] = 1;    /* c6  = 5(1) - 6(1)            =  -1   */
  u[7] = 0;    u[8] = 0.5;  /* c7  = 7(0) - 8(0.5)          =  -4   */
  u[9] = 0.5;  u[10] = -2;  /* c8  = 9(0.5) - 10(0)         =   4.5 */
  u[11] = 1;   u[12] = 0;   /* c11 = 11(1) - 12(0)          =  11   */
  u[13] = 0;   u[14] = 1;   /* c12 = 13(0) - 14(1)          = -14   */
  u[15] = 2;   u[16] = 1;   /* c13 = 15(2) - 16(1)          =  14   */
  u[17] = 1;   u[18] = 2;   /* c16 = lambda11(1) + lambda12(2) = 11 - 24 = -13 */
  u[19] = -1;  u[20] = -1;  /* c17 = 0                              */
  u[21] = 3;   u[22] = -5;  /* c18 = lambda15(3)            =  45   */
  u[23] = 1;   u[24] = 1;   /* c10 = lambda17 + lambda18    = 17 - 18 = -1 */
  u[25] = 2;   u[26] = 0;   /* c15 = lambda17(2)            =  34   */
  u[27] = 0;   u[28] = 0.5; /* c9  = lambda20(0.5)          = -10   */
  u[29] = 1;   u[30] = 1;   /* c14 = lambda19 + lambda20    = 19 - 20 = -1 */
  u[31] = 2;   u[32] = 1;   /* c19 = lambda21(2) + lambda22(1) = 42 - 22 = 20; c21 = -20 */
  double cj[NMS_NJOINT + 1];
  cpg_output(&c, u, 0.7, -0.3, cj); /* elbows: c20 = 0.7, c22 = -0.3 */
  static const double want[NMS_NJOINT + 1] = {
      0,   0,   0,   0,   /* 0 unused, pelvis 1-3 */
      2,   -12, -1,  -4,  4.5, /* 4-8 trunk */
      -10, -1,  11,  -14, 14,  /* 9-13 right hip rot, ab/ad, flex, knee, ankle */
      -1,  34,  -13, 0,   45,  /* 14-18 left */
      20,  0.7, -20, -0.3};    /* 19-22 shoulders, elbows */
  for (int i = 0; i <= NMS_NJOINT; i++) {
    if (fabs(cj[i] - want[i]) > 1e-12) fail_msg("c_%d = %g, expected %g", i, cj[i], want[i]);
  }
}

/* --- rhythm of a pair ------------------------------------------------------------------ */

/* Period (upward zero crossings of u1 - u2, linearly interpolated) and half-amplitude
 * (half the peak-to-peak of the pair's output y1 - y2 = [u1]+ - [u2]+) after t0. */
typedef struct {
  double t0, prev_d, first, last, ymax, ymin;
  int ncross, have_prev;
} rhythm;

static void rhythm_init(rhythm *r, double t0) {
  memset(r, 0, sizeof *r);
  r->t0 = t0;
  r->ymax = -1e300;
  r->ymin = 1e300;
}

static void rhythm_sample(rhythm *r, double t, double h, double u1, double u2) {
  if (t < r->t0) return;
  double d = u1 - u2, y = posf(u1) - posf(u2);
  if (r->have_prev && r->prev_d < 0.0 && d >= 0.0) {
    double tc = t - h * d / (d - r->prev_d);
    if (r->ncross == 0) r->first = tc;
    r->last = tc;
    r->ncross++;
  }
  r->prev_d = d;
  r->have_prev = 1;
  if (y > r->ymax) r->ymax = y;
  if (y < r->ymin) r->ymin = y;
}

static double rhythm_period(const rhythm *r) {
  assert_true(r->ncross >= 3);
  return (r->last - r->first) / (r->ncross - 1);
}
static double rhythm_half_amplitude(const rhythm *r) { return 0.5 * (r->ymax - r->ymin); }

/* All 16 pairs with the same tau, tau', mutual inhibition delta inside each pair and no
 * feedback, integrated with the project's Heun step (improved Euler, integrate.c's formula)
 * at h through cpg_derivative.  Returns pair 1's rhythm; checks that every other pair, which
 * starts the same way, runs the same (no leak between pairs). */
static void heun_pairs(double tau, double tau2, double w, double beta, double u0, double h,
                       double t_end, double t0, double *period, double *half_amp) {
  double tau22[22], tau2_22[22], lambda22[22];
  for (int k = 0; k < 22; k++) {
    tau22[k] = tau;
    tau2_22[k] = tau2;
    lambda22[k] = 1.0;
  }
  static double delta[NMS_NOSC + 1][NMS_NOSC + 1];
  cpg_delta_pairs(delta, w);
  static nms_cpg c;
  assert_int_equal(cpg_expand(&c, tau22, tau2_22, lambda22, beta, u0, delta), 0);
  double u[33] = {0}, z[33] = {0};
  double k1u[33], k1z[33], k2u[33], k2z[33], ut[33], zt[33];
  for (int n = 1; n <= NMS_NOSC; n += 2) u[n] = 0.1; /* break the pair's symmetry */
  rhythm r;
  rhythm_init(&r, t0);
  long nstep = (long)(t_end / h + 0.5);
  for (long s = 1; s <= nstep; s++) {
    cpg_derivative(&c, u, z, NULL, k1u, k1z);
    for (int n = 1; n <= NMS_NOSC; n++) {
      ut[n] = u[n] + h * k1u[n];
      zt[n] = z[n] + h * k1z[n];
    }
    cpg_derivative(&c, ut, zt, NULL, k2u, k2z);
    for (int n = 1; n <= NMS_NOSC; n++) {
      u[n] += 0.5 * h * (k1u[n] + k2u[n]);
      z[n] += 0.5 * h * (k1z[n] + k2z[n]);
    }
    rhythm_sample(&r, s * h, h, u[1], u[2]);
  }
  for (int n = 3; n <= NMS_NOSC; n++) assert_close(u[n], u[(n % 2) ? 1 : 2], 1e-12);
  *period = rhythm_period(&r);
  *half_amp = rhythm_half_amplitude(&r);
}

/* Independent reference: the two-neuron pair written out here (not through cpg.c),
 * classical RK4 at 1e-5 s. */
static void pair_rhs(const double x[4], double tau, double tau2, double w, double beta,
                     double u0, double dx[4]) {
  dx[0] = (-x[0] + w * posf(x[1]) - beta * x[2] + u0) / tau;
  dx[1] = (-x[1] + w * posf(x[0]) - beta * x[3] + u0) / tau;
  dx[2] = (-x[2] + posf(x[0])) / tau2;
  dx[3] = (-x[3] + posf(x[1])) / tau2;
}

static void rk4_pair(double tau, double tau2, double w, double beta, double u0, double h,
                     double t_end, double t0, double *period, double *half_amp) {
  double x[4] = {0.1, 0, 0, 0}, k1[4], k2[4], k3[4], k4[4], xt[4];
  rhythm r;
  rhythm_init(&r, t0);
  long nstep = (long)(t_end / h + 0.5);
  for (long s = 1; s <= nstep; s++) {
    pair_rhs(x, tau, tau2, w, beta, u0, k1);
    for (int i = 0; i < 4; i++) xt[i] = x[i] + 0.5 * h * k1[i];
    pair_rhs(xt, tau, tau2, w, beta, u0, k2);
    for (int i = 0; i < 4; i++) xt[i] = x[i] + 0.5 * h * k2[i];
    pair_rhs(xt, tau, tau2, w, beta, u0, k3);
    for (int i = 0; i < 4; i++) xt[i] = x[i] + h * k3[i];
    pair_rhs(xt, tau, tau2, w, beta, u0, k4);
    for (int i = 0; i < 4; i++) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    rhythm_sample(&r, s * h, h, x[0], x[1]);
  }
  *period = rhythm_period(&r);
  *half_amp = rhythm_half_amplitude(&r);
}

/* Taga's hip pair (LINEAGE.md 2): tau 0.05 s, tau' 0.6 s, delta -2, beta 2.5, u0 5.5.
 * 30 s, measured over the last 15 s (as LINEAGE.md 3). */
#define TAU 0.05
#define TAU2 0.6
#define W (-2.0)
#define BETA 2.5
#define H_PAPER 4e-4 /* 0.4 ms, the paper's step (2.8) */

static void test_pair_matches_reference_and_lineage(void **state) {
  (void)state;
  double p, a, pr, ar;
  heun_pairs(TAU, TAU2, W, BETA, 5.5, H_PAPER, 30.0, 15.0, &p, &a);
  rk4_pair(TAU, TAU2, W, BETA, 5.5, 1e-5, 30.0, 15.0, &pr, &ar);
  print_message("Heun 0.4 ms: P = %.5f s, A = %.4f; RK4 1e-5 s: P = %.5f s, A = %.4f\n", p, a,
                pr, ar);
  /* Heun at 0.4 ms against the reference: 0.1 % on the period and on the amplitude (the
   * two agree to about 1e-5 relative; the margin is for other compilers and flags). */
  assert_close(p, pr, 1e-3 * pr);
  assert_close(a, ar, 1e-3 * ar);
  /* LINEAGE.md 3 (Euler at 0.1 ms, figures rounded to 4 and 3 digits): 1 % on both. */
  assert_close(p, 1.126, 0.01 * 1.126);
  assert_close(a, 3.09, 0.01 * 3.09);
  assert_close(pr, 1.126, 0.01 * 1.126);
  assert_close(ar, 3.09, 0.01 * 3.09);
}

/* With feed = 0 the pair is time-invariant under t -> k t when both time constants scale
 * by k, so P(k tau, k tau') = k P exactly; through the fixed 0.4 ms Heun step the two runs
 * differ only by their discretization error: 0.1 % on the period and the amplitude (seen:
 * under 0.002 %). */
static void test_time_scaling(void **state) {
  (void)state;
  double p1, a1;
  heun_pairs(TAU, TAU2, W, BETA, 5.5, H_PAPER, 30.0, 15.0, &p1, &a1);
  const double ks[2] = {0.5, 2.0};
  for (int i = 0; i < 2; i++) {
    double k = ks[i], pk, ak;
    heun_pairs(k * TAU, k * TAU2, W, BETA, 5.5, H_PAPER, 30.0 * k, 15.0 * k, &pk, &ak);
    print_message("k = %.1f: P = %.5f s (k P = %.5f), A = %.4f (A(1) = %.4f)\n", k, pk,
                  k * p1, ak, a1);
    assert_close(pk, k * p1, 1e-3 * k * p1);
    assert_close(ak, a1, 1e-3 * a1); /* time scaling leaves the amplitude alone */
  }
}

/* max(k u, 0) = k max(u, 0) for k > 0, so with feed = 0 the whole system is homogeneous of
 * degree one in (u, z, u0): the limit cycle for k u0 is k times the one for u0, with the same
 * period.  LINEAGE.md: u0 = 1.0 / 5.5 / 8.3 give P 1.126 s and half-amplitudes 0.56 / 3.09 /
 * 4.67.  Tolerances: 0.1 % on the period and on A/u0 (the runs start from the same u1 = 0.1,
 * so only the transient differs); 1 % on the rounded LINEAGE figures. */
static void test_u0_independence(void **state) {
  (void)state;
  const double u0s[3] = {1.0, 5.5, 8.3}, lineage_a[3] = {0.56, 3.09, 4.67};
  double p[3], a[3];
  for (int i = 0; i < 3; i++) {
    heun_pairs(TAU, TAU2, W, BETA, u0s[i], H_PAPER, 30.0, 15.0, &p[i], &a[i]);
    assert_close(a[i], lineage_a[i], 0.01 * lineage_a[i]);
  }
  print_message("u0 1 / 5.5 / 8.3: P = %.5f / %.5f / %.5f s, A = %.4f / %.4f / %.4f\n", p[0],
                p[1], p[2], a[0], a[1], a[2]);
  for (int i = 1; i < 3; i++) {
    assert_close(p[i], p[0], 1e-3 * p[0]);
    assert_close(a[i] / u0s[i], a[0] / u0s[0], 1e-3 * a[0] / u0s[0]);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_distinct_map),
      cmocka_unit_test(test_joint_map),
      cmocka_unit_test(test_expand),
      cmocka_unit_test(test_derivative_hand),
      cmocka_unit_test(test_output_hand),
      cmocka_unit_test(test_pair_matches_reference_and_lineage),
      cmocka_unit_test(test_time_scaling),
      cmocka_unit_test(test_u0_independence),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
