/* Ground contact (A4) and passive joint moments (A2). */
#include <string.h>
#include <unistd.h>

#include "body.h"
#include "contact.h"
#include "integrate.h"
#include "model.h"
#include "passive.h"
#include "testutil.h"

NMS_TEST_MODEL_FIXTURE

/* The body held rigid in the standing posture and free to move vertically only: it drops
 * from 5 mm above the ground and settles on its 8 springs at z = -M g / (8 xi1) (A4). */
typedef struct {
  nms_data *d;
  double z0;
} drop_ctx;

static void drop_rhs(void *ctx, double t, const double *x, double *dx) {
  drop_ctx *c = ctx;
  double q[NMS_NQ] = {0}, qd[NMS_NQ] = {0}, qfrc[NMS_NQ] = {0};
  int iz = M->coord[24].qpos;
  q[iz] = x[0];
  qd[iz] = x[1];
  body_set_state(M, c->d, q, qd);
  contact_forces(M, c->d, 0.0, qfrc);
  dx[0] = x[1];
  dx[1] = qfrc[iz] / M->mass_kg - NMS_GRAVITY;
}

static void test_static_deflection(void **st) {
  nms_error err;
  drop_ctx c = {nms_data_make(M, &err), 0};
  contact_reset(c.d);
  double x[2] = {0.005, 0}, k1[2], work[NMS_INTEGRATE_WORK(2)];
  for (int step = 0; step < 20000; step++) { /* 8 s at 0.4 ms */
    drop_rhs(&c, 0, x, k1);
    contact_commit(M, c.d, 0.0);
    integrate_step(NMS_HEUN, drop_rhs, &c, 0, 0.4e-3, 2, x, k1, work);
  }
  /* contact points are at z = 0 when q = 0, so the pelvis offset is the deflection */
  double expect = -M->mass_kg * NMS_GRAVITY / (8 * NMS_XI1_N_PER_M);
  printf("  settled at %.6f m, A4 predicts %.6f m\n", x[0], expect);
  assert_close(x[0], expect, 1e-6);
  assert_close(x[1], 0.0, 1e-6);
  /* the standing posture of the model is on that deflection */
  assert_close(M->q_stand[M->coord[24].qpos], expect, 1e-12);
  nms_data_free(c.d);
}

/* The horizontal spring's rest point is where the point first touched the ground. */
static void test_rest_point_reset(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  contact_reset(d);
  double q[NMS_NQ] = {0}, qd[NMS_NQ] = {0}, qfrc[NMS_NQ] = {0};
  int ix = M->coord[22].qpos, iz = M->coord[24].qpos;
  q[iz] = -0.01; /* all 8 points 1 cm into the ground */
  body_set_state(M, d, q, qd);
  contact_forces(M, d, 0.0, qfrc); /* first touch: no horizontal spring yet */
  for (int j = 0; j < NMS_NCONTACT; j++) {
    assert_close(d->contact_force[j][0], 0.0, 1e-12);
    assert_close(d->contact_force[j][2], NMS_XI1_N_PER_M * 0.01, 1e-9);
  }
  contact_commit(M, d, 0.0);
  /* slide 2 mm forward at 0.1 m/s while sinking at 0.05 m/s */
  q[ix] = 0.002;
  qd[ix] = 0.1;
  qd[iz] = -0.05;
  body_set_state(M, d, q, qd);
  memset(qfrc, 0, sizeof qfrc);
  contact_forces(M, d, 0.0, qfrc);
  for (int j = 0; j < NMS_NCONTACT; j++) {
    /* G_x = -xi1 (h_x - h0_x) - xi2 hdot_x = -9000 * 0.002 - 400 * 0.1 = -58 N */
    assert_close(d->contact_force[j][0], -58.0, 1e-9);
    /* G_z = -xi1 h_z + xi2 max(-hdot_z, 0) = 90 + 20 = 110 N */
    assert_close(d->contact_force[j][2], 110.0, 1e-9);
  }
  assert_close(d->grf[0][2] + d->grf[1][2], 880.0, 1e-8);
  /* rising: the damper does not pull the point down (max(-hdot_z, 0) = 0) */
  qd[iz] = 0.05;
  body_set_state(M, d, q, qd);
  memset(qfrc, 0, sizeof qfrc);
  contact_forces(M, d, 0.0, qfrc);
  assert_close(d->contact_force[0][2], 90.0, 1e-9);
  /* leaving the ground forgets the rest point; the next touchdown sets a new one */
  q[iz] = 0.01;
  body_set_state(M, d, q, qd);
  contact_forces(M, d, 0.0, qfrc);
  contact_commit(M, d, 0.0);
  assert_int_equal(d->contact_active[0], 0);
  q[iz] = -0.001;
  q[ix] = 0.05;
  qd[ix] = 0;
  qd[iz] = 0;
  body_set_state(M, d, q, qd);
  contact_forces(M, d, 0.0, qfrc);
  contact_commit(M, d, 0.0);
  assert_close(d->contact_rest[0][0], d->contact_pos[0][0], 1e-15);
  /* Coulomb option: |G_xy| <= mu G_z */
  q[ix] = 0.06;
  body_set_state(M, d, q, qd);
  contact_forces(M, d, 0.5, qfrc);
  for (int j = 0; j < NMS_NCONTACT; j++)
    assert_true(hypot(d->contact_force[j][0], d->contact_force[j][1]) <= 0.5 * d->contact_force[j][2] + 1e-9);
  nms_data_free(d);
}

