/* Peripheral system (A10): min sum s^3 s.t. A s = c, s >= 0.
 *
 * Every check compares with an expectation computed here independently of the solver:
 * closed forms (1 DOF, the hand case, a non-spanning group), the optimality conditions and
 * the duality gap recomputed from (s, lambda), an augmented-Lagrangian primal solver with
 * exact coordinate minimization, and a Lawson-Hanson NNLS for the infeasible cases. */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "lp_vertex.h"
#include "peripheral.h"
#include "testutil.h"

#define ND NMS_MAX_GROUP_DOF
#define NM NMS_MAX_GROUP_MUSCLE

/* ---- helpers --------------------------------------------------------------------------- */

/* A leg-like group: each muscle crosses 1-3 DOF with moment arms of 0.01-0.1 m (either
 * sign) and has a force gain of 1000-5000 N, so A_im is 10-500 N m per unit stimulus. */
static void random_group(uint64_t *seed, int n, int nm, double *A) {
  for (int k = 0; k < n * nm; k++) A[k] = 0.0;
  for (int m = 0; m < nm; m++) {
    double gain_N = test_rand(seed, 1000, 5000);
    int ncross = 1 + (int)test_rand(seed, 0, 3);
    for (int k = 0; k < ncross; k++) {
      int i = (int)test_rand(seed, 0, n);
      double arm_m = test_rand(seed, 0.01, 0.1);
      if (test_rand(seed, 0, 1) < 0.5) arm_m = -arm_m;
      A[i * nm + m] = arm_m * gain_N;
    }
  }
}

static void mat_vec(int n, int nm, const double *A, const double *s, double *out) {
  for (int i = 0; i < n; i++) {
    out[i] = 0.0;
    for (int m = 0; m < nm; m++) out[i] += A[i * nm + m] * s[m];
  }
}

static double resid_max(int n, int nm, const double *A, const double *s, const double *c) {
  double As[ND], r = 0.0;
  mat_vec(n, nm, A, s, As);
  for (int i = 0; i < n; i++)
    if (fabs(As[i] - c[i]) > r) r = fabs(As[i] - c[i]);
  return r;
}

static double resid_norm2(int n, int nm, const double *A, const double *s, const double *c) {
  double As[ND], r = 0.0;
  mat_vec(n, nm, A, s, As);
  for (int i = 0; i < n; i++) r += (As[i] - c[i]) * (As[i] - c[i]);
  return sqrt(r);
}

static double cubic_cost(int nm, const double *s) {
  double J = 0.0;
  for (int m = 0; m < nm; m++) J += s[m] * s[m] * s[m];
  return J;
}

/* y_m = a_m . lambda, column by column */
static double col_dot(int n, int nm, const double *A, int m, const double *lam) {
  double y = 0.0;
  for (int i = 0; i < n; i++) y += A[i * nm + m] * lam[i];
  return y;
}

/* the dual function phi(lambda) = lambda.c - (2/(3 sqrt 3)) sum max(0, a_m.lambda)^(3/2) */
static double dual_value(int n, int nm, const double *A, const double *c, const double *lam) {
  double v = 0.0;
  for (int i = 0; i < n; i++) v += lam[i] * c[i];
  for (int m = 0; m < nm; m++) {
    double y = col_dot(n, nm, A, m, lam);
    if (y > 0) v -= 2.0 / (3.0 * sqrt(3.0)) * y * sqrt(y);
  }
  return v;
}

/* Independent primal solver: the augmented Lagrangian
 *   L(s, mu) = sum s^3 - mu.(A s - c) + (beta/2) |A s - c|^2
 * minimized over s >= 0 by cyclic coordinate descent, each coordinate exactly: dL/ds_m =
 * 3 s^2 + B s + C with B = beta |a_m|^2, C = beta a_m.q - a_m.mu (q: A s - c without m),
 * whose nonnegative root is -2C / (B + sqrt(B^2 - 12 C)) when C < 0, else s_m = 0; then
 * mu <- mu - beta (A s - c).  Nothing here is shared with the solver (no dual Newton). */
static void alm_solve_box(int n, int nm, const double *A, const double *c, double smax, double *s);
static void alm_solve(int n, int nm, const double *A, const double *c, double *s) {
  alm_solve_box(n, nm, A, c, INFINITY, s);
}
/* the same over 0 <= s_m <= smax: each coordinate's convex 1-D minimum clamped to the box */
static void alm_solve_box(int n, int nm, const double *A, const double *c, double smax, double *s) {
  double mu[ND] = {0}, r[ND], a2[NM], a2max = 0.0, cmax = 0.0;
  for (int m = 0; m < nm; m++) {
    s[m] = 0.0;
    a2[m] = 0.0;
    for (int i = 0; i < n; i++) a2[m] += A[i * nm + m] * A[i * nm + m];
    if (a2[m] > a2max) a2max = a2[m];
  }
  for (int i = 0; i < n; i++)
    if (fabs(c[i]) > cmax) cmax = fabs(c[i]);
  double beta = 10.0 / a2max;
  for (int outer = 0; outer < 2000; outer++) {
    for (int i = 0; i < n; i++) {
      r[i] = -c[i];
      for (int m = 0; m < nm; m++) r[i] += A[i * nm + m] * s[m];
    }
    for (int sweep = 0; sweep < 2000; sweep++) {
      double dmax = 0.0;
      for (int m = 0; m < nm; m++) {
        if (a2[m] == 0.0) continue;
        double aq = 0.0, amu = 0.0;
        for (int i = 0; i < n; i++) {
          aq += A[i * nm + m] * (r[i] - A[i * nm + m] * s[m]);
          amu += A[i * nm + m] * mu[i];
        }
        double B = beta * a2[m], C = beta * aq - amu;
        double sn = C < 0 ? -2.0 * C / (B + sqrt(B * B - 12.0 * C)) : 0.0;
        if (sn > smax) sn = smax;
        double ds = sn - s[m];
        if (fabs(ds) > dmax) dmax = fabs(ds);
        for (int i = 0; i < n; i++) r[i] += A[i * nm + m] * ds;
        s[m] = sn;
      }
      if (dmax < 1e-15) break;
    }
    double rm = 0.0;
    for (int i = 0; i < n; i++) {
      mu[i] -= beta * r[i];
      if (fabs(r[i]) > rm) rm = fabs(r[i]);
    }
    if (rm < 1e-12 * cmax) break;
  }
}

