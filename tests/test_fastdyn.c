/* fastdyn against MuJoCo 2.2.2 as the reference, on random states of the project's model
 * and of a small model that exercises the general paths (GENERAL_XML). */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fastdyn.h"
#include "testutil.h"

#define NTRIAL 100
#define MAXV 64

typedef struct {
  mjModel *m;
  fd_model *fm;
} fixture;

static fixture HASE, GEN;

/* A model with the features the walking model lacks: rotated body and inertial frames,
 * general axes, anchors off the body origin, a slide after hinges, armature, bodies without
 * joints (one welded to the world), a second tree, a site on the world, other gravity. */
static const char *GENERAL_XML =
    "<mujoco model='general'>"
    "  <option gravity='0.3 -1.2 -9.5'><flag contact='disable'/></option>"
    "  <worldbody>"
    "    <body name='base' pos='0.1 0.2 1.0' quat='0.9 0.1 -0.2 0.3'>"
    "      <joint type='hinge' axis='0.3 0.4 0.5' pos='0.05 -0.02 0.01' armature='0.01'/>"
    "      <joint type='slide' axis='1 1 0'/>"
    "      <joint type='hinge' axis='0 0 -1'/>"
    "      <inertial pos='0.01 0.02 -0.1' mass='3' fullinertia='0.05 0.04 0.03 0.001 -0.002 0.003'/>"
    "      <site name='s0' pos='0.1 0 0'/>"
    "      <body name='fixed' pos='0 0.1 -0.2' euler='0.3 0.2 0.1'>"
    "        <inertial pos='0 0 -0.05' mass='0.7' diaginertia='0.003 0.002 0.001'/>"
    "        <site name='s1' pos='0.02 0.03 0.04'/>"
    "        <body name='leaf' pos='0 0 -0.3'>"
    "          <joint type='hinge' axis='1 0 0' pos='0 0 0.02'/>"
    "          <joint type='hinge' axis='0 1 0'/>"
    "          <joint type='slide' axis='0.2 -0.3 1' armature='0.2'/>"
    "          <inertial pos='0.01 0 -0.1' quat='0.8 0.3 0.1 0.2' mass='1.1' diaginertia='0.012 0.015 0.004'/>"
    "          <site name='s2' pos='0 0 -0.2'/>"
    "          <site name='s3' pos='0.05 0.05 -0.1'/>"
    "        </body>"
    "      </body>"
    "      <body name='side' pos='0.2 0 0'>"
    "        <joint type='hinge' axis='0 -1 0'/>"
    "        <inertial pos='0.1 0 0' mass='0.5' diaginertia='0.001 0.002 0.002'/>"
    "      </body>"
    "    </body>"
    "    <site name='on_world' pos='0.3 0.2 0.1'/>"
    "    <body name='welded' pos='-1 0 0.5' euler='0 0.4 0'>"
    "      <inertial pos='0 0 0' mass='1' diaginertia='0.01 0.01 0.01'/>"
    "      <body name='on_welded' pos='0 0 -0.2'>"
    "        <joint type='hinge' axis='0 1 0' pos='0 0 0.1'/>"
    "        <inertial pos='0 0 -0.1' mass='0.4' diaginertia='0.004 0.004 0.001'/>"
    "        <site name='s5' pos='0 0.01 -0.2'/>"
    "      </body>"
    "    </body>"
    "    <body name='second_root' pos='1 0 0.5'>"
    "      <joint type='slide' axis='0 0 1'/>"
    "      <joint type='hinge' axis='0 1 0' pos='0.1 0 0'/>"
    "      <inertial pos='0 0 0' mass='2' diaginertia='0.02 0.02 0.02'/>"
    "      <site name='s4' pos='0.1 0.1 0.1'/>"
    "    </body>"
    "  </worldbody>"
    "</mujoco>";

static mjModel *load_string(const char *xml) {
  char path[64];
  snprintf(path, sizeof path, "/tmp/test_fastdyn_%d.xml", (int)getpid());
  FILE *f = fopen(path, "w");
  if (!f) return NULL;
  fputs(xml, f);
  fclose(f);
  char err[512] = "";
  mjModel *m = mj_loadXML(path, NULL, err, sizeof err);
  if (!m) fprintf(stderr, "load: %s\n", err);
  remove(path);
  return m;
}

static int fixture_open(fixture *fx, mjModel *m) {
  fx->m = m;
  if (!m) return -1;
  fx->fm = fd_model_make(m);
  if (!fx->fm) fprintf(stderr, "fd_model_make: %s\n", fd_model_why(m));
  return fx->fm ? 0 : -1;
}

