/* The command line: bad input gives exit 2 and a message naming the file, line or field;
 * a run writes complete outputs; a fall is a result (exit 0). */
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/sto.h"
#include "testutil.h"

static char tmpdir[64];

static const char *bin(void) {
  const char *b = getenv("NMSGAIT_BIN");
  return b ? b : "build/nmsgait";
}

/* runs nmsgait with args; returns the exit code; stderr goes to errbuf */
static int run(const char *args, char *errbuf, size_t cap) {
  char cmd[2048], errfile[128];
  snprintf(errfile, sizeof errfile, "%s/stderr.txt", tmpdir);
  snprintf(cmd, sizeof cmd, "%s %s >/dev/null 2>%s", bin(), args, errfile);
  int st = system(cmd);
  FILE *f = fopen(errfile, "r");
  size_t n = f ? fread(errbuf, 1, cap - 1, f) : 0;
  errbuf[n] = '\0';
  if (f) fclose(f);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void expect_input_error(const char *args, const char *must_contain) {
  char err[4096];
  int rc = run(args, err, sizeof err);
  if (rc != 2) fail_msg("'%s': exit %d, expected 2; stderr: %s", args, rc, err);
  if (!strstr(err, must_contain)) fail_msg("'%s': stderr does not mention '%s': %s", args, must_contain, err);
}

static void test_bad_inputs(void **st) {
  char args[1024], path[512];
  snprintf(args, sizeof args, "simulate --model %s/missing.xml --out %s/o", tmpdir, tmpdir);
  expect_input_error(args, "missing.xml");
  /* malformed MJCF: MuJoCo's parser reports the line */
  snprintf(path, sizeof path, "%s/broken.xml", tmpdir);
  FILE *f = fopen(path, "w");
  fputs("<mujoco>\n  <worldbody>\n    <body name='pelvis'>\n  </worldbody>\n</mujoco>\n", f);
  fclose(f);
  snprintf(args, sizeof args, "simulate --model %s --out %s/o", path, tmpdir);
  expect_input_error(args, "broken.xml");
  /* a valid MJCF that is not this model */
  f = fopen(path, "w");
  fputs("<mujoco><worldbody><body name='pelvis'><freejoint/><geom size='0.1'/></body></worldbody></mujoco>\n", f);
  fclose(f);
  expect_input_error(args, "joints");
  expect_input_error("simulate --frobnicate 3 --out x", "--frobnicate");
  expect_input_error("simulate --duration abc --out x", "--duration");
  expect_input_error("simulate --duration -1 --out x", "--duration");
  expect_input_error("simulate --integrator euler --out x", "--integrator");
  expect_input_error("simulate --duration 1", "--out");
  expect_input_error("simulate --push t=1,dur=0.2,fq=3 --out x", "'fq'");
  expect_input_error("simulate --push t=1,dur=0.2,fy=8O --out x", "'fy'");
  expect_input_error("simulate --push dur=0.2,fy=80 --out x", "'t'");
  expect_input_error("simulate --push t=1,dur=0,fy=80 --out x", "'dur'");
  expect_input_error("simulate --push t=1,dur=0.2,body=tail --out x", "tail");
  expect_input_error("simulate --assist abc --out x", "--assist");
  expect_input_error("simulate --assist 20 --out x", "--assist");
  expect_input_error("simulate --fall-height 1.5 --out x", "--fall-height");
  expect_input_error("simulate --fall-tilt 200 --out x", "--fall-tilt");
  expect_input_error("simulate --fall-pelvis 200 --out x", "--fall-pelvis");
  expect_input_error("optimize --fall-pelvis -1 --out x", "--fall-pelvis");
  expect_input_error("simulate --fall-twist 181 --out x", "--fall-twist");
  expect_input_error("optimize --fall-twist x --out x", "--fall-twist");
  expect_input_error("simulate --fall-yaw -3 --out x", "--fall-yaw");
  expect_input_error("simulate --fall-flight -1 --out x", "--fall-flight");
  expect_input_error("simulate --hold frontal --out x", "--hold");
  expect_input_error("optimize --starts 0 --out x", "--starts");
  expect_input_error("optimize --assist -1 --out x", "--assist");
  expect_input_error("optimize --stage lateral --out x", "--stage");
  expect_input_error("optimize --track /nonexistent.csv --out x", "/nonexistent.csv");
  expect_input_error("optimize --track-sigma -1 --out x", "--track-sigma");
  expect_input_error("optimize --track-limit 0 --out x", "--track-limit");
  expect_input_error("optimize --track-limit 0.1 --out x", "needs --track");
  expect_input_error("optimize --track-hips -1 --out x", "--track-hips");
  expect_input_error("optimize --track-hips 2 --out x", "needs --track");
  expect_input_error("optimize --track-pelvis 0 --out x", "--track-pelvis");
  expect_input_error("optimize --track-pelvis 5 --out x", "needs --track");
  expect_input_error("optimize --track-trunk -1 --out x", "--track-trunk");
  expect_input_error("optimize --track-trunk 4 --out x", "needs --track");
  expect_input_error("optimize --rank-cycle 0 --out x", "--rank-cycle");
  expect_input_error("optimize --track data/gait-reference/grf.csv --out x", "grf.csv:1: field 'hip_flexion_r_deg'");
  expect_input_error("reach /nonexistent-run", "/nonexistent-run/coordinates.sto");
  expect_input_error("reach --every 0 x", "--every");
  expect_input_error("reach --frobnicate x", "--frobnicate");
  expect_input_error("reach", "usage");
  expect_input_error("bogus", "bogus");
  /* nothing was written for the failed runs */
  struct stat sb;
  snprintf(path, sizeof path, "%s/o/summary.json", tmpdir);
  assert_int_not_equal(stat(path, &sb), 0);
}

static double sto_col(const char *path, const char *col, long row) {
  nms_error err;
  int ncol;
  char **names;
  double *data;
  long n = sto_read(path, &ncol, &names, &data, &err);
  assert_true(n > 0);
  if (row < 0) row += n;
  double v = NAN;
  for (int c = 0; c < ncol; c++)
    if (!strcmp(names[c], col)) v = data[row * ncol + c];
  sto_free_names(names, ncol);
  free(data);
  return v;
}

static void test_run_outputs(void **st) {
  char args[1024], err[4096], path[512];
  snprintf(args, sizeof args, "simulate --params params/taga.par --duration 0.3 --out %s/run", tmpdir);
  assert_int_equal(run(args, err, sizeof err), 0);
  const char *files[] = {"coordinates", "speeds", "grf", "moments", "muscles"};
  for (int i = 0; i < 5; i++) {
    snprintf(path, sizeof path, "%s/run/%s.sto", tmpdir, files[i]);
    nms_error e;
    int ncol;
    char **names;
    double *data;
    long n = sto_read(path, &ncol, &names, &data, &e);
    assert_int_equal(n, 31); /* 0 .. 0.3 s at 100 Hz */
    for (long k = 0; k < n * ncol; k++) assert_true(isfinite(data[k]));
    sto_free_names(names, ncol);
    free(data);
  }
  /* standing on the springs: the feet carry the body weight at t = 0 (M g = 667 N) */
  snprintf(path, sizeof path, "%s/run/grf.sto", tmpdir);
  double fz = sto_col(path, "ground_force_r_vz", 0) + sto_col(path, "ground_force_l_vz", 0);
  assert_close(fz, 68.0 * 9.81, 0.5);
  snprintf(path, sizeof path, "%s/run/summary.json", tmpdir);
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  char buf[8192];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = 0;
  fclose(f);
  const char *keys[] = {"\"fell\"", "\"fall_time_s\"", "\"fall_cause\"", "\"sim_time_s\"", "\"steps\"",
                        "\"distance_m\"", "\"speed_mps\"", "\"stride_length_m\"", "\"step_width_m\"",
                        "\"cycle_time_s\"", "\"specific_power\"", "\"tension_rate\"", "\"criterion\"",
                        "\"wall_time_s\"", "\"realtime_factor\""};
  for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
    if (!strstr(buf, keys[k])) fail_msg("summary.json lacks %s", keys[k]);
  assert_null(strstr(buf, "nan"));
}

/* a push to the left moves the pelvis to the left (the exact force balance is checked in
 * test_simulate) */
static void test_push_direction(void **st) {
  char args[1024], err[4096], path[512];
  snprintf(args, sizeof args, "simulate --params params/taga.par --duration 0.1 --out %s/nopush", tmpdir);
  assert_int_equal(run(args, err, sizeof err), 0);
  snprintf(args, sizeof args, "simulate --params params/taga.par --duration 0.1 --push t=0.02,dur=0.05,fy=80 --out %s/push", tmpdir);
  assert_int_equal(run(args, err, sizeof err), 0);
  snprintf(path, sizeof path, "%s/nopush/coordinates.sto", tmpdir);
  double y0 = sto_col(path, "pelvis_ty", -1);
  snprintf(path, sizeof path, "%s/push/coordinates.sto", tmpdir);
  double y1 = sto_col(path, "pelvis_ty", -1);
  assert_true(y1 - y0 > 1e-4);
}

/* the recorded coordinates of the run in tmpdir/DIR (coordinates.sto), at least 3 rows */
static long read_coordinates(const char *dir, int *ncol, char ***names, double **data) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s/coordinates.sto", tmpdir, dir);
  nms_error e;
  long n = sto_read(path, ncol, names, data, &e);
  if (n <= 2) fail_msg("%s: %ld rows (%s)", path, n, n < 0 ? e.msg : "too few");
  return n;
}