/* Independent NNLS (Lawson-Hanson): min |A x - b|_2 over x >= 0; returns the distance. */
static int ls_on_set(int n, int nm, const double *A, const double *b, const int *P, double *z) {
  int idx[NM], k = 0;
  for (int j = 0; j < nm; j++) {
    z[j] = 0.0;
    if (P[j]) idx[k++] = j;
  }
  double G[NM][NM], rhs[NM], L[NM][NM], u[NM];
  for (int a = 0; a < k; a++) {
    rhs[a] = 0.0;
    for (int i = 0; i < n; i++) rhs[a] += A[i * nm + idx[a]] * b[i];
    for (int e = 0; e < k; e++) {
      G[a][e] = 0.0;
      for (int i = 0; i < n; i++) G[a][e] += A[i * nm + idx[a]] * A[i * nm + idx[e]];
    }
  }
  for (int j = 0; j < k; j++) {
    double v = G[j][j];
    for (int q = 0; q < j; q++) v -= L[j][q] * L[j][q];
    if (!(v > 1e-12 * G[j][j])) return -1; /* dependent column */
    L[j][j] = sqrt(v);
    for (int i = j + 1; i < k; i++) {
      double w = G[i][j];
      for (int q = 0; q < j; q++) w -= L[i][q] * L[j][q];
      L[i][j] = w / L[j][j];
    }
  }
  for (int i = 0; i < k; i++) {
    double v = rhs[i];
    for (int q = 0; q < i; q++) v -= L[i][q] * u[q];
    u[i] = v / L[i][i];
  }
  for (int i = k - 1; i >= 0; i--) {
    double v = u[i];
    for (int q = i + 1; q < k; q++) v -= L[q][i] * u[q];
    u[i] = v / L[i][i];
  }
  for (int a = 0; a < k; a++) z[idx[a]] = u[a];
  return 0;
}

static double nnls(int n, int nm, const double *A, const double *b, double *x) {
  int P[NM] = {0};
  double z[NM], r[ND], amax = 0.0, bmax = 0.0;
  for (int j = 0; j < nm; j++) x[j] = 0.0;
  for (int k = 0; k < n * nm; k++)
    if (fabs(A[k]) > amax) amax = fabs(A[k]);
  for (int i = 0; i < n; i++)
    if (fabs(b[i]) > bmax) bmax = fabs(b[i]);
  for (int outer = 0; outer < 3 * nm + 10; outer++) {
    mat_vec(n, nm, A, x, r);
    for (int i = 0; i < n; i++) r[i] = b[i] - r[i];
    int jmax = -1;
    double wmax = 1e-12 * amax * bmax;
    for (int j = 0; j < nm; j++) {
      double w = 0.0;
      for (int i = 0; i < n; i++) w += A[i * nm + j] * r[i];
      if (!P[j] && w > wmax) {
        wmax = w;
        jmax = j;
      }
    }
    if (jmax < 0) break;
    P[jmax] = 1;
    for (int inner = 0; inner < nm + 5; inner++) {
      if (ls_on_set(n, nm, A, b, P, z)) {
        P[jmax] = 0;
        break;
      }
      int ok = 1;
      for (int j = 0; j < nm; j++)
        if (P[j] && z[j] <= 0) ok = 0;
      if (ok) {
        memcpy(x, z, sizeof(double) * nm);
        break;
      }
      double alpha = 1.0;
      for (int j = 0; j < nm; j++)
        if (P[j] && z[j] <= 0 && x[j] / (x[j] - z[j]) < alpha) alpha = x[j] / (x[j] - z[j]);
      for (int j = 0; j < nm; j++) {
        x[j] += alpha * (z[j] - x[j]);
        if (P[j] && x[j] <= 1e-15) {
          P[j] = 0;
          x[j] = 0.0;
        }
      }
    }
  }
  return resid_norm2(n, nm, A, x, b);
}

static void assert_all_finite_nonneg(int nm, const double *s) {
  for (int m = 0; m < nm; m++) {
    assert_true(isfinite(s[m]));
    assert_true(s[m] >= 0.0);
  }
}

/* ---- the hand-computed case -------------------------------------------------------------- */

/* 1 DOF, a = (1, 2), c = 3.  Stationarity gives s_m = sqrt(a_m lambda / 3), so
 *   c = sum a_m s_m = sqrt(lambda/3) (1 * 1 + 2 * sqrt 2) = sqrt(lambda/3) (1 + 2 sqrt 2) = 3
 *   => sqrt(lambda/3) = 3 / (1 + 2 sqrt 2),  s_1 = 3 / (1 + 2 sqrt 2) = 0.78361162...,
 *      s_2 = sqrt 2 s_1 = 1.10819418...,  lambda = 27 / (1 + 2 sqrt 2)^2 = 27 / (9 + 4 sqrt 2)
 *      = 1.84213...,  J = s_1^3 + s_2^3 = s_1^3 (1 + 2 sqrt 2) = lambda c / 3 = lambda. */
static void test_hand_two_muscles(void **st) {
  (void)st;
  const double A[2] = {1.0, 2.0}, c[1] = {3.0};
  double s[2], lam[1] = {0.0};
  peripheral_result res;
  int rc = peripheral_solve(1, 2, A, c, s, lam, &res);
  double s1 = 3.0 / (1.0 + 2.0 * sqrt(2.0)), lambda = 27.0 / (9.0 + 4.0 * sqrt(2.0));
  printf("  s = (%.12f, %.12f), lambda = %.12f (hand: %.12f, %.12f, %.12f)\n", s[0], s[1],
         lam[0], s1, sqrt(2.0) * s1, lambda);
  assert_int_equal(rc, 0);
  assert_int_equal(res.feasible, 1);
  assert_close(s[0], s1, 1e-14);
  assert_close(s[1], sqrt(2.0) * s1, 1e-14);
  assert_close(lam[0], lambda, 1e-14);
  assert_close(cubic_cost(2, s), lambda, 1e-14);
  assert_close(s[0] + 2.0 * s[1], 3.0, 1e-14);
  assert_true(res.residual <= 1e-14);
}

/* 1 DOF, any signs: the active muscles are those with a_m c > 0, and
 * lambda = 3 (c / sum_active |a_m|^(3/2))^2 sign(c), s_m = sqrt(a_m lambda / 3). */
static void test_one_dof_closed_form(void **st) {
  (void)st;
  uint64_t seed = 11;
  for (int trial = 0; trial < 200; trial++) {
    int nm = 1 + (int)test_rand(&seed, 0, 6);
    double A[NM], c[1], s[NM], lam[1] = {0.0}, sum = 0.0;
    for (int m = 0; m < nm; m++) A[m] = test_rand(&seed, -500, 500);
    A[0] = 300.0; /* one positive ... */
    if (nm > 1) A[1] = -250.0; /* ... and one negative column: feasible for any c */
    c[0] = test_rand(&seed, -100, 100);
    for (int m = 0; m < nm; m++)
      if (A[m] * c[0] > 0) sum += pow(fabs(A[m]), 1.5);
    double lambda = 3.0 * pow(c[0] / sum, 2) * (c[0] > 0 ? 1 : -1);
    peripheral_result res;
    int rc = peripheral_solve(1, nm, A, c, s, lam, &res);
    if (nm == 1 && c[0] < 0) { /* a lone positive column cannot pull: infeasible */
      assert_int_equal(rc, 1);
      assert_close(s[0], 0.0, 0.0);
      continue;
    }
    assert_int_equal(rc, 0);
    assert_close(lam[0], lambda, 1e-12 * fabs(lambda));
    for (int m = 0; m < nm; m++) {
      double expect = A[m] * lambda > 0 ? sqrt(A[m] * lambda / 3.0) : 0.0;
      assert_close(s[m], expect, 1e-12);
    }
    assert_true(resid_max(1, nm, A, s, c) <= 1e-9);
  }
}

