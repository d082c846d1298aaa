/* The search driver (search/optimize) and `nmsgait optimize`: results that do not depend on
 * the number of threads, resume after a stop or a SIGKILL at a random moment ending in the
 * same files as an uninterrupted run, the paper's initial-condition update, damaged
 * checkpoints refused with the file and the reason, one short real run of the command line,
 * and (when build/nmsgait-mpi exists) MPI equal to threads.  A cheap objective stands in for
 * the walking simulation except in the command-line runs. */
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "assist.h"
#include "io/params.h"
#include "nmsgait.h"
#include "search/objective.h"
#include "search/optimize.h"
#include "testutil.h"

#define STATE_LEN (2 * NMS_NQ + NMS_MAX_NEURAL)
#define NSEARCHED 20

static nms_model *model;
static char tmpdir[64];
static double target[NMS_NSEARCH];

/* The cheap objective: a sphere in the normalized searched coordinates around target[k] (the
 * default value shifted by 0.06 ((k mod 5) - 2)), "walking" within distance^2 < 0.05, a score that also depends on
 * the initial state (init_u_1), and a mid state that depends on the candidate. */
typedef struct {
  long spin;      /* busy work per evaluation */
  int record;     /* threads = 1 only: keep what every call saw */
  int ncall;
  double init_u1[4096], mid_u1[4096], score[4096];
  int has_init[4096], walked[4096];
} cheap_cfg;

static int cheap(const nms_model *m, const nms_params *p, const nms_walk_options *o,
                 nms_walk_eval *ev, nms_error *err, void *user) {
  (void)m, (void)o, (void)err;
  cheap_cfg *c = user;
  memset(ev, 0, sizeof *ev);
  double v[NMS_NSEARCH], d = 0;
  nms_params_to_vector(p, v);
  for (int k = 0; k < NMS_NSEARCH; k++) {
    if (!p->searched[k]) continue;
    double x = (v[k] - p->lo[k]) / (p->hi[k] - p->lo[k]);
    d += (x - target[k]) * (x - target[k]);
  }
  double init = p->has_init ? p->init_u[1] : 0.0;
  ev->walked = d < 0.05;
  ev->distance_m = 10 / (1 + d);
  ev->time_s = 5 / (1 + d);
  ev->steps = ev->walked ? 6 : 2;
  ev->specific_power = d;
  ev->tension_rate = 2 * d;
  ev->criterion = 1 / (0.01 + d);
  ev->score = (ev->walked ? NMS_WALK_SCORE + ev->criterion : ev->distance_m + 0.5 * ev->time_s) +
              1e-3 * init;
  ev->has_mid_state = 1;
  for (int j = 0; j < STATE_LEN; j++) ev->mid_state[j] = 0.1 * sin(13.0 * j + 7.0 * d);
  volatile double sink = 0;
  for (long i = 0; c && i < c->spin; i++) sink += sqrt((double)i);
  if (c && c->record && c->ncall < 4096) {
    int i = c->ncall++;
    c->init_u1[i] = init;
    c->has_init[i] = p->has_init;
    c->mid_u1[i] = ev->mid_state[2 * NMS_NQ];
    c->score[i] = ev->score;
    c->walked[i] = ev->walked;
  }
  return 0;
}

/* defaults with only NSEARCHED parameters searched (spread over the families) */
static void start_params(nms_params *p) {
  nms_params_default(p);
  for (int k = 0; k < NMS_NSEARCH; k++) p->searched[k] = (k % 6 == 0) && k / 6 < NSEARCHED;
}

static void options(nms_optimize_options *o, nms_algorithm a, int gens, int threads,
                    cheap_cfg *c) {
  nms_optimize_options_default(o);
  o->algorithm = a;
  o->generations = gens;
  o->seed = 9;
  o->threads = threads;
  o->progress = 0;
  o->sigma0 = 0.1;
  o->objective = cheap;
  o->objective_user = c;
  if (a == NMS_ALG_GA) o->population = 16;
}

static void dir(char *buf, size_t cap, const char *name) {
  snprintf(buf, cap, "%s/%s", tmpdir, name);
}

/* history.csv without its column wall_s (the last, or the one before the hold share) */
static char *history_sans_wall(const char *d) {
  char path[256];
  snprintf(path, sizeof path, "%s/history.csv", d);
  char *s = slurp(path, NULL), *out = malloc(strlen(s) + 1), *o = out;
  int col = -1;
  for (char *line = strtok(s, "\n"); line; line = strtok(NULL, "\n")) {
    /* the fields of the line, wall_s's left out (found by name in the header) */
    char *f[64];
    int nf = 0;
    for (char *p = line; nf < 64;) {
      f[nf++] = p;
      char *c = strchr(p, ',');
      if (!c) break;
      *c = '\0';
      p = c + 1;
    }
    if (col < 0)
      for (int k = 0; k < nf; k++)
        if (!strcmp(f[k], "wall_s")) col = k;
    assert_true(col >= 0);
    for (int k = 0, first = 1; k < nf; k++)
      if (k != col) o += sprintf(o, "%s%s", first ? "" : ",", f[k]), first = 0;
    o += sprintf(o, "\n");
  }
  free(s);
  return out;
}

static int count_lines(const char *s) {
  int n = 0;
  for (; *s; s++) n += *s == '\n';
  return n;
}

/* best.par bytes and history rows (but wall_s) of two run directories are equal */
static void same_result(const char *a, const char *b) {
  char pa[256], pb[256];
  snprintf(pa, sizeof pa, "%s/best.par", a);
  snprintf(pb, sizeof pb, "%s/best.par", b);
  size_t la, lb;
  char *x = slurp(pa, &la), *y = slurp(pb, &lb);
  if (la != lb || memcmp(x, y, la)) fail_msg("%s and %s differ", pa, pb);
  free(x), free(y);
  x = history_sans_wall(a);
  y = history_sans_wall(b);
  if (strcmp(x, y)) fail_msg("history of %s and %s differ:\n%s\n---\n%s", a, b, x, y);
  free(x), free(y);
}

static void run_ok(const nms_params *start, const nms_optimize_options *o, const char *d,
                   nms_optimize_result *res) {
  nms_error err = {0};
  if (nms_optimize(model, start, o, d, res, &err)) fail_msg("nms_optimize %s: %s", d, err.msg);
}

static void resume_ok(const char *d, int gens, const nms_optimize_options *ses,
                      nms_optimize_result *res) {
  nms_error err = {0};
  if (nms_optimize_resume(model, d, gens, ses, res, &err)) fail_msg("resume %s: %s", d, err.msg);
}

/* 1, 2 and 3 threads give the same files, for both algorithms */
static void test_threads(void **st) {
  nms_params start;
  start_params(&start);
  for (int a = 0; a < 2; a++) {
    char d1[128], d2[128], d3[128];
    snprintf(d1, sizeof d1, "%s/thr%d_1", tmpdir, a);
    snprintf(d2, sizeof d2, "%s/thr%d_2", tmpdir, a);
    snprintf(d3, sizeof d3, "%s/thr%d_3", tmpdir, a);
    nms_optimize_options o;
    nms_optimize_result r1, r2, r3;
    options(&o, (nms_algorithm)a, 25, 1, NULL);
    run_ok(&start, &o, d1, &r1);
    o.threads = 2;
    run_ok(&start, &o, d2, &r2);
    o.threads = 3;
    run_ok(&start, &o, d3, &r3);
    same_result(d1, d2);
    same_result(d1, d3);
    assert_int_equal(r1.generations, 25);
    assert_int_equal(r1.dimension, NSEARCHED);
    assert_int_equal(r1.population, a ? 16 : 4 + (int)floor(3 * log(NSEARCHED)));
    assert_int_equal(r1.evaluations, 25L * r1.population);
    /* the optimum region ("walking", distance^2 < 0.05 from about 0.14 at the start) is found */
    assert_true(r1.best.walked);
    assert_true(r1.best_score > NMS_WALK_SCORE);
    /* fixed parameters keep their values in best.par; searched ones lie in their bounds */
    char path[256];
    snprintf(path, sizeof path, "%s/best.par", d1);
    nms_params best, def;
    nms_error err = {0};
    if (nms_params_read(path, &best, &err)) fail_msg("%s", err.msg);
    nms_params_default(&def);
    double vb[NMS_NSEARCH], vd[NMS_NSEARCH];
    nms_params_to_vector(&best, vb);
    nms_params_to_vector(&def, vd);
    int moved = 0;
    for (int k = 0; k < NMS_NSEARCH; k++) {
      if (!start.searched[k]) assert_true(vb[k] == vd[k]);
      else moved += vb[k] != vd[k];
      assert_true(vb[k] >= best.lo[k] && vb[k] <= best.hi[k]);
    }
    /* CMA-ES moves every coordinate; the GA's children may inherit genes of x0 unchanged */
    if (a == NMS_ALG_CMAES) assert_int_equal(moved, NSEARCHED);
    else assert_true(moved >= NSEARCHED / 2);
    assert_true(best.has_init); /* candidates walked: the initial-condition update ran */
  }
}

/* a run stopped after 7 generations and resumed equals one that ran through; a finished run
 * extended by --generations equals one that had the larger target from the start */