/* the summary's sim_time_s and whether it contains TEXT */
static double summary_time(const char *dir, const char *text, int *has_text) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s/summary.json", tmpdir, dir);
  size_t len;
  char *sum = slurp(path, &len);
  char *ts = strstr(sum, "\"sim_time_s\":");
  assert_non_null(ts);
  double t = strtod(ts + strlen("\"sim_time_s\":"), NULL);
  *has_text = strstr(sum, text) != NULL;
  free(sum);
  return t;
}

/* the pelvis's tilt from the recorded angles: for the rotations q1 (Z), q2 (X), q3 (Y) in
 * that order, cos(tilt) = cos(q2) cos(q3) */
static double pelvis_tilt_deg(const double *row, const int *col) {
  return acos(cos(row[col[0]] * M_PI / 180) * cos(row[col[1]] * M_PI / 180)) * 180 / M_PI;
}
/* the lumbar twist: |q5| */
static double twist_deg(const double *row, const int *col) { return fabs(row[col[0]]); }

/* A fall criterion (OPTION LIMIT, an angle computed here from the recorded coordinates by
 * angle() from the columns COLS): the run ends when the angle first reaches the limit.  Every
 * sample before the end is within it, the angle extrapolated from the last two samples to
 * the end time is the limit, the summary gives CAUSE and the limit, and without the criterion the same
 * start runs on (it falls later, the pelvis low). */