static int setup(void **st) {
  (void)st;
  char err[512] = "";
  mjModel *m = mj_loadXML(TEST_MODEL, NULL, err, sizeof err);
  if (!m) fprintf(stderr, "%s\n", err);
  if (fixture_open(&HASE, m)) return -1;
  return fixture_open(&GEN, load_string(GENERAL_XML));
}

static int teardown(void **st) {
  (void)st;
  fd_model_free(HASE.fm);
  fd_model_free(GEN.fm);
  mj_deleteModel(HASE.m);
  mj_deleteModel(GEN.m);
  return 0;
}

static void random_state(uint64_t *seed, int n, double *q, double *qd, double *f) {
  for (int i = 0; i < n; i++) {
    q[i] = test_rand(seed, -0.8, 0.8);
    qd[i] = test_rand(seed, -3, 3);
    f[i] = test_rand(seed, -50, 50);
  }
}

/* MuJoCo's positions and velocity stages for (q, qd) */
static void mj_state(const mjModel *m, mjData *d, const double *q, const double *qd) {
  memcpy(d->qpos, q, sizeof(double) * m->nq);
  memcpy(d->qvel, qd, sizeof(double) * m->nv);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_comVel(m, d);
}

static void check_vec(const double *a, const double *b, int n, double tol, double *worst) {
  for (int k = 0; k < n; k++) {
    double e = fabs(a[k] - b[k]);
    if (e > *worst) *worst = e;
    assert_close(a[k], b[k], tol);
  }
}

static void kinematics(const fixture *fx, uint64_t seed) {
  const mjModel *m = fx->m;
  mjData *d = mj_makeData(m);
  fd_data *fd = fd_data_make(fx->fm);
  assert_non_null(fd);
  double worst = 0;
  for (int t = 0; t < NTRIAL; t++) {
    double q[MAXV], qd[MAXV], f[MAXV];
    random_state(&seed, m->nv, q, qd, f);
    mj_state(m, d, q, qd);
    fd_kinematics(fx->fm, fd, q, qd);
    for (int s = 0; s < m->nsite; s++) check_vec(fd_site_pos(fd, s), d->site_xpos + 3 * s, 3, 1e-12, &worst);
    for (int b = 0; b < m->nbody; b++) {
      check_vec(fd_body_xpos(fd, b), d->xpos + 3 * b, 3, 1e-12, &worst);
      check_vec(fd_body_xmat(fd, b), d->xmat + 9 * b, 9, 1e-12, &worst);
      check_vec(fd_body_xipos(fd, b), d->xipos + 3 * b, 3, 1e-12, &worst);
    }
    for (int j = 0; j < m->njnt; j++) {
      check_vec(fd_joint_axis(fd, j), d->xaxis + 3 * j, 3, 1e-12, &worst);
      check_vec(fd_joint_anchor(fd, j), d->xanchor + 3 * j, 3, 1e-12, &worst);
    }
  }
  printf("  %s: worst kinematics difference %.3g\n", m->names, worst);
  fd_data_free(fd);
  mj_deleteData(d);
}
static void test_kinematics_hase(void **st) {
  (void)st;
  kinematics(&HASE, 1);
}
static void test_kinematics_general(void **st) {
  (void)st;
  kinematics(&GEN, 2);
}

static void accelerations(const fixture *fx, uint64_t seed) {
  const mjModel *m = fx->m;
  mjData *d = mj_makeData(m);
  fd_data *fd = fd_data_make(fx->fm);
  double worst = 0;
  for (int t = 0; t < NTRIAL; t++) {
    double q[MAXV], qd[MAXV], f[MAXV], a[MAXV], a2[MAXV];
    random_state(&seed, m->nv, q, qd, f);
    memcpy(d->qpos, q, sizeof(double) * m->nq);
    memcpy(d->qvel, qd, sizeof(double) * m->nv);
    memcpy(d->qfrc_applied, f, sizeof(double) * m->nv);
    mj_forward(m, d);
    fd_kinematics(fx->fm, fd, q, qd);
    fd_accelerations(fx->fm, fd, f, a);
    for (int i = 0; i < m->nv; i++) {
      double e = fabs(a[i] - d->qacc[i]) / (1 + fabs(d->qacc[i]));
      if (e > worst) worst = e;
      assert_close(a[i], d->qacc[i], 1e-8 * (1 + fabs(d->qacc[i])));
    }
    /* in place, and again: same result */
    memcpy(a2, f, sizeof(double) * m->nv);
    fd_accelerations(fx->fm, fd, a2, a2);
    for (int i = 0; i < m->nv; i++) assert_true(a2[i] == a[i]);
  }
  printf("  %s: worst relative acceleration difference vs mj_forward %.3g\n", m->names, worst);
  fd_data_free(fd);
  mj_deleteData(d);
}
static void test_accelerations_hase(void **st) {
  (void)st;
  accelerations(&HASE, 3);
}
static void test_accelerations_general(void **st) {
  (void)st;
  accelerations(&GEN, 4);
}

