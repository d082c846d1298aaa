/* The search aid of src/assist.h: its generalized forces against MuJoCo's Jacobians and a
 * torque computed by hand, its zero at the standing posture, and the search's fall criteria. */
#include <math.h>
#include <string.h>

#include "assist.h"
#include "body.h"
#include "model.h"
#include "testutil.h"

NMS_TEST_MODEL_FIXTURE

/* hand-computed world torque of one segment from MuJoCo's own kinematics */
static void hand_torque(mjData *md, int body, const double *qd, double K, double C, double tau[3],
                        double *jacr) {
  const double *R = md->xmat + 9 * body;
  double w[3] = {0, 0, 0};
  mj_jacBody(M->mj, md, NULL, jacr, body);
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < NMS_NQ; i++) w[k] += jacr[k * NMS_NQ + i] * qd[i];
  /* b_z x e_z with b_z the third column of R */
  tau[0] = K * R[5] - C * w[0];
  tau[1] = -K * R[2] - C * w[1];
  tau[2] = 0.0;
}

/* qfrc of the assist = Jr_pelvis^T tau_pelvis + Jr_thorax^T tau_thorax + Jp^T f_harness */
static void test_generalized_forces(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  uint64_t seed = 21;
  for (int trial = 0; trial < 256; trial++) {
    double q[NMS_NQ], qd[NMS_NQ];
    memcpy(q, M->q_stand, sizeof q);
    for (int i = 0; i < NMS_NQ; i++) {
      q[i] += test_rand(&seed, -0.5, 0.5);
      qd[i] = test_rand(&seed, -2, 2);
    }
    /* half the trials below the harness height, half above */
    q[M->coord[24].qpos] = M->q_stand[M->coord[24].qpos] + (trial % 2 ? -0.25 : 0.1);
    if (trial % 2) qd[M->coord[24].qpos] = -0.5; /* sinking: the harness pulls */
    double level = test_rand(&seed, 0.1, 1.5);
    /* the parts taken away: every subset of the seven, wholly (trials 0-127) and by random
     * shares (128-255); lv: each part's level */
    unsigned off = (unsigned)trial % 128u;
    double cut[NMS_ASSIST_NPART], lv[NMS_ASSIST_NPART];
    for (int k = 0; k < NMS_ASSIST_NPART; k++) {
      cut[k] = off >> k & 1u ? (trial >= 128 ? test_rand(&seed, 0, 1) : 1.0) : 0.0;
      lv[k] = level * (1.0 - cut[k]);
    }
    /* the pitch hold in a quarter of the trials: a constant moment either way and a damper */
    double m0 = 0, cp = 0;
    if (trial % 4 == 3) {
      m0 = test_rand(&seed, -100, 100);
      cp = test_rand(&seed, 0, 80);
    }
    body_set_state(M, d, q, qd);
    double qfrc[NMS_NQ] = {0};
    assist_forces(M, d, level, cut, m0, cp, q, qd, qfrc);

    memcpy(d->mj->qpos, q, sizeof q);
    mj_kinematics(M->mj, d->mj);
    mj_comPos(M->mj, d->mj);
    double expect[NMS_NQ] = {0}, jacr[3 * NMS_NQ], jacp[3 * NMS_NQ], tau[3];
    const int bodies[2] = {M->pelvis_body, M->thorax_body};
    const double K[2] = {NMS_ASSIST_PELVIS_K, NMS_ASSIST_THORAX_K};
    const double C[2] = {NMS_ASSIST_PELVIS_C, NMS_ASSIST_THORAX_C};
    const double W = M->mass_kg * NMS_GRAVITY;
    double part[NMS_ASSIST_NPART] = {0}; /* the load by part, by hand */
    double pitch_expect = 0;             /* the signed pitch moment on the pelvis */
    for (int b = 0; b < 2; b++) {
      double lb = b == 0 ? lv[NMS_ASSIST_pelvis] : lv[NMS_ASSIST_thorax];
      hand_torque(d->mj, bodies[b], qd, lb * K[b], lb * C[b], tau, jacr);
      double roll = 0, pitch = 0;
      if (b == 0) { /* the pelvis tilt's pitch part, and the heading spring */
        const double *R = d->mj->xmat + 9 * bodies[0];
        const double psi = atan2(R[3], R[0]);
        /* about the heading's forward axis (cos, sin, 0) and lateral axis (-sin, cos, 0) */
        roll = tau[0] * cos(psi) + tau[1] * sin(psi);
        pitch = (1.0 - cut[NMS_ASSIST_pelvis_pitch]) * (-tau[0] * sin(psi) + tau[1] * cos(psi));
        double wx = 0, wy = 0; /* the pelvis's angular velocity, for the hold's damper */
        for (int i = 0; i < NMS_NQ; i++) {
          wx += jacr[i] * qd[i];
          wy += jacr[NMS_NQ + i] * qd[i];
        }
        pitch += m0 - cp * (-wx * sin(psi) + wy * cos(psi));
        pitch_expect = pitch;
        tau[0] = roll * cos(psi) - pitch * sin(psi);
        tau[1] = roll * sin(psi) + pitch * cos(psi);
        double wz = 0;
        for (int i = 0; i < NMS_NQ; i++) wz += jacr[2 * NMS_NQ + i] * qd[i];
        tau[2] = -lv[NMS_ASSIST_heading] * (NMS_ASSIST_YAW_K * psi + NMS_ASSIST_YAW_C * wz);
      }
      for (int i = 0; i < NMS_NQ; i++)
        for (int k = 0; k < 3; k++) expect[i] += jacr[k * NMS_NQ + i] * tau[k];
      double tilt = sqrt(tau[0] * tau[0] + tau[1] * tau[1]) / W, yaw = fabs(tau[2]) / W;
      if (b == 1) part[NMS_ASSIST_thorax] = tilt;
      else if (tilt + yaw > 0) { /* |tau| shared as its tilt and heading components, the
                                    tilt's share as its roll and pitch ones */
        double t = sqrt(tilt * tilt + yaw * yaw) * tilt / (tilt + yaw);
        if (fabs(roll) + fabs(pitch) > 0) {
          part[NMS_ASSIST_pelvis] = t * fabs(roll) / (fabs(roll) + fabs(pitch));
          part[NMS_ASSIST_pelvis_pitch] = t * fabs(pitch) / (fabs(roll) + fabs(pitch));
        }
        part[NMS_ASSIST_heading] = sqrt(tilt * tilt + yaw * yaw) * yaw / (tilt + yaw);
      }
    }
    const double *pp = d->mj->xpos + 3 * M->pelvis_body;
    double sink = NMS_ASSIST_HEIGHT_FRAC * M->stand_height_m - pp[2];
    double fz = sink > 0 ? lv[NMS_ASSIST_harness] * (NMS_ASSIST_HEIGHT_K * sink -
                                    NMS_ASSIST_HEIGHT_C * qd[M->coord[24].qpos]) : 0.0;
    if (fz > 0) {
      mj_jac(M->mj, d->mj, jacp, NULL, pp, M->pelvis_body);
      for (int i = 0; i < NMS_NQ; i++) expect[i] += jacp[2 * NMS_NQ + i] * fz;
      part[NMS_ASSIST_harness] = fz / W;
    }
    if (trial % 2 && lv[NMS_ASSIST_harness] > 0) assert_true(fz > 0); /* harness exercised */
    double lp = lv[NMS_ASSIST_pull];
    double fx = lp * NMS_ASSIST_SPEED_C * (NMS_ASSIST_SPEED_MPS - qd[M->coord[22].qpos]);
    fx = fmax(-lp * NMS_ASSIST_SPEED_FMAX, fmin(lp * NMS_ASSIST_SPEED_FMAX, fx));
    mj_jac(M->mj, d->mj, jacp, NULL, pp, M->pelvis_body);
    for (int i = 0; i < NMS_NQ; i++) expect[i] += jacp[i] * fx;
    part[NMS_ASSIST_pull] = fabs(fx) / W;
    const int hip_q[4] = {9, 10, 14, 15};
    for (int k = 0; k < 4; k++) {
      int qi = M->coord[hip_q[k] - 1].qpos;
      double n = lv[NMS_ASSIST_hips] * (NMS_ASSIST_HIP_K * q[qi] + NMS_ASSIST_HIP_C * qd[qi]);
      expect[qi] -= n;
      part[NMS_ASSIST_hips] += fabs(n) / W;
    }
    for (int i = 0; i < NMS_NQ; i++) assert_close(qfrc[i], expect[i], 1e-9 * (1 + fabs(expect[i])));
    /* the load by part (hand-computed) and its total */
    double total = 0;
    for (int k = 0; k < NMS_ASSIST_NPART; k++) {
      assert_close(d->assist_part_load[k], part[k], 1e-12 * (1 + part[k]));
      if (lv[k] == 0.0 && !(k == NMS_ASSIST_pelvis_pitch && (m0 != 0 || cp != 0)))
        assert_true(d->assist_part_load[k] == 0.0);
      total += part[k];
    }
    assert_close(d->assist_load, total, 1e-12 * (1 + total));
    assert_close(d->assist_pitch_moment, pitch_expect, 1e-9 * (1 + fabs(pitch_expect)));
    /* no cut (NULL) is the same as all shares 0, to the bit */
    if (off == 0 && m0 == 0 && cp == 0) {
      double q0[NMS_NQ] = {0};
      assist_forces(M, d, level, NULL, 0, 0, q, qd, q0);
      assert_memory_equal(q0, qfrc, sizeof q0);
    }
  }
  nms_data_free(d);
}