static void check_fall_criterion(const char *option, double limit, const char *cols,
                                 double (*angle)(const double *, const int *), const char *cause) {
  char args[1024], err[4096], path[512];
  snprintf(args, sizeof args, "simulate --params params/start_reference.par --duration 2 "
           "%s %g --out %s/fc", option, limit, tmpdir);
  assert_int_equal(run(args, err, sizeof err), 0);
  int ncol;
  char **names;
  double *data;
  long n = read_coordinates("fc", &ncol, &names, &data);
  int ct = -1, col[2] = {-1, -1}, ncols = 0;
  char want[128];
  snprintf(want, sizeof want, "%s", cols);
  for (char *tok = strtok(want, ","); tok && ncols < 2; tok = strtok(NULL, ","), ncols++)
    for (int c = 0; c < ncol; c++)
      if (!strcmp(names[c], tok)) col[ncols] = c;
  for (int c = 0; c < ncol; c++)
    if (!strcmp(names[c], "time")) ct = c;
  assert_true(ct >= 0 && col[0] >= 0 && (ncols < 2 || col[1] >= 0));
  double ang[2] = {0, 0}, t[2] = {0, 0};
  for (long r = 0; r < n; r++) {
    ang[0] = ang[1];
    t[0] = t[1];
    ang[1] = angle(data + r * ncol, col);
    t[1] = data[r * ncol + ct];
    assert_true(ang[1] <= limit + 1e-9);
  }
  sto_free_names(names, ncol);
  free(data);
  snprintf(path, sizeof path, "%s/fc/summary.json", tmpdir);
  size_t len;
  char *sum = slurp(path, &len);
  char lim[64];
  snprintf(lim, sizeof lim, "(limit %.1f)\"", limit);
  if (!strstr(sum, cause) || !strstr(sum, lim))
    fail_msg("%s %g: the summary does not say '%s ... %s'", option, limit, cause, lim);
  char *ts = strstr(sum, "\"sim_time_s\":");
  assert_non_null(ts);
  double tend = strtod(ts + strlen("\"sim_time_s\":"), NULL);
  free(sum);
  double at_end = ang[1] + (ang[1] - ang[0]) / (t[1] - t[0]) * (tend - t[1]);
  printf("  %s %g: the run ends at %.4f s; the recorded angle %.3f deg at %.2f s, "
         "extrapolated %.3f deg at the end\n", option, limit, tend, ang[1], t[1], at_end);
  assert_true(tend >= t[1] && tend - t[1] < 0.01);
  assert_close(at_end, limit, 0.25);
  snprintf(args, sizeof args, "simulate --params params/start_reference.par --duration 2 "
           "--out %s/fc0", tmpdir);
  assert_int_equal(run(args, err, sizeof err), 0);
  int has;
  assert_true(summary_time("fc0", cause, &has) > tend + 0.05);
  assert_false(has);
}

