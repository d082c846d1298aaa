/* nmsgait optimize: the parameter search (docs/search.md).  Exit codes as the rest of the
 * tool: 0 the search ran, 2 bad input (options, files, a damaged checkpoint), 1 internal. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "assist.h"
#include "io/params.h"
#include "common.h"
#include "nmsgait.h"
#include "search/optimize.h"

#ifdef NMS_MPI
#include <mpi.h>
#endif

#define DEFAULT_MODEL "models/hase2002.xml"
#define DEFAULT_PARAMS "params/default.par"

static void optimize_usage(FILE *f) {
  fputs("usage: nmsgait optimize [--model FILE] [--params START.par] [--algorithm cmaes|ga]\n"
        "                        [--generations N] [--population N] [--threads N] [--seed N]\n"
        "                        [--steps N] [--max-time S] [--sigma S] --out DIR\n"
        "       nmsgait optimize --resume DIR [--generations N] [--threads N]\n"
        "\n"
        "  --algorithm    cmaes (default) or ga\n"
        "  --generations  generations in all (default: the paper's 10000 evaluations / population)\n"
        "  --population   candidates per generation (default: CMA-ES 4 + floor(3 ln n), GA 40)\n"
        "  --threads      evaluation threads (default 0: all cores)\n"
        "  --seed         random seed (default 1); a run is reproducible from it\n"
        "  --steps        heel strikes an evaluation asks for (default 6, the paper's)\n"
        "  --max-time     simulated seconds an evaluation may take (default 6)\n"
        "  --dt S, --integrator heun|rk4   the evaluations' integration (default Heun 0.4 ms)\n"
        "  --stage sagittal|frontal|3d  hold the frontal and transverse DOF (a first stage), the\n"
        "                 transverse DOF only (frontal), or none (3d, default)\n"
        "  --assist L     search aid, not the paper's model: hold the pelvis and thorax upright\n"
        "                 at level L (default 0; the acquisition lowers it stage by stage to 0);\n"
        "                 --assist-off PARTS: these parts off (thorax, pelvis, heading, harness,\n"
        "                 pull, hips, pelvis_pitch: the pelvis spring's pitch part; comma-\n"
        "                 separated; NAME=F takes away the share F of a part);\n"
        "                 --assist-pitch-moment NM, --assist-pitch-damping C: the pitch hold,\n"
        "                 a constant moment NM (N m, + tips the pelvis forward) and a damper C\n"
        "                 (N m s/rad) on the pelvis's pitch (default 0, 0: off)\n"
        "  --fall-height F, --fall-tilt DEG, --fall-yaw DEG   the evaluations' fall criteria:\n"
        "                 pelvis below F of its standing height (default 0.8), thorax over DEG\n"
        "                 from vertical (45), pelvis heading over DEG from +X (45); --fall-flight S:\n"
        "                 both feet off the ground for over S (0.05); --fall-pelvis DEG: the\n"
        "                 pelvis tilted over DEG from upright (off); --fall-twist DEG: the\n"
        "                 lumbar rotation over DEG either way (off); --fall-stall V: the\n"
        "                 pelvis gone forward less than V x 2 s in a 2 s window (m/s; off)\n"
        "  --track CSV    shape the score of falls toward the sagittal leg angles of measured\n"
        "                 walking (data/gait-reference/kinematics.csv), tracked in time;\n"
        "                 --track-cycle S (1.1), --track-weight W (1 per second of tracking;\n"
        "                 among assisted walks tracking has the share W / (W + 2) of the rank),\n"
        "                 --track-sigma RAD (0.3: the RMS error at which a sample earns 1/e),\n"
        "                 --track-limit L (off: a sample's credit is divided by 1 + J / L, J\n"
        "                 the posture's joint-limit load in body weights m, passive.h),\n"
        "                 --track-hips W (off: the hips' ab/adduction and rotation join the\n"
        "                 tracked angles, each with weight W against a sagittal angle's 1),\n"
        "                 --track-pelvis W (off: the pelvis tilt joins them, weight W),\n"
        "                 --track-trunk W (off: the lumbar bending and rotation join them,\n"
        "                 each with weight W)\n"
        "  --rank-cycle DEG  an assisted walk's rank is divided by 1 + c / DEG, c its\n"
        "                 stride-to-stride change (summary's stride_change_deg; off)\n"
        "  --starts K     evaluate each candidate from K initial speeds (x1, 1.1, 0.9, ...) and\n"
        "                 score the mean; a walk must walk from all (default 1)\n"
        "  --start-pitch-spread NM  with --starts K >= 2 and the aid on, start k adds 0, +NM,\n"
        "                 -NM, +2 NM, -2 NM, ... to the pitch hold (--assist-pitch-moment), the\n"
        "                 faster starts the stronger hold: a walk must walk on a hold a little\n"
        "                 stronger and weaker too (in (0, 100] N m; off)\n"
        "  --twin W       stability shaping: the first start runs again with every initial\n"
        "                 speed changed by 1e-6 (--twin-eps); twin_s is the time until the two\n"
        "                 runs differ by 1 deg RMS (--twin-threshold).  No start walks unless\n"
        "                 the first walks and keeps its twin to the end; a fall earns W per\n"
        "                 second of twin_s (in the first start's score: W / K in the mean of\n"
        "                 K starts; every start's with --twin-starts all).  A stable gait\n"
        "                 keeps its twin, a chaotic one loses it within seconds (in (0, 100];\n"
        "                 off)\n"
        "  --twin-eps E    with --twin: the twin's change of each initial speed (rad/s, m/s; in\n"
        "                 (0, 1]; default 1e-6)\n"
        "  --twin-threshold DEG  with --twin: the RMS difference at which the twin has left\n"
        "                 (deg, in (0, 90]; default 1).  Over a 12 s run the defaults pass a\n"
        "                 difference that grows up to roughly 0.9 /s; 1e-3 and 0.1 deg, up to\n"
        "                 roughly 0.1 /s\n"
        "  --twin-starts first|all  with --twin and --starts K: the twin follows the first\n"
        "                 start alone (first, the default) or every start (all: a walk must\n"
        "                 keep its twin from each start, and each start's fall earns its\n"
        "                 own twin's W per second)\n"
        "  --twin-rank R  with --twin: a walk's rank (an assisted walk's, or C) is divided by\n"
        "                 1 + max(r, 0) / R, r its twin's growth rate (1/s; the slope of the\n"
        "                 log difference between 1e-5 and 0.1 deg, as tools/twin.sh fits it),\n"
        "                 so that a walk whose twin grows slower ranks first; one that\n"
        "                 crossed that window in under 10 samples has rank 0 (R in (0,\n"
        "                 100] /s; off)\n"
        "  --push SPEC    a push in every evaluation, from every start, as simulate's --push\n"
        "                 (t, dur, fx, fy, fz, body; e.g. \"t=4,dur=0.2,fx=-60\"; repeatable,\n"
        "                 at most 16; each must start before --max-time): a walk must also\n"
        "                 walk through the pushes (off)\n"
        "  --hold-descent D  with the aid and a pitch hold: the candidates walk on a share of\n"
        "                 the hold (moment and damper; or of what --descent-of names), from 1;\n"
        "                 after a generation in which a\n"
        "                 candidate walked it goes down by D, after 10 on one share without a\n"
        "                 walk up by D / 2; a walk on less of it scores higher (0.9 of a walk's\n"
        "                 rank) and is kept as the best; DIR/best.hold gives the best's share\n"
        "                 (D in (0, 1]; off; with the hold, not with --start-pitch-spread)\n"
        "  --descent-of LIST  with --hold-descent: what the descent takes away, the pitch hold\n"
        "                 (hold) and parts of the aid by their --assist-off names, e.g.\n"
        "                 \"thorax\" or \"hold,thorax\" (a part at its stage level times the\n"
        "                 share; best.hold gives cut_PART, its --assist-off share) (hold)\n"
        "  --descent-walkers F  with --hold-descent: step down only after a generation in\n"
        "                 which at least the share F of the candidates walked, and up after\n"
        "                 10 on one share with fewer (F in (0, 1]; off: one walker)\n"
        "  --ic-update on|off  the paper's initial-condition update: after a generation whose\n"
        "                 best walked, the next starts from the state in the middle of that\n"
        "                 walk (on); or every generation from the start file's initial state\n"
        "                 (off; with --starts K > 1 the file must give one) (on)\n"
        "  --sigma        initial step (CMA-ES), or spread and mutation step (GA), in normalized\n"
        "                 units (default 0.01)\n"
        "  --out DIR      writes DIR/best.par, DIR/history.csv, DIR/checkpoint every generation\n"
        "  --resume DIR   continues the run in DIR from its last completed generation\n",
        f);
}

static int opt_fail(const char *opt, const char *v, const char *what) {
  fprintf(stderr, "nmsgait optimize: option %s: '%s' %s\n", opt, v, what);
  return NMS_ERR_INPUT;
}

/* a shaping option that works on the tracking: without --track, the message and
 * NMS_ERR_INPUT, else 0 */
