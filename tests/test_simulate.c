/* The whole derivative: external pushes enter as the paper's force on a segment, and a run
 * is deterministic. */
#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "body.h"
#include "controller.h"
#include "derivative.h"
#include "model.h"
#include "testutil.h"

NMS_TEST_MODEL_FIXTURE

/* Lifted 1 m (no contact), at rest: the total linear momentum changes at the rate
 * M_tot J_com qdd = F_push + M_tot g, whatever the muscles and passive moments do. */
static void test_push_momentum(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  nms_options opt;
  nms_options_default(&opt);
  opt.npush = 1;
  assert_int_equal(nms_push_parse(M, "t=0.5,dur=0.2,fx=30,fy=80,fz=-20,body=thorax", "test", &opt.push[0], &err), 0);
  nms_system sys = {M, d, &opt, NULL, 1};
  double x[2 * NMS_NQ] = {0}, dx[2 * NMS_NQ];
  memcpy(x, M->q_stand, sizeof(double) * NMS_NQ);
  x[M->coord[24].qpos] += 1.0;
  x[M->coord[10].qpos] = 0.3; /* hip flexed: passive moments are not zero */
  double jac[3 * NMS_NQ];
  const double F[3] = {30, 80, -20};
  for (int on = 0; on < 2; on++) {
    double t = on ? 0.6 : 0.2;
    nms_derivative(&sys, t, x, dx);
    memcpy(d->mj->qpos, x, sizeof(double) * NMS_NQ);
    mj_kinematics(M->mj, d->mj);
    mj_comPos(M->mj, d->mj);
    mj_jacSubtreeCom(M->mj, d->mj, jac, M->pelvis_body);
    for (int k = 0; k < 3; k++) {
      double a = 0;
      for (int i = 0; i < NMS_NQ; i++) a += jac[k * NMS_NQ + i] * dx[NMS_NQ + i];
      double expect = (on ? F[k] : 0.0) / M->mass_kg - (k == 2 ? NMS_GRAVITY : 0.0);
      assert_close(a, expect, 1e-9);
    }
  }
  nms_data_free(d);
}

/* a slope tilts gravity: lifted and at rest, the COM accelerates at g (-sin a, 0, -cos a) */
static void test_slope_gravity(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  nms_options opt;
  nms_options_default(&opt);
  opt.slope_deg = 3.0;
  nms_system sys = {M, d, &opt, NULL, 1};
  double x[2 * NMS_NQ] = {0}, dx[2 * NMS_NQ], jac[3 * NMS_NQ];
  memcpy(x, M->q_stand, sizeof(double) * NMS_NQ);
  x[M->coord[24].qpos] += 1.0;
  nms_derivative(&sys, 0, x, dx);
  memcpy(d->mj->qpos, x, sizeof(double) * NMS_NQ);
  mj_kinematics(M->mj, d->mj);
  mj_comPos(M->mj, d->mj);
  mj_jacSubtreeCom(M->mj, d->mj, jac, M->pelvis_body);
  const double a = 3.0 * M_PI / 180, expect[3] = {-NMS_GRAVITY * sin(a), 0, -NMS_GRAVITY * cos(a)};
  for (int k = 0; k < 3; k++) {
    double acc = 0;
    for (int i = 0; i < NMS_NQ; i++) acc += jac[k * NMS_NQ + i] * dx[NMS_NQ + i];
    assert_close(acc, expect[k], 1e-9);
  }
  nms_data_free(d);
}

static void test_deterministic(void **st) {
  nms_options opt;
  nms_options_default(&opt);
  opt.duration_s = 0.3;
  nms_result a, b;
  nms_error err;
  assert_int_equal(nms_simulate(M, NULL, &opt, NULL, &a, &err), 0);
  assert_int_equal(nms_simulate(M, NULL, &opt, NULL, &b, &err), 0);
  assert_true(a.distance_m == b.distance_m);
  assert_true(a.n_eval == b.n_eval);
}

/* the assisted walker of tests/data (full aid, transverse DOF held) for duration_s */
static nms_controller *walker_options(nms_options *opt, double duration_s) {
  nms_error err;
  nms_controller *c = nms_controller_load("tests/data/walker_frontal_assisted.par", &err);
  assert_non_null(c);
  nms_options_default(opt);
  opt->duration_s = duration_s;
  opt->assist = 1.0;
  opt->locked = NMS_LOCK_TRANSVERSE;
  return c;
}

/* The stride-to-stride change (nms_result.stride_change_rad) against a second route to the
 * same postures: runs that keep the state at the k-th right heel strike (capture_right_strike
 * = k, the search's initial-condition update), from which the RMS change of the 19 anatomical
 * angles between successive strikes is computed here, and averaged.  An assisted walker
 * (tests/data/walker_frontal_assisted.par, full aid, transverse DOF held). */