/* the pelvis criterion (--fall-pelvis 8) */
static void test_fall_pelvis(void **st) {
  (void)st;
  check_fall_criterion("--fall-pelvis", 8, "pelvis_list,pelvis_tilt", pelvis_tilt_deg,
                       "pelvis tilted 8.0 deg from upright");
}

/* the lumbar twist criterion (--fall-twist 8): the lumbar rotation swings past 8 deg within
 * 0.1 s of this start (-4 deg at 0.02 s, +16 at 0.12 s) */
static void test_fall_twist(void **st) {
  (void)st;
  check_fall_criterion("--fall-twist", 8, "lumbar_rotation", twist_deg,
                       "lumbar spine twisted ");
}

/* the stall criterion (--fall-stall V): the pelvis's forward travel in each 2 s window, read
 * from the recorded pelvis_tx of a run without it (the aid's pull walks this start on at about
 * 1 m/s, a little slower after the first window), sets V between the first window's travel and
 * a later, shorter one's: the run with it ends at that window's end, the summary giving the
 * recorded travel; with V below every window's, it runs the whole 6 s. */
static void test_fall_stall(void **st) {
  (void)st;
  char args[1024], err[4096];
  const char *run0 = "simulate --params params/start_reference.par --assist 1 --duration 6";
  snprintf(args, sizeof args, "%s --out %s/stall0", run0, tmpdir);
  assert_int_equal(run(args, err, sizeof err), 0);
  int ncol;
  char **names;
  double *data;
  long n = read_coordinates("stall0", &ncol, &names, &data);
  int ct = -1, cx = -1;
  for (int c = 0; c < ncol; c++) {
    if (!strcmp(names[c], "time")) ct = c;
    if (!strcmp(names[c], "pelvis_tx")) cx = c;
  }
  assert_true(ct >= 0 && cx >= 0);
  double xw[4]; /* pelvis_tx at 0, 2, 4 and 6 s */
  int nw = 0;
  for (long r = 0; r < n && nw < 4; r++)
    if (fabs(data[r * ncol + ct] - 2.0 * nw) < 1e-9) xw[nw++] = data[r * ncol + cx];
  sto_free_names(names, ncol);
  free(data);
  assert_int_equal(nw, 4);
  int has;
  assert_close(summary_time("stall0", "stalled", &has), 6.0, 1e-9);
  assert_false(has);
  int k = 1; /* the first later window shorter than the first */
  while (k < 3 && xw[k + 1] - xw[k] >= xw[1] - xw[0]) k++;
  assert_true(k < 3);
  double dk = xw[k + 1] - xw[k], v = 0.25 * (xw[1] - xw[0] + dk);
  snprintf(args, sizeof args, "%s --fall-stall %.6f --out %s/stall1", run0, v, tmpdir);
  assert_int_equal(run(args, err, sizeof err), 0);
  char cause[128];
  snprintf(cause, sizeof cause, "pelvis went %.3f m forward in 2.0 s (at least %.3f m: stalled)", dk,
           2.0 * v);
  double tend = summary_time("stall1", cause, &has);
  printf("  --fall-stall %.4f: windows of %.3f, %.3f, %.3f m; the run ends at %.4f s\n", v,
         xw[1] - xw[0], xw[2] - xw[1], xw[3] - xw[2], tend);
  if (!has) fail_msg("--fall-stall %g: the summary does not say '%s'", v, cause);
  assert_close(tend, 2.0 * (k + 1), 1e-9);
  double dmin = fmin(xw[1] - xw[0], fmin(xw[2] - xw[1], xw[3] - xw[2]));
  snprintf(args, sizeof args, "%s --fall-stall %.6f --out %s/stall2", run0, 0.49 * dmin, tmpdir);
  assert_int_equal(run(args, err, sizeof err), 0);
  assert_close(summary_time("stall2", "stalled", &has), 6.0, 1e-9);
  assert_false(has);
  expect_input_error("simulate --fall-stall -1 --out x", "--fall-stall");
}