static void test_stop_resume(void **st) {
  nms_params start;
  start_params(&start);
  for (int a = 0; a < 2; a++) {
    char du[128], dr[128], de[128];
    snprintf(du, sizeof du, "%s/sr%d_u", tmpdir, a);
    snprintf(dr, sizeof dr, "%s/sr%d_r", tmpdir, a);
    snprintf(de, sizeof de, "%s/sr%d_e", tmpdir, a);
    nms_optimize_options o;
    nms_optimize_result r;
    options(&o, (nms_algorithm)a, 20, 2, NULL);
    run_ok(&start, &o, du, &r);
    o.stop_after = 7;
    run_ok(&start, &o, dr, &r);
    assert_int_equal(r.generations, 7);
    nms_optimize_options ses = o;
    ses.stop_after = 0;
    ses.threads = 1; /* another thread count on resume */
    resume_ok(dr, 0, &ses, &r);
    assert_int_equal(r.resumed_from, 7);
    assert_int_equal(r.generations, 20);
    same_result(du, dr);
    /* extension: 12 generations, then resume to 20 */
    o.stop_after = 0;
    o.generations = 12;
    run_ok(&start, &o, de, &r);
    resume_ok(de, 20, &ses, &r);
    same_result(du, de);
    /* resuming a finished run changes nothing */
    resume_ok(de, 0, &ses, &r);
    assert_int_equal(r.generations, 20);
    same_result(du, de);
    nms_optimize_options peek;
    int done = 0;
    nms_error err = {0};
    assert_int_equal(nms_optimize_peek(de, &peek, &done, &err), 0);
    assert_int_equal(done, 20);
    assert_int_equal(peek.generations, 20);
    assert_int_equal((int)peek.algorithm, a);
    assert_true(peek.seed == 9);
    assert_true(peek.objective == NULL);
    /* a target below the generations done is refused */
    assert_int_equal(nms_optimize_resume(model, de, 5, &ses, &r, &err), -1);
    assert_int_equal(err.code, NMS_ERR_INPUT);
  }
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* A child runs the driver and is killed with SIGKILL at a random moment, four times; then
 * the run is resumed to its end.  The files equal those of an uninterrupted run. */
static void test_kill_resume(void **st) {
  nms_params start;
  start_params(&start);
  cheap_cfg cfg = {.spin = 200000};
  for (int a = 0; a < 2; a++) {
    char du[128], dk[128], ck[160];
    snprintf(du, sizeof du, "%s/kill%d_u", tmpdir, a);
    snprintf(dk, sizeof dk, "%s/kill%d_k", tmpdir, a);
    snprintf(ck, sizeof ck, "%s/checkpoint", dk);
    nms_optimize_options o;
    nms_optimize_result r;
    options(&o, (nms_algorithm)a, 60, 2, &cfg);
    double t0 = now();
    run_ok(&start, &o, du, &r);
    double T = now() - t0;
    uint64_t seed = (uint64_t)time(NULL) ^ ((uint64_t)getpid() << 20);
    int killed = 0;
    char log[512] = "";
    for (int round = 0; round < 4; round++) {
      double delay = test_rand(&seed, 0.05, 0.4) * T;
      pid_t pid = fork();
      assert_true(pid >= 0);
      if (pid == 0) {
        nms_error err = {0};
        struct stat sb;
        int rc = stat(ck, &sb) == 0 ? nms_optimize_resume(model, dk, 0, &o, NULL, &err)
                                    : nms_optimize(model, &start, &o, dk, NULL, &err);
        _exit(rc ? 3 : 0);
      }
      struct timespec ts = {(time_t)delay, (long)((delay - (time_t)delay) * 1e9)};
      nanosleep(&ts, NULL);
      kill(pid, SIGKILL);
      int status;
      waitpid(pid, &status, 0);
      int done = -1;
      nms_optimize_options peek;
      nms_error err = {0};
      struct stat sb;
      if (stat(ck, &sb) == 0 && nms_optimize_peek(dk, &peek, &done, &err))
        fail_msg("after a kill: %s", err.msg);
      if (WIFEXITED(status)) assert_int_equal(WEXITSTATUS(status), 0);
      killed += WIFSIGNALED(status);
      size_t l = strlen(log);
      snprintf(log + l, sizeof log - l, " %.3fs:%s@%d", delay,
               WIFSIGNALED(status) ? "killed" : "done", done);
    }
    printf("%s: uninterrupted %.2f s; kills (delay:outcome@generations in checkpoint):%s\n",
           a ? "ga" : "cmaes", T, log);
    assert_true(killed >= 1);
    struct stat sb;
    if (stat(ck, &sb) == 0) resume_ok(dk, 0, &o, &r);
    else run_ok(&start, &o, dk, &r);
    assert_int_equal(r.generations, 60);
    same_result(du, dk);
  }
}

/* a CMA-ES run of gens generations on one thread in tmpdir/name, every call recorded in cfg
 * (the initial-condition update on or off) */
static void run_recorded(const char *name, int gens, int ic_update_off, cheap_cfg *cfg,
                         nms_params *start, nms_optimize_options *o, char *d, size_t cap,
                         nms_optimize_result *r) {
  start_params(start);
  memset(cfg, 0, sizeof *cfg);
  cfg->record = 1;
  dir(d, cap, name);
  options(o, NMS_ALG_CMAES, gens, 1, cfg);
  o->walk.ic_update_off = ic_update_off;
  run_ok(start, o, d, r);
}

/* The initial state of every candidate of generation g >= 1 is the mid state of the best
 * candidate of the generation before when it walked, else the one before (threads = 1, so
 * the calls come in candidate order). */
static void test_initial_condition_update(void **st) {
  nms_params start;
  static cheap_cfg cfg;
  char d[128];
  nms_optimize_options o;
  nms_optimize_result r;
  run_recorded("icu", 30, 0, &cfg, &start, &o, d, sizeof d, &r);
  int L = r.population;
  assert_int_equal(cfg.ncall, 30 * L);
  int has = 0, updates = 0, walked_gens = 0;
  double init = 0;
  for (int g = 0; g < 30; g++) {
    int best = g * L;
    for (int k = 0; k < L; k++) {
      int i = g * L + k;
      assert_int_equal(cfg.has_init[i], has);
      if (has) assert_true(cfg.init_u1[i] == init);
      if (cfg.score[i] > cfg.score[best]) best = i;
    }
    if (cfg.walked[best]) {
      walked_gens++;
      updates += !has || init != cfg.mid_u1[best];
      has = 1;
      init = cfg.mid_u1[best];
    }
  }
  assert_true(walked_gens >= 10);
  assert_true(updates >= 5);
  /* best.par carries the initial state its candidate was evaluated from */
  char path[256];
  snprintf(path, sizeof path, "%s/best.par", d);
  nms_params best;
  nms_error err = {0};
  if (nms_params_read(path, &best, &err)) fail_msg("%s", err.msg);
  assert_true(best.has_init);
  int found = 0;
  for (int i = 0; i < cfg.ncall; i++) found |= cfg.has_init[i] && cfg.init_u1[i] == best.init_u[1];
  assert_true(found);
}

/* The update off (nms_walk_options.ic_update_off): every generation starts from the start's
 * own initial state (here none: has_init 0 in every call) though candidates walked, where the
 * update above moves it; the checkpoint keeps the switch, a resume goes on without the update,
 * the session-18 layout (the corpus's valid_v6_twin_rank_2gen) reads it as on, and a
 * switch that is neither 0 nor 1 is refused, as is the switch off with several starts and
 * no initial state. */
static void test_initial_condition_fixed(void **st) {
  (void)st;
  nms_params start;
  static cheap_cfg cfg;
  char d[128];
  nms_optimize_options o;
  nms_optimize_result r;
  run_recorded("icfix", 20, 1, &cfg, &start, &o, d, sizeof d, &r);
  nms_optimize_options ses = o;
  ses.walk.ic_update_off = 0; /* (the run's own, stored, is what a resume goes on with) */
  resume_ok(d, 30, &ses, &r);
  assert_int_equal(r.resumed_from, 20);
  int L = r.population, walked = 0;
  assert_int_equal(cfg.ncall, 30 * L);
  for (int i = 0; i < cfg.ncall; i++) {
    assert_int_equal(cfg.has_init[i], 0);
    walked += cfg.walked[i];
  }
  assert_true(walked >= 10 * L / 2); /* (the update would have run: see above) */
  char path[256];
  snprintf(path, sizeof path, "%s/best.par", d);
  nms_params best;
  nms_error err = {0};
  if (nms_params_read(path, &best, &err)) fail_msg("%s", err.msg);
  assert_false(best.has_init);
  nms_optimize_options peek;
  int done = 0;
  if (nms_optimize_peek(d, &peek, &done, &err)) fail_msg("peek: %s", err.msg);
  assert_int_equal(done, 30);
  assert_int_equal(peek.walk.ic_update_off, 1);
  char d18[128], cmd[512];
  dir(d18, sizeof d18, "ck_s18");
  snprintf(cmd, sizeof cmd, "mkdir -p %s && cp tests/fuzz/corpus/checkpoint/"
           "valid_v6_twin_rank_2gen %s/checkpoint", d18, d18);
  assert_int_equal(system(cmd), 0);
  if (nms_optimize_peek(d18, &peek, &done, &err)) fail_msg("peek: %s", err.msg);
  assert_int_equal(done, 2);
  assert_close(peek.walk.twin_rate_ref_per_s, 0.5, 0);
  assert_int_equal(peek.walk.ic_update_off, 0);
  /* and the corpus's checkpoint of this layout (nmsgait optimize --ic-update off, 2
   * generations) reads it as off */
  snprintf(cmd, sizeof cmd, "cp tests/fuzz/corpus/checkpoint/valid_v6_ic_update_off_2gen "
           "%s/checkpoint", d18);
  assert_int_equal(system(cmd), 0);
  if (nms_optimize_peek(d18, &peek, &done, &err)) fail_msg("peek: %s", err.msg);
  assert_int_equal(done, 2);
  assert_int_equal(peek.walk.ic_update_off, 1);
  o.walk.ic_update_off = 2;
  char d2[128];
  dir(d2, sizeof d2, "icfix2");
  assert_int_equal(nms_optimize(model, &start, &o, d2, &r, &err), -1);
  assert_int_equal(err.code, NMS_ERR_INPUT);
  assert_non_null(strstr(err.msg, "initial-condition update"));
  /* kept at a start without speeds, three starts would be one */
  o.walk.ic_update_off = 1;
  o.walk.starts = 3;
  assert_int_equal(nms_optimize(model, &start, &o, d2, &r, &err), -1);
  assert_int_equal(err.code, NMS_ERR_INPUT);
  assert_non_null(strstr(err.msg, "--ic-update off with 3 starts"));
}

static void expect_bad_checkpoint(const char *d, const char *must) {
  nms_error err = {0};
  nms_optimize_result r;
  int rc = nms_optimize_resume(model, d, 0, NULL, &r, &err);
  if (rc != -1 || err.code != NMS_ERR_INPUT) fail_msg("resume %s: rc %d code %d (%s)", d, rc, err.code, err.msg);
  if (!strstr(err.msg, "checkpoint") || !strstr(err.msg, must))
    fail_msg("message '%s' does not name the file and '%s'", err.msg, must);
}

static void write_bytes(const char *path, const char *p, size_t n) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(p, 1, n, f), n);
  fclose(f);
}