/* A2: the canonical form against hand values, and its sense */
static void test_passive(void **st) {
  const double k[7] = {1.51, 21.88, -0.6981, 2.44, 5.05, 1.81, 0.1}; /* hip flexion */
  /* q = 0: 1.51 e^(-21.88*0.6981) - 2.44 e^(-5.05*1.81) = 3.6e-7 - 2.6e-4 */
  assert_close(passive_moment(k, 0, 0), 1.51 * exp(-21.88 * 0.6981) - 2.44 * exp(-5.05 * 1.81), 1e-15);
  assert_true(fabs(passive_moment(k, 0, 0)) < 1e-3);
  assert_true(passive_moment(k, -1.0, 0) > 10);  /* pushes back into range below C1 */
  assert_true(passive_moment(k, 2.2, 0) < -10);  /* and above C2 */
  assert_close(passive_moment(k, 0, 2.0) - passive_moment(k, 0, 0), -0.2, 1e-15); /* damping */
  /* model: every anatomical DOF has a passive element, the pelvis none */
  double q[NMS_NQ] = {0}, qd[NMS_NQ], n[NMS_NQ];
  for (int i = 0; i < NMS_NQ; i++) qd[i] = 1.0;
  passive_moments(M, q, qd, n);
  for (int i = 0; i < NMS_NQ; i++) {
    const nms_coord *c = &M->coord[i];
    if (c->paper_index >= 4 && c->paper_index <= 22) assert_true(c->passive[6] > 0);
    else assert_close(n[c->qpos], 0.0, 0.0);
  }
  /* spine flexion rows are the extension-positive rows of passive_joints.csv flipped:
   * n_flex(q) = -n_ext(-q) */
  const double ext[7] = {0.25, 61.08, -0.1745, 0.35, 92.16, 0.0567, 0.1};
  const double *flex = M->coord[5].passive; /* q6 */
  for (double a = -0.3; a <= 0.3; a += 0.05) assert_close(passive_moment(flex, a, 0), -passive_moment(ext, -a, 0), 1e-9);
}

/* The joint-limit load (passive.h), by hand: the right knee (q12) hyperextended to -0.2 rad
 * from the all-zero posture adds its elastic moment, A1 exp(-B1 (q - C1)) with the knee row
 * of passive_joints.csv (6.09, 33.94, -0.13; the flexion term is 1e-12 there), less its
 * moment at 0 (0.074 N m, the row's n_at_q0), over M g; and it ignores the rates (no damping). */