/* a number from a run's summary.json */
static double summary_num(const char *dir, const char *key) {
  char path[512], k[128];
  snprintf(path, sizeof path, "%s/%s/summary.json", tmpdir, dir);
  size_t len;
  char *sum = slurp(path, &len);
  snprintf(k, sizeof k, "\"%s\":", key);
  char *p = strstr(sum, k);
  if (!p) fail_msg("%s: no %s", path, key);
  double v = strtod(p + strlen(k), NULL);
  free(sum);
  return v;
}

/* The pitch hold (--assist-pitch-moment, --assist-pitch-damping) in the sagittal plane.
 * (1) With every spring of the aid off and no damper, the summary's mean pitch moment is the
 * constant given, and its sign is the one documented: +150 N m leaves the pelvis tilted
 * further forward at 0.3 s than no hold, and -150 further back.  (2) With half the tilt
 * spring's pitch part, a damper and a moment, the summary's mean equals the one recomputed
 * from the recorded pelvis tilt and its rate, sample by sample, as the spring and the hold are
 * written in assist.h: -500 N m/rad sin(tilt) - (50 + 40) N m s/rad rate + 30 N m (in the
 * sagittal plane the heading is 0 and the tilt is the pitch). */
static void test_pitch_hold(void **st) {
  (void)st;
  char args[1024], err[4096], path[512];
  const char *run0 = "simulate --params params/start_reference.par --assist 1 --hold sagittal "
                     "--duration 0.3 --output-rate 2500";
  const char *off = "thorax,pelvis,heading,harness,pull,hips";
  const double m0[3] = {150, 0, -150};
  const char *dirs[3] = {"hold+", "hold0", "hold-"};
  double tilt[3];
  for (int k = 0; k < 3; k++) {
    snprintf(args, sizeof args, "%s --assist-off %s --assist-pitch-moment %g --out %s/%s", run0,
             off, m0[k], tmpdir, dirs[k]);
    assert_int_equal(run(args, err, sizeof err), 0);
    assert_close(summary_num(dirs[k], "assist_mean_pitch_moment_Nm"), m0[k], 1e-9);
    snprintf(path, sizeof path, "%s/%s/coordinates.sto", tmpdir, dirs[k]);
    tilt[k] = sto_col(path, "pelvis_tilt", -1);
  }
  printf("  pelvis tilt at 0.3 s: %.2f deg with +150 N m, %.2f without, %.2f with -150\n",
         tilt[0], tilt[1], tilt[2]);
  assert_true(tilt[0] > tilt[1] + 0.5 && tilt[1] > tilt[2] + 0.5);

  snprintf(args, sizeof args, "%s --assist-off thorax,harness,pull,hips,pelvis_pitch=0.5 "
           "--assist-pitch-moment 30 --assist-pitch-damping 40 --out %s/hold2", run0, tmpdir);
  assert_int_equal(run(args, err, sizeof err), 0);
  int ncol, nsp;
  char **names, **snames;
  double *data, *sdata;
  long n = read_coordinates("hold2", &ncol, &names, &data);
  nms_error e;
  snprintf(path, sizeof path, "%s/hold2/speeds.sto", tmpdir);
  long ns = sto_read(path, &nsp, &snames, &sdata, &e);
  assert_int_equal(ns, n);
  int ca = -1, cw = -1;
  for (int c = 0; c < ncol; c++)
    if (!strcmp(names[c], "pelvis_tilt")) ca = c;
  for (int c = 0; c < nsp; c++)
    if (!strcmp(snames[c], "pelvis_tilt")) cw = c;
  assert_true(ca >= 0 && cw >= 0);
  double sum = 0, amax = 0;
  for (long r = 0; r < n - 1; r++) { /* each step's moment, from the sample at its start */
    double a = data[r * ncol + ca] * M_PI / 180, w = sdata[r * nsp + cw] * M_PI / 180;
    sum += -500 * sin(a) - 90 * w + 30;
    amax = fmax(amax, fabs(a));
  }
  double expect = sum / (double)(n - 1), got = summary_num("hold2", "assist_mean_pitch_moment_Nm");
  printf("  half the pitch spring, 40 N m s/rad and 30 N m: mean %.3f N m, from the samples "
         "%.3f (tilt up to %.1f deg)\n", got, expect, amax * 180 / M_PI);
  assert_true(amax > 2 * M_PI / 180); /* the spring is exercised */
  assert_close(got, expect, 0.02 * fabs(expect) + 0.2);
  sto_free_names(names, ncol);
  sto_free_names(snames, nsp);
  free(data);
  free(sdata);
  expect_input_error("simulate --assist-pitch-moment 10 --out x", "needs --assist > 0");
  expect_input_error("simulate --assist 1 --assist-pitch-damping -1 --out x",
                     "--assist-pitch-damping");
  expect_input_error("optimize --assist-pitch-moment 10 --out x", "needs --assist > 0");
  expect_input_error("optimize --assist 1 --assist-pitch-moment 2000 --out x",
                     "--assist-pitch-moment");
  /* the starts' pitch spread: a number in (0, 100], with two starts or more and the aid, and
   * a last start's hold the simulator takes */
  expect_input_error("optimize --assist 1 --starts 3 --start-pitch-spread 0 --out x",
                     "--start-pitch-spread");
  expect_input_error("optimize --assist 1 --starts 3 --start-pitch-spread 101 --out x",
                     "--start-pitch-spread");
  expect_input_error("optimize --assist 1 --start-pitch-spread 5 --out x", "needs --starts >= 2");
  expect_input_error("optimize --starts 3 --start-pitch-spread 5 --out x", "needs --assist > 0");
  expect_input_error("optimize --assist 1 --assist-pitch-moment -700 --starts 9 "
                     "--start-pitch-spread 80 --out x",
                     "would exceed 1000 N m");
}