static void test_bad_checkpoint(void **st) {
  nms_params start;
  start_params(&start);
  char d[128], ck[160];
  dir(d, sizeof d, "bad");
  snprintf(ck, sizeof ck, "%s/checkpoint", d);
  nms_optimize_options o;
  nms_optimize_result r;
  options(&o, NMS_ALG_CMAES, 3, 1, NULL);
  run_ok(&start, &o, d, &r);
  size_t n;
  char *good = slurp(ck, &n), *bad = malloc(n);
  memcpy(bad, good, n);
  bad[n / 2] ^= 0x10;
  write_bytes(ck, bad, n);
  expect_bad_checkpoint(d, "checksum");
  write_bytes(ck, good, n - 9);
  expect_bad_checkpoint(d, "truncated");
  memcpy(bad, good, n);
  bad[0] = 'X';
  write_bytes(ck, bad, n);
  expect_bad_checkpoint(d, "magic");
  memcpy(bad, good, n);
  bad[8] = 7;
  write_bytes(ck, bad, n);
  expect_bad_checkpoint(d, "version");
  write_bytes(ck, good, 5);
  expect_bad_checkpoint(d, "magic");
  unlink(ck);
  expect_bad_checkpoint(d, "cannot open");
  write_bytes(ck, good, n);
  /* a directory that another run holds is refused */
  char lk[160];
  snprintf(lk, sizeof lk, "%s/lock", d);
  pid_t pid = fork();
  if (pid == 0) {
    int fd = open(lk, O_RDWR);
    flock(fd, LOCK_EX);
    sleep(30);
    _exit(0);
  }
  int locked = 0;
  for (int i = 0; i < 200 && !locked; i++) { /* until the child holds it */
    int fd = open(lk, O_RDWR);
    locked = flock(fd, LOCK_EX | LOCK_NB) != 0;
    close(fd);
    if (!locked) usleep(10000);
  }
  assert_true(locked);
  nms_error err = {0};
  assert_int_equal(nms_optimize_resume(model, d, 4, &o, &r, &err), -1);
  assert_non_null(strstr(err.msg, "another nmsgait optimize is running"));
  kill(pid, SIGKILL);
  waitpid(pid, NULL, 0);
  resume_ok(d, 4, &o, &r);
  assert_int_equal(r.generations, 4);
  free(good);
  free(bad);
}

/* Command line --------------------------------------------------------------------------- */

static const char *bin(void) {
  const char *b = getenv("NMSGAIT_BIN");
  return b ? b : "build/nmsgait";
}