static void point_forces(const fixture *fx, uint64_t seed) {
  const mjModel *m = fx->m;
  mjData *d = mj_makeData(m);
  fd_data *fd = fd_data_make(fx->fm);
  double worst = 0;
  for (int t = 0; t < NTRIAL; t++) {
    double q[MAXV], qd[MAXV], f[MAXV];
    random_state(&seed, m->nv, q, qd, f);
    mj_state(m, d, q, qd);
    fd_kinematics(fx->fm, fd, q, qd);
    for (int b = 0; b < m->nbody; b++) {
      double F[3], p[3], zero[3] = {0, 0, 0}, mine[MAXV], ref[MAXV];
      for (int k = 0; k < 3; k++) {
        F[k] = test_rand(&seed, -500, 500);
        p[k] = d->xipos[3 * b + k] + test_rand(&seed, -0.3, 0.3);
      }
      for (int i = 0; i < m->nv; i++) mine[i] = ref[i] = f[i]; /* both accumulate */
      fd_point_force(fx->fm, fd, b, F, p, mine);
      mj_applyFT(m, d, F, zero, p, b, ref);
      check_vec(mine, ref, m->nv, 1e-10, &worst);
    }
  }
  printf("  %s: worst point-force difference vs mj_applyFT %.3g\n", m->names, worst);
  fd_data_free(fd);
  mj_deleteData(d);
}
static void test_point_force_hase(void **st) {
  (void)st;
  point_forces(&HASE, 5);
}
static void test_point_force_general(void **st) {
  (void)st;
  point_forces(&GEN, 6);
}

static void velocities(const fixture *fx, uint64_t seed) {
  const mjModel *m = fx->m;
  mjData *d = mj_makeData(m);
  fd_data *fd = fd_data_make(fx->fm);
  double worst = 0;
  for (int t = 0; t < NTRIAL; t++) {
    double q[MAXV], qd[MAXV], f[MAXV];
    random_state(&seed, m->nv, q, qd, f);
    mj_state(m, d, q, qd);
    mj_subtreeVel(m, d);
    fd_kinematics(fx->fm, fd, q, qd);
    for (int s = 0; s < m->nsite; s++) {
      double res[6], v[3];
      mj_objectVelocity(m, d, mjOBJ_SITE, s, res, 0);
      fd_point_velocity(fd, m->site_bodyid[s], fd_site_pos(fd, s), v);
      check_vec(v, res + 3, 3, 1e-10, &worst);
    }
    for (int b = 0; b < m->nbody; b++) {
      double res[6], v[3], w[3];
      mj_objectVelocity(m, d, mjOBJ_BODY, b, res, 0); /* at the body's COM */
      fd_point_velocity(fd, b, fd_body_xipos(fd, b), v);
      fd_body_angvel(fd, b, w);
      check_vec(v, res + 3, 3, 1e-10, &worst);
      check_vec(w, res, 3, 1e-10, &worst);
    }
    double c[3], vc[3];
    fd_com(fd, c, vc);
    check_vec(c, d->subtree_com, 3, 1e-12, &worst);
    check_vec(vc, d->subtree_linvel, 3, 1e-10, &worst);
  }
  printf("  %s: worst velocity difference vs mj_objectVelocity/mj_subtreeVel %.3g\n", m->names,
         worst);
  fd_data_free(fd);
  mj_deleteData(d);
}
static void test_velocities_hase(void **st) {
  (void)st;
  velocities(&HASE, 7);
}
static void test_velocities_general(void **st) {
  (void)st;
  velocities(&GEN, 8);
}