/* optimize --push: the pushes act in every evaluation.  The best candidate's recorded fall
 * time (history.csv, best_time_s) is the one `simulate` gives its best.par with the same push
 * and the search's fall criteria, a second path through the simulator; without the push the
 * same set falls at another time, so the number shows the push was there. */
static double history_field(const char *dir, int col) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s/history.csv", tmpdir, dir);
  size_t len;
  char *h = slurp(path, &len);
  char *row = strchr(h, '\n');
  if (!row) fail_msg("%s: no generation row", path);
  char *p = row + 1;
  for (int c = 0; c < col; c++) {
    p = strchr(p, ',');
    if (!p) fail_msg("%s: row has no column %d", path, col);
    p++;
  }
  double v = strtod(p, NULL);
  free(h);
  return v;
}

static void test_optimize_push(void **st) {
  (void)st;
  char args[1024], err[4096];
  const char *push = "t=0.1,dur=0.3,fx=-1500";
  const char *crit = "--fall-height 0.8 --fall-tilt 45 --fall-yaw 45 --fall-flight 0.05";
  snprintf(args, sizeof args, "optimize --params params/default.par --assist 1 --stage sagittal "
           "--population 4 --generations 1 --seed 3 --max-time 1 --threads 1 --push %s --out %s/optpush",
           push, tmpdir);
  assert_int_equal(run(args, err, sizeof err), 0);
  double t_eval = history_field("optpush", 7); /* best_time_s */
  double t_with = 0, t_without = 0;
  for (int k = 0; k < 2; k++) {
    snprintf(args, sizeof args, "simulate --params %s/optpush/best.par --assist 1 --hold sagittal "
             "--duration 1 %s %s%s --out %s/optpush-sim%d", tmpdir, crit, k ? "" : "--push ",
             k ? "" : push, tmpdir, k);
    assert_int_equal(run(args, err, sizeof err), 0);
    snprintf(args, sizeof args, "optpush-sim%d", k);
    *(k ? &t_without : &t_with) = summary_num(args, "sim_time_s");
  }
  printf("  the best's evaluation ends at %.4f s; simulate with the push %.4f s, without %.4f s\n",
         t_eval, t_with, t_without);
  assert_close(t_eval, t_with, 1e-9);
  assert_true(fabs(t_without - t_with) > 0.05);
  /* bad pushes: named, exit 2; a push after the evaluations' end could never act */
  expect_input_error("optimize --push t=1,dur=0.2,fq=3 --out x", "option --push #1: field 'fq'");
  expect_input_error("optimize --max-time 2 --push t=1,dur=0.2,fx=5 --push t=2,dur=0.2,fx=5 "
                     "--out x", "option --push #2: field 't'");
  snprintf(args, sizeof args, "optimize --resume %s/optpush --push t=0.1,dur=0.2,fx=5", tmpdir);
  expect_input_error(args, "cannot be combined with --resume");
  /* and the twin's weight and the longest run it records */
  expect_input_error("optimize --twin 0 --out x", "--twin");
  expect_input_error("optimize --twin 101 --out x", "--twin");
  expect_input_error("optimize --twin 5 --max-time 4000 --out x", "at most 3600 s");
}