static int sh(const char *cmd, char *errbuf, size_t cap) {
  char full[4096], errfile[128];
  snprintf(errfile, sizeof errfile, "%s/stderr.txt", tmpdir);
  snprintf(full, sizeof full, "%s >/dev/null 2>%s", cmd, errfile);
  int st = system(full);
  FILE *f = fopen(errfile, "r");
  size_t k = f ? fread(errbuf, 1, cap - 1, f) : 0;
  errbuf[k] = '\0';
  if (f) fclose(f);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void expect_exit2(const char *args, const char *must) {
  char cmd[2048], err[4096];
  snprintf(cmd, sizeof cmd, "%s optimize %s", bin(), args);
  int rc = sh(cmd, err, sizeof err);
  if (rc != 2) fail_msg("'%s': exit %d, expected 2; stderr: %s", args, rc, err);
  if (!strstr(err, must)) fail_msg("'%s': stderr does not name '%s': %s", args, must, err);
}

/* 2 generations of 4 real walking evaluations (--max-time 0.5) */
static void test_cli_run(void **st) {
  char d[128], cmd[1024], err[4096], path[256];
  dir(d, sizeof d, "cli");
  double t0 = now();
  snprintf(cmd, sizeof cmd, "%s optimize --generations 2 --population 4 --max-time 0.5 --threads 2 "
           "--ic-update off --out %s",
           bin(), d);
  int rc = sh(cmd, err, sizeof err);
  if (rc) fail_msg("exit %d: %s", rc, err);
  double wall = now() - t0;
  /* (speed is nmsgait bench's to measure, not a test's) */
  printf("nmsgait optimize, 2 generations x 4 evaluations: %.2f s\n", wall);
  snprintf(path, sizeof path, "%s/best.par", d);
  nms_params p;
  nms_error e = {0};
  if (nms_params_read(path, &p, &e)) fail_msg("%s", e.msg);
  char *h = history_sans_wall(d);
  assert_int_equal(count_lines(h), 3);
  assert_non_null(strstr(h, "generation,evaluations,best_score,mean_score,gen_best_score,walked_count,"
                            "best_distance_m,best_time_s,best_S,best_D,best_C,sigma"));
  assert_non_null(strstr(h, "\n2,8,"));
  free(h);
  nms_optimize_options o;
  int done = 0;
  if (nms_optimize_peek(d, &o, &done, &e)) fail_msg("%s", e.msg);
  assert_int_equal(done, 2);
  assert_int_equal(o.population, 4);
  assert_int_equal(o.walk.steps, 6);
  assert_close(o.walk.max_time_s, 0.5, 0);
  assert_int_equal(o.walk.ic_update_off, 1);
  assert_non_null(strstr(o.model_path, "hase2002.xml"));
  /* resume to 3 generations */
  snprintf(cmd, sizeof cmd, "%s optimize --resume %s --generations 3", bin(), d);
  rc = sh(cmd, err, sizeof err);
  if (rc) fail_msg("resume: exit %d: %s", rc, err);
  h = history_sans_wall(d);
  assert_int_equal(count_lines(h), 4);
  free(h);

  /* bad input: exit 2 naming the option or the file */
  char args[512];
  expect_exit2("--algorithm simplex --out x", "--algorithm");
  expect_exit2("--population 1 --out x", "--population");
  expect_exit2("--population many --out x", "--population");
  expect_exit2("--generations 0 --out x", "--generations");
  expect_exit2("--threads -1 --out x", "--threads");
  expect_exit2("--seed -3 --out x", "--seed");
  expect_exit2("--steps 0 --out x", "--steps");
  expect_exit2("--max-time 0 --out x", "--max-time");
  expect_exit2("--sigma abc --out x", "--sigma");
  expect_exit2("--frobnicate 1 --out x", "--frobnicate");
  expect_exit2("--hold-descent yes --out x", "--hold-descent");
  expect_exit2("--hold-descent 0 --out x", "--hold-descent");
  expect_exit2("--hold-descent 1.5 --out x", "--hold-descent");
  expect_exit2("--hold-descent 0.01 --assist 1 --out x", "--hold-descent"); /* no hold */
  expect_exit2("--hold-descent 0.01 --assist-pitch-moment 10 --out x", "--assist"); /* no aid */
  expect_exit2("--hold-descent 0.01 --assist 1 --assist-pitch-moment 10 --starts 3 "
               "--start-pitch-spread 2 --out x", "--start-pitch-spread");
  expect_exit2("--descent-of thorax --assist 1 --out x", "--descent-of"); /* no descent */
  expect_exit2("--hold-descent 0.01 --assist 1 --descent-of thorax,frob --out x", "frob");
  expect_exit2("--hold-descent 0.01 --assist 1 --descent-of thorax=0.5 --out x", "thorax=0.5");
  expect_exit2("--hold-descent 0.01 --assist 1 --descent-of hold --out x", "--hold-descent");
  /* (a part the stage does not have: the library's check, named) */
  expect_exit2("--hold-descent 0.01 --assist 1 --assist-off thorax --descent-of thorax --out x",
               "part thorax");
  expect_exit2("--twin-starts every --twin 5 --out x", "--twin-starts");
  expect_exit2("--twin-eps 0 --twin 5 --out x", "--twin-eps");
  expect_exit2("--twin-threshold 100 --twin 5 --out x", "--twin-threshold");
  expect_exit2("--twin-eps 1e-3 --out x", "--twin-eps"); /* no twin */
  expect_exit2("--twin-starts all --starts 3 --out x", "--twin-starts"); /* no twin */
  expect_exit2("--twin-starts all --twin 5 --out x", "--twin-starts");   /* one start */
  expect_exit2("--twin-threshold 0.5 --out x", "--twin-threshold");     /* no twin */
  expect_exit2("--twin-rank 0.5 --out x", "--twin-rank");               /* no twin */
  expect_exit2("--twin-rank 0 --twin 5 --out x", "--twin-rank");
  expect_exit2("--twin-rank 101 --twin 5 --out x", "--twin-rank");
  expect_exit2("--descent-walkers 0.5 --out x", "--descent-walkers"); /* no descent */
  expect_exit2("--ic-update maybe --out x", "--ic-update");
  expect_exit2("--hold-descent 0.1 --assist 1 --assist-pitch-moment 5 --descent-walkers 2 "
               "--out x", "--descent-walkers");
  expect_exit2("--generations 2", "--out");
  expect_exit2("--out", "--out");
  snprintf(args, sizeof args, "--params %s/missing.par --out %s/m", tmpdir, tmpdir);
  expect_exit2(args, "missing.par");
  snprintf(args, sizeof args, "--out %s", d);
  expect_exit2(args, "--resume");
  snprintf(args, sizeof args, "--resume %s --seed 4", d);
  expect_exit2(args, "--seed");
  snprintf(args, sizeof args, "--resume %s --generations 2", d);
  expect_exit2(args, "--generations");
  snprintf(args, sizeof args, "--resume %s/nothing", tmpdir);
  expect_exit2(args, "nothing/checkpoint");
  /* a damaged checkpoint: exit 2 naming the file and what is wrong */
  snprintf(path, sizeof path, "%s/checkpoint", d);
  size_t n;
  char *ck = slurp(path, &n);
  ck[n - 100] ^= 1;
  write_bytes(path, ck, n);
  free(ck);
  snprintf(args, sizeof args, "--resume %s", d);
  expect_exit2(args, "checkpoint: checksum mismatch");
}


/* The hold's descent: the cheap objective, but a candidate "walks" only on a share of at
 * least hold_min (0.4) of the hold, and the walks score by the share taken away as
 * nms_walk_evaluate's do (1000 + 0.9 (1 - s) + 0.1 rank); the falls do not see it.  With
 * hold_rank_top, the rank is 1 on the whole hold and 0 on any less. */
typedef struct {
  int ncall;
  double share[8192];
} hold_cfg;
static double hold_min = 0.4;
static int hold_rank_top = 0;
/* with hold_few_share > 0: below that share only about a quarter of the walks walk (those
 * whose distance, a function of the candidate, has a millionth's digit count divisible by 4) */
static double hold_few_share = 0.0;

static int cheap_hold(const nms_model *m, const nms_params *p, const nms_walk_options *o,
                      nms_walk_eval *ev, nms_error *err, void *user) {
  if (cheap(m, p, o, ev, err, NULL)) return -1;
  hold_cfg *c = user;
  if (c && c->ncall < 8192) c->share[c->ncall++] = o->hold_share;
  ev->walked &= o->hold_share >= hold_min;
  if (hold_few_share > 0 && o->hold_share < hold_few_share)
    ev->walked &= (long)(ev->distance_m * 1e6) % 4 == 0;
  double rank = hold_rank_top ? (o->hold_share == 1.0) : ev->criterion / 100.0;
  if (ev->walked) ev->score = NMS_WALK_SCORE + 0.9 * (1.0 - o->hold_share) + 0.1 * rank;
  else if (ev->score > NMS_WALK_SCORE)
    ev->score = ev->distance_m + 0.5 * ev->time_s;
  ev->hold_share = o->hold_share;
  return 0;
}

static double file_share(const char *d, double moment_Nm, double damping_want) {
  char path[256];
  snprintf(path, sizeof path, "%s/best.hold", d);
  char *s = slurp(path, NULL);
  double share = NAN, moment = NAN, damping = NAN;
  assert_int_equal(sscanf(s, "share %lf\nmoment_Nm %lf\ndamping_Nm_s_per_rad %lf", &share,
                          &moment, &damping), 3);
  assert_close(moment, moment_Nm * share, 1e-9);
  assert_close(damping, damping_want * share, 1e-9);
  free(s);
  return share;
}

/* a history row's walked_count (column 6) and hold_share (the last column) */
static void row_walked_share(const char *line, int *walked, double *share) {
  const char *f = line;
  for (int k = 0; k < 5; k++) f = strchr(f, ',') + 1;
  *walked = atoi(f);
  const char *last = strchr(line, '\n');
  while (last[-1] != ',') last--;
  *share = atof(last);
}

/* a run the library refuses (NMS_ERR_INPUT), its message naming what */
static void expect_refused(const nms_params *start, const nms_optimize_options *o,
                           const char *d, const char *what) {
  nms_optimize_result r;
  nms_error err = {0};
  assert_int_equal(nms_optimize(model, start, o, d, &r, &err), -1);
  assert_int_equal(err.code, NMS_ERR_INPUT);
  if (!strstr(err.msg, what)) fail_msg("refused, but the message does not name '%s': %s", what, err.msg);
}

/* one generation of the descent's rule, by hand: down by D after one in which at least need
 * walked, up by D / 2 after NMS_HOLD_WAIT_GENS in a row with fewer (rise_on_none: without
 * any walker, the one-walker rule of sessions 15-17); counts the steps into downs, ups */
static void descent_step(double *share, int *wait, int walked, int need, int rise_on_none,
                         double D, int *downs, int *ups) {
  *wait = (rise_on_none ? walked > 0 : walked >= need) ? 0 : *wait + 1;
  if (walked >= need) {
    *share = fmax(0.0, *share - D), *wait = 0;
    if (downs) (*downs)++;
  } else if (*wait >= NMS_HOLD_WAIT_GENS) {
    *share = fmin(1.0, *share + D / 2), *wait = 0;
    if (ups) (*ups)++;
  }
}

/* The descent, recomputed from the history's rows (walked_count, hold_share) by its rule: the
 * first generation runs on 1; after a generation that walked the share goes down by D (not
 * below 0), after NMS_HOLD_WAIT_GENS generations in a row on one share without a walk up by
 * D / 2 (not above 1).  Every candidate of a generation saw that generation's share.  The
 * search takes the hold down to the least share on which candidates walk, and best.hold and
 * the result give it; 1 and 2 threads, and a stop and resume, give the same files; a descent
 * without a hold to take away is refused. */
static void test_hold_descent(void **st) {
  (void)st;
  nms_params start;
  start_params(&start);
  nms_optimize_options o;
  static hold_cfg c;
  memset(&c, 0, sizeof c);
  const double D = 0.0625;
  const int G = 80;
  options(&o, NMS_ALG_CMAES, G, 1, NULL);
  o.objective = cheap_hold;
  o.objective_user = &c;
  o.walk.sim.assist = 1.0;
  o.walk.sim.assist_pitch_moment_Nm = 50.0;
  o.walk.sim.assist_pitch_damping = 10.0;
  o.walk.hold_descent = D;
  o.walk.hold_share = 0.3; /* (ignored: the descent starts from the whole hold) */
  char d1[128], d2[128], dr[128];
  dir(d1, sizeof d1, "hold_1");
  dir(d2, sizeof d2, "hold_2");
  dir(dr, sizeof dr, "hold_r");
  nms_optimize_result r1, r2, rr;
  run_ok(&start, &o, d1, &r1);
  assert_int_equal(r1.dimension, NSEARCHED);
  int lambda = r1.population;
  assert_int_equal(c.ncall, G * lambda);
  char path[256];
  snprintf(path, sizeof path, "%s/history.csv", d1);
  char *h = slurp(path, NULL);
  assert_non_null(strstr(h, ",sigma,wall_s,hold_share\n"));
  /* the rows: walked_count (column 6) and hold_share (the last) */
  double share = 1.0, least_walked = 2.0;
  int g = 0, wait = 0, ups = 0, downs = 0;
  for (char *line = strchr(h, '\n') + 1; *line; line = strchr(line, '\n') + 1, g++) {
    int walked;
    double row_share;
    row_walked_share(line, &walked, &row_share);
    assert_close(row_share, share, 1e-12);
    for (int i = 0; i < lambda; i++) assert_close(c.share[g * lambda + i], share, 0.0);
    if (walked) least_walked = fmin(least_walked, share);
    descent_step(&share, &wait, walked, 1, 1, D, &downs, &ups);
  }
  free(h);
  assert_int_equal(g, G);
  assert_close(r1.hold_share, share, 1e-12);
  double best = file_share(d1, 50.0, 10.0);
  printf("hold descent %.4f: %d steps down, %d up; the least share walked on %.4f, best.par's "
         "%.4f (walks from 0.4)\n", D, downs, ups, least_walked, best);
  assert_true(downs >= 9 && ups >= 1);
  assert_true(r1.best.walked);
  assert_close(r1.best.hold_share, best, 0.0);
  assert_close(best, least_walked, 0.0);
  assert_true(best >= 0.4 && best < 0.4 + D);
  o.threads = 2;
  o.objective_user = NULL;
  run_ok(&start, &o, d2, &r2);
  same_result(d1, d2);
  assert_close(file_share(d2, 50.0, 10.0), best, 0.0);
  o.stop_after = 23;
  run_ok(&start, &o, dr, &rr);
  nms_optimize_options ses = o;
  ses.stop_after = 0;
  resume_ok(dr, 0, &ses, &rr);
  assert_int_equal(rr.generations, G);
  same_result(d1, dr);
  assert_close(file_share(dr, 50.0, 10.0), best, 0.0);
  assert_close(rr.best.hold_share, best, 0.0);
  assert_close(rr.hold_share, r1.hold_share, 0.0);
  /* a step of 0.1 (not exact in binary) reaches none of the hold, 0 exactly, where every
   * candidate walks; and a walk on less of the hold is kept as the best though it scores
   * less (rank 1 on the whole hold, 0 below: 1000.1 against 1000.09) */
  nms_error err = {0};
  o.stop_after = 0;
  hold_min = 0.0;
  hold_rank_top = 1;
  o.walk.hold_descent = 0.1;
  o.walk.sim.assist_pitch_moment_Nm = 50.0;
  o.walk.sim.assist_pitch_damping = 10.0;
  o.generations = 60;
  o.objective_user = NULL;
  dir(d2, sizeof d2, "hold_tenth");
  run_ok(&start, &o, d2, &r2);
  hold_min = 0.4;
  hold_rank_top = 0;
  printf("descent 0.1: the best on %.17g of the hold, the next generation on %.17g\n",
         r2.best.hold_share, r2.hold_share);
  assert_true(r2.best.walked);
  assert_true(r2.hold_share == 0.0 && r2.best.hold_share == 0.0);
  assert_true(file_share(d2, 50.0, 10.0) == 0.0);
  /* the first walk on 0.9 (1000.09) replaced the one on the whole hold (1000.1): the
   * history's best score falls once */
  snprintf(path, sizeof path, "%s/history.csv", d2);
  h = slurp(path, NULL);
  int falls = 0, zero = 0;
  double prev = -INFINITY;
  for (char *line = strchr(h, '\n') + 1; *line; line = strchr(line, '\n') + 1) {
    double b = atof(strchr(strchr(line, ',') + 1, ',') + 1);
    char *nl = strchr(line, '\n'), *last = nl;
    while (last[-1] != ',') last--;
    double row_share = atof(last);
    assert_false(row_share > 0 && row_share < 1e-9); /* (no residue: 1 - 10 x 0.1 is 1.4e-16) */
    zero += row_share == 0.0;
    if (b < prev) {
      falls++;
      assert_close(prev, NMS_WALK_SCORE + 0.1, 1e-9);
      assert_close(b, NMS_WALK_SCORE + 0.9 * 0.1, 1e-9);
    }
    prev = b;
  }
  free(h);
  assert_int_equal(falls, 1);
  assert_true(zero > 0);
  /* refused: no hold, or a descent that is no share, or one with the starts' spread */
  o.walk.hold_descent = D;
  o.walk.start_pitch_spread_Nm = 5.0;
  o.walk.starts = 3;
  dir(d2, sizeof d2, "hold_spread");
  assert_int_equal(nms_optimize(model, &start, &o, d2, &r2, &err), -1);
  assert_int_equal(err.code, NMS_ERR_INPUT);
  assert_non_null(strstr(err.msg, "spread"));
  o.walk.start_pitch_spread_Nm = 0.0;
  o.walk.starts = 1;
  dir(d2, sizeof d2, "hold_bad");
  o.walk.hold_descent = 1.5;
  assert_int_equal(nms_optimize(model, &start, &o, d2, &r2, &err), -1);
  assert_int_equal(err.code, NMS_ERR_INPUT);
  o.walk.hold_descent = D;
  o.walk.sim.assist_pitch_moment_Nm = o.walk.sim.assist_pitch_damping = 0.0;
  assert_int_equal(nms_optimize(model, &start, &o, d2, &r2, &err), -1);
  assert_int_equal(err.code, NMS_ERR_INPUT);
  assert_non_null(strstr(err.msg, "hold's descent"));
}

/* The descent's share of walkers (descent_walk_frac 0.5 of 12 candidates: need 6; below
 * 0.7 of the hold only about a quarter of the cheap walks walk): the shares, recomputed from
 * the history's rows by the rule, go down only after a generation in which at least need
 * candidates walked, and up after NMS_HOLD_WAIT_GENS in a row on one share with fewer; so
 * the descent waits about 0.7, where a quarter of the neighbourhood walks, and the rise
 * of one walker's rule (after generations without any) parts from the history there; the
 * checkpoint keeps the share (peek); refused without a descent or out of (0, 1]. */
static void test_descent_walkers(void **st) {
  (void)st;
  nms_params start;
  start_params(&start);
  nms_optimize_options o;
  const double D = 0.0625;
  const int G = 120;
  options(&o, NMS_ALG_CMAES, G, 1, NULL);
  o.objective = cheap_hold;
  o.objective_user = NULL;
  o.walk.sim.assist = 1.0;
  o.walk.sim.assist_pitch_moment_Nm = 50.0;
  o.walk.sim.assist_pitch_damping = 10.0;
  o.walk.hold_descent = D;
  o.walk.descent_walk_frac = 0.45; /* (ceil(5.4) = 6) */
  char d[128];
  dir(d, sizeof d, "descent_walkers");
  nms_optimize_result r;
  hold_few_share = 0.7;
  run_ok(&start, &o, d, &r);
  hold_few_share = 0.0;
  const int lambda = r.population, need = (int)ceil(0.45 * lambda);
  assert_int_equal(lambda, 12);
  assert_int_equal(need, 6);
  char path[256];
  snprintf(path, sizeof path, "%s/history.csv", d);
  char *h = slurp(path, NULL);
  double share = 1.0, least_walked = 2.0, old_share = 1.0;
  int g = 0, wait = 0, downs = 0, ups = 0, few = 0, old_wait = 0, old_parts = 0;
  for (char *line = strchr(h, '\n') + 1; *line; line = strchr(line, '\n') + 1, g++) {
    int walked;
    double row_share;
    row_walked_share(line, &walked, &row_share);
    assert_close(row_share, share, 1e-12);
    if (walked) least_walked = fmin(least_walked, share);
    if (walked > 0 && walked < need) few++;
    /* (one walker's rise: after generations without any walker) */
    if (!old_parts) {
      if (fabs(row_share - old_share) > 1e-12) old_parts = 1;
      descent_step(&old_share, &old_wait, walked, need, 1, D, NULL, NULL);
    }
    descent_step(&share, &wait, walked, need, 0, D, &downs, &ups);
  }
  free(h);
  assert_int_equal(g, G);
  assert_close(r.hold_share, share, 1e-12);
  double best = file_share(d, 50.0, 10.0);
  printf("descent walkers 0.45 (%d of %d): %d steps down, %d up, %d generations with 1-%d "
         "walkers; the least share walked on %.4f, best.par's %.4f; one walker's rule %s\n",
         need, lambda, downs, ups, few, need - 1, least_walked, best,
         old_parts ? "parts from the history" : "gives the same shares");
  assert_true(few >= 10 && downs >= 4 && ups >= 2 && old_parts);
  assert_close(best, least_walked, 0.0);
  assert_true(best < 0.7 && best > 0.4);
  nms_optimize_options peek;
  int done = 0;
  nms_error err = {0};
  if (nms_optimize_peek(d, &peek, &done, &err)) fail_msg("peek: %s", err.msg);
  assert_close(peek.walk.descent_walk_frac, 0.45, 0.0);
  char d2[128];
  dir(d2, sizeof d2, "descent_walkers_refused");
  o.walk.descent_walk_frac = 1.5;
  expect_refused(&start, &o, d2, "--descent-walkers");
  o.walk.descent_walk_frac = 0.5;
  o.walk.hold_descent = 0.0;
  expect_refused(&start, &o, d2, "--descent-walkers");
}

/* The layout of commit 62f6791 (session 18, the twin's growth in the rank before the
 * descent's share of walkers; tests/fuzz/corpus/checkpoint/valid_v6_twin_rank_62f6791_2gen,
 * written by that build with --twin-rank 0.5): its options read as given, the share of
 * walkers as one walker. */
static void test_checkpoint_62f6791(void **st) {
  (void)st;
  char d[128], cmd[512];
  dir(d, sizeof d, "ck62f6791");
  snprintf(cmd, sizeof cmd, "mkdir -p %s && cp tests/fuzz/corpus/checkpoint/"
           "valid_v6_twin_rank_62f6791_2gen %s/checkpoint", d, d);
  assert_int_equal(system(cmd), 0);
  nms_optimize_options o;
  int done = 0;
  nms_error err = {0};
  if (nms_optimize_peek(d, &o, &done, &err)) fail_msg("peek: %s", err.msg);
  assert_int_equal(done, 2);
  assert_close(o.walk.twin.weight, 5.0, 0);
  assert_int_equal(o.walk.twin_every_start, 1);
  assert_close(o.walk.twin_rate_ref_per_s, 0.5, 0);
  assert_close(o.walk.hold_descent, 0.5, 0);
  assert_close(o.walk.descent_walk_frac, 0.0, 0);
}

/* The twin at every start (nms_walk_options.twin_every_start; its evaluation: test_objective
 * test_twin_every_start) and the twin's growth in the rank (twin_rate_ref_per_s;
 * test_twin_rate): the checkpoint keeps them, a resume goes on with them, a change of 0
 * runs and resumes, and the library refuses a twin it could not resume (nms_twin_check). */
static void test_twin_every_start_stored(void **st) {
  (void)st;
  nms_params start;
  start_params(&start);
  nms_optimize_options o;
  static cheap_cfg c;
  memset(&c, 0, sizeof c);
  options(&o, NMS_ALG_CMAES, 2, 1, &c);
  o.walk.starts = 2;
  o.walk.twin.weight = 5.0;
  o.walk.twin_every_start = 1;
  o.walk.twin_rate_ref_per_s = 0.7;
  char d[128];
  dir(d, sizeof d, "twin_every_start");
  nms_optimize_result r;
  run_ok(&start, &o, d, &r);
  nms_optimize_options peek;
  int done = 0;
  nms_error err = {0};
  if (nms_optimize_peek(d, &peek, &done, &err)) fail_msg("peek: %s", err.msg);
  assert_int_equal(done, 2);
  assert_int_equal(peek.walk.twin_every_start, 1);
  assert_close(peek.walk.twin_rate_ref_per_s, 0.7, 0.0);
  nms_optimize_options ses = o;
  resume_ok(d, 3, &ses, &r);
  if (nms_optimize_peek(d, &peek, &done, &err)) fail_msg("peek: %s", err.msg);
  assert_int_equal(done, 3);
  assert_int_equal(peek.walk.twin_every_start, 1);
  assert_close(peek.walk.twin_rate_ref_per_s, 0.7, 0.0);
  /* a change of 0 (the twin is the run itself) is a run the library makes and resumes */
  o.walk.twin.eps = 0.0;
  char d0[128];
  dir(d0, sizeof d0, "twin_every_start_eps0");
  run_ok(&start, &o, d0, &r);
  if (nms_optimize_peek(d0, &peek, &done, &err)) fail_msg("peek: %s", err.msg);
  assert_close(peek.walk.twin.eps, 0.0, 0.0);
  /* refused: without the twin, neither 0 nor 1, a change or threshold out of range */
  char d2[128];
  dir(d2, sizeof d2, "twin_every_start_refused");
  o.walk.twin.weight = 0.0;
  assert_int_equal(nms_optimize(model, &start, &o, d2, &r, &err), -1);
  assert_int_equal(err.code, NMS_ERR_INPUT);
  assert_non_null(strstr(err.msg, "twin at every start needs the twin"));
  o.walk.twin_every_start = 0;
  expect_refused(&start, &o, d2, "twin in the rank needs the twin");
  o.walk.twin.weight = 5.0;
  o.walk.twin_rate_ref_per_s = 200.0;
  expect_refused(&start, &o, d2, "growth reference 200");
  o.walk.twin_rate_ref_per_s = 0.7;
  o.walk.twin_every_start = 2;
  assert_int_equal(nms_optimize(model, &start, &o, d2, &r, &err), -1);
  assert_non_null(strstr(err.msg, "neither 0 nor 1"));
  o.walk.twin_every_start = 1;
  o.walk.twin.eps = 2.0;
  assert_int_equal(nms_optimize(model, &start, &o, d2, &r, &err), -1);
  assert_non_null(strstr(err.msg, "change 2"));
  o.walk.twin.eps = 1e-6;
  o.walk.twin.threshold_rad = 0.0;
  assert_int_equal(nms_optimize(model, &start, &o, d2, &r, &err), -1);
  assert_non_null(strstr(err.msg, "threshold 0 rad"));
}

/* A descent of a part of the aid (descent_of: the thorax spring, of which the stage has
 * 0.8), without a hold: the shares follow the descent's rule as for the hold (the cheap
 * objective walks from 0.4 on); best.hold gives the share and the thorax spring's
 * --assist-off share it comes to, 1 - s 0.8, and no hold; the checkpoint keeps what the
 * descent takes away (peek), and a stop and resume gives the same files; refused: a part the
 * stage does not have, a set without a descent, bits of no part. */
static void test_descent_of_part(void **st) {
  (void)st;
  nms_params start;
  start_params(&start);
  nms_optimize_options o;
  static hold_cfg c;
  memset(&c, 0, sizeof c);
  const double D = 0.0625;
  const int G = 60;
  options(&o, NMS_ALG_CMAES, G, 1, NULL);
  o.objective = cheap_hold;
  o.objective_user = &c;
  o.walk.sim.assist = 1.0;
  o.walk.sim.assist_cut[NMS_ASSIST_thorax] = 0.2;
  o.walk.hold_descent = D;
  o.walk.descent_of = NMS_DESCENT_PART(NMS_ASSIST_thorax);
  char d1[128], dr[128], path[256];
  dir(d1, sizeof d1, "descent_thorax");
  dir(dr, sizeof dr, "descent_thorax_r");
  nms_optimize_result r1, rr;
  run_ok(&start, &o, d1, &r1);
  assert_int_equal(c.ncall, G * r1.population);
  assert_true(r1.descent_of == NMS_DESCENT_PART(NMS_ASSIST_thorax));
  assert_true(r1.best.walked);
  assert_true(r1.best.hold_share >= 0.4 && r1.best.hold_share < 0.4 + D);
  snprintf(path, sizeof path, "%s/best.hold", d1);
  char *s = slurp(path, NULL);
  double share = NAN, cut = NAN;
  assert_int_equal(sscanf(s, "share %lf\ncut_thorax %lf\n", &share, &cut), 2);
  assert_null(strstr(s, "moment_Nm"));
  free(s);
  printf("thorax descent %.4f: best.par on %.4f of the stage's thorax spring, --assist-off "
         "thorax=%.6f\n", D, share, cut);
  assert_close(share, r1.best.hold_share, 0.0);
  assert_close(cut, 1.0 - share * 0.8, 1e-15);
  /* the checkpoint keeps it */
  nms_optimize_options peek;
  int done = 0;
  nms_error err = {0};
  if (nms_optimize_peek(d1, &peek, &done, &err)) fail_msg("peek: %s", err.msg);
  assert_true(peek.walk.descent_of == NMS_DESCENT_PART(NMS_ASSIST_thorax));
  assert_close(peek.walk.hold_descent, D, 0.0);
  o.objective_user = NULL;
  o.stop_after = 17;
  run_ok(&start, &o, dr, &rr);
  nms_optimize_options ses = o;
  ses.stop_after = 0;
  resume_ok(dr, 0, &ses, &rr);
  same_result(d1, dr);
  assert_close(rr.best.hold_share, r1.best.hold_share, 0.0);
  /* refused */
  o.stop_after = 0;
  char d2[128];
  dir(d2, sizeof d2, "descent_refused");
  nms_optimize_result r2;
  o.walk.sim.assist_cut[NMS_ASSIST_thorax] = 1.0;
  assert_int_equal(nms_optimize(model, &start, &o, d2, &r2, &err), -1);
  assert_int_equal(err.code, NMS_ERR_INPUT);
  assert_non_null(strstr(err.msg, "part thorax"));
  o.walk.sim.assist_cut[NMS_ASSIST_thorax] = 0.2;
  o.walk.hold_descent = 0.0;
  assert_int_equal(nms_optimize(model, &start, &o, d2, &r2, &err), -1);
  assert_int_equal(err.code, NMS_ERR_INPUT);
  assert_non_null(strstr(err.msg, "needs --hold-descent"));
  o.walk.hold_descent = D;
  o.walk.descent_of = NMS_DESCENT_PART(NMS_ASSIST_NPART); /* no part of the aid */
  assert_int_equal(nms_optimize(model, &start, &o, d2, &r2, &err), -1);
  assert_int_equal(err.code, NMS_ERR_INPUT);
  assert_non_null(strstr(err.msg, "name nothing"));
  /* without the hold in it, a descent needs no pitch hold and goes with the starts' spread */
  o.walk.descent_of = NMS_DESCENT_PART(NMS_ASSIST_thorax);
  o.walk.starts = 3;
  o.walk.start_pitch_spread_Nm = 2.0;
  o.generations = 2;
  dir(d2, sizeof d2, "descent_spread");
  run_ok(&start, &o, d2, &r2);
}

/* MPI: equal to the threaded run, when the MPI build exists */
static void test_mpi(void **st) {
  if (access("build/nmsgait-mpi", X_OK) != 0 || system("command -v mpirun >/dev/null 2>&1") != 0) {
    printf("SKIP: MPI equality test (build/nmsgait-mpi or mpirun not found; `make mpi` builds it)\n");
    return;
  }
  struct stat sm, sl;
  if (stat("build/nmsgait-mpi", &sm) == 0 && stat("build/libnmsgait.a", &sl) == 0 &&
      sm.st_mtime < sl.st_mtime)
    printf("note: build/nmsgait-mpi is older than build/libnmsgait.a (rebuild it: make mpi)\n");
  char da[128], db[128], cmd[2048], err[4096];
  dir(da, sizeof da, "mpi_np2");
  dir(db, sizeof db, "mpi_threads");
  const char *args = "optimize --generations 2 --population 6 --max-time 0.5 --seed 5 --sigma 0.01";
  snprintf(cmd, sizeof cmd,
           "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 "
           "build/nmsgait-mpi %s --threads 1 --out %s", args, da);
  int rc = sh(cmd, err, sizeof err);
  if (rc) fail_msg("mpirun: exit %d: %s", rc, err);
  snprintf(cmd, sizeof cmd, "%s %s --threads 2 --out %s", bin(), args, db);
  rc = sh(cmd, err, sizeof err);
  if (rc) fail_msg("threads: exit %d: %s", rc, err);
  same_result(da, db);
  printf("MPI (2 ranks) and 2 threads: same best.par and history\n");
  /* and with the hold's descent (the share travels with the options to the ranks): walks of
   * one step, which every candidate makes, take the hold down each generation */
  const char *hold = "optimize --generations 3 --population 6 --max-time 1 --steps 1 --stage sagittal "
                     "--fall-height 0.5 --fall-flight 0 --seed 5 --sigma 0.01 --assist 1 "
                     "--assist-pitch-moment 20 --assist-pitch-damping 10 --hold-descent 0.1";
  dir(da, sizeof da, "mpi_hold_np2");
  dir(db, sizeof db, "mpi_hold_threads");
  snprintf(cmd, sizeof cmd,
           "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 "
           "build/nmsgait-mpi %s --threads 1 --out %s", hold, da);
  rc = sh(cmd, err, sizeof err);
  if (rc) fail_msg("mpirun (hold): exit %d: %s", rc, err);
  snprintf(cmd, sizeof cmd, "%s %s --threads 2 --out %s", bin(), hold, db);
  rc = sh(cmd, err, sizeof err);
  if (rc) fail_msg("threads (hold): exit %d: %s", rc, err);
  same_result(da, db);
  double sa = file_share(da, 20.0, 10.0);
  assert_close(sa, file_share(db, 20.0, 10.0), 0.0);
  assert_true(sa < 1.0); /* (it went down) */
  printf("and with the hold's descent: the same files, the best on %.2f of the hold\n", sa);
}

static int setup(void **st) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/nms_test_optimize_XXXXXX");
  if (!mkdtemp(tmpdir)) return -1;
  nms_error err = {0};
  nms_params def;
  double v[NMS_NSEARCH];
  nms_params_default(&def);
  nms_params_to_vector(&def, v);
  for (int k = 0; k < NMS_NSEARCH; k++)
    target[k] = (v[k] - def.lo[k]) / (def.hi[k] - def.lo[k]) + 0.06 * ((k % 5) - 2);
  model = nms_model_load(TEST_MODEL, &err);
  if (!model) {
    fprintf(stderr, "%s\n", err.msg);
    return -1;
  }
  return 0;
}