static void energy(const fixture *fx, uint64_t seed) {
  mjModel *m = mj_copyModel(NULL, fx->m);
  m->opt.enableflags |= mjENBL_ENERGY;
  mjData *d = mj_makeData(m);
  fd_data *fd = fd_data_make(fx->fm);
  double worst = 0;
  for (int t = 0; t < NTRIAL; t++) {
    double q[MAXV], qd[MAXV], f[MAXV];
    random_state(&seed, m->nv, q, qd, f);
    memcpy(d->qpos, q, sizeof(double) * m->nq);
    memcpy(d->qvel, qd, sizeof(double) * m->nv);
    mj_forward(m, d);
    fd_kinematics(fx->fm, fd, q, qd);
    double e = fd_energy(fx->fm, fd), ref = d->energy[0] + d->energy[1];
    if (fabs(e - ref) > worst) worst = fabs(e - ref);
    assert_close(e, ref, 1e-9 * (1 + fabs(ref)));
  }
  printf("  %s: worst energy difference vs mj_energyPos + mj_energyVel %.3g J\n", m->names, worst);
  fd_data_free(fd);
  mj_deleteData(d);
  mj_deleteModel(m);
}
static void test_energy_hase(void **st) {
  (void)st;
  energy(&HASE, 9);
}
static void test_energy_general(void **st) {
  (void)st;
  energy(&GEN, 10);
}

/* far from the origin (a long walk) the results keep their accuracy */
static void test_far_from_origin(void **st) {
  (void)st;
  const mjModel *m = HASE.m;
  mjData *d = mj_makeData(m);
  fd_data *fd = fd_data_make(HASE.fm);
  uint64_t seed = 11;
  for (int t = 0; t < 20; t++) {
    double q[MAXV], qd[MAXV], f[MAXV], a[MAXV];
    random_state(&seed, m->nv, q, qd, f);
    q[0] += 1000;
    q[1] -= 300;
    memcpy(d->qpos, q, sizeof(double) * m->nq);
    memcpy(d->qvel, qd, sizeof(double) * m->nv);
    memcpy(d->qfrc_applied, f, sizeof(double) * m->nv);
    mj_forward(m, d);
    fd_kinematics(HASE.fm, fd, q, qd);
    fd_accelerations(HASE.fm, fd, f, a);
    for (int i = 0; i < m->nv; i++) assert_close(a[i], d->qacc[i], 1e-8 * (1 + fabs(d->qacc[i])));
  }
  fd_data_free(fd);
  mj_deleteData(d);
}

/* hinge angles far outside +-pi (and beyond the polynomial sine's range, 1e6 rad) */
static void test_large_angles(void **st) {
  (void)st;
  const mjModel *m = HASE.m;
  mjData *d = mj_makeData(m);
  fd_data *fd = fd_data_make(HASE.fm);
  uint64_t seed = 13;
  double worst = 0;
  for (int t = 0; t < NTRIAL; t++) {
    double q[MAXV], qd[MAXV], f[MAXV], a[MAXV];
    random_state(&seed, m->nv, q, qd, f);
    for (int j = 0; j < m->njnt; j++)
      if (m->jnt_type[j] == mjJNT_HINGE) q[j] *= t % 10 == 0 ? 1e6 : 50;
    memcpy(d->qpos, q, sizeof(double) * m->nq);
    memcpy(d->qvel, qd, sizeof(double) * m->nv);
    memcpy(d->qfrc_applied, f, sizeof(double) * m->nv);
    mj_forward(m, d);
    fd_kinematics(HASE.fm, fd, q, qd);
    fd_accelerations(HASE.fm, fd, f, a);
    for (int s = 0; s < m->nsite; s++) check_vec(fd_site_pos(fd, s), d->site_xpos + 3 * s, 3, 1e-12, &worst);
    for (int b = 0; b < m->nbody; b++) check_vec(fd_body_xmat(fd, b), d->xmat + 9 * b, 9, 1e-12, &worst);
    for (int i = 0; i < m->nv; i++) assert_close(a[i], d->qacc[i], 1e-8 * (1 + fabs(d->qacc[i])));
  }
  printf("  worst kinematics difference at large angles %.3g\n", worst);
  fd_data_free(fd);
  mj_deleteData(d);
}

/* the equation of motion itself: M(q) qacc + h(q, qd) = qfrc with MuJoCo's inverse
 * dynamics (mj_rne with flg_acc = 1), independent of MuJoCo's factorization */
static void test_equation_of_motion(void **st) {
  (void)st;
  const mjModel *m = HASE.m;
  mjData *d = mj_makeData(m);
  fd_data *fd = fd_data_make(HASE.fm);
  uint64_t seed = 14;
  double worst = 0;
  for (int t = 0; t < NTRIAL; t++) {
    double q[MAXV], qd[MAXV], f[MAXV], tau[MAXV];
    random_state(&seed, m->nv, q, qd, f);
    fd_kinematics(HASE.fm, fd, q, qd);
    fd_accelerations(HASE.fm, fd, f, d->qacc);
    mj_state(m, d, q, qd);
    mj_rne(m, d, 1, tau);
    for (int i = 0; i < m->nv; i++) {
      if (fabs(tau[i] - f[i]) > worst) worst = fabs(tau[i] - f[i]);
      assert_close(tau[i], f[i], 1e-9 * (1 + fabs(f[i])));
    }
  }
  printf("  worst residual |M qacc + h - qfrc| %.3g\n", worst);
  fd_data_free(fd);
  mj_deleteData(d);
}