static void test_stride_change(void **st) {
  (void)st;
  nms_error err;
  nms_options opt;
  nms_controller *c = walker_options(&opt, 4.0);
  nms_result r;
  assert_int_equal(nms_simulate(M, c, &opt, NULL, &r, &err), 0);
  assert_false(r.fell);
  static nms_result rk[12];
  int K = 0;
  for (int k = 1; k <= 12; k++) {
    nms_options ok = opt;
    ok.capture_right_strike = k;
    assert_int_equal(nms_simulate(M, c, &ok, NULL, &rk[k - 1], &err), 0);
    if (!rk[k - 1].captured) break;
    K = k;
  }
  assert_true(K >= 3);
  double sum = 0.0;
  for (int k = 1; k < K; k++) {
    double e2 = 0.0;
    for (int i = 4; i <= 22; i++) {
      int j = M->coord[i - 1].qpos;
      double d = rk[k].captured_x[j] - rk[k - 1].captured_x[j];
      e2 += d * d;
    }
    sum += sqrt(e2 / 19.0);
  }
  printf("  %d right heel strikes in %.1f s: stride change %.4f deg (recomputed %.4f)\n", K,
         r.sim_time_s, r.stride_change_rad * 180 / M_PI, sum / (K - 1) * 180 / M_PI);
  assert_close(r.stride_change_rad, sum / (K - 1), 1e-12);
  assert_true(r.stride_change_rad > 0.0);
  /* fewer than two strikes: not known */
  opt.duration_s = 0.3;
  assert_int_equal(nms_simulate(M, c, &opt, NULL, &r, &err), 0);
  assert_true(isnan(r.stride_change_rad));
  nms_controller_free(c);
}

/* the oscillator pairs' activity against a second count from the states of every step,
 * recorded through the sample hook */
typedef struct {
  double h, t_end;
  double on[NMS_NPAIR][2];
  long switches[NMS_NPAIR];
  int lead[NMS_NPAIR], nrec;
} pair_rec;
static void pair_record(void *ctx, double t, const double *x, int n) {
  pair_rec *r = ctx;
  if (t > r->t_end - 0.5 * r->h) return; /* the last sample ends the run: not a step */
  const double *u = x + 2 * NMS_NQ - 1; /* u_1..u_32, as derivative.c lays them out */
  for (int j = 0; j < NMS_NPAIR; j++) {
    double ua = u[2 * j + 1], ub = u[2 * j + 2];
    if (ua > 0) r->on[j][0] += r->h;
    if (ub > 0) r->on[j][1] += r->h;
    int lead = ua > ub;
    if (r->nrec > 0 && lead != r->lead[j]) r->switches[j]++;
    r->lead[j] = lead;
  }
  r->nrec++;
}
static void test_oscillator_pairs(void **st) {
  (void)st;
  nms_error err;
  nms_options opt;
  nms_controller *c = walker_options(&opt, 3.0);
  opt.output_dt_s = opt.dt_s;
  static pair_rec rec;
  memset(&rec, 0, sizeof rec);
  rec.h = opt.dt_s;
  rec.t_end = opt.duration_s;
  opt.on_sample = pair_record;
  opt.on_sample_ctx = &rec;
  nms_result r;
  assert_int_equal(nms_simulate(M, c, &opt, NULL, &r, &err), 0);
  assert_false(r.fell);
  assert_int_equal(rec.nrec, (int)(opt.duration_s / opt.dt_s + 0.5));
  for (int j = 0; j < NMS_NPAIR; j++) {
    for (int k = 0; k < 2; k++) assert_close(r.pair_active[j][k], rec.on[j][k] / r.sim_time_s, 1e-12);
    assert_close(r.pair_switch_hz[j], rec.switches[j] / r.sim_time_s, 1e-12);
  }
  /* the hip flexion pair of a walker leads in turn, twice a cycle (0.6-1.5 s) or, with a
   * switch back and forth near a crossing, up to four times (with the session-8 trunk paths
   * this walker's pair switches 10 times in 3 s, 7 steps: 8 would be twice a cycle) */
  assert_true(r.pair_switch_hz[5] > 2 / 1.5 && r.pair_switch_hz[5] < 4 / 0.6);
  printf("  hip flexion pair: active %.2f / %.2f, %.2f switches/s\n", r.pair_active[5][0],
         r.pair_active[5][1], r.pair_switch_hz[5]);
  /* no neural system: all 0 */
  nms_options o0;
  nms_options_default(&o0);
  o0.duration_s = 0.1;
  assert_int_equal(nms_simulate(M, NULL, &o0, NULL, &r, &err), 0);
  for (int j = 0; j < NMS_NPAIR; j++)
    assert_true(r.pair_switch_hz[j] == 0 && r.pair_active[j][0] == 0 && r.pair_active[j][1] == 0);
  nms_controller_free(c);
}

/* a non-finite state ends the run as diverged, with the time, and no NaN reaches outputs */
static void test_divergence(void **st) {
  nms_options opt;
  nms_options_default(&opt);
  opt.duration_s = 1.0;
  opt.npush = 1;
  nms_error err;
  /* an absurd push sends the body to a runaway speed */
  assert_int_equal(nms_push_parse(M, "t=0.1,dur=0.05,fx=1e9", "test", &opt.push[0], &err), 0);
  nms_result r;
  assert_int_equal(nms_simulate(M, NULL, &opt, NULL, &r, &err), 0);
  assert_true(r.diverged && r.fell);
  assert_true(r.fall_time_s >= 0.1 && r.fall_time_s < 0.2);
  assert_non_null(strstr(r.fall_cause, "diverged"));
}