static int needs_track(const nms_optimize_options *o, const char *opt, const char *why) {
  if (o->walk.track.on) return 0;
  fprintf(stderr, "nmsgait optimize: option %s: %s, so it needs --track CSV\n", opt, why);
  return NMS_ERR_INPUT;
}

/* a reference that did not read: the message, naming the option, and NMS_ERR_INPUT */
static int read_fail(const char *opt, const nms_error *e) {
  fprintf(stderr, "nmsgait optimize: option %s: %s\n", opt, e->msg);
  return NMS_ERR_INPUT;
}

/* the --push specs on the model's bodies into w->sim.push; each must act within the
 * evaluations (start before max_time_s): on error the message, naming the push, and -1 */
static int parse_pushes(const nms_model *m, const char *const *spec, int n, nms_walk_options *w) {
  w->sim.npush = n;
  for (int i = 0; i < n; i++) {
    char where[64];
    nms_error perr = {0};
    snprintf(where, sizeof where, "option --push #%d", i + 1);
    if (nms_push_parse(m, spec[i], where, &w->sim.push[i], &perr)) {
      fprintf(stderr, "nmsgait optimize: %s\n", perr.msg);
      return -1;
    }
    if (!(w->sim.push[i].t_s < w->max_time_s)) {
      fprintf(stderr, "nmsgait optimize: %s: field 't': %g s is not before the evaluations' end "
                      "(--max-time %g s): the push would never act\n",
              where, w->sim.push[i].t_s, w->max_time_s);
      return -1;
    }
  }
  return 0;
}

