/* Rigid-body dynamics: the project's pipeline (body.c, MuJoCo stages without tendons)
 * against MuJoCo's full mj_forward, and the residual of A1, on random states. */
#include <stdlib.h>
#include <string.h>

#include "body.h"
#include "model.h"
#include "testutil.h"

NMS_TEST_MODEL_FIXTURE

static void random_state(uint64_t *seed, double *q, double *qd, double *f) {
  for (int i = 0; i < NMS_NQ; i++) {
    q[i] = test_rand(seed, -0.8, 0.8);
    qd[i] = test_rand(seed, -3, 3);
    f[i] = test_rand(seed, -50, 50);
  }
}

/* accelerations of the default backend (fastdyn.c) and of the MuJoCo-stage backend both match
 * mj_forward (which also runs MuJoCo's tendon stage) to 1e-8 */
static void test_accel_vs_mj_forward(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  mjData *ref = mj_makeData(M->mj);
  uint64_t seed = 12345;
  double worst = 0;
  for (int trial = 0; trial < 100; trial++) {
    body_use_backend(d, trial % 2 ? NMS_BACKEND_MUJOCO : NMS_BACKEND_FAST);
    double q[NMS_NQ], qd[NMS_NQ], f[NMS_NQ], qdd[NMS_NQ];
    random_state(&seed, q, qd, f);
    body_set_state(M, d, q, qd);
    body_accelerations(M, d, f, qdd);
    memcpy(ref->qpos, q, sizeof q);
    memcpy(ref->qvel, qd, sizeof qd);
    memcpy(ref->qfrc_applied, f, sizeof f);
    mj_forward(M->mj, ref);
    for (int i = 0; i < NMS_NQ; i++) {
      double e = fabs(qdd[i] - ref->qacc[i]) / (1 + fabs(ref->qacc[i]));
      if (e > worst) worst = e;
    }
  }
  printf("  worst relative acceleration difference vs mj_forward: %.3g\n", worst);
  assert_true(worst < 1e-8);
  mj_deleteData(ref);
  nms_data_free(d);
}

/* MuJoCo's inverse dynamics: tau = M(q) qdd + h(q, qd) */
static void inverse_dynamics(mjData *ref, const double *q, const double *qd, const double *qdd,
                             double *tau) {
  memcpy(ref->qpos, q, sizeof(double) * NMS_NQ);
  memcpy(ref->qvel, qd, sizeof(double) * NMS_NQ);
  memcpy(ref->qacc, qdd, sizeof(double) * NMS_NQ);
  mj_kinematics(M->mj, ref);
  mj_comPos(M->mj, ref);
  mj_comVel(M->mj, ref);
  mj_rne(M->mj, ref, 1, tau);
}

/* residual of A1: M(q) qdd + h(q, qd) = n, with M and h from separate MuJoCo calls */
static void test_equation_of_motion_residual(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  mjData *ref = mj_makeData(M->mj);
  uint64_t seed = 777;
  for (int trial = 0; trial < 20; trial++) {
    double q[NMS_NQ], qd[NMS_NQ], f[NMS_NQ], qdd[NMS_NQ];
    random_state(&seed, q, qd, f);
    body_set_state(M, d, q, qd);
    body_accelerations(M, d, f, qdd);
    /* inverse dynamics with the same accelerations: rne with flg_acc = 1 gives M qdd + h */
    double tau[NMS_NQ];
    inverse_dynamics(ref, q, qd, qdd, tau);
    for (int i = 0; i < NMS_NQ; i++) assert_close(tau[i], f[i], 1e-8 * (1 + fabs(f[i])));
  }
  mj_deleteData(ref);
  nms_data_free(d);
}

/* a point force's generalized force equals J^T f with MuJoCo's point Jacobian */
static void test_point_force(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  uint64_t seed = 99;
  double q[NMS_NQ], qd[NMS_NQ], f[NMS_NQ];
  random_state(&seed, q, qd, f);
  body_set_state(M, d, q, qd);
  int body = M->foot_body[0];
  double p[3] = {0.1, -0.2, 0.05}, F[3] = {30, -40, 500};
  double qfrc[NMS_NQ] = {0};
  body_point_force(M, d, body, F, p, qfrc);
  double jacp[3 * NMS_NQ];
  memcpy(d->mj->qpos, q, sizeof q); /* MuJoCo's own kinematics for its Jacobian */
  mj_kinematics(M->mj, d->mj);
  mj_comPos(M->mj, d->mj);
  mj_jac(M->mj, d->mj, jacp, NULL, p, body);
  for (int i = 0; i < NMS_NQ; i++) {
    double e = jacp[i] * F[0] + jacp[NMS_NQ + i] * F[1] + jacp[2 * NMS_NQ + i] * F[2];
    assert_close(qfrc[i], e, 1e-9);
  }
  /* the vertical slide DOF feels exactly the vertical force */
  assert_close(qfrc[M->coord[24].qpos], F[2], 1e-12);
  nms_data_free(d);
}