static int teardown(void **st) {
  nms_model_free(model);
  if (getenv("NMS_TEST_KEEP")) {
    printf("kept %s\n", tmpdir);
    return 0;
  }
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmpdir);
  return system(cmd) ? -1 : 0;
}

/* Resumes the checkpoint of tests/data/checkpoint-NAME (2 generations) to generation 3 and
 * checks its history row (all but the wall time) against want and its best.par against the
 * fixture's best3.par (both from the build that wrote the checkpoint, resuming it on the
 * current model: when the model changed in session 8, the fixtures' rows were regenerated
 * so, by frozen binaries of sessions 6 and 7 kept outside the repository); o: the options it
 * read. */
static void resume_old_checkpoint(const char *name, nms_optimize_options *o, const char *want) {
  char d[128], cmd[512];
  dir(d, sizeof d, name);
  snprintf(cmd, sizeof cmd, "mkdir -p %s && cp tests/data/checkpoint-%s/* %s/", d, name, d);
  assert_int_equal(system(cmd), 0);
  int done = 0;
  nms_error err;
  if (nms_optimize_peek(d, o, &done, &err)) fail_msg("peek: %s", err.msg);
  assert_int_equal(done, 2);
  nms_optimize_options ses;
  memset(&ses, 0, sizeof ses);
  ses.threads = 1;
  ses.progress = 0;
  nms_optimize_result r;
  if (nms_optimize_resume(model, d, 3, &ses, &r, &err)) fail_msg("resume: %s", err.msg);
  assert_int_equal(r.failed_evaluations, 0);
  char path[192];
  snprintf(path, sizeof path, "%s/history.csv", d);
  size_t n;
  char *h = slurp(path, &n);
  char *last = strstr(h, "\n3,");
  assert_non_null(last);
  if (strncmp(last + 1, want, strlen(want)))
    fail_msg("generation 3 differs from the %s build's:\n  got  %.*s\n  want %s", name,
             (int)strlen(want), last + 1, want);
  free(h);
  snprintf(path, sizeof path, "%s/best.par", d);
  char *b = slurp(path, &n);
  snprintf(path, sizeof path, "tests/data/checkpoint-%s/best3.par", name);
  char *b6 = slurp(path, &n);
  assert_string_equal(b, b6);
  free(b);
  free(b6);
}