/* ---- random feasible groups -------------------------------------------------------------- */

/* c = A s_true with s_true in (0, 0.15]: moments of 1-100 N m.  Checks:
 *  - A s = c to 1e-9 N m (recomputed here), and the reported residual is that one;
 *  - optimality (KKT): s_m = sqrt(max(0, a_m.lambda)/3) to 1e-9, 3 s_m^2 = a_m.lambda where
 *    s_m > 0 and a_m.lambda <= 0 where s_m = 0 (to 1e-12 of 3 max s^2), and a duality gap
 *    J(s) - phi(lambda) below 1e-9 J;
 *  - the independent augmented-Lagrangian solution: feasible to 1e-8 N m, same cost to
 *    1e-8 relative, and above the Lagrangian bound phi(lambda) + lambda.(A s_alm - c). */
static void test_random_feasible(void **st) {
  (void)st;
  const int sizes[][2] = {{5, 18}, {5, 14}, {2, 5}, {1, 3}, {8, 32}};
  uint64_t seed = 2024;
  for (size_t z = 0; z < sizeof sizes / sizeof sizes[0]; z++) {
    int n = sizes[z][0], nm = sizes[z][1];
    double worst_res = 0, worst_kkt = 0, worst_gap = 0, worst_alm = 0, cmin = 1e300, cmaxall = 0;
    for (int trial = 0; trial < 40; trial++) {
      double A[ND * NM], st_[NM], c[ND], s[NM], lam[ND] = {0}, s_alm[NM];
      random_group(&seed, n, nm, A);
      for (int m = 0; m < nm; m++) st_[m] = test_rand(&seed, 0.0, 0.15);
      mat_vec(n, nm, A, st_, c);
      double cmax = 0;
      for (int i = 0; i < n; i++) cmax = fmax(cmax, fabs(c[i]));
      cmin = fmin(cmin, cmax);
      cmaxall = fmax(cmaxall, cmax);

      peripheral_result res;
      int rc = peripheral_solve(n, nm, A, c, s, lam, &res);
      assert_int_equal(rc, 0);
      assert_int_equal(res.feasible, 1);
      assert_all_finite_nonneg(nm, s);
      double r = resid_max(n, nm, A, s, c);
      assert_true(r <= 1e-9);
      assert_close(res.residual, r, 1e-12);
      worst_res = fmax(worst_res, r);

      double smax = 0;
      for (int m = 0; m < nm; m++) smax = fmax(smax, s[m]);
      for (int m = 0; m < nm; m++) {
        double y = col_dot(n, nm, A, m, lam);
        double kkt = fabs(s[m] - sqrt(fmax(0.0, y) / 3.0));
        assert_true(kkt <= 1e-9);
        worst_kkt = fmax(worst_kkt, kkt);
        if (s[m] > 0)
          assert_close(3.0 * s[m] * s[m], y, 1e-12 * 3.0 * smax * smax);
        else
          assert_true(y <= 1e-12 * 3.0 * smax * smax);
      }
      double J = cubic_cost(nm, s), phi = dual_value(n, nm, A, c, lam);
      assert_true(fabs(J - phi) <= 1e-9 * J);
      worst_gap = fmax(worst_gap, fabs(J - phi) / J);

      alm_solve(n, nm, A, c, s_alm);
      double J_alm = cubic_cost(nm, s_alm), Ar[ND], lr = 0.0;
      assert_true(resid_max(n, nm, A, s_alm, c) <= 1e-8);
      assert_close(J_alm, J, 1e-8 * J);
      worst_alm = fmax(worst_alm, fabs(J_alm - J) / J);
      mat_vec(n, nm, A, s_alm, Ar);
      for (int i = 0; i < n; i++) lr += lam[i] * (Ar[i] - c[i]);
      assert_true(J_alm - lr >= phi - 1e-12 * J);
    }
    printf("  %dx%d: max|c| %.3g-%.3g N m; worst |As-c| %.2e N m, KKT %.2e, gap %.2e, "
           "|J-J_alm|/J %.2e\n",
           n, nm, cmin, cmaxall, worst_res, worst_kkt, worst_gap, worst_alm);
  }
}

/* c on the boundary of the cone: columns (1,0), (0,1), (1,1) x 100 N m, c = (50, 0).  Only
 * the first muscle can act (any other adds to DOF 2, which must stay at 0): s = (0.5, 0, 0). */
static void test_boundary_feasible(void **st) {
  (void)st;
  const double A[6] = {100, 0, 100, 0, 100, 100}, c[2] = {50, 0};
  double s[3], lam[2] = {0, 0};
  peripheral_result res;
  int rc = peripheral_solve(2, 3, A, c, s, lam, &res);
  assert_int_equal(rc, 0);
  assert_close(s[0], 0.5, 1e-12);
  assert_close(s[1], 0.0, 1e-12);
  assert_close(s[2], 0.0, 1e-12);
  assert_true(resid_max(2, 3, A, s, c) <= 1e-9);
}

/* ---- infeasible and degenerate ----------------------------------------------------------- */
/* Degenerate groups: all moment arms >= 0 (a pointed cone) and c = A s_true with two
 * muscles only, so c lies on a low-dimensional face of the cone, several muscles sit at
 * a_m.lambda = 0 at the optimum and the dual optimum is not unique.  This cannot happen in a
 * group whose columns positively span (every DOF has flexors and extensors), but the solver
 * must stay sane: s finite and >= 0, the constraints met closely, and the flag telling the
 * truth about the residual it reports (feasible <=> residual <= PERIPHERAL_RTOL scale). */