static void test_passive_limit_load(void **st) {
  (void)st;
  double q[NMS_NQ] = {0};
  int knee = M->coord[11].qpos; /* paper q12 */
  assert_int_equal(M->coord[11].paper_index, 12);
  assert_close(M->coord[11].passive[0], 6.09, 1e-12);
  assert_close(M->coord[11].passive[1], 33.94, 1e-12);
  assert_close(M->coord[11].passive[2], -0.13, 1e-12);
  double L0 = passive_limit_load(M, q);
  q[knee] = -0.2;
  double L1 = passive_limit_load(M, q);
  double hand = (6.09 * exp(33.94 * 0.07) - 6.09 * exp(-33.94 * 0.13)) / (M->mass_kg * 9.81);
  assert_close(L1 - L0, hand, 1e-6 * hand);
  printf("  knee at -0.2 rad: %.1f N m, joint-limit load %.4f (all zero: %.4f) body weights m\n",
         6.09 * exp(33.94 * 0.07), L1, L0);
  /* the standing posture hardly touches the limits: under 0.02 */
  assert_true(L0 < 0.02);
}

/* A2's cap (passive.h): below it the exponential as written; at it the same value and slope
 * from both sides (one-sided finite differences); beyond it linear; the model's cached cap
 * points give the same moments. */
static void test_passive_cap(void **st) {
  const double *k = M->coord[5].passive; /* q6, lower lumbar flexion: B up to 92 per rad */
  const double cap = NMS_PASSIVE_CAP_NM;
  /* the second term, -A2 exp(-B2 (C2 - q)), reaches -cap at q* = C2 + ln(cap/A2)/B2 */
  double qs = k[5] + log(cap / k[3]) / k[4];
  double raw = k[0] * exp(-k[1] * (qs - 0.01 - k[2])) - k[3] * exp(-k[4] * (k[5] - qs + 0.01));
  assert_close(passive_moment(k, qs - 0.01, 0), raw, 1e-12 * fabs(raw));
  const double h = 1e-7;
  double m0 = passive_moment(k, qs, 0);
  assert_close(m0, -cap + k[0] * exp(-k[1] * (qs - k[2])), 1e-9);
  double sl = (m0 - passive_moment(k, qs - h, 0)) / h, sr = (passive_moment(k, qs + h, 0) - m0) / h;
  assert_close(sl, -cap * k[4], 1e-4 * cap * k[4]);
  assert_close(sr, -cap * k[4], 1e-4 * cap * k[4]);
  /* linear beyond: equal steps give equal changes */
  double a = passive_moment(k, qs + 0.1, 0), b = passive_moment(k, qs + 0.2, 0),
         c = passive_moment(k, qs + 0.3, 0);
  assert_close(c - b, b - a, 1e-9 * fabs(c));
  printf("  q6 term reaches %.0f N m at %.2f deg; slope there %.0f N m/rad; at +10 deg beyond: "
         "%.0f N m (the exponential: %.0f)\n", cap, qs * 180 / M_PI, sl,
         passive_moment(k, qs + 0.1745, 0), -k[3] * exp(-k[4] * (k[5] - qs - 0.1745)));
  /* the model's cached cap points */
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  uint64_t seed = 8;
  double q[NMS_NQ], qd[NMS_NQ], n[NMS_NQ];
  for (int t = 0; t < 50; t++) {
    for (int i = 0; i < NMS_NQ; i++) {
      q[i] = test_rand(&seed, -1.5, 1.5);
      qd[i] = test_rand(&seed, -3, 3);
    }
    passive_moments(M, q, qd, n);
    for (int i = 0; i < NMS_NQ; i++) {
      const nms_coord *co = &M->coord[i];
      if (co->paper_index >= 4 && co->paper_index <= 22)
        assert_close(n[co->qpos], passive_moment(co->passive, q[co->qpos], qd[co->qpos]), 1e-12);
    }
  }
  nms_data_free(d);
}

/* The limits' tissue damping (passive.h): what it adds to A2 at a speed qd is -tau k qd, with k
 * the elastic part's stiffness -dn/dq from a central difference (in the free range, beyond
 * the start of a limit, beyond the cap); at qd = 0 it adds nothing; tau = 0 is A2 exactly.  A
 * model generated with --limit-tau carries tau in user[8] of each anatomical joint, and a
 * value out of range names that field. */
