/* Muscles: path lengths and moment arms against MuJoCo's spatial tendons and finite
 * differences; Hatze's curves (A5); positive spanning of every group's moment arms. */
#include <stdlib.h>
#include <string.h>

#include "body.h"
#include "model.h"
#include "muscle.h"
#include "testutil.h"

NMS_TEST_MODEL_FIXTURE

static void random_posture(uint64_t *seed, double *q) {
  for (int i = 0; i < NMS_NQ; i++) q[i] = test_rand(seed, -0.5, 0.5);
}

/* r = -dL/dq by central differences of the path length, to 1e-6 m */
static void test_moment_arms_finite_difference(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  double zero[NMS_NQ] = {0}, q[NMS_NQ];
  uint64_t seed = 42;
  double worst = 0;
  for (int trial = 0; trial < 10; trial++) {
    random_posture(&seed, q);
    for (int i = 0; i < M->nmuscle; i++) {
      const nms_muscle *mu = &M->muscle[i];
      double L, arm[NMS_MAX_CROSS], armp[NMS_MAX_CROSS];
      body_set_state(M, d, q, zero);
      muscle_path(M, d, i, &L, arm);
      for (int c = 0; c < mu->ncross; c++) {
        const double h = 1e-6;
        double Lp, Lm, qq[NMS_NQ];
        memcpy(qq, q, sizeof q);
        qq[mu->cross_qpos[c]] += h;
        body_set_state(M, d, qq, zero);
        muscle_path(M, d, i, &Lp, armp);
        qq[mu->cross_qpos[c]] -= 2 * h;
        body_set_state(M, d, qq, zero);
        muscle_path(M, d, i, &Lm, armp);
        double fd = -(Lp - Lm) / (2 * h);
        worst = fmax(worst, fabs(fd - arm[c]));
        assert_close(arm[c], fd, 1e-6);
      }
    }
  }
  printf("  worst |r - (-dL/dq)_fd| = %.3g m\n", worst);
  nms_data_free(d);
}

/* the same lengths and moment arms as MuJoCo's own spatial tendons (mj_tendon), and zero
 * moment arm on every DOF a muscle does not cross (including the six pelvis DOF) */
static void test_paths_vs_mujoco_tendons(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  mjData *ref = mj_makeData(M->mj);
  double zero[NMS_NQ] = {0}, q[NMS_NQ];
  uint64_t seed = 7;
  for (int trial = 0; trial < 10; trial++) {
    random_posture(&seed, q);
    body_set_state(M, d, q, zero);
    memcpy(ref->qpos, q, sizeof q);
    mj_kinematics(M->mj, ref);
    mj_comPos(M->mj, ref);
    mj_tendon(M->mj, ref);
    assert_false(mj_isSparse(M->mj)); /* ten_J is dense */
    for (int i = 0; i < M->nmuscle; i++) {
      const nms_muscle *mu = &M->muscle[i];
      double L, arm[NMS_MAX_CROSS];
      muscle_path(M, d, i, &L, arm);
      assert_close(L, ref->ten_length[i], 1e-12);
      for (int v = 0; v < NMS_NQ; v++) {
        double mine = 0;
        for (int c = 0; c < mu->ncross; c++)
          if (mu->cross_qpos[c] == v) mine = arm[c];
        assert_close(mine, -ref->ten_J[i * NMS_NQ + v], 1e-12);
      }
    }
  }
  mj_deleteData(ref);
  nms_data_free(d);
}

/* rest length = length standing (A5), so l = 1 there */
static void test_rest_length(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  double zero[NMS_NQ] = {0};
  body_set_state(M, d, M->q_stand, zero);
  muscle_geometry(M, d, zero);
  for (int i = 0; i < M->nmuscle; i++) {
    assert_close(d->length_m[i] / M->muscle[i].rest_length_m, 1.0, 1e-12);
    assert_close(d->fl[i], 1.0, 1e-3);
  }
  nms_data_free(d);
}