/* site velocities equal the finite-difference rate of the site positions */
static void test_site_velocity(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  uint64_t seed = 5;
  double q[NMS_NQ], qd[NMS_NQ], f[NMS_NQ], qp[NMS_NQ], qm[NMS_NQ];
  random_state(&seed, q, qd, f);
  const double h = 1e-6;
  int site = M->contact_site[2];
  for (int i = 0; i < NMS_NQ; i++) {
    qp[i] = q[i] + h * qd[i];
    qm[i] = q[i] - h * qd[i];
  }
  double pp[3], pm[3], v[3];
  body_set_state(M, d, qp, qd);
  memcpy(pp, body_site_pos(d, site), sizeof pp);
  body_set_state(M, d, qm, qd);
  memcpy(pm, body_site_pos(d, site), sizeof pm);
  body_set_state(M, d, q, qd);
  body_site_velocity(M, d, site, v);
  for (int k = 0; k < 3; k++) assert_close(v[k], (pp[k] - pm[k]) / (2 * h), 1e-7);
  nms_data_free(d);
}

/* centre-of-mass velocity equals the finite-difference rate of the centre of mass */
static void test_com_velocity(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  uint64_t seed = 11;
  double q[NMS_NQ], qd[NMS_NQ], f[NMS_NQ], qp[NMS_NQ], qm[NMS_NQ], cp[3], cm[3], v[3];
  random_state(&seed, q, qd, f);
  const double h = 1e-6;
  for (int i = 0; i < NMS_NQ; i++) {
    qp[i] = q[i] + h * qd[i];
    qm[i] = q[i] - h * qd[i];
  }
  double dummy[3], c0[3];
  body_set_state(M, d, qp, qd);
  body_com(M, d, cp, dummy);
  body_set_state(M, d, qm, qd);
  body_com(M, d, cm, dummy);
  body_set_state(M, d, q, qd);
  body_com(M, d, c0, v);
  for (int k = 0; k < 3; k++) assert_close(v[k], (cp[k] - cm[k]) / (2 * h), 1e-7);
  /* and both backends agree */
  double c1[3], v1[3];
  body_use_backend(d, NMS_BACKEND_MUJOCO);
  body_set_state(M, d, q, qd);
  body_com(M, d, c1, v1);
  body_use_backend(d, NMS_BACKEND_FAST);
  for (int k = 0; k < 3; k++) {
    assert_close(c0[k], c1[k], 1e-12);
    assert_close(v[k], v1[k], 1e-10);
  }
  nms_data_free(d);
}

/* held DOF: zero acceleration there, and M qdd + h = n on every other DOF (inverse dynamics by
 * MuJoCo's rne); the held DOF take whatever constraint moment that needs.  The welded
 * articulated-body pass and the affine method (on both engines) agree. */
static void test_locked_accelerations(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  mjData *ref = mj_makeData(M->mj);
  uint64_t seed = 31;
  for (int trial = 0; trial < 40; trial++) {
    /* the sagittal stage's 9 held DOF, then the frontal stage's 4 */
    unsigned long mask = trial < 20 ? NMS_LOCK_SAGITTAL : NMS_LOCK_TRANSVERSE;
    int lk[NMS_NQ], nl = 0;
    for (int i = 1; i <= NMS_NQ; i++)
      if (mask >> i & 1) lk[nl++] = M->coord[i - 1].qpos;
    assert_int_equal(nl, trial < 20 ? 9 : 4);
    double q[NMS_NQ], qd[NMS_NQ], f[NMS_NQ], qdd[NMS_NQ], tau[NMS_NQ];
    random_state(&seed, q, qd, f);
    /* three ways: the tree dynamics welding the held joints (the default), the affine
     * method on the tree dynamics, and the affine method on MuJoCo's stages */
    double qdd_ref[NMS_NQ];
    for (int way = 0; way < 3; way++) {
      body_use_backend(d, way == 2 ? NMS_BACKEND_MUJOCO : NMS_BACKEND_FAST);
      body_set_state(M, d, q, qd);
      if (way == 0) body_accelerations_locked(M, d, f, lk, nl, qdd);
      else body_accelerations_locked_affine(M, d, f, lk, nl, qdd);
      inverse_dynamics(ref, q, qd, qdd, tau);
      for (int i = 0; i < NMS_NQ; i++) {
        int held = 0;
        for (int k = 0; k < nl; k++) held |= lk[k] == i;
        if (held) assert_close(qdd[i], 0.0, 0.0);
        else assert_close(tau[i], f[i], 1e-8 * (1 + fabs(f[i])));
        if (way == 0) qdd_ref[i] = qdd[i];
        else assert_close(qdd[i], qdd_ref[i], 1e-9 * (1 + fabs(qdd_ref[i])));
      }
    }
    body_use_backend(d, NMS_BACKEND_FAST);
  }
  mj_deleteData(ref);
  nms_data_free(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_accel_vs_mj_forward),
      cmocka_unit_test(test_equation_of_motion_residual),
      cmocka_unit_test(test_point_force),
      cmocka_unit_test(test_site_velocity),
      cmocka_unit_test(test_com_velocity),
      cmocka_unit_test(test_locked_accelerations),
  };
  return cmocka_run_group_tests_name("dynamics", tests, setup, teardown);
}