static void test_passive_limit_damping(void **st) {
  const double tau = 0.005, h = 1e-6;
  for (int i = 0; i < NMS_NQ; i++) {
    const nms_coord *c = &M->coord[i];
    if (c->paper_index < 4 || c->paper_index > 22) continue;
    assert_true(c->limit_tau_s == 0.0); /* the paper's model: A2 as written */
    const double *k = c->passive;
    /* the free range's middle, 0.1 rad past each limit's start, and past each cap */
    double qs[5] = {0.5 * (k[2] + k[5]), k[2] - 0.1, k[5] + 0.1, k[2] - log(NMS_PASSIVE_CAP_NM / k[0]) / k[1] - 0.05,
                    k[5] + log(NMS_PASSIVE_CAP_NM / k[3]) / k[4] + 0.05};
    for (int j = 0; j < 5; j++) {
      double q = qs[j], qd = 1.7;
      double kfd = -(passive_moment_capped(k, c->passive_xcap, 0.0, q + h, 0.0) -
                     passive_moment_capped(k, c->passive_xcap, 0.0, q - h, 0.0)) / (2 * h);
      double n0 = passive_moment_capped(k, c->passive_xcap, tau, q, 0.0);
      double n1 = passive_moment_capped(k, c->passive_xcap, tau, q, qd);
      assert_close(n0, passive_moment(k, q, 0.0), 1e-12 * fmax(1.0, fabs(n0)));
      assert_close(n1 - n0, -(k[6] + tau * kfd) * qd, 1e-6 * fmax(1.0, tau * kfd * qd));
      assert_close(passive_moment_capped(k, c->passive_xcap, 0.0, q, qd), passive_moment(k, q, qd), 1e-12 * fmax(1.0, fabs(n1)));
    }
  }
  /* the generated model */
  char path[64], cmd[256];
  snprintf(path, sizeof path, "/tmp/nmsgait_limit_tau_%d.xml", (int)getpid());
  snprintf(cmd, sizeof cmd, "python3 tools/gen_model.py --limit-tau %g data/anatomy %s", tau, path);
  assert_int_equal(system(cmd), 0);
  nms_error err;
  nms_model *m = nms_model_load(path, &err);
  if (!m) fail_msg("%s", err.msg);
  double q[NMS_NQ] = {0}, qd[NMS_NQ], n[NMS_NQ];
  for (int i = 0; i < NMS_NQ; i++) qd[i] = -2.0;
  q[m->coord[11].qpos] = -0.35; /* the right knee 20 deg hyperextended, into its cap */
  passive_moments(m, q, qd, n);
  for (int i = 0; i < NMS_NQ; i++) {
    const nms_coord *c = &m->coord[i];
    int anat = c->paper_index >= 4 && c->paper_index <= 22;
    assert_true(c->limit_tau_s == (anat ? tau : 0.0));
    if (anat)
      assert_close(n[c->qpos], passive_moment_capped(c->passive, c->passive_xcap, tau, q[c->qpos], qd[c->qpos]), 1e-12);
  }
  const nms_coord *knee = &m->coord[11];
  double extra = n[knee->qpos] - passive_moment(knee->passive, q[knee->qpos], qd[knee->qpos]);
  /* beyond the cap the stiffness is the tangent's, 300 B1: the damping there is tau 300 B1 */
  assert_close(extra, tau * NMS_PASSIVE_CAP_NM * knee->passive[1] * 2.0, 1e-9);
  printf("  knee 20 deg hyperextended at -2 rad/s: limit damping %.1f N m (A2's own %.1f N m)\n", extra,
         knee->passive[6] * 2.0);
  nms_model_free(m);
  /* out of range: the field is named */
  snprintf(cmd, sizeof cmd, "sed -i 's/ 0.005\"\\/>/ 0.5\"\\/>/' %s", path);
  assert_int_equal(system(cmd), 0);
  m = nms_model_load(path, &err);
  assert_null(m);
  if (!strstr(err.msg, "user[8]") || !strstr(err.msg, "0.5")) fail_msg("message: %s", err.msg);
  snprintf(cmd, sizeof cmd, "rm -f %s", path);
  assert_int_equal(system(cmd), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_static_deflection),
      cmocka_unit_test(test_rest_point_reset),
      cmocka_unit_test(test_passive),
      cmocka_unit_test(test_passive_cap),
      cmocka_unit_test(test_passive_limit_load),
      cmocka_unit_test(test_passive_limit_damping),
  };
  return cmocka_run_group_tests_name("contact_passive", tests, setup, teardown);
}