/* A5 curves */
static void test_hatze_curves(void **st) {
  /* f_L(1) = 0.32 + 0.71 sin(3.722 * 0.344) = 1.0000 (Hatze's constants are rounded) */
  assert_close(muscle_fl(1.0), 0.32 + 0.71 * sin(3.722 * 0.344), 1e-15);
  assert_close(muscle_fl(1.0), 1.0, 3e-4); /* 1.00027 with the published constants */
  /* peak near the rest length, falling on both sides */
  double lbest = 0, fbest = -1;
  for (double l = 0.5; l <= 1.6; l += 1e-4)
    if (muscle_fl(l) > fbest) fbest = muscle_fl(l), lbest = l;
  assert_true(lbest > 0.9 && lbest < 1.1);
  assert_true(muscle_fl(0.7) < 0.9 && muscle_fl(1.4) < 0.9);
  /* f_v(0, 1) = 1/0.99 - 0.01 = 1.0001 */
  assert_close(muscle_fv(1.0, 0.0), 1.0, 2e-4);
  assert_close(muscle_fv(1.0, 0.0), 1.0 / 0.99 - 0.01, 1e-15);
  /* increasing in v: shortening (v < 0) weakens, lengthening strengthens, up to ~2 */
  for (double v = -1.0; v < 1.0; v += 0.01) assert_true(muscle_fv(1.0, v + 0.01) >= muscle_fv(1.0, v));
  assert_true(muscle_fv(1.0, -0.3) < 0.5);
  assert_close(muscle_fv(1.0, 5.0), 2.0 / 0.99 - 0.01, 1e-6);
  assert_true(muscle_fv(1.3, -5.0) == 0.0); /* clipped: a muscle does not push */
}

/* ---- positive spanning: every moment direction of a group is a nonnegative combination
 * of its muscles' moment vectors (Fmax r_m).  Checked with an independent Lawson-Hanson NNLS
 * on +-e_j and random directions. */
static double nnls_residual(int n, int m, const double *A, const double *b) {
  /* min ||A x - b||, x >= 0; A is n x m row-major (n <= 8, m <= 32) */
  double x[32] = {0}, w[32];
  int P[32] = {0};
  for (int outer = 0; outer < 200; outer++) {
    double r[8];
    for (int i = 0; i < n; i++) {
      r[i] = b[i];
      for (int j = 0; j < m; j++) r[i] -= A[i * m + j] * x[j];
    }
    int jmax = -1;
    double wmax = 1e-12;
    for (int j = 0; j < m; j++) {
      w[j] = 0;
      for (int i = 0; i < n; i++) w[j] += A[i * m + j] * r[i];
      if (!P[j] && w[j] > wmax) wmax = w[j], jmax = j;
    }
    if (jmax < 0) break;
    P[jmax] = 1;
    for (int inner = 0; inner < 100; inner++) {
      /* least squares on the passive set P via normal equations (Cholesky) */
      int idx[32], k = 0;
      for (int j = 0; j < m; j++)
        if (P[j]) idx[k++] = j;
      double G[32][32], g[32], z[32] = {0};
      for (int a = 0; a < k; a++) {
        g[a] = 0;
        for (int i = 0; i < n; i++) g[a] += A[i * m + idx[a]] * b[i];
        for (int c = 0; c < k; c++) {
          G[a][c] = a == c ? 1e-14 : 0;
          for (int i = 0; i < n; i++) G[a][c] += A[i * m + idx[a]] * A[i * m + idx[c]];
        }
      }
      for (int a = 0; a < k; a++) { /* Gaussian elimination with partial pivoting */
        int piv = a;
        for (int c = a + 1; c < k; c++)
          if (fabs(G[c][a]) > fabs(G[piv][a])) piv = c;
        for (int c = 0; c < k; c++) {
          double t = G[a][c];
          G[a][c] = G[piv][c];
          G[piv][c] = t;
        }
        double t = g[a];
        g[a] = g[piv];
        g[piv] = t;
        for (int c = a + 1; c < k; c++) {
          double f = G[c][a] / G[a][a];
          for (int e = a; e < k; e++) G[c][e] -= f * G[a][e];
          g[c] -= f * g[a];
        }
      }
      for (int a = k - 1; a >= 0; a--) {
        z[a] = g[a];
        for (int c = a + 1; c < k; c++) z[a] -= G[a][c] * z[c];
        z[a] /= G[a][a];
      }
      int allpos = 1;
      for (int a = 0; a < k; a++) allpos &= z[a] > 0;
      if (allpos) {
        for (int a = 0; a < k; a++) x[idx[a]] = z[a];
        break;
      }
      double alpha = 1;
      for (int a = 0; a < k; a++)
        if (z[a] <= 0) alpha = fmin(alpha, x[idx[a]] / (x[idx[a]] - z[a]));
      for (int a = 0; a < k; a++) {
        x[idx[a]] += alpha * (z[a] - x[idx[a]]);
        if (x[idx[a]] <= 1e-15) P[idx[a]] = 0, x[idx[a]] = 0;
      }
    }
  }
  double res = 0;
  for (int i = 0; i < n; i++) {
    double r = b[i];
    for (int j = 0; j < m; j++) r -= A[i * m + j] * x[j];
    res += r * r;
  }
  return sqrt(res);
}