static int parse_long(const char *opt, const char *v, long lo, long hi, long *out) {
  char *end;
  errno = 0;
  long x = strtol(v, &end, 10);
  if (end == v || *end || errno == ERANGE || x < lo || x > hi) {
    fprintf(stderr, "nmsgait optimize: option %s: '%s' is not an integer in %ld..%ld\n", opt, v,
            lo, hi);
    return -1;
  }
  *out = x;
  return 0;
}

static int parse_pos(const char *opt, const char *v, double hi, double *out) {
  char *end;
  errno = 0;
  double x = strtod(v, &end);
  if (end == v || *end || errno == ERANGE || !isfinite(x) || !(x > 0) || x > hi) {
    fprintf(stderr, "nmsgait optimize: option %s: '%s' is not a number in (0, %g]\n", opt, v, hi);
    return -1;
  }
  *out = x;
  return 0;
}


/* absolute path when it resolves, else the path as given */
static void store_path(char *dst, size_t cap, const char *path) {
  char abs[PATH_MAX];
  const char *s = realpath(path, abs) && strlen(abs) < cap ? abs : path;
  size_t n = strlen(s) < cap ? strlen(s) : cap - 1;
  memcpy(dst, s, n);
  dst[n] = '\0';
}

typedef struct {
  int released; /* MPI: the worker ranks were told to go (or to quit) */
} cli_ctx;

#ifdef NMS_MPI
/* rank 0 -> workers: go (with the model path and threads) or quit */
static void mpi_release(cli_ctx *c, int go, const char *model_path, int threads) {
  if (c->released) return;
  c->released = 1;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size <= 1) return;
  int info[2] = {go, threads};
  char path[1024] = "";
  if (go) snprintf(path, sizeof path, "%s", model_path);
  MPI_Bcast(info, 2, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Bcast(path, sizeof path, MPI_CHAR, 0, MPI_COMM_WORLD);
}