/* the push protocol on a set that does not walk: it says so and writes perturb.json */
static void test_perturb_needs_a_walker(void **st) {
  char args[1024], err[4096], path[512];
  snprintf(args, sizeof args, "perturb --params params/taga.par --duration 2 --out %s/perturb", tmpdir);
  assert_int_equal(run(args, err, sizeof err), 0);
  snprintf(path, sizeof path, "%s/perturb/perturb.json", tmpdir);
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  char buf[2048];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = 0;
  fclose(f);
  assert_non_null(strstr(buf, "\"base_fell\":\ttrue"));
  expect_input_error("perturb --max-force 5 --out x", "--max-force");
}

int main(void) {
  strcpy(tmpdir, "/tmp/nmsgait_cli_XXXXXX");
  if (!mkdtemp(tmpdir)) return 1;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bad_inputs),
      cmocka_unit_test(test_run_outputs),
      cmocka_unit_test(test_push_direction),
      cmocka_unit_test(test_fall_pelvis),
      cmocka_unit_test(test_fall_twist),
      cmocka_unit_test(test_fall_stall),
      cmocka_unit_test(test_pitch_hold),
      cmocka_unit_test(test_optimize_push),
      cmocka_unit_test(test_perturb_needs_a_walker),
  };
  int rc = cmocka_run_group_tests_name("cli", tests, NULL, NULL);
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmpdir);
  if (system(cmd)) rc = rc ? rc : 1;
  return rc;
}