static void test_degenerate_random(void **st) {
  (void)st;
  uint64_t seed = 31;
  int n = 5, nm = 18, flagged = 0, trials = 300;
  double worst = 0;
  for (int trial = 0; trial < trials; trial++) {
    double A[ND * NM], st_[NM] = {0}, c[ND], s[NM], lam[ND] = {0};
    random_group(&seed, n, nm, A);
    for (int k = 0; k < n * nm; k++) A[k] = fabs(A[k]);
    st_[(int)test_rand(&seed, 0, nm)] = test_rand(&seed, 0.01, 0.15);
    st_[(int)test_rand(&seed, 0, nm)] = test_rand(&seed, 0.01, 0.15);
    mat_vec(n, nm, A, st_, c);
    peripheral_result res;
    int rc = peripheral_solve(n, nm, A, c, s, lam, &res);
    assert_all_finite_nonneg(nm, s);
    double r = resid_max(n, nm, A, s, c), As_abs[ND], scale = 0;
    for (int i = 0; i < n; i++) {
      As_abs[i] = 0;
      for (int m = 0; m < nm; m++) As_abs[i] += A[i * nm + m] * s[m];
      scale = fmax(scale, fmax(fabs(c[i]), As_abs[i]));
    }
    assert_close(res.residual, r, 1e-12 * scale);
    assert_int_equal(res.feasible, r <= PERIPHERAL_RTOL * scale);
    assert_int_equal(rc, !res.feasible);
    assert_true(r <= 1e-5 * scale);
    worst = fmax(worst, r / scale);
    flagged += rc != 0;
  }
  printf("  %d pointed-cone cases: worst |As-c|/scale %.2e, %d flagged as not met to "
         "%.0e scale\n",
         trials, worst, flagged, PERIPHERAL_RTOL);
  assert_true(flagged <= trials / 20);
}


/* All columns pull one way and c asks for the other: nothing helps, so s = 0, residual |c|. */
static void test_infeasible_one_way(void **st) {
  (void)st;
  const double A[3] = {100, 200, 300}, c[1] = {-5};
  double s[3], lam[1] = {0};
  peripheral_result res;
  int rc = peripheral_solve(1, 3, A, c, s, lam, &res);
  assert_int_equal(rc, 1);
  assert_int_equal(res.feasible, 0);
  for (int m = 0; m < 3; m++) assert_close(s[m], 0.0, 0.0);
  assert_close(res.residual, 5.0, 1e-12);
  assert_true(isfinite(lam[0]));
}

/* 2 DOF whose columns all lie along (1, 1): b_m (1, 1) with b = (50, 100, 150) N m.  The
 * closest point to c = (30, 10) is (20, 20) (residual (10, -10)); reaching it with least
 * cost is the 1-DOF problem sum b_m s_m = 20: s_m = sqrt(b_m) 20 / sum b^(3/2). */
static void test_infeasible_not_spanning(void **st) {
  (void)st;
  const double b[3] = {50, 100, 150};
  double A[6], c[2] = {30, 10}, s[3], lam[2] = {0, 0}, sum = 0;
  for (int m = 0; m < 3; m++) {
    A[m] = A[3 + m] = b[m];
    sum += pow(b[m], 1.5);
  }
  peripheral_result res;
  int rc = peripheral_solve(2, 3, A, c, s, lam, &res);
  assert_int_equal(rc, 1);
  assert_int_equal(res.feasible, 0);
  assert_all_finite_nonneg(3, s);
  /* to 1e-6 relative: the best effort is regularized (rho = PERIPHERAL_RHO_REL max |a_m|^2,
   * 1e-6: a bias of ~3e-7 here), and its multipliers hold the large (c - A s)/rho, so their
   * small share along the columns, which sets s, carries rounding of about eps/rho_rel */
  printf("  s = (%.10f, %.10f, %.10f), closed form (%.10f, %.10f, %.10f), |As - c| = %.10f\n",
         s[0], s[1], s[2], sqrt(b[0]) * 20 / sum, sqrt(b[1]) * 20 / sum, sqrt(b[2]) * 20 / sum,
         res.residual);
  for (int m = 0; m < 3; m++) assert_close(s[m], sqrt(b[m]) * 20.0 / sum, 1e-6 * s[m]);
  assert_close(res.residual, 10.0, 1e-6 * 10.0);
}

/* Random 5x18 groups whose first row is >= 0, with c_0 < 0: infeasible.  The best effort is
 * documented as the minimizer of G(s) = sum s^3 + |A s - c|^2 / (2 rho), rho =
 * PERIPHERAL_RHO_REL max_m |a_m|^2.  Against the independent NNLS point x: |A s - c| >=
 * |A x - c| (nothing is closer than the NNLS distance), G(s) <= G(x), and where x needs no
 * large stimuli (max x <= 1) the distance exceeds NNLS's by at most the bias bound below. */
static void test_infeasible_random(void **st) {
  (void)st;
  uint64_t seed = 77;
  int n = 5, nm = 18, compared = 0;
  double worst = 0;
  for (int trial = 0; trial < 100; trial++) {
    double A[ND * NM], c[ND], s[NM], x[NM], lam[ND] = {0};
    random_group(&seed, n, nm, A);
    for (int m = 0; m < nm; m++) A[m] = fabs(A[m]);
    for (int i = 0; i < n; i++) c[i] = test_rand(&seed, -100, 100);
    c[0] = -fabs(c[0]) - 1.0;
    peripheral_result res;
    int rc = peripheral_solve(n, nm, A, c, s, lam, &res);
    assert_int_equal(rc, 1);
    assert_int_equal(res.feasible, 0);
    assert_all_finite_nonneg(nm, s);
    for (int i = 0; i < n; i++) assert_true(isfinite(lam[i]));
    assert_close(res.residual, resid_max(n, nm, A, s, c), 1e-9);

    double dist = nnls(n, nm, A, c, x), ours = resid_norm2(n, nm, A, s, c);
    assert_true(ours >= dist * (1 - 1e-12));
    double colmax2 = 0;
    for (int m = 0; m < nm; m++) {
      double v = 0;
      for (int i = 0; i < n; i++) v += A[i * nm + m] * A[i * nm + m];
      colmax2 = fmax(colmax2, v);
    }
    double rho = PERIPHERAL_RHO_REL * colmax2;
    double G = cubic_cost(nm, s) + ours * ours / (2 * rho);
    double Gx = cubic_cost(nm, x) + dist * dist / (2 * rho);
    assert_true(G <= Gx * (1 + 1e-9));
    double xmax = 0;
    for (int m = 0; m < nm; m++) xmax = fmax(xmax, x[m]);
    if (xmax <= 1.0) {
      /* G(s) <= G(x) gives |r_s|^2 - |r_x|^2 <= 2 rho (sum x^3 - sum s^3) <= 2 rho sum x^3,
       * so |r_s| - |r_x| <= rho sum x^3 / |r_x|: the regularization's bias, bounded by hand */
      double bias = rho * cubic_cost(nm, x) / dist;
      if (!(ours - dist <= bias * (1 + 1e-6) + 1e-12 * dist))
        printf("ERROR: |As-c| %.12g, NNLS distance %.12g, bias bound %.3g\n", ours, dist, bias);
      assert_true(ours - dist <= bias * (1 + 1e-6) + 1e-12 * dist);
      worst = fmax(worst, (ours - dist) / dist);
      compared++;
    }
  }
  printf("  %d of 100 with NNLS stimuli <= 1: worst (|As-c| - dist)/dist = %.2e\n", compared,
         worst);
  assert_true(compared >= 20);
}