/* the part names: a list parses to its bits, formats back, and an unknown name is an error
 * that names it */
static void test_parts_parse(void **st) {
  (void)st;
  double c[NMS_ASSIST_NPART];
  nms_error err = {0};
  char buf[128];
  assert_int_equal(assist_parse_off("thorax,hips", c, &err), 0);
  for (int k = 0; k < NMS_ASSIST_NPART; k++)
    assert_true(c[k] == (k == NMS_ASSIST_thorax || k == NMS_ASSIST_hips ? 1.0 : 0.0));
  assist_format_off(c, buf, sizeof buf);
  assert_string_equal(buf, "thorax,hips");
  assert_int_equal(assist_parse_off("hips=0.25,thorax", c, &err), 0);
  assert_true(c[NMS_ASSIST_hips] == 0.25 && c[NMS_ASSIST_thorax] == 1.0 && c[NMS_ASSIST_pull] == 0.0);
  assist_format_off(c, buf, sizeof buf);
  assert_string_equal(buf, "thorax,hips=0.25");
  assert_int_equal(assist_parse_off("none", c, &err), 0);
  for (int k = 0; k < NMS_ASSIST_NPART; k++) assert_true(c[k] == 0.0);
  assist_format_off(c, buf, sizeof buf);
  assert_string_equal(buf, "none");
  assert_int_equal(assist_parse_off("pelvis,heading,harness,pull", c, &err), 0);
  assert_true(c[NMS_ASSIST_pelvis] == 1.0 && c[NMS_ASSIST_pull] == 1.0 && c[NMS_ASSIST_hips] == 0.0);
  /* errors leave cut unchanged and name what is wrong */
  assert_int_equal(assist_parse_off("thorax,thorx", c, &err), -1);
  assert_true(c[NMS_ASSIST_pelvis] == 1.0 && c[NMS_ASSIST_thorax] == 0.0);
  assert_int_equal(err.code, NMS_ERR_INPUT);
  assert_non_null(strstr(err.msg, "'thorx'"));
  assert_int_equal(assist_parse_off("hip", c, &err), -1); /* a prefix is not a name */
  assert_int_equal(assist_parse_off("hips=1.5", c, &err), -1);
  assert_non_null(strstr(err.msg, "'hips=1.5'"));
  assert_int_equal(assist_parse_off("hips=", c, &err), -1);
  assert_int_equal(assist_parse_off("hips=0.5x", c, &err), -1);
  assert_int_equal(assist_parse_off("hips=nan", c, &err), -1);
  assert_int_equal(assist_parse_off("hips= 0.5", c, &err), -1);
  assert_int_equal(assist_parse_off("thorax,", c, &err), -1); /* empty items */
  assert_non_null(strstr(err.msg, "empty"));
  assert_int_equal(assist_parse_off("thorax,,hips", c, &err), -1);
  assert_int_equal(assist_parse_off(",thorax", c, &err), -1);
  assert_int_equal(assist_parse_off("hips,hips=0.5", c, &err), -1); /* named twice */
  assert_non_null(strstr(err.msg, "twice"));
  /* a share formats so that it reads back exactly */
  double d3[NMS_ASSIST_NPART] = {0};
  d3[NMS_ASSIST_pull] = 0.1 + 0.2;
  assist_format_off(d3, buf, sizeof buf);
  assert_int_equal(assist_parse_off(buf, c, &err), 0);
  assert_true(c[NMS_ASSIST_pull] == 0.1 + 0.2);
  assert_string_equal(buf, "pull=0.30000000000000004");
  d3[NMS_ASSIST_hips] = 0.5;
  char small[12];
  assist_format_off(d3, small, sizeof small); /* does not fit: says so */
  assert_non_null(strstr(small, "..."));
}

