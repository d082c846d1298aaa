/* Senses for A8: absolute segment angles and their rates, segment origins, COG, gates. */
#include <string.h>

#include "body.h"
#include "contact.h"
#include "model.h"
#include "senses.h"
#include "testutil.h"

static void rot(int axis, double a, double R[9]) {
  double c = cos(a), s = sin(a);
  memset(R, 0, 9 * sizeof(double));
  if (axis == 0) { R[0] = 1; R[4] = c; R[5] = -s; R[7] = s; R[8] = c; }
  if (axis == 1) { R[4] = 1; R[0] = c; R[2] = s; R[6] = -s; R[8] = c; }
  if (axis == 2) { R[8] = 1; R[0] = c; R[1] = -s; R[3] = s; R[4] = c; }
}
static void mul(const double A[9], const double B[9], double C[9]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      C[3 * i + j] = 0;
      for (int k = 0; k < 3; k++) C[3 * i + j] += A[3 * i + k] * B[3 * k + j];
    }
}
static void compose(double x, double y, double z, double R[9]) {
  double Rx[9], Ry[9], Rz[9], T[9];
  rot(0, x, Rx);
  rot(1, y, Ry);
  rot(2, z, Rz);
  mul(Ry, Rx, T);
  mul(Rz, T, R);
}

/* the angles invert R = Rz Ry Rx, and the rates are the time derivatives of the angles */
static void test_absolute_angles(void **st) {
  uint64_t seed = 8;
  for (int t = 0; t < 100; t++) {
    double a[3], ad[3], R[9], Rp[9], Rm[9], th[3], thd[3];
    for (int k = 0; k < 3; k++) a[k] = test_rand(&seed, -1.2, 1.2), ad[k] = test_rand(&seed, -3, 3);
    compose(a[0], a[1], a[2], R);
    /* world angular velocity from R' R^T by central differences */
    const double h = 1e-6;
    compose(a[0] + h * ad[0], a[1] + h * ad[1], a[2] + h * ad[2], Rp);
    compose(a[0] - h * ad[0], a[1] - h * ad[1], a[2] - h * ad[2], Rm);
    double W[9];
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        W[3 * i + j] = 0;
        for (int k = 0; k < 3; k++) W[3 * i + j] += (Rp[3 * i + k] - Rm[3 * i + k]) / (2 * h) * R[3 * j + k];
      }
    double w[3] = {W[7], W[2], W[3]};
    senses_absolute_angles(R, w, th, thd);
    for (int k = 0; k < 3; k++) {
      assert_close(th[k], a[k], 1e-12);
      assert_close(thd[k], ad[k], 1e-6);
    }
  }
}

static void test_senses_of_the_body(void **st) {
  nms_error err;
  nms_model *m = nms_model_load(TEST_MODEL, &err);
  assert_non_null(m);
  nms_data *d = nms_data_make(m, &err);
  double q[NMS_NQ], qd[NMS_NQ] = {0};
  memcpy(q, m->q_stand, sizeof q);
  /* neutral angles of the standing posture are all zero (body frames parallel to the world) */
  for (int i = 1; i <= 22; i++)
    for (int k = 0; k < 3; k++) assert_close(m->thetabar[i][k], 0.0, 1e-12);
  /* flex the right hip 30 deg and tilt the pelvis 10 deg forward, lift the left foot */
  q[m->coord[10].qpos] = 30 * M_PI / 180;
  q[m->coord[2].qpos] = 10 * M_PI / 180;
  q[m->coord[15].qpos] = 50 * M_PI / 180; /* left hip flexed more: its foot is higher */
  qd[m->coord[2].qpos] = 0.5;
  body_set_state(m, d, q, qd);
  /* lower the body until the right foot's lowest point is 1 mm in the ground */
  double zmin = 1e9;
  for (int j = 0; j < NMS_NCONTACT; j++)
    if (m->contact_foot[j] == 0) zmin = fmin(zmin, body_site_pos(d, m->contact_site[j])[2]);
  q[m->coord[24].qpos] -= zmin + 0.001;
  body_set_state(m, d, q, qd);
  double qfrc[NMS_NQ] = {0};
  contact_forces(m, d, 0.0, qfrc);
  nms_senses s;
  senses_compute(m, d, q, qd, &s);
  /* theta_y of the pelvis is its tilt; of the right thigh, tilt minus hip flexion (hip flexion
   * is about -Y) */
  assert_close(s.theta[3][1], 10 * M_PI / 180, 1e-12);
  assert_close(s.theta[11][1], -20 * M_PI / 180, 1e-12);
  assert_close(s.thetad[3][1], 0.5, 1e-12);
  assert_close(s.thetad[11][1], 0.5, 1e-12);
  assert_close(s.q[11], 30 * M_PI / 180, 1e-15);
  /* p_10 = p_11 = right hip centre = thigh origin; p_12 the knee */
  int thigh = mj_name2id(m->mj, mjOBJ_BODY, "thigh_r"), shank = mj_name2id(m->mj, mjOBJ_BODY, "shank_r");
  for (int k = 0; k < 3; k++) {
    assert_close(s.p[10][k], body_xpos(d, thigh)[k], 0);
    assert_close(s.p[11][k], body_xpos(d, thigh)[k], 0);
    assert_close(s.p[12][k], body_xpos(d, shank)[k], 0);
  }
  /* gates: the right foot is down, the left one lifted */
  assert_close(s.gr, 1.0, 0);
  assert_close(s.gl, 0.0, 0);
  /* COG = MuJoCo's subtree COM of the root, and its velocity MuJoCo's subtree velocity */
  memcpy(d->mj->qpos, q, sizeof q);
  memcpy(d->mj->qvel, qd, sizeof qd);
  mj_kinematics(m->mj, d->mj);
  mj_comPos(m->mj, d->mj);
  mj_comVel(m->mj, d->mj);
  mj_subtreeVel(m->mj, d->mj);
  for (int k = 0; k < 3; k++) {
    assert_close(s.cog[k], d->mj->subtree_com[3 * m->pelvis_body + k], 1e-12);
    assert_close(s.cogd[k], d->mj->subtree_linvel[3 * m->pelvis_body + k], 1e-10);
  }
  nms_data_free(d);
  nms_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_absolute_angles),
      cmocka_unit_test(test_senses_of_the_body),
  };
  return cmocka_run_group_tests_name("senses", tests, NULL, NULL);
}