static void check_spanning(nms_data *d, const double *q, const char *label) {
  double zero[NMS_NQ] = {0};
  body_set_state(M, d, q, zero);
  muscle_geometry(M, d, zero);
  for (int g = 0; g < NMS_NGROUP; g++) {
    const nms_group *G = &M->group[g];
    double A[NMS_MAX_GROUP_DOF * NMS_MAX_GROUP_MUSCLE];
    for (int i = 0; i < G->ndof; i++)
      for (int k = 0; k < G->nmuscle; k++) {
        int mi = G->muscle[k];
        double r = 0;
        for (int c = 0; c < M->muscle[mi].ncross; c++)
          if (M->muscle[mi].cross_qpos[c] == G->qpos[i]) r = d->arm_m[mi][c];
        A[i * G->nmuscle + k] = r * d->gain_N[mi];
      }
    uint64_t seed = 3 + g;
    for (int t = 0; t < 2 * G->ndof + 30; t++) {
      double b[8];
      if (t < 2 * G->ndof) {
        for (int i = 0; i < G->ndof; i++) b[i] = i == t / 2 ? (t % 2 ? -1.0 : 1.0) : 0.0;
      } else {
        for (int i = 0; i < G->ndof; i++) b[i] = test_rand(&seed, -1, 1);
      }
      double res = nnls_residual(G->ndof, G->nmuscle, A, b);
      if (res > 1e-6) fail_msg("%s: group %d cannot produce moment direction %d (residual %.3g)", label, g, t, res);
    }
  }
}

static void test_groups_span(void **st) {
  /* the check can fail: two columns (1,0), (0,1) cannot make (-1, 0) */
  const double A2[4] = {1, 0, 0, 1}, b2[2] = {-1, 0}, b3[2] = {0.5, 2};
  assert_close(nnls_residual(2, 2, A2, b2), 1.0, 1e-12);
  assert_close(nnls_residual(2, 2, A2, b3), 0.0, 1e-12);
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  double q[NMS_NQ];
  memcpy(q, M->q_stand, sizeof q);
  check_spanning(d, q, "standing");
  /* walking postures: hip flexion +30 / -15 deg, knee 60 deg, ankle +-15 deg, trunk flexed */
  const struct { int coord; double deg; } poses[] = {
      {11, 30}, {11, -15}, {12, 60}, {13, 15}, {13, -15}, {6, 10}, {8, -10}, {19, 30}, {20, 60}};
  for (size_t p = 0; p < sizeof poses / sizeof poses[0]; p++) {
    memcpy(q, M->q_stand, sizeof q);
    int idx = poses[p].coord - 1;
    q[M->coord[idx].qpos] = poses[p].deg * M_PI / 180;
    /* the mirror DOF on the left too, where there is one */
    if (poses[p].coord >= 9 && poses[p].coord <= 13) q[M->coord[idx + 5].qpos] = -q[M->coord[idx].qpos] * (poses[p].coord == 12 ? -1 : 1);
    char label[64];
    snprintf(label, sizeof label, "q%d = %g deg", poses[p].coord, poses[p].deg);
    check_spanning(d, q, label);
  }
  nms_data_free(d);
}

/* groups have the DOF of the paper's five groups */
static void test_group_dofs(void **st) {
  const int expect[NMS_NGROUP] = {5, 5, 5, 2, 2};
  for (int g = 0; g < NMS_NGROUP; g++) assert_int_equal(M->group[g].ndof, expect[g]);
  assert_int_equal(M->nmuscle, 60);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_moment_arms_finite_difference),
      cmocka_unit_test(test_paths_vs_mujoco_tendons),
      cmocka_unit_test(test_rest_length),
      cmocka_unit_test(test_hatze_curves),
      cmocka_unit_test(test_group_dofs),
      cmocka_unit_test(test_groups_span),
  };
  return cmocka_run_group_tests_name("muscle", tests, setup, teardown);
}