/* standing upright and at rest: no torque; a pelvis rolled by theta alone: K sin(theta) */
static void test_upright_and_roll(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  double q[NMS_NQ], qd[NMS_NQ] = {0}, tau[3];
  memcpy(q, M->q_stand, sizeof q);
  body_set_state(M, d, q, qd);
  assist_torque(M, d, M->pelvis_body, 1000, 100, tau);
  for (int k = 0; k < 3; k++) assert_close(tau[k], 0.0, 1e-12);
  assist_torque(M, d, M->thorax_body, 1000, 100, tau);
  for (int k = 0; k < 3; k++) assert_close(tau[k], 0.0, 1e-12);
  const double theta = 0.3;
  q[M->coord[1].qpos] = theta; /* q2, pelvis roll */
  body_set_state(M, d, q, qd);
  assist_torque(M, d, M->pelvis_body, 1000, 100, tau);
  assert_close(hypot(tau[0], tau[1]), 1000 * sin(theta), 1e-9);
  /* restoring: the torque opposes the roll, whose world axis is the pelvis roll joint's */
  const double *ax = body_joint_axis(d, M->mj->dof_jntid[M->coord[1].qpos]);
  assert_true(tau[0] * ax[0] + tau[1] * ax[1] + tau[2] * ax[2] < -0.99 * 1000 * sin(theta));
  nms_data_free(d);
}