static void test_zero_c(void **st) {
  (void)st;
  uint64_t seed = 5;
  double A[5 * 18], c[5] = {0}, s[18], lam[5] = {1, -2, 3, -4, 5};
  random_group(&seed, 5, 18, A);
  peripheral_result res;
  int rc = peripheral_solve(5, 18, A, c, s, lam, &res);
  assert_int_equal(rc, 0);
  assert_int_equal(res.feasible, 1);
  for (int m = 0; m < 18; m++) assert_close(s[m], 0.0, 0.0);
  for (int i = 0; i < 5; i++) assert_close(lam[i], 0.0, 0.0);
  assert_close(res.residual, 0.0, 0.0);
}

/* Zero columns (a muscle with no force gain) get s = 0 and change nothing else; a group
 * whose columns are all zero can only give s = 0, flagged infeasible. */
static void test_zero_columns(void **st) {
  (void)st;
  uint64_t seed = 8;
  double A[5 * 18], c[5], s[18], s_ref[18], st_[18], lam[5] = {0}, lam_ref[5] = {0};
  random_group(&seed, 5, 18, A);
  for (int m = 0; m < 18; m++) st_[m] = (m % 4 == 1) ? 0.0 : test_rand(&seed, 0, 0.15);
  mat_vec(5, 18, A, st_, c);
  double Ar[5 * 13];
  int k = 0, keep[18];
  for (int m = 0; m < 18; m++) keep[m] = m % 4 != 1;
  for (int i = 0; i < 5; i++)
    for (int m = 0, j = 0; m < 18; m++)
      if (keep[m]) Ar[i * 13 + j++] = A[i * 18 + m];
  for (int m = 0; m < 18; m++)
    if (!keep[m])
      for (int i = 0; i < 5; i++) A[i * 18 + m] = 0.0;
  peripheral_result res, res_ref;
  assert_int_equal(peripheral_solve(5, 18, A, c, s, lam, &res), 0);
  assert_int_equal(peripheral_solve(5, 13, Ar, c, s_ref, lam_ref, &res_ref), 0);
  for (int m = 0; m < 18; m++) {
    if (keep[m]) assert_close(s[m], s_ref[k++], 1e-12);
    else assert_close(s[m], 0.0, 0.0);
  }
  assert_true(res.residual <= 1e-9);

  double Z[2 * 3] = {0}, cz[2] = {1, -2}, sz[3], lz[2] = {0, 0};
  assert_int_equal(peripheral_solve(2, 3, Z, cz, sz, lz, &res), 1);
  for (int m = 0; m < 3; m++) assert_close(sz[m], 0.0, 0.0);
  assert_close(res.residual, 2.0, 0.0);
  /* no muscles at all */
  assert_int_equal(peripheral_solve(2, 0, Z, cz, sz, lz, &res), 1);
}

static void test_invalid_input(void **st) {
  (void)st;
  double A[2 * 3] = {100, -100, 50, 20, 30, -40}, c[2] = {1, 2}, s[3] = {7, 7, 7}, lam[2];
  peripheral_result res;
  assert_int_equal(peripheral_solve(NMS_MAX_GROUP_DOF + 1, 3, A, c, s, lam, &res), -1);
  assert_int_equal(peripheral_solve(2, NMS_MAX_GROUP_MUSCLE + 1, A, c, s, lam, &res), -1);
  A[4] = NAN;
  assert_int_equal(peripheral_solve(2, 3, A, c, s, lam, &res), -1);
  for (int m = 0; m < 3; m++) assert_close(s[m], 0.0, 0.0);
  A[4] = 30;
  lam[0] = NAN; /* a broken warm start is ignored */
  lam[1] = 0;
  assert_int_equal(peripheral_solve(2, 3, A, c, s, lam, &res), 0);
  assert_true(resid_max(2, 3, A, s, c) <= 1e-12);
  assert_int_equal(peripheral_solve(2, 3, A, c, s, NULL, NULL), 0); /* lambda, res optional */
}

/* ---- warm start ------------------------------------------------------------------------- */

/* A leg-like 5x18 group along a gait cycle of 1 s sampled every 0.4 ms: the gains and
 * arms drift by up to 30 %, the moments swing over +-80 N m. */
typedef struct {
  double r[5 * 18], g[18], ph[5], amp[5];
} gait;

static void gait_make(uint64_t *seed, gait *G) {
  memset(G->r, 0, sizeof G->r);
  for (int m = 0; m < 18; m++) {
    G->g[m] = test_rand(seed, 1000, 5000);
    int i = m % 5;
    G->r[i * 18 + m] = ((m / 5) % 2 ? -1 : 1) * test_rand(seed, 0.02, 0.08);
    if (test_rand(seed, 0, 1) < 0.5) {
      int j = (i + 1 + (int)test_rand(seed, 0, 4)) % 5;
      G->r[j * 18 + m] = (test_rand(seed, 0, 1) < 0.5 ? -1 : 1) * test_rand(seed, 0.01, 0.05);
    }
  }
  for (int i = 0; i < 5; i++) {
    G->ph[i] = test_rand(seed, 0, 6.28);
    G->amp[i] = test_rand(seed, 20, 80);
  }
}

static void gait_at(const gait *G, double t, double *A, double *c) {
  const double w = 2 * M_PI; /* 1 s cycle */
  for (int m = 0; m < 18; m++) {
    double gm = G->g[m] * (1 + 0.3 * sin(w * t + m));
    for (int i = 0; i < 5; i++)
      A[i * 18 + m] = G->r[i * 18 + m] * (1 + 0.2 * sin(w * t + 0.5 * i + m)) * gm;
  }
  for (int i = 0; i < 5; i++)
    c[i] = G->amp[i] * sin(w * t + G->ph[i]) + 0.3 * G->amp[i] * sin(2 * w * t + 2 * G->ph[i]);
}