/* A version-1 checkpoint (tests/data/checkpoint-v1: written by the build of session 6, whose
 * aid had one part fewer; 2 generations of u0 alone, population 4, 0.3 s evaluations, the aid
 * at 1 with "thorax,hips=0.5" off, fall tilt and heading 45 deg, the hip shaping 2, the
 * limit-cycle rank 3 deg, two starts): its options read as they were given on that command
 * line, the new part not cut, the pelvis criterion off, and the walking simulation resumed
 * from it gives generation 3 as the session-6 build gave it (its history row, all but the
 * wall time, and its best.par). */
static void test_checkpoint_v1(void **st) {
  (void)st;
  nms_optimize_options o;
  resume_old_checkpoint("v1", &o,
                        "3,12,0.959454414692,0.954402118601,0.959454414692,0,0.0337483783789,"
                        "0.1808,9.20520031941,6.8353852189e+13,0.000146100780142,0.0360415803277,");
  assert_int_equal(o.population, 4);
  assert_int_equal(o.walk.starts, 2);
  assert_close(o.walk.max_time_s, 0.3, 1e-15);
  assert_close(o.walk.sim.assist, 1.0, 0);
  assert_close(o.walk.sim.assist_cut[NMS_ASSIST_thorax], 1.0, 0);
  assert_close(o.walk.sim.assist_cut[NMS_ASSIST_hips], 0.5, 0);
  assert_close(o.walk.sim.assist_cut[NMS_ASSIST_pelvis], 0.0, 0);
  assert_close(o.walk.sim.assist_cut[NMS_ASSIST_pelvis_pitch], 0.0, 0);
  assert_close(o.walk.sim.fall_pelvis_deg, 0.0, 0);
  assert_close(o.walk.sim.fall_twist_deg, 0.0, 0);
  assert_close(o.walk.sim.fall_tilt_deg, 45.0, 0);
  assert_close(o.walk.sim.fall_yaw_deg, 45.0, 0);
  assert_true(o.walk.track.on);
  assert_close(o.walk.track_hips.weight, 2.0, 0);
  assert_close(o.walk.cycle_ref_rad, 3.0 * M_PI / 180.0, 1e-15);
}