/* The search's fall criteria: a silent body (no neural system) sinks from standing; it falls
 * earlier with the pelvis limit at 0.8 of its standing height than at one half, and the
 * cause names the limit.  Level 0 gives exactly the run without the option. */
static void test_fall_criteria(void **st) {
  nms_error err;
  nms_options o;
  nms_options_default(&o);
  o.duration_s = 3.0;
  nms_result r_half, r_strict, r_zero;
  assert_int_equal(nms_simulate(M, NULL, &o, NULL, &r_half, &err), 0);
  o.fall_height_frac = 0.8;
  assert_int_equal(nms_simulate(M, NULL, &o, NULL, &r_strict, &err), 0);
  assert_true(r_half.fell && r_strict.fell);
  assert_true(r_strict.fall_time_s < r_half.fall_time_s);
  assert_non_null(strstr(r_strict.fall_cause, "0.80 of its standing height"));
  o.fall_height_frac = 0.0;
  o.assist = 0.0;
  assert_int_equal(nms_simulate(M, NULL, &o, NULL, &r_zero, &err), 0);
  assert_true(r_zero.fall_time_s == r_half.fall_time_s && r_zero.distance_m == r_half.distance_m);
  /* the harness at level 1 catches a silent body: it hangs at K_h (0.85 h_s - z) = M g at
   * most, z >= 0.85 h_s - M g / K_h = 0.745 h_s, so its pelvis stays above 0.7 h_s for 3 s
   * (and it falls without the harness, above) */
  o.assist = 1.0;
  o.fall_height_frac = 0.7;
  nms_result r_assist;
  assert_int_equal(nms_simulate(M, NULL, &o, NULL, &r_assist, &err), 0);
  printf("  silent body: falls at %.3f s (0.5 limit), %.3f s (0.8 limit); with assist 1: %s\n",
         r_half.fall_time_s, r_strict.fall_time_s, r_assist.fell ? r_assist.fall_cause : "stays up");
  assert_false(r_assist.fell);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_generalized_forces),
      cmocka_unit_test(test_parts_parse),
      cmocka_unit_test(test_upright_and_roll),
      cmocka_unit_test(test_fall_criteria),
  };
  return cmocka_run_group_tests_name("assist", tests, setup, teardown);
}