static void test_warm_start(void **st) {
  (void)st;
  uint64_t seed = 99;
  gait G;
  gait_make(&seed, &G);
  double A[90], c[5], s[18], lam[5] = {0}, lam_cold[5];
  peripheral_result res, res_cold;
  long it_warm = 0, it_cold = 0;
  int steps = 2500, fewer = 0, again0 = 0;
  for (int k = 0; k < steps; k++) {
    gait_at(&G, k * 0.4e-3, A, c);
    memset(lam_cold, 0, sizeof lam_cold);
    assert_int_equal(peripheral_solve(5, 18, A, c, s, lam_cold, &res_cold), 0);
    assert_int_equal(peripheral_solve(5, 18, A, c, s, lam, &res), 0);
    assert_true(res.residual <= 1e-9);
    it_warm += res.iterations;
    it_cold += res_cold.iterations;
    fewer += res.iterations < res_cold.iterations;
    /* the same problem again from its own multipliers: nothing left to do (but for a
     * step that stopped just at the tolerance, e.g. with a muscle switching on) */
    peripheral_result again;
    assert_int_equal(peripheral_solve(5, 18, A, c, s, lam, &again), 0);
    assert_true(again.iterations <= 1);
    again0 += again.iterations == 0;
  }
  printf("  %d steps of 0.4 ms: mean Newton steps warm %.2f, cold %.2f; warm fewer in %d; "
         "re-solve at 0 steps in %d\n",
         steps, (double)it_warm / steps, (double)it_cold / steps, fewer, again0);
  assert_true(2 * it_warm < it_cold);
  assert_true(fewer > steps * 9 / 10);
  assert_true(again0 > steps * 99 / 100);

  /* after an infeasible step (the multipliers come back large), the next feasible step
   * still converges, in no more steps than a cold start needs plus a few */
  double Ai[3] = {100, 200, 300}, ci[1] = {-5}, si[3], li[1] = {0};
  peripheral_solve(1, 3, Ai, ci, si, li, &res);
  ci[0] = 5;
  assert_int_equal(peripheral_solve(1, 3, Ai, ci, si, li, &res), 0);
  gait_at(&G, 0.35, A, c);
  memset(lam_cold, 0, sizeof lam_cold);
  peripheral_solve(5, 18, A, c, s, lam_cold, &res_cold);
  for (int i = 0; i < 5; i++) lam[i] = -1e6 * c[i]; /* a far-off, wrong warm start */
  assert_int_equal(peripheral_solve(5, 18, A, c, s, lam, &res), 0);
  assert_true(res.iterations <= res_cold.iterations + 2);
}

/* ---- timing (printed for docs/peripheral.md; not asserted) ------------------------------- */

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* The hinted solve (peripheral_solve_hint: phase 2 first, warm, after a solve out of reach)
 * along a slowly drifting command that starts out of reach and comes back into reach: each
 * answer equals the cold solve's (stimuli to 1e-6 of the largest, the same feasibility),
 * with fewer Newton steps in all. */
static void hint_matches_cold(double bound) {
  uint64_t seed = 314;
  int n = 5, nm = 18;
  double A[ND * NM];
  random_group(&seed, n, nm, A);
  for (int m = 0; m < nm; m++) A[m] = fabs(A[m]); /* DOF 0 can only be pushed one way */
  double c0[ND], c1[ND];
  for (int i = 0; i < n; i++) {
    c0[i] = test_rand(&seed, -100, 100);
    c1[i] = test_rand(&seed, -10, 10);
  }
  c0[0] = -60.0; /* out of reach: DOF 0 needs a negative moment */
  c1[0] = 30.0;  /* within reach */
  double lam_h[ND] = {0}, worst = 0;
  int prev_inf = 0, it_h = 0, it_c = 0, n_inf = 0, n_ok = 0;
  for (int k = 0; k <= 400; k++) {
    double w = k < 200 ? 0.0 : (k - 200) / 200.0, c[ND];
    for (int i = 0; i < n; i++) c[i] = (1 - w) * c0[i] + w * c1[i] + 2.0 * sin(0.05 * k + i);
    double sc[NM], sh[NM], lam_c[ND] = {0};
    peripheral_result rc_, rh_;
    int rc = peripheral_solve_hint(n, nm, A, c, bound, sc, lam_c, 0, &rc_);
    int rh = peripheral_solve_hint(n, nm, A, c, bound, sh, lam_h, prev_inf, &rh_);
    assert_int_equal(rh, rc);
    double smax = 0;
    for (int m = 0; m < nm; m++) smax = fmax(smax, sc[m]);
    for (int m = 0; m < nm; m++) {
      assert_close(sh[m], sc[m], 1e-6 * smax + 1e-12);
      worst = fmax(worst, fabs(sh[m] - sc[m]) / (smax + 1e-300));
    }
    prev_inf = rh == 1;
    n_inf += prev_inf;
    n_ok += !prev_inf;
    it_h += rh_.iterations;
    it_c += rc_.iterations;
  }
  printf("  bound %g: %d out of reach, %d within: Newton steps hinted %d, cold %d; worst |ds|/s_max %.2e\n",
         bound, n_inf, n_ok, it_h, it_c, worst);
  assert_true(n_inf > 100 && n_ok > 50);
  assert_true(it_h < it_c);
}

/* Jumps: a command far out of reach, then at once one within reach of the box (c = A s_true),
 * on random leg-like groups; the hinted solve must agree with the cold one on feasibility
 * and stimuli (the review found false "out of reach" answers here when the hinted phase 2
 * ran out of steps far from its optimum). */
static void hint_after_jump(void) {
  uint64_t seed = 2718;
  int flagged = 0;
  for (int trial = 0; trial < 400; trial++) {
    int n = 5, nm = 18;
    double A[ND * NM], st_[NM], c_out[ND], c_in[ND], s_h[NM], s_c[NM], lam[ND] = {0}, lc[ND] = {0};
    random_group(&seed, n, nm, A);
    for (int m = 0; m < nm; m++) st_[m] = test_rand(&seed, 0.0, 1.0);
    mat_vec(n, nm, A, st_, c_in);
    for (int i = 0; i < n; i++) c_out[i] = test_rand(&seed, -1, 1) * 5000.0;
    peripheral_result r;
    int rc0 = peripheral_solve_hint(n, nm, A, c_out, 1.0, s_h, lam, 0, &r);
    int rh = peripheral_solve_hint(n, nm, A, c_in, 1.0, s_h, lam, rc0 == 1, &r);
    int rc = peripheral_solve_hint(n, nm, A, c_in, 1.0, s_c, lc, 0, &r);
    assert_int_equal(rc, 0);
    assert_int_equal(rh, rc);
    for (int m = 0; m < nm; m++) assert_close(s_h[m], s_c[m], 1e-6);
    flagged += rc0 == 1;
  }
  printf("  400 jumps from out of reach (%d flagged) to within reach: hinted = cold\n", flagged);
  assert_true(flagged > 300);
}

static void test_hint_matches_cold(void **st) {
  (void)st;
  hint_matches_cold(INFINITY);
  hint_matches_cold(1.0);
  hint_after_jump();
}

/* ---- the bound 0 <= s <= smax ------------------------------------------------------------ */