/* --so-per-step: the step's later evaluations keep the stimuli of its first (paper 2.4) */
static void test_so_per_step(void **st) {
  nms_error err;
  nms_controller *c = nms_controller_load("params/taga.par", &err);
  assert_non_null(c);
  nms_data *d = nms_data_make(M, &err);
  nms_options opt;
  nms_options_default(&opt);
  double x[2 * NMS_NQ + NMS_NNEURAL] = {0}, dx[2 * NMS_NQ + NMS_NNEURAL], x2[2 * NMS_NQ + NMS_NNEURAL];
  memcpy(x, M->q_stand, sizeof(double) * NMS_NQ);
  nms_controller_initial(c, x + 2 * NMS_NQ - 1, x + 2 * NMS_NQ - 1 + NMS_NOSC);
  memcpy(x2, x, sizeof x);
  x2[M->coord[10].qpos] += 0.05; /* another posture */
  for (int k = 0; k < 2 * NMS_NOSC; k++) x2[2 * NMS_NQ + k] += 0.5;
  for (int per_step = 0; per_step < 2; per_step++) {
    opt.so_per_step = per_step;
    nms_system sys = {M, d, &opt, c, 1};
    nms_derivative(&sys, 0, x, dx);
    double s1[NMS_MAX_MUSCLE];
    memcpy(s1, d->stim, sizeof s1);
    nms_derivative(&sys, 0, x2, dx); /* step_start is now 0 */
    int same = !memcmp(s1, d->stim, sizeof s1);
    assert_int_equal(same, per_step);
  }
  nms_data_free(d);
  nms_controller_free(c);
}

#if defined(__SANITIZE_ADDRESS__)
#define NMS_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NMS_UNDER_ASAN 1
#endif
#endif
#ifndef NMS_UNDER_ASAN
#define NMS_UNDER_ASAN 0
#endif

static long max_rss_kb(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss; /* kB on Linux */
}

static long dir_bytes(const char *dir) {
  DIR *dp = opendir(dir);
  long sum = 0;
  struct dirent *e;
  char path[600];
  struct stat sb;
  while (dp && (e = readdir(dp))) {
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    if (e->d_name[0] != '.' && stat(path, &sb) == 0) sum += (long)sb.st_size;
  }
  if (dp) closedir(dp);
  return sum;
}

/* A long run holds memory flat: the outputs are streamed to disk, not kept.  A 32 s run in
 * the search aid's harness (taga.par steps along in it without falling) writes about 13 MB
 * of .sto files; the process's peak resident size may grow by at most 2 MB over that of a 2 s
 * run with the same outputs (were the rows kept in memory, it would grow by about the size
 * of the files). */
static void test_memory_flat(void **st) {
  nms_error err;
  nms_controller *c = nms_controller_load("params/taga.par", &err);
  assert_non_null(c);
  nms_options opt;
  nms_options_default(&opt);
  opt.assist = 1.0;
  char dir[] = "/tmp/nms_test_memflat_XXXXXX";
  assert_non_null(mkdtemp(dir));
  nms_result r;
  opt.duration_s = 2.0;
  assert_int_equal(nms_simulate(M, c, &opt, dir, &r, &err), 0);
  long rss_short = max_rss_kb(), bytes_short = dir_bytes(dir);
  opt.duration_s = 32.0;
  assert_int_equal(nms_simulate(M, c, &opt, dir, &r, &err), 0);
  long rss_long = max_rss_kb(), bytes_long = dir_bytes(dir);
  printf("  2 s run: %ld kB outputs, peak RSS %ld kB; 32 s run (%d steps, fell %d): %ld kB "
         "outputs, peak RSS %ld kB\n", bytes_short / 1024, rss_short, r.steps, r.fell,
         bytes_long / 1024, rss_long);
  assert_false(r.fell);
  assert_true(bytes_long > 10L * 1024 * 1024);
#if NMS_UNDER_ASAN
  /* AddressSanitizer holds freed blocks in quarantine, so the peak grows without a leak: the
   * bound is checked in the normal build */
  (void)rss_long, (void)rss_short;
#else
  assert_true(rss_long - rss_short < 2048);
#endif
  char cmd[700];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  assert_int_equal(system(cmd), 0);
  nms_controller_free(c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_push_momentum),
      cmocka_unit_test(test_slope_gravity),
      cmocka_unit_test(test_deterministic),
      cmocka_unit_test(test_divergence),
      cmocka_unit_test(test_so_per_step),
      cmocka_unit_test(test_memory_flat),
      cmocka_unit_test(test_stride_change),
      cmocka_unit_test(test_oscillator_pairs),
  };
  return cmocka_run_group_tests_name("simulate", tests, setup, teardown);
}