/* The options of checkpoint-v2, -v3 and -v4, given on the same command line but for the
 * pelvis and twist criteria and the trunk shaping (fall_pelvis_deg, fall_twist_deg,
 * track_trunk: as expected of each): params/start_reference.par, population 4, seed 3, two
 * starts, 0.3 s evaluations, the aid at 1 with "thorax,hips=0.5,pelvis_pitch" off, the
 * search's fall criteria (0.8, 45 deg, 45 deg, 0.05 s), the hip shaping 2, the pelvis shaping
 * 10, the limit-cycle rank 3 deg; the stall criterion, newer than all three, off. */
static void check_old_options(const nms_optimize_options *o, double fall_pelvis_deg,
                              double fall_twist_deg, double track_trunk) {
  assert_int_equal(o->population, 4);
  assert_int_equal(o->walk.starts, 2);
  assert_close(o->walk.max_time_s, 0.3, 1e-15);
  assert_close(o->walk.sim.assist_cut[NMS_ASSIST_thorax], 1.0, 0);
  assert_close(o->walk.sim.assist_cut[NMS_ASSIST_hips], 0.5, 0);
  assert_close(o->walk.sim.assist_cut[NMS_ASSIST_pelvis_pitch], 1.0, 0);
  assert_close(o->walk.sim.fall_pelvis_deg, fall_pelvis_deg, 0);
  assert_close(o->walk.sim.fall_twist_deg, fall_twist_deg, 0);
  assert_close(o->walk.sim.fall_stall_mps, 0.0, 0);
  assert_close(o->walk.sim.fall_height_frac, 0.8, 0);
  assert_close(o->walk.sim.fall_tilt_deg, 45.0, 0);
  assert_close(o->walk.sim.fall_yaw_deg, 45.0, 0);
  assert_close(o->walk.sim.fall_flight_s, 0.05, 0);
  assert_close(o->walk.track_hips.weight, 2.0, 0);
  assert_close(o->walk.track_pelvis.weight, 10.0, 0);
  assert_close(o->walk.track_trunk.weight, track_trunk, 0);
  assert_close(o->walk.cycle_ref_rad, 3.0 * M_PI / 180.0, 1e-15);
}

/* A version-2 checkpoint (tests/data/checkpoint-v2: written by the build of session 7, before
 * the pelvis criterion and the trunk shaping): its options read as given, those two off, and
 * generation 3 is the session-7 build's. */
static void test_checkpoint_v2(void **st) {
  (void)st;
  nms_optimize_options o;
  resume_old_checkpoint("v2", &o,
                        "3,12,0.646410504814,0.458738919658,0.646410504814,0,0.485756580164,0.3,"
                        "4.11975283783,7.89337578705e+16,1.26688441682e-07,0.0094811760603,");
  check_old_options(&o, 0.0, 0.0, 0.0);
}

/* A version-3 checkpoint (tests/data/checkpoint-v3: written by the build of session 8, before
 * the twist criterion; the pelvis criterion 30 deg and the trunk shaping 5): its options read
 * as given (the pelvis criterion, just before the new field, and the fall height, just after
 * it, included), and generation 3 is the session-8 build's. */
static void test_checkpoint_v3(void **st) {
  (void)st;
  nms_optimize_options o;
  resume_old_checkpoint("v3", &o,
                        "3,12,0.474221932536,0.317809135166,0.466368201253,0,0.240126889962,"
                        "0.2476,5.74691804824,3.02892367547e+16,3.30149653739e-07,"
                        "0.00947774523913,");
  check_old_options(&o, 30.0, 0.0, 5.0);
}

/* A version-4 checkpoint (tests/data/checkpoint-v4: written by the build of session 9, before
 * the stall criterion; the pelvis criterion 30 deg, the twist criterion 12 deg and the trunk
 * shaping 5): its options read as given (the twist criterion, just before the new field, and
 * the fall height, just after it, included), and generation 3 is the session-9 build's. */
static void test_checkpoint_v4(void **st) {
  (void)st;
  nms_optimize_options o;
  resume_old_checkpoint("v4", &o,
                        "3,12,0.357393676462,0.293609070318,0.357393676462,0,0.137784204905,"
                        "0.1212,6.15019235165,1.16599152366e+17,8.57638715415e-08,"
                        "0.00948294049571,");
  check_old_options(&o, 30.0, 12.0, 5.0);
}