static int mpi_worker_main(void) {
  int info[2];
  char path[1024];
  MPI_Bcast(info, 2, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Bcast(path, sizeof path, MPI_CHAR, 0, MPI_COMM_WORLD);
  if (!info[0]) return 0;
  nms_error err = {0};
  nms_model *m = nms_model_load(path, &err);
  if (!m) {
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    fprintf(stderr, "nmsgait optimize (rank %d): %s\n", rank, err.msg);
    MPI_Abort(MPI_COMM_WORLD, NMS_ERR_INPUT);
    return NMS_ERR_INPUT;
  }
  int rc = nms_optimize_mpi_worker(m, info[1], &err);
  nms_model_free(m);
  return rc ? NMS_ERR_INTERNAL : 0;
}
#else
static void mpi_release(cli_ctx *c, int go, const char *model_path, int threads) {
  (void)go, (void)model_path, (void)threads;
  c->released = 1;
}
#endif

static void report(const nms_optimize_result *r, const char *dir) {
  printf("optimize: %d generations (%d new), %ld evaluations of %d parameters, population %d, "
         "%.2f evaluations/s\n",
         r->generations, r->generations - r->resumed_from, r->evaluations, r->dimension,
         r->population, r->evals_per_s);
  if (r->best.walked)
    printf("best score %.10g: walks %d steps, %.2f m in %.2f s; S %.4g, D %.4g, C %.4g\n",
           r->best_score, r->best.steps, r->best.distance_m, r->best.time_s,
           r->best.specific_power, r->best.tension_rate, r->best.criterion);
  else
    printf("best score %.10g: falls after %d steps, %.2f m in %.2f s (no candidate walked yet)\n",
           r->best_score, r->best.steps, r->best.distance_m, r->best.time_s);
  /* the twin, where the best was evaluated with it in this session (a checkpoint keeps
   * neither figure) */
  if (r->twin_on && isfinite(r->best.twin_s)) {
    printf("the best's twin (its first start): kept %.4g s", r->best.twin_s);
    if (isfinite(r->best.twin_rate_per_s))
      printf(", the difference growing at %.4g /s\n", r->best.twin_rate_per_s);
    else /* (+inf: it crossed the window too fast; NaN: it stayed below it) */
      printf(", %s (fewer than %d samples between %g and %g deg)\n",
             r->best.twin_rate_per_s > 0 ? "the difference growing too fast to fit"
                                         : "no growth fitted",
             NMS_TWIN_RATE_MIN_SAMPLES, NMS_TWIN_RATE_LO_DEG, NMS_TWIN_RATE_HI_DEG);
    if (r->twin_every_start)
      printf("(every start ran its own twin, and each start's rank was divided by its own "
             "growth)\n");
  }
  if (r->hold_descent > 0) {
    char what[128];
    nms_descent_format(r->descent_of, what, sizeof what);
    printf("the best's share of the descended aid (%s): %.6g (best.hold); the next "
           "generation's: %.6g\n", what, r->best.hold_share, r->hold_share);
  }
  if (r->failed_evaluations)
    printf("%ld evaluations failed (scored -inf; see the messages above)\n", r->failed_evaluations);
  printf("outputs in %s/ (best.par, history.csv, checkpoint)\n", dir);
}

static int optimize_main(int argc, char **argv, cli_ctx *ctx) {
  const char *model_path = NULL, *params_path = NULL, *out_dir = NULL, *resume_dir = NULL;
  nms_optimize_options o;
  nms_optimize_options_default(&o);
  int given_run_opt = 0;          /* an option that --resume takes from the checkpoint */
  const char *run_opt_name = NULL;
  const char *track_csv = NULL;    /* --track, read again for --track-hips */
  double track_hips = 0.0, track_pelvis = 0.0, track_trunk = 0.0;
  long generations = 0, threads = 0;
  const char *push_spec[NMS_MAX_PUSH]; /* --push, parsed once the model is loaded */
  int npush = 0;
  const char *twin_tuned = NULL;   /* --twin-eps or --twin-threshold, the last given */
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      optimize_usage(stdout);
      return 0;
    }
    static const char *const known[] = {"--model", "--params", "--algorithm", "--generations",
                                        "--population", "--threads", "--seed", "--steps",
                                        "--max-time", "--sigma", "--out", "--resume",
                                        "--dt", "--integrator", "--stage", "--assist",
                                        "--fall-height", "--fall-tilt", "--fall-yaw",
                                        "--fall-pelvis", "--fall-twist", "--fall-stall",
                                        "--fall-flight", "--track", "--track-cycle",
                                        "--track-weight", "--track-sigma", "--track-limit",
                                        "--track-hips", "--track-pelvis", "--track-trunk",
                                        "--rank-cycle", "--starts", "--start-pitch-spread",
                                        "--assist-off", "--assist-pitch-moment",
                                        "--assist-pitch-damping", "--push", "--twin",
                                        "--twin-starts", "--twin-eps", "--twin-threshold",
                                        "--twin-rank",
                                        "--hold-descent", "--descent-of",
                                        "--descent-walkers", "--ic-update"};
    int ok = 0;
    for (size_t k = 0; k < sizeof known / sizeof *known; k++) ok |= !strcmp(a, known[k]);
    if (!ok) {
      fprintf(stderr, "nmsgait optimize: unknown option '%s' (see nmsgait optimize --help)\n", a);
      return NMS_ERR_INPUT;
    }
    if (i + 1 >= argc) {
      fprintf(stderr, "nmsgait optimize: option %s needs a value\n", a);
      return NMS_ERR_INPUT;
    }
    const char *v = argv[++i];
    long x;
    double d;
    if (strcmp(a, "--generations") && strcmp(a, "--threads") && strcmp(a, "--resume")) {
      given_run_opt = 1;
      run_opt_name = a;
    }
    if (!strcmp(a, "--model")) model_path = v;
    else if (!strcmp(a, "--params")) params_path = v;
    else if (!strcmp(a, "--out")) out_dir = v;
    else if (!strcmp(a, "--resume")) resume_dir = v;
    else if (!strcmp(a, "--algorithm")) {
      if (!strcmp(v, "cmaes")) o.algorithm = NMS_ALG_CMAES;
      else if (!strcmp(v, "ga")) o.algorithm = NMS_ALG_GA;
      else return opt_fail(a, v, "is not cmaes or ga");
    } else if (!strcmp(a, "--generations")) {
      if (parse_long(a, v, 1, NMS_OPT_MAX_GENERATIONS, &generations)) return NMS_ERR_INPUT;
    } else if (!strcmp(a, "--population")) {
      if (parse_long(a, v, 4, 512, &x)) return NMS_ERR_INPUT;
      o.population = (int)x;
    } else if (!strcmp(a, "--threads")) {
      if (parse_long(a, v, 0, 256, &threads)) return NMS_ERR_INPUT;
    } else if (!strcmp(a, "--seed")) {
      char *end;
      errno = 0;
      unsigned long long s = strtoull(v, &end, 10);
      if (end == v || *end || errno == ERANGE || v[0] == '-')
        return opt_fail(a, v, "is not an unsigned integer");
      o.seed = (uint64_t)s;
    } else if (!strcmp(a, "--steps")) {
      if (parse_long(a, v, 1, 1000, &x)) return NMS_ERR_INPUT;
      o.walk.steps = (int)x;
    } else if (!strcmp(a, "--max-time")) {
      if (parse_pos(a, v, 1e5, &d)) return NMS_ERR_INPUT;
      o.walk.max_time_s = d;
    } else if (!strcmp(a, "--sigma")) {
      if (parse_pos(a, v, 10, &d)) return NMS_ERR_INPUT;
      o.sigma0 = d;
    } else if (!strcmp(a, "--dt")) {
      if (parse_pos(a, v, 0.01, &d)) return NMS_ERR_INPUT;
      o.walk.sim.dt_s = d;
    } else if (!strcmp(a, "--assist") || !strcmp(a, "--fall-height") || !strcmp(a, "--fall-tilt") ||
               !strcmp(a, "--fall-yaw") || !strcmp(a, "--fall-flight") ||
               !strcmp(a, "--fall-pelvis") || !strcmp(a, "--fall-twist") ||
               !strcmp(a, "--fall-stall")) {
      char *end;
      errno = 0;
      d = strtod(v, &end);
      int bad = end == v || *end || errno == ERANGE || !isfinite(d) || d < 0;
      if (!strcmp(a, "--assist")) bad |= d > 10, o.walk.sim.assist = d;
      if (!strcmp(a, "--fall-height")) bad |= d >= 1, o.walk.sim.fall_height_frac = d;
      if (!strcmp(a, "--fall-tilt")) bad |= d > 180, o.walk.sim.fall_tilt_deg = d;
      if (!strcmp(a, "--fall-yaw")) bad |= d > 180, o.walk.sim.fall_yaw_deg = d;
      if (!strcmp(a, "--fall-pelvis")) bad |= d > 180, o.walk.sim.fall_pelvis_deg = d;
      if (!strcmp(a, "--fall-twist")) bad |= d > 180, o.walk.sim.fall_twist_deg = d;
      if (!strcmp(a, "--fall-flight")) bad |= d > 1e6, o.walk.sim.fall_flight_s = d;
      if (!strcmp(a, "--fall-stall")) bad |= d > 100, o.walk.sim.fall_stall_mps = d;
      if (bad) return opt_fail(a, v, !strcmp(a, "--assist")        ? "is not in [0, 10]"
                                     : !strcmp(a, "--fall-height") ? "is not in [0, 1)"
                                     : !strcmp(a, "--fall-flight") ? "is not a time >= 0 s"
                                     : !strcmp(a, "--fall-stall")  ? "is not in [0, 100] m/s"
                                                                   : "is not in [0, 180] deg");
    } else if (!strcmp(a, "--assist-pitch-moment") || !strcmp(a, "--assist-pitch-damping")) {
      char *end;
      errno = 0;
      d = strtod(v, &end);
      int moment = !strcmp(a, "--assist-pitch-moment");
      if (end == v || *end || errno == ERANGE || !(fabs(d) <= 1000) || (!moment && d < 0))
        return opt_fail(a, v, moment ? "is not in [-1000, 1000] N m" : "is not in [0, 1000] N m s/rad");
      if (moment) o.walk.sim.assist_pitch_moment_Nm = d;
      else o.walk.sim.assist_pitch_damping = d;
    } else if (!strcmp(a, "--assist-off")) {
      nms_error aerr = {0};
      if (assist_parse_off(v, o.walk.sim.assist_cut, &aerr)) {
        fprintf(stderr, "nmsgait optimize: option --assist-off: %s\n", aerr.msg);
        return NMS_ERR_INPUT;
      }
    } else if (!strcmp(a, "--track")) {
      nms_error terr = {0};
      double cyc = o.walk.track.cycle_s, w = o.walk.track.weight, sg = o.walk.track.sigma_rad;
      track_csv = v;
      if (nms_track_read(v, &o.walk.track, &terr)) {
        fprintf(stderr, "nmsgait optimize: option --track: %s\n", terr.msg);
        return NMS_ERR_INPUT;
      }
      if (cyc > 0) o.walk.track.cycle_s = cyc;
      if (w > 0) o.walk.track.weight = w;
      if (sg > 0) o.walk.track.sigma_rad = sg;
    } else if (!strcmp(a, "--starts")) {
      if (parse_long(a, v, 1, 9, &x)) return NMS_ERR_INPUT;
      o.walk.starts = (int)x;
    } else if (!strcmp(a, "--twin")) {
      if (parse_pos(a, v, 100, &d)) return NMS_ERR_INPUT;
      o.walk.twin.weight = d;
    } else if (!strcmp(a, "--twin-eps")) {
      if (parse_pos(a, v, 1.0, &d)) return NMS_ERR_INPUT;
      o.walk.twin.eps = d;
      twin_tuned = a;
    } else if (!strcmp(a, "--twin-threshold")) {
      if (parse_pos(a, v, 90.0, &d)) return NMS_ERR_INPUT;
      o.walk.twin.threshold_rad = d * M_PI / 180.0;
      twin_tuned = a;
    } else if (!strcmp(a, "--twin-starts")) {
      if (strcmp(v, "first") && strcmp(v, "all")) {
        fprintf(stderr, "nmsgait optimize: option --twin-starts: '%s' is neither first nor all\n", v);
        return NMS_ERR_INPUT;
      }
      o.walk.twin_every_start = !strcmp(v, "all");
    } else if (!strcmp(a, "--twin-rank")) {
      if (parse_pos(a, v, NMS_TWIN_RATE_REF_MAX, &d)) return NMS_ERR_INPUT;
      o.walk.twin_rate_ref_per_s = d;
    } else if (!strcmp(a, "--hold-descent")) {
      if (parse_pos(a, v, 1.0, &d)) return NMS_ERR_INPUT;
      o.walk.hold_descent = d;
    } else if (!strcmp(a, "--descent-walkers")) {
      if (parse_pos(a, v, 1.0, &d)) return NMS_ERR_INPUT;
      o.walk.descent_walk_frac = d;
    } else if (!strcmp(a, "--ic-update")) {
      if (strcmp(v, "on") && strcmp(v, "off")) {
        fprintf(stderr, "nmsgait optimize: option --ic-update: '%s' is neither on nor off\n", v);
        return NMS_ERR_INPUT;
      }
      o.walk.ic_update_off = !strcmp(v, "off");
    } else if (!strcmp(a, "--descent-of")) {
      nms_error derr;
      if (nms_descent_parse(v, &o.walk.descent_of, &derr)) {
        fprintf(stderr, "nmsgait optimize: option --descent-of: %s\n", derr.msg);
        return NMS_ERR_INPUT;
      }
    } else if (!strcmp(a, "--push")) {
      if (npush == NMS_MAX_PUSH) return opt_fail(a, v, "is one push too many (at most 16)");
      push_spec[npush++] = v;
    } else if (!strcmp(a, "--start-pitch-spread")) {
      if (parse_pos(a, v, 100, &d)) return NMS_ERR_INPUT;
      o.walk.start_pitch_spread_Nm = d;
    } else if (!strcmp(a, "--track-cycle")) {
      if (parse_pos(a, v, 10, &d)) return NMS_ERR_INPUT;
      o.walk.track.cycle_s = d;
    } else if (!strcmp(a, "--track-weight")) {
      if (parse_pos(a, v, 100, &d)) return NMS_ERR_INPUT;
      o.walk.track.weight = d;
    } else if (!strcmp(a, "--track-sigma")) {
      if (parse_pos(a, v, 10, &d)) return NMS_ERR_INPUT;
      o.walk.track.sigma_rad = d;
    } else if (!strcmp(a, "--track-limit")) {
      if (parse_pos(a, v, 100, &d)) return NMS_ERR_INPUT;
      o.walk.limit_ref_bw_m = d;
    } else if (!strcmp(a, "--rank-cycle")) {
      if (parse_pos(a, v, 180, &d)) return NMS_ERR_INPUT;
      o.walk.cycle_ref_rad = d * M_PI / 180.0;
    } else if (!strcmp(a, "--track-hips")) {
      if (parse_pos(a, v, 100, &d)) return NMS_ERR_INPUT;
      track_hips = d;
    } else if (!strcmp(a, "--track-pelvis")) {
      if (parse_pos(a, v, 100, &d)) return NMS_ERR_INPUT;
      track_pelvis = d;
    } else if (!strcmp(a, "--track-trunk")) {
      if (parse_pos(a, v, 100, &d)) return NMS_ERR_INPUT;
      track_trunk = d;
    } else if (!strcmp(a, "--stage")) {
      if (!strcmp(v, "sagittal")) o.walk.sim.locked = NMS_LOCK_SAGITTAL;
      else if (!strcmp(v, "frontal")) o.walk.sim.locked = NMS_LOCK_TRANSVERSE;
      else if (!strcmp(v, "3d")) o.walk.sim.locked = 0;
      else return opt_fail(a, v, "is not sagittal, frontal or 3d");
    } else if (!strcmp(a, "--integrator")) {
      if (!strcmp(v, "heun")) o.walk.sim.integrator = NMS_HEUN;
      else if (!strcmp(v, "rk4")) o.walk.sim.integrator = NMS_RK4;
      else return opt_fail(a, v, "is not heun or rk4");
    }
  }
  o.threads = (int)threads;
  if ((o.walk.sim.assist_pitch_moment_Nm != 0 || o.walk.sim.assist_pitch_damping != 0) &&
      !(o.walk.sim.assist > 0)) {
    fprintf(stderr, "nmsgait optimize: options --assist-pitch-moment, --assist-pitch-damping: the "
                    "pitch hold is a part of the aid and needs --assist > 0\n");
    return NMS_ERR_INPUT;
  }
  char dwhy[256];
  if (nms_descent_check(&o.walk, dwhy, sizeof dwhy)) {
    fprintf(stderr, "nmsgait optimize: option %s\n", dwhy);
    return NMS_ERR_INPUT;
  }
  if (o.walk.twin_rate_ref_per_s > 0 && !(o.walk.twin.weight > 0)) {
    fprintf(stderr, "nmsgait optimize: option --twin-rank: it needs the twin (--twin W)\n");
    return NMS_ERR_INPUT;
  }
  if (twin_tuned && !(o.walk.twin.weight > 0)) {
    fprintf(stderr, "nmsgait optimize: option %s: it needs the twin (--twin W)\n", twin_tuned);
    return NMS_ERR_INPUT;
  }
  if (o.walk.twin_every_start && (!(o.walk.twin.weight > 0) || o.walk.starts < 2)) {
    fprintf(stderr, "nmsgait optimize: option --twin-starts all: it needs %s\n",
            !(o.walk.twin.weight > 0) ? "the twin (--twin W)" : "more than one start (--starts K)");
    return NMS_ERR_INPUT;
  }
  if (o.walk.twin.weight > 0 && o.walk.max_time_s > NMS_TWIN_MAX_TIME_S) {
    fprintf(stderr, "nmsgait optimize: option --twin: the twin records a start's run, "
                    "at most %g s (--max-time %g)\n", NMS_TWIN_MAX_TIME_S, o.walk.max_time_s);
    return NMS_ERR_INPUT;
  }
  if (o.walk.start_pitch_spread_Nm > 0) {
    /* the hold the last start gets (the largest shift) must be one the simulator takes
     * (|moment| <= 1000) */
    int K = o.walk.starts;
    double top = fabs(o.walk.sim.assist_pitch_moment_Nm) + fabs(nms_walk_start_pitch(&o.walk, K - 1));
    if (K < 2 || !(o.walk.sim.assist > 0) || top > 1000) {
      fprintf(stderr, "nmsgait optimize: option --start-pitch-spread: %s\n",
              K < 2 ? "it shifts the pitch hold of the starts after the first and needs --starts >= 2"
              : !(o.walk.sim.assist > 0) ? "the pitch hold is a part of the aid and needs --assist > 0"
                                         : "the starts' pitch hold would exceed 1000 N m");
      return NMS_ERR_INPUT;
    }
  }
  {
    /* a walk's minimum distance and duration scale with the steps asked for, at the default
     * per-step values of nms_walk_options_default */
    nms_walk_options def;
    nms_walk_options_default(&def);
    o.walk.min_distance_m = def.min_distance_m / def.steps * o.walk.steps;
    o.walk.min_time_s = def.min_time_s / def.steps * o.walk.steps;
  }
  nms_error terr = {0};
  if (track_hips > 0) {
    if (needs_track(&o, "--track-hips", "it adds angles to the tracking")) return NMS_ERR_INPUT;
    if (nms_track_hips_read(track_csv, track_hips, &o.walk.track_hips, &terr))
      return read_fail("--track-hips", &terr);
  }
  if (track_pelvis > 0) {
    if (needs_track(&o, "--track-pelvis", "it adds an angle to the tracking"))
      return NMS_ERR_INPUT;
    if (nms_track_pelvis_read(track_csv, track_pelvis, &o.walk.track_pelvis, &terr))
      return read_fail("--track-pelvis", &terr);
  }
  if (track_trunk > 0) {
    if (needs_track(&o, "--track-trunk", "it adds angles to the tracking")) return NMS_ERR_INPUT;
    if (nms_track_trunk_read(track_csv, track_trunk, &o.walk.track_trunk, &terr))
      return read_fail("--track-trunk", &terr);
  }
  if (o.walk.limit_ref_bw_m > 0 &&
      needs_track(&o, "--track-limit", "it divides the tracking credit"))
    return NMS_ERR_INPUT;
  nms_error err = {0};
  nms_optimize_result res;

  if (resume_dir) {
    if (given_run_opt) {
      fprintf(stderr, "nmsgait optimize: option %s cannot be combined with --resume (the run's "
                      "options are stored in the checkpoint; only --generations and --threads "
                      "may be given)\n", run_opt_name);
      return NMS_ERR_INPUT;
    }
    nms_optimize_options stored;
    int done = 0;
    if (nms_optimize_peek(resume_dir, &stored, &done, &err)) {
      fprintf(stderr, "nmsgait optimize: --resume %s: %s\n", resume_dir, err.msg);
      return err.code ? err.code : NMS_ERR_INPUT;
    }
    if (generations && generations < done) {
      fprintf(stderr, "nmsgait optimize: option --generations: %ld is below the %d generations "
                      "already done in %s\n", generations, done, resume_dir);
      return NMS_ERR_INPUT;
    }
    nms_model *m = nms_model_load(stored.model_path, &err);
    if (!m) {
      fprintf(stderr, "nmsgait optimize: model of the run in %s: %s\n", resume_dir, err.msg);
      return err.code ? err.code : NMS_ERR_INPUT;
    }
    mpi_release(ctx, 1, stored.model_path, o.threads);
    int rc = nms_optimize_resume(m, resume_dir, (int)generations, &o, &res, &err);
    nms_model_free(m);
    if (rc) {
      fprintf(stderr, "nmsgait optimize: %s\n", err.msg);
      return err.code ? err.code : NMS_ERR_INTERNAL;
    }
    report(&res, resume_dir);
    return 0;
  }

  if (!out_dir) {
    fprintf(stderr, "nmsgait optimize: --out DIR is required (or --resume DIR)\n");
    return NMS_ERR_INPUT;
  }
  char ck[2100];
  struct stat sb;
  snprintf(ck, sizeof ck, "%s/checkpoint", out_dir);
  if (stat(ck, &sb) == 0) {
    fprintf(stderr, "nmsgait optimize: option --out: %s already holds a run (%s); continue it "
                    "with --resume %s or choose another directory\n", out_dir, ck, out_dir);
    return NMS_ERR_INPUT;
  }
  o.generations = (int)generations;
  char buf[2][1100];
  if (!model_path) model_path = cli_find_default(DEFAULT_MODEL, buf[0], sizeof buf[0]);
  if (!params_path) params_path = cli_find_default(DEFAULT_PARAMS, buf[1], sizeof buf[1]);
  nms_params *start = malloc(sizeof *start);
  if (!start) return NMS_ERR_INTERNAL;
  if (nms_params_read(params_path, start, &err)) {
    fprintf(stderr, "nmsgait optimize: %s\n", err.msg);
    free(start);
    return err.code ? err.code : NMS_ERR_INPUT;
  }
  int n = 0;
  for (int k = 0; k < NMS_NSEARCH; k++) n += start->searched[k] != 0;
  if (!n) {
    fprintf(stderr, "nmsgait optimize: %s: every parameter is fixed; nothing to search\n",
            params_path);
    free(start);
    return NMS_ERR_INPUT;
  }
  nms_model *m = nms_model_load(model_path, &err);
  if (!m) {
    fprintf(stderr, "nmsgait optimize: %s\n", err.msg);
    free(start);
    return err.code ? err.code : NMS_ERR_INPUT;
  }
  if (parse_pushes(m, push_spec, npush, &o.walk)) {
    nms_model_free(m);
    free(start);
    return NMS_ERR_INPUT;
  }
  store_path(o.model_path, sizeof o.model_path, model_path);
  store_path(o.params_path, sizeof o.params_path, params_path);
  mpi_release(ctx, 1, o.model_path, o.threads);
  int rc = nms_optimize(m, start, &o, out_dir, &res, &err);
  nms_model_free(m);
  free(start);
  if (rc) {
    fprintf(stderr, "nmsgait optimize: %s\n", err.msg);
    return err.code ? err.code : NMS_ERR_INTERNAL;
  }
  report(&res, out_dir);
  return 0;
}

int cmd_optimize(int argc, char **argv) {
  cli_ctx ctx = {0};
#ifdef NMS_MPI
  int init = 0, rank = 0;
  MPI_Initialized(&init);
  if (!init) MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) {
    int rc = mpi_worker_main();
    MPI_Finalize();
    return rc;
  }
#endif
  int rc = optimize_main(argc, argv, &ctx);
#ifdef NMS_MPI
  if (!ctx.released) mpi_release(&ctx, 0, NULL, 0);
  else nms_optimize_mpi_stop();
  MPI_Finalize();
#else
  (void)ctx;
#endif
  return rc;
}