/* 1 DOF, a = (1, 2), s <= 1.  c = 2.9: unbounded, s_2 = 2.9 sqrt 2 / (1 + 2 sqrt 2) = 1.071
 * would exceed 1, so s_2 = 1 (saturated), s_1 = 2.9 - 2 = 0.9, lambda = 3 s_1^2 = 2.43, and
 * y_2 = 2 lambda = 4.86 >= 3 confirms the saturation.  c = 3.5 is beyond 1 + 2 = 3: flagged,
 * with both muscles at the bound (the nearest reachable moment, residual 0.5).  c = 2.5 leaves
 * both below the bound: the unbounded answer. */
static void test_bound_hand(void **st) {
  (void)st;
  const double A[2] = {1.0, 2.0};
  double s[2], lam[1] = {0};
  peripheral_result r;
  double c = 2.9;
  assert_int_equal(peripheral_solve_hint(1, 2, A, &c, 1.0, s, lam, 0, &r), 0);
  assert_close(s[0], 0.9, 1e-12);
  assert_close(s[1], 1.0, 0.0);
  assert_close(lam[0], 2.43, 1e-11);
  c = 3.5;
  lam[0] = 0;
  assert_int_equal(peripheral_solve_hint(1, 2, A, &c, 1.0, s, lam, 0, &r), 1);
  assert_int_equal(r.feasible, 0);
  assert_close(s[0], 1.0, 1e-6);
  assert_close(s[1], 1.0, 1e-6);
  assert_close(r.residual, 0.5, 1e-6);
  c = 2.5;
  lam[0] = 0;
  double su[2], lu[1] = {0};
  assert_int_equal(peripheral_solve_hint(1, 2, A, &c, 1.0, s, lam, 0, &r), 0);
  assert_int_equal(peripheral_solve(1, 2, A, &c, su, lu, &r), 0);
  assert_close(s[0], su[0], 1e-14);
  assert_close(s[1], su[1], 1e-14);
  assert_true(s[1] < 1.0);
}

/* Random leg-like groups with c = A s_true, s_true in [0, 1]: feasible within the bound.  The
 * answer meets c, keeps 0 <= s <= 1, satisfies the bounded KKT conditions (3 s^2 = a.lambda
 * strictly inside, a.lambda <= 0 at 0, a.lambda >= 3 at 1) and agrees with the independent
 * boxed augmented-Lagrangian solver. */
static void test_bound_random(void **st) {
  (void)st;
  uint64_t seed = 4242;
  int saturated = 0;
  double worst = 0;
  for (int trial = 0; trial < 100; trial++) {
    int n = 3 + trial % 3, nm = 12 + trial % 7;
    double A[ND * NM], st_[NM], c[ND], s[NM], x[NM], lam[ND] = {0};
    random_group(&seed, n, nm, A);
    /* every other group near its capacity (s_true 0.85-1), so that answers saturate */
    for (int m = 0; m < nm; m++)
      st_[m] = trial % 2 ? test_rand(&seed, 0.85, 1.0) : test_rand(&seed, 0.0, 0.6);
    mat_vec(n, nm, A, st_, c);
    peripheral_result r;
    int rc = peripheral_solve_hint(n, nm, A, c, 1.0, s, lam, 0, &r);
    assert_int_equal(rc, 0);
    double cmax = 0;
    for (int i = 0; i < n; i++) cmax = fmax(cmax, fabs(c[i]));
    assert_true(resid_max(n, nm, A, s, c) <= 1e-9 * cmax);
    for (int m = 0; m < nm; m++) {
      assert_true(s[m] >= 0.0 && s[m] <= 1.0);
      double y = col_dot(n, nm, A, m, lam);
      if (s[m] == 0.0) assert_true(y <= 1e-7 * (1 + fabs(y)));
      else if (s[m] == 1.0) assert_true(y >= 3.0 * (1 - 1e-7));
      else assert_close(3 * s[m] * s[m], y, 1e-6 * (1 + y));
      saturated += s[m] == 1.0;
    }
    alm_solve_box(n, nm, A, c, 1.0, x);
    for (int m = 0; m < nm; m++) {
      assert_close(s[m], x[m], 1e-5);
      worst = fmax(worst, fabs(s[m] - x[m]));
    }
  }
  printf("  100 bounded groups: %d saturated muscles; worst |s - s_ALM| = %.2e\n", saturated, worst);
  assert_true(saturated > 20);
}

/* Beyond capacity: c 1.5 times the box's reach along a random direction.  Flagged,
 * 0 <= s <= 1, and A s is (to 1e-6) the reachable moment nearest c: its distance equals that
 * of an independent box-constrained least squares (cyclic coordinate descent). */
static void test_bound_beyond_capacity(void **st) {
  (void)st;
  uint64_t seed = 99;
  double worst = 0;
  for (int trial = 0; trial < 50; trial++) {
    int n = 5, nm = 18;
    double A[ND * NM], st_[NM], c[ND], s[NM], x[NM] = {0}, lam[ND] = {0}, r[ND];
    random_group(&seed, n, nm, A);
    /* a direction e and the most any s in the box reaches along it, h = sum max(0, a_m.e);
     * c = 1.5 h e is beyond it */
    double e[ND], en = 0, h = 0;
    for (int i = 0; i < n; i++) e[i] = test_rand(&seed, -1, 1), en += e[i] * e[i];
    for (int i = 0; i < n; i++) e[i] /= sqrt(en);
    for (int m = 0; m < nm; m++) h += fmax(0.0, col_dot(n, nm, A, m, e));
    for (int i = 0; i < n; i++) c[i] = 1.5 * h * e[i];
    (void)st_;
    peripheral_result res;
    assert_int_equal(peripheral_solve_hint(n, nm, A, c, 1.0, s, lam, 0, &res), 1);
    for (int m = 0; m < nm; m++) assert_true(s[m] >= 0.0 && s[m] <= 1.0);
    for (int i = 0; i < n; i++) r[i] = -c[i];
    for (int sweep = 0; sweep < 20000; sweep++) {
      double dmax = 0;
      for (int m = 0; m < nm; m++) {
        double a2 = 0, ar = 0;
        for (int i = 0; i < n; i++) a2 += A[i * nm + m] * A[i * nm + m], ar += A[i * nm + m] * r[i];
        if (a2 == 0) continue;
        double xn = fmin(1.0, fmax(0.0, x[m] - ar / a2)), dx = xn - x[m];
        for (int i = 0; i < n; i++) r[i] += A[i * nm + m] * dx;
        x[m] = xn;
        dmax = fmax(dmax, fabs(dx));
      }
      if (dmax < 1e-15) break;
    }
    double dist = resid_norm2(n, nm, A, x, c), ours = resid_norm2(n, nm, A, s, c);
    assert_true(ours >= dist * (1 - 1e-9));
    assert_close(ours, dist, 1e-6 * dist);
    worst = fmax(worst, (ours - dist) / dist);
  }
  printf("  50 commands 1.5x beyond capacity: worst (|As-c| - dist)/dist = %.2e\n", worst);
}