/* A version-5 checkpoint (tests/data/checkpoint-v5: written by the build of session 11,
 * before the pitch hold; as checkpoint-v4, with the stall criterion 0.1 m/s as well): its
 * options read as given (the stall criterion, just before the new fields, and the fall
 * height, just after them, included), the pitch hold off, and generation 3 is the session-11
 * build's. */
static void test_checkpoint_v5(void **st) {
  (void)st;
  nms_optimize_options o;
  resume_old_checkpoint("v5", &o,
                        "3,12,0.357393676462,0.293609070318,0.357393676462,0,0.137784204905,"
                        "0.1212,6.15019235165,1.16599152366e+17,8.57638715415e-08,"
                        "0.00948294049571,");
  nms_optimize_options s = o;
  s.walk.sim.fall_stall_mps = 0.0; /* the rest as check_old_options expects */
  check_old_options(&s, 30.0, 12.0, 5.0);
  assert_close(o.walk.sim.fall_stall_mps, 0.1, 0);
  assert_close(o.walk.sim.assist_pitch_moment_Nm, 0.0, 0);
  assert_close(o.walk.sim.assist_pitch_damping, 0.0, 0);
}

/* the options of the version-6 fixtures (as check_old_options, with the stall criterion 0.1
 * and the pitch hold 20 N m, 10 N m s/rad), the starts' pitch spread `spread` */
static void check_v6_options(const nms_optimize_options *o, double spread) {
  nms_optimize_options s = *o;
  s.walk.sim.fall_stall_mps = 0.0; /* the rest as check_old_options expects */
  check_old_options(&s, 30.0, 12.0, 5.0);
  assert_close(o->walk.sim.fall_stall_mps, 0.1, 0);
  assert_close(o->walk.sim.assist_pitch_moment_Nm, 20.0, 0);
  assert_close(o->walk.sim.assist_pitch_damping, 10.0, 0);
  assert_close(o->walk.start_pitch_spread_Nm, spread, 0);
}

/* A version-6 checkpoint of session 12's layout (tests/data/checkpoint-v6: written by the
 * build of session 12, before the starts' pitch spread; as checkpoint-v5, with the pitch hold
 * 20 N m and 10 N m s/rad as well): its options read as given, the spread off, and generation
 * 3 is the session-12 build's. */
static void test_checkpoint_v6(void **st) {
  (void)st;
  nms_optimize_options o;
  resume_old_checkpoint("v6", &o,
                        "3,12,0.370938950925,0.28813244988,0.370938950925,0,0.17132540021,"
                        "0.1992,7.52784347385,5.00504552528e+16,1.99798081935e-07,"
                        "0.00948847715834,");
  check_v6_options(&o, 0.0);
}

/* A version-6 checkpoint of session 13's layout (tests/data/checkpoint-v6s13: written by the
 * build of session 13, before the twin; as checkpoint-v6, with the starts' pitch spread 5 N m
 * as well): its options read as given, the twin off, and generation 3 is the session-13
 * build's. */
static void test_checkpoint_v6s13(void **st) {
  (void)st;
  nms_optimize_options o;
  resume_old_checkpoint("v6s13", &o,
                        "3,12,0.307591338838,0.229400010119,0.285653067767,0,0.134736368652,"
                        "0.1272,5.66273361335,2.00713723392e+16,4.98220630761e-07,"
                        "0.009488958681,");
  check_v6_options(&o, 5.0);
  assert_close(o.walk.twin.weight, 0.0, 0);
}

/* A version-6 checkpoint of session 14's layout (tests/data/checkpoint-v6s14: written by the
 * build of session 14, before the hold's descent; as checkpoint-v6s13, with the twin 5 and a
 * push, t 0.1 s, 0.1 s, 20 N forward, as well): its options read as given, the descent
 * off, and generation 3 is the session-14 build's. */
static void test_checkpoint_v6s14(void **st) {
  (void)st;
  nms_optimize_options o;
  resume_old_checkpoint("v6s14", &o,
                        "3,12,0.845960533437,0.655854580864,0.845960533437,0,0.173382336892,"
                        "0.1992,7.43686446307,5.08692647441e+16,1.96582070348e-07,"
                        "0.00948847715834,");
  check_v6_options(&o, 5.0);
  assert_close(o.walk.twin.weight, 5.0, 0);
  assert_int_equal(o.walk.sim.npush, 1);
  assert_close(o.walk.sim.push[0].f_N[0], 20.0, 0);
  assert_close(o.walk.hold_descent, 0.0, 0);
}

/* A version-6 checkpoint of session 15's layout (tests/data/checkpoint-v6s15: written by the
 * build of session 15, before the descent's parts; as checkpoint-v6s14, without the starts'
 * spread and with the hold's descent 0.5, its share still 1 as nothing walks in 0.3 s): its
 * options read as given, the descent taking the hold alone away (descent_of 0), and
 * generation 3 is the session-15 build's. */
static void test_checkpoint_v6s15(void **st) {
  (void)st;
  nms_optimize_options o;
  resume_old_checkpoint("v6s15", &o,
                        "3,12,0.858746860879,0.835396804843,0.858746860879,0,0.187764987376,"
                        "0.2216,7.42589059543,5.5479260509e+16,1.80247294634e-07,"
                        "0.0062840445815,");
  check_v6_options(&o, 0.0);
  assert_close(o.walk.twin.weight, 5.0, 0);
  assert_int_equal(o.walk.sim.npush, 1);
  assert_close(o.walk.hold_descent, 0.5, 0);
  assert_close(o.walk.hold_share, 1.0, 0);
  assert_true(o.walk.descent_of == 0);
  assert_true(nms_descent_mask(&o.walk) == NMS_DESCENT_HOLD);
}

/* A version-6 checkpoint of session 16's layout (tests/data/checkpoint-v6s16: written by the
 * build of session 16, before the twin at every start; as checkpoint-v6s15, with the parts'
 * descent "hold,harness" as well, u0 alone searched): its options read as given, the twin at the first start alone, and generation 3 is
 * the session-16 build's. */
static void test_checkpoint_v6s16(void **st) {
  (void)st;
  nms_optimize_options o;
  resume_old_checkpoint("v6s16", &o,
                        "3,12,0.759585804968,0.759255586832,0.759585804968,0,0.153816599454,"
                        "0.1644,2.35910607657,6.02448095673e+15,1.65988753443e-06,"
                        "0.0360415803277,");
  check_v6_options(&o, 0.0);
  assert_close(o.walk.twin.weight, 5.0, 0);
  assert_int_equal(o.walk.sim.npush, 1);
  assert_close(o.walk.hold_descent, 0.5, 0);
  assert_true(o.walk.descent_of == (NMS_DESCENT_HOLD | NMS_DESCENT_PART(NMS_ASSIST_harness)));
  assert_int_equal(o.walk.twin_every_start, 0);
}

/* A version-6 checkpoint of session 17's layout (tests/data/checkpoint-v6s17: written by the
 * build of session 17, before the twin's growth in the rank; as checkpoint-v6s16, with the
 * seed 5, the twin's change 1e-4 and threshold 0.5 deg, and the twin at every start): its
 * options read as given, the growth in the rank off, the descent stepping down on one
 * walker, and generation 3 is the session-17 build's. */
static void test_checkpoint_v6s17(void **st) {
  (void)st;
  nms_optimize_options o;
  resume_old_checkpoint("v6s17", &o,
                        "3,12,1.16199651561,1.16051173151,1.16199651561,0,0.155418019917,"
                        "0.1652,2.05822748712,6.03345828768e+15,1.65741858313e-06,"
                        "0.0264224427022,");
  check_v6_options(&o, 0.0);
  assert_close(o.walk.twin.weight, 5.0, 0);
  assert_close(o.walk.twin.eps, 1e-4, 0);
  assert_close(o.walk.twin.threshold_rad, 0.5 * M_PI / 180.0, 1e-15);
  assert_int_equal(o.walk.sim.npush, 1);
  assert_close(o.walk.hold_descent, 0.5, 0);
  assert_true(o.walk.descent_of == (NMS_DESCENT_HOLD | NMS_DESCENT_PART(NMS_ASSIST_harness)));
  assert_int_equal(o.walk.twin_every_start, 1);
  assert_close(o.walk.twin_rate_ref_per_s, 0.0, 0);
  assert_close(o.walk.descent_walk_frac, 0.0, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_threads),
      cmocka_unit_test(test_stop_resume),
      cmocka_unit_test(test_kill_resume),
      cmocka_unit_test(test_initial_condition_update),
      cmocka_unit_test(test_initial_condition_fixed),
      cmocka_unit_test(test_hold_descent),
      cmocka_unit_test(test_bad_checkpoint),
      cmocka_unit_test(test_checkpoint_v1),
      cmocka_unit_test(test_checkpoint_v2),
      cmocka_unit_test(test_checkpoint_v3),
      cmocka_unit_test(test_checkpoint_v4),
      cmocka_unit_test(test_checkpoint_v5),
      cmocka_unit_test(test_checkpoint_v6),
      cmocka_unit_test(test_checkpoint_v6s13),
      cmocka_unit_test(test_checkpoint_v6s14),
      cmocka_unit_test(test_checkpoint_v6s15),
      cmocka_unit_test(test_checkpoint_v6s16),
      cmocka_unit_test(test_checkpoint_v6s17),
      cmocka_unit_test(test_checkpoint_62f6791),
      cmocka_unit_test(test_twin_every_start_stored),
      cmocka_unit_test(test_descent_walkers),
      cmocka_unit_test(test_descent_of_part),
      cmocka_unit_test(test_cli_run),
      cmocka_unit_test(test_mpi),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