/* mjDSBL_GRAVITY is honoured */
static void test_gravity_disabled(void **st) {
  (void)st;
  mjModel *m = mj_copyModel(NULL, GEN.m);
  m->opt.disableflags |= mjDSBL_GRAVITY;
  fd_model *fm = fd_model_make(m);
  assert_non_null(fm);
  mjData *d = mj_makeData(m);
  fd_data *fd = fd_data_make(fm);
  uint64_t seed = 15;
  for (int t = 0; t < 20; t++) {
    double q[MAXV], qd[MAXV], f[MAXV], a[MAXV];
    random_state(&seed, m->nv, q, qd, f);
    memcpy(d->qpos, q, sizeof(double) * m->nq);
    memcpy(d->qvel, qd, sizeof(double) * m->nv);
    memcpy(d->qfrc_applied, f, sizeof(double) * m->nv);
    mj_forward(m, d);
    fd_kinematics(fm, fd, q, qd);
    fd_accelerations(fm, fd, f, a);
    for (int i = 0; i < m->nv; i++) assert_close(a[i], d->qacc[i], 1e-8 * (1 + fabs(d->qacc[i])));
  }
  fd_data_free(fd);
  fd_model_free(fm);
  mj_deleteData(d);
  mj_deleteModel(m);
}

/* several data blocks of one model do not interfere */
static void test_independent_data(void **st) {
  (void)st;
  const mjModel *m = HASE.m;
  fd_data *a = fd_data_make(HASE.fm), *b = fd_data_make(HASE.fm);
  uint64_t seed = 12;
  double q1[MAXV], qd1[MAXV], f1[MAXV], q2[MAXV], qd2[MAXV], f2[MAXV], x[MAXV], y[MAXV], z[MAXV];
  random_state(&seed, m->nv, q1, qd1, f1);
  random_state(&seed, m->nv, q2, qd2, f2);
  fd_kinematics(HASE.fm, a, q1, qd1);
  fd_accelerations(HASE.fm, a, f1, x);
  fd_kinematics(HASE.fm, b, q2, qd2);
  fd_accelerations(HASE.fm, b, f2, y);
  fd_accelerations(HASE.fm, a, f1, z);
  for (int i = 0; i < m->nv; i++) assert_true(x[i] == z[i]);
  fd_data_free(a);
  fd_data_free(b);
}

/* models outside the supported set are refused with a reason */
static void test_unsupported(void **st) {
  (void)st;
  assert_null(fd_model_why(HASE.m));
  assert_null(fd_model_why(GEN.m));
  assert_non_null(fd_model_why(NULL));
  const char *xml[] = {
      "<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body></worldbody></mujoco>",
      "<mujoco><worldbody><body><joint type='ball'/><geom size='0.1'/></body></worldbody></mujoco>",
      ("<mujoco><worldbody><body mocap='true'/><body><joint/><geom size='0.1'/></body>"
       "</worldbody></mujoco>"),
  };
  for (size_t i = 0; i < sizeof xml / sizeof *xml; i++) {
    mjModel *m = load_string(xml[i]);
    assert_non_null(m);
    assert_null(fd_model_make(m));
    const char *why = fd_model_why(m);
    assert_non_null(why);
    printf("  refused: %s\n", why);
    mj_deleteModel(m);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_kinematics_hase),     cmocka_unit_test(test_kinematics_general),
      cmocka_unit_test(test_accelerations_hase),  cmocka_unit_test(test_accelerations_general),
      cmocka_unit_test(test_point_force_hase),    cmocka_unit_test(test_point_force_general),
      cmocka_unit_test(test_velocities_hase),     cmocka_unit_test(test_velocities_general),
      cmocka_unit_test(test_energy_hase),         cmocka_unit_test(test_energy_general),
      cmocka_unit_test(test_far_from_origin),     cmocka_unit_test(test_large_angles),
      cmocka_unit_test(test_equation_of_motion),  cmocka_unit_test(test_gravity_disabled),
      cmocka_unit_test(test_independent_data),
      cmocka_unit_test(test_unsupported),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