static void test_timing(void **st) {
  (void)st;
  enum { STEPS = 20000, REP = 5 };
  static double t_warm[STEPS], t_cold[STEPS];
  uint64_t seed = 99;
  gait G;
  gait_make(&seed, &G);
  double A[90], c[5], s[18], lam[5] = {0}, lam_cold[5];
  peripheral_result res;
  for (int k = 0; k < STEPS; k++) {
    gait_at(&G, k * 0.4e-3, A, c);
    double lam0[5];
    memcpy(lam0, lam, sizeof lam0);
    double t0 = now_s();
    for (int r = 0; r < REP; r++) { /* the same warm solve REP times, from the same lambda */
      memcpy(lam, lam0, sizeof lam);
      peripheral_solve(5, 18, A, c, s, lam, &res);
    }
    double t1 = now_s();
    for (int r = 0; r < REP; r++) {
      memset(lam_cold, 0, sizeof lam_cold);
      peripheral_solve(5, 18, A, c, s, lam_cold, &res);
    }
    double t2 = now_s();
    t_warm[k] = (t1 - t0) / REP;
    t_cold[k] = (t2 - t1) / REP;
    assert_true(isfinite(s[0]));
  }
  qsort(t_warm, STEPS, sizeof(double), cmp_double);
  qsort(t_cold, STEPS, sizeof(double), cmp_double);
  printf("  5x18 leg group, %d steps of a gait cycle: warm median %.2f us (p99 %.2f), "
         "cold median %.2f us (p99 %.2f)\n",
         STEPS, 1e6 * t_warm[STEPS / 2], 1e6 * t_warm[STEPS * 99 / 100], 1e6 * t_cold[STEPS / 2],
         1e6 * t_cold[STEPS * 99 / 100]);
}

/* Pure-moment capacity (peripheral_capacity) against the LP solved by enumerating its
 * vertices (lp_vertex.h): a hand case, then random groups of 1-4 DOF and 2-10 muscles, both
 * ways on every DOF, with the bound 1 and 0.7, to 1e-3 relative (the reach test lets a
 * command miss by 1e-6 of its size, which past a slanted edge of the reach is a few times
 * more along the ray, and a solve flagged near the edge that the continuation does not rescue
 * stops the bisection a little short); bad input gives -1. */
static void test_capacity(void **st) {
  (void)st;
  /* 2 DOF, 3 muscles: columns (1, 1), (1, -1), (-1, 0) N m per unit stimulus.  DOF 0 +:
   * s1 = s2 = t/2 -> 2; DOF 0 -: s3 alone -> 1; DOF 1 +: s1 - s2 = t with s1 + s2 = s3 <= 1
   * -> 1 (s1 = s3 = 1); DOF 1 -: likewise 1 */
  const double H[6] = {1, 1, -1, 1, -1, 0};
  assert_close(peripheral_capacity(2, 3, H, 1.0, 0, 1), 2.0, 1e-8);
  assert_close(peripheral_capacity(2, 3, H, 1.0, 0, -1), 1.0, 1e-8);
  assert_close(peripheral_capacity(2, 3, H, 1.0, 1, 1), 1.0, 1e-8);
  assert_close(peripheral_capacity(2, 3, H, 1.0, 1, -1), 1.0, 1e-8);
  assert_close(lp_vertex_capacity(2, 3, H, 1.0, 0, 1), 2.0, 1e-12);
  /* a DOF no muscle drives one way: 0 */
  const double P[2] = {3, 5};
  assert_close(peripheral_capacity(1, 2, P, 1.0, 0, -1), 0.0, 0.0);
  assert_close(peripheral_capacity(1, 2, P, 0.5, 0, 1), 4.0, 1e-8);
  uint64_t seed = 12345;
  double worst = 0.0;
  int n_zero = 0, n_cases = 0;
  for (int trial = 0; trial < 200; trial++) {
    /* at least one muscle more than DOF, as in the model's groups (the enumeration needs the
     * rows of the DOF some muscle crosses to be independent) */
    int n = 1 + (int)test_rand(&seed, 0, 4), nm = n + 1 + (int)test_rand(&seed, 0, 6);
    double A[ND * NM], smax = trial % 2 ? 0.7 : 1.0;
    do random_group(&seed, n, nm, A);
    while (!lp_vertex_full_rank(n, nm, A));
    for (int i = 0; i < n; i++)
      for (int sg = -1; sg <= 1; sg += 2) {
        double want = lp_vertex_capacity(n, nm, A, smax, i, sg);
        double got = peripheral_capacity(n, nm, A, smax, i, sg);
        double err = fabs(got - want) / (1.0 + want);
        if (err > 1e-3)
          fail_msg("trial %d (%d DOF, %d muscles), DOF %d sign %d: %.9g, the LP %.9g", trial, n,
                   nm, i, sg, got, want);
        worst = fmax(worst, err);
        n_zero += want == 0.0;
        n_cases++;
      }
  }
  printf("  %d capacities of random groups: worst relative difference from the LP %.2e (%d of "
         "them 0)\n", n_cases, worst, n_zero);
  assert_true(n_zero > 0 && n_zero < n_cases);
  assert_true(peripheral_capacity(0, 3, H, 1.0, 0, 1) < 0);
  assert_true(peripheral_capacity(2, 3, H, 1.0, 2, 1) < 0);
  assert_true(peripheral_capacity(2, 3, NULL, 1.0, 0, 1) < 0);
  assert_true(peripheral_capacity(2, 3, H, 0.0, 0, 1) < 0);
  assert_true(peripheral_capacity(2, 3, H, 1.0, 0, 0) < 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_hand_two_muscles),
      cmocka_unit_test(test_one_dof_closed_form),
      cmocka_unit_test(test_random_feasible),
      cmocka_unit_test(test_boundary_feasible),
      cmocka_unit_test(test_degenerate_random),
      cmocka_unit_test(test_infeasible_one_way),
      cmocka_unit_test(test_infeasible_not_spanning),
      cmocka_unit_test(test_infeasible_random),
      cmocka_unit_test(test_zero_c),
      cmocka_unit_test(test_zero_columns),
      cmocka_unit_test(test_invalid_input),
      cmocka_unit_test(test_warm_start),
      cmocka_unit_test(test_hint_matches_cold),
      cmocka_unit_test(test_bound_hand),
      cmocka_unit_test(test_bound_random),
      cmocka_unit_test(test_bound_beyond_capacity),
      cmocka_unit_test(test_capacity),
      cmocka_unit_test(test_timing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
