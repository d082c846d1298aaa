/* nmsgait: command-line front end.  It parses options and reports; the library does the
 * work.  Exit codes: 0 the run happened (a fall is a result), 2 bad input, 1 internal error. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "assist.h"
#include "bench.h"
#include "common.h"
#include "nmsgait.h"
#include "perturb.h"

int cmd_optimize(int argc, char **argv); /* cli/optimize.c */
int cmd_report(int argc, char **argv);   /* cli/report.c */
int cmd_reach(int argc, char **argv);    /* cli/reach.c */
#define DEFAULT_MODEL "models/hase2002.xml"
#define DEFAULT_PARAMS "params/default.par"

static void usage(FILE *f) {
  fputs("usage: nmsgait simulate [--model FILE] [--params FILE] [--duration S] [--push SPEC]...\n"
        "                        [--integrator heun|rk4] [--dt S] [--friction MU]\n"
        "                        [--output-rate HZ] [--hold sagittal] [--so-per-step] [--report]\n"
        "                        [--assist LEVEL] [--fall-height FRAC] [--fall-tilt DEG]\n"
        "                        [--fall-yaw DEG] [--fall-flight S] [--fall-pelvis DEG]\n"
        "                        [--fall-twist DEG] [--fall-stall V] [--assist-off PARTS]\n"
        "                        [--assist-pitch-moment NM] [--assist-pitch-damping C] --out DIR\n"
        "       nmsgait bench [--json] [--accuracy] [--model FILE] [--params FILE] [--sim-seconds S]\n"
        "       nmsgait optimize [--params START.par] [--algorithm cmaes|ga] ... --out DIR  (optimize --help)\n"
        "       nmsgait report RUN_DIR   (figures, gait table, 3-D playback of a run)\n"
        "       nmsgait perturb [--params FILE] --out DIR   (push protocol and slopes)\n"
        "       nmsgait reach RUN_DIR   (the muscle groups' reach over a run's postures)\n"
        "       nmsgait --help\n"
        "\n"
        "  --push SPEC   comma-separated key=value: t (start, s), dur (s), fx, fy, fz (N, global\n"
        "                frame), body (segment, default pelvis); e.g. \"t=10,dur=0.2,fy=80\"\n"
        "  --friction MU Coulomb limit on the ground springs (default off, as in the paper)\n"
        "  --hold sagittal|transverse  hold the frontal and transverse DOF (the search's sagittal\n"
        "                stage) or the transverse ones (its frontal stage)\n"
        "  --so-per-step  static optimization once per step, as the paper (default: every\n"
        "                evaluation)\n"
        "  --assist LEVEL  search aid, not the paper's model: hold the pelvis and thorax upright\n"
        "                with a world-frame spring (1 = full; default 0, off; docs/acquisition.md)\n"
        "  --fall-height FRAC  a fall is the pelvis below FRAC of its standing height (default 0.5)\n"
        "  --fall-tilt DEG  a fall is also the thorax tilted over DEG from vertical (default off)\n"
        "  --fall-yaw DEG  ... or the pelvis heading over DEG from +X (default off)\n"
        "  --fall-pelvis DEG  ... or the pelvis tilted over DEG from upright (default off)\n"
        "  --fall-twist DEG  ... or the lumbar rotation over DEG either way (default off)\n"
        "  --fall-stall V  ... or the pelvis gone forward less than V x 2 s in a 2 s window\n"
        "                (m/s; windows from t = 0; default off)\n"
        "  --fall-flight S  ... or both feet off the ground for over S seconds (default off)\n"
        "  --assist-off PARTS  with --assist: these parts of the aid off, comma-separated:\n"
        "                thorax, pelvis, heading, harness, pull, hips, pelvis_pitch (the\n"
        "                pelvis spring's pitch part alone) (default none); NAME=F takes away\n"
        "                the share F of a part (hips=0.5: the hip springs at half)\n"
        "  --assist-pitch-moment NM, --assist-pitch-damping C  with --assist: the pitch hold, a\n"
        "                constant moment NM (N m, + tips the pelvis forward) and a damper C\n"
        "                (N m s/rad) on the pelvis's pitch, at these values (default 0, 0: off)\n",
        f);
}

static int fail_input(const char *msg) {
  fprintf(stderr, "nmsgait: %s\n", msg);
  return NMS_ERR_INPUT;
}

static int parse_double(const char *opt, const char *s, double *out) {
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || *end || errno == ERANGE || !isfinite(v)) {
    fprintf(stderr, "nmsgait: option %s: '%s' is not a number\n", opt, s);
    return -1;
  }
  *out = v;
  return 0;
}


/* The model and the parameters, from the given paths or the defaults.  Returns 0, or the exit
 * code after printing the error. */
static int load_inputs(const char *model_path, const char *params_path, nms_model **m,
                       nms_controller **ctrl) {
  char buf[2][1100];
  if (!model_path) model_path = cli_find_default(DEFAULT_MODEL, buf[0], sizeof buf[0]);
  if (!params_path) params_path = cli_find_default(DEFAULT_PARAMS, buf[1], sizeof buf[1]);
  nms_error err = {0};
  *m = NULL;
  *ctrl = nms_controller_load(params_path, &err);
  if (*ctrl) *m = nms_model_load(model_path, &err);
  if (!*m) {
    fprintf(stderr, "nmsgait: %s\n", err.msg);
    nms_controller_free(*ctrl);
    *ctrl = NULL;
    return err.code ? err.code : NMS_ERR_INTERNAL;
  }
  return 0;
}

static int cmd_simulate(int argc, char **argv) {
  const char *model_path = NULL, *params_path = NULL, *out_dir = NULL;
  int want_report = 0;
  const char *push_spec[NMS_MAX_PUSH];
  int npush = 0;
  nms_options opt;
  nms_options_default(&opt);
  double rate_hz = 1.0 / opt.output_dt_s;
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage(stdout);
      return 0;
    }
    if (!strcmp(a, "--report")) {
      want_report = 1;
      continue;
    }
    if (!strcmp(a, "--so-per-step")) {
      opt.so_per_step = 1;
      continue;
    }
    int known = !strcmp(a, "--model") || !strcmp(a, "--params") || !strcmp(a, "--duration") ||
                !strcmp(a, "--push") || !strcmp(a, "--out") || !strcmp(a, "--integrator") ||
                !strcmp(a, "--dt") || !strcmp(a, "--friction") || !strcmp(a, "--output-rate") ||
                !strcmp(a, "--hold") || !strcmp(a, "--assist") || !strcmp(a, "--fall-height") ||
                !strcmp(a, "--fall-tilt") || !strcmp(a, "--fall-yaw") || !strcmp(a, "--fall-flight") ||
                !strcmp(a, "--fall-pelvis") || !strcmp(a, "--fall-twist") ||
                !strcmp(a, "--fall-stall") || !strcmp(a, "--assist-off") ||
                !strcmp(a, "--assist-pitch-moment") || !strcmp(a, "--assist-pitch-damping");
    if (!known) {
      fprintf(stderr, "nmsgait simulate: unknown option '%s' (see nmsgait --help)\n", a);
      return NMS_ERR_INPUT;
    }
    if (i + 1 >= argc) {
      fprintf(stderr, "nmsgait simulate: option %s needs a value\n", a);
      return NMS_ERR_INPUT;
    }
    const char *v = argv[++i];
    if (!strcmp(a, "--model")) model_path = v;
    else if (!strcmp(a, "--params")) params_path = v;
    else if (!strcmp(a, "--out")) out_dir = v;
    else if (!strcmp(a, "--hold")) {
      if (!strcmp(v, "sagittal")) opt.locked = NMS_LOCK_SAGITTAL;
      else if (!strcmp(v, "transverse")) opt.locked = NMS_LOCK_TRANSVERSE;
      else if (!strcmp(v, "none")) opt.locked = 0;
      else {
        fprintf(stderr, "nmsgait simulate: option --hold: '%s' is not sagittal, transverse or none\n", v);
        return NMS_ERR_INPUT;
      }
    } else if (!strcmp(a, "--assist-off")) {
      nms_error aerr = {0};
      if (assist_parse_off(v, opt.assist_cut, &aerr)) {
        fprintf(stderr, "nmsgait simulate: option --assist-off: %s\n", aerr.msg);
        return NMS_ERR_INPUT;
      }
    } else if (!strcmp(a, "--push")) {
      if (npush == NMS_MAX_PUSH) return fail_input("option --push: at most 16 pushes");
      push_spec[npush++] = v;
    } else if (!strcmp(a, "--integrator")) {
      if (!strcmp(v, "heun")) opt.integrator = NMS_HEUN;
      else if (!strcmp(v, "rk4")) opt.integrator = NMS_RK4;
      else {
        fprintf(stderr, "nmsgait simulate: option --integrator: '%s' is not heun or rk4\n", v);
        return NMS_ERR_INPUT;
      }
    } else {
      double x;
      if (parse_double(a, v, &x)) return NMS_ERR_INPUT;
      if (!strcmp(a, "--duration")) opt.duration_s = x;
      else if (!strcmp(a, "--dt")) opt.dt_s = x;
      else if (!strcmp(a, "--friction")) opt.friction_mu = x;
      else if (!strcmp(a, "--assist")) opt.assist = x;
      else if (!strcmp(a, "--fall-height")) opt.fall_height_frac = x;
      else if (!strcmp(a, "--fall-tilt")) opt.fall_tilt_deg = x;
      else if (!strcmp(a, "--fall-yaw")) opt.fall_yaw_deg = x;
      else if (!strcmp(a, "--fall-flight")) opt.fall_flight_s = x;
      else if (!strcmp(a, "--fall-pelvis")) opt.fall_pelvis_deg = x;
      else if (!strcmp(a, "--fall-twist")) opt.fall_twist_deg = x;
      else if (!strcmp(a, "--fall-stall")) opt.fall_stall_mps = x;
      else if (!strcmp(a, "--assist-pitch-moment")) opt.assist_pitch_moment_Nm = x;
      else if (!strcmp(a, "--assist-pitch-damping")) opt.assist_pitch_damping = x;
      else if (!strcmp(a, "--output-rate")) {
        if (!(x > 0)) return fail_input("option --output-rate: must be > 0");
        rate_hz = x;
      }
    }
  }
  if (!out_dir) return fail_input("simulate: --out DIR is required");
  opt.output_dt_s = 1.0 / rate_hz;
  nms_model *m;
  nms_controller *ctrl;
  int lrc = load_inputs(model_path, params_path, &m, &ctrl);
  if (lrc) return lrc;
  nms_error err = {0};
  opt.npush = npush;
  for (int i = 0; i < npush; i++) {
    char where[64];
    snprintf(where, sizeof where, "option --push #%d", i + 1);
    if (nms_push_parse(m, push_spec[i], where, &opt.push[i], &err)) {
      fprintf(stderr, "nmsgait: %s\n", err.msg);
      nms_model_free(m);
      nms_controller_free(ctrl);
      return err.code;
    }
  }
  nms_result res;
  int rc = nms_simulate(m, ctrl, &opt, out_dir, &res, &err);
  nms_model_free(m);
  nms_controller_free(ctrl);
  if (rc) {
    fprintf(stderr, "nmsgait: %s\n", err.msg);
    return err.code ? err.code : NMS_ERR_INTERNAL;
  }
  printf("simulated %.3f s in %.2f s wall (%.1fx real time), %d steps, %.2f m\n", res.sim_time_s,
         res.wall_time_s, res.realtime_factor, res.steps, res.distance_m);
  if (res.fell) printf("fell at %.3f s: %s\n", res.fall_time_s, res.fall_cause);
  else printf("did not fall\n");
  printf("outputs in %s/ (summary.json, *.sto)\n", out_dir);
  if (want_report) {
    char *rargv[] = {argv[0], "report", (char *)out_dir, NULL};
    return cmd_report(3, rargv);
  }
  return 0;
}

static int cmd_bench(int argc, char **argv) {
  const char *model_path = NULL, *params_path = NULL;
  int json = 0, accuracy = 0;
  nms_options opt;
  nms_options_default(&opt);
  opt.duration_s = 1e5;
  nms_bench_options bo = {10.0, 0, 2.0, 4};
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--json")) {
      json = 1;
      continue;
    }
    if (!strcmp(a, "--accuracy")) {
      accuracy = 1;
      continue;
    }
    if (!strcmp(a, "--so-per-step")) {
      opt.so_per_step = 1;
      continue;
    }
    if (!strcmp(a, "--help")) {
      puts("usage: nmsgait bench [--json] [--accuracy] [--model FILE] [--params FILE]\n"
           "                     [--sim-seconds S] [--threads N] [--integrator heun|rk4] [--dt S]\n"
           "                     [--so-per-step]\n"
           "  --accuracy  also compare integrator choices with Heun at 0.1 ms over six steps");
      return 0;
    }
    int known = !strcmp(a, "--model") || !strcmp(a, "--params") || !strcmp(a, "--sim-seconds") ||
                !strcmp(a, "--threads") || !strcmp(a, "--integrator") || !strcmp(a, "--dt");
    if (!known) {
      fprintf(stderr, "nmsgait bench: unknown option '%s'\n", a);
      return NMS_ERR_INPUT;
    }
    if (i + 1 >= argc) {
      fprintf(stderr, "nmsgait bench: option %s needs a value\n", a);
      return NMS_ERR_INPUT;
    }
    const char *v = argv[++i];
    double x;
    if (!strcmp(a, "--model")) model_path = v;
    else if (!strcmp(a, "--params")) params_path = v;
    else if (!strcmp(a, "--integrator")) {
      if (!strcmp(v, "heun")) opt.integrator = NMS_HEUN;
      else if (!strcmp(v, "rk4")) opt.integrator = NMS_RK4;
      else return fail_input("bench: option --integrator: not heun or rk4");
    } else {
      if (parse_double(a, v, &x)) return NMS_ERR_INPUT;
      if (!strcmp(a, "--sim-seconds")) {
        if (!(x >= 1 && x <= 1e4)) return fail_input("bench: option --sim-seconds: not in [1, 1e4]");
        bo.sim_seconds = x;
      } else if (!strcmp(a, "--threads")) {
        if (!(x >= 1 && x <= 256 && x == (int)x)) return fail_input("bench: option --threads: not an integer in 1..256");
        bo.threads = (int)x;
      } else if (!strcmp(a, "--dt")) {
        if (!(x > 0 && x <= 0.01)) return fail_input("bench: option --dt: not in (0, 0.01]");
        opt.dt_s = x;
      }
    }
  }
  nms_model *m;
  nms_controller *ctrl;
  int lrc = load_inputs(model_path, params_path, &m, &ctrl);
  if (lrc) return lrc;
  nms_error err = {0};
  nms_bench_result r;
  int rc = nms_bench(m, ctrl, &opt, &bo, &r, &err);
  nms_accuracy acc[] = {{.integrator = NMS_HEUN, .dt_s = 0.4e-3}, {.integrator = NMS_HEUN, .dt_s = 0.2e-3},
                        {.integrator = NMS_RK4, .dt_s = 0.4e-3}, {.integrator = NMS_RK4, .dt_s = 0.8e-3}};
  const int nacc = accuracy ? (int)(sizeof acc / sizeof acc[0]) : 0;
  if (!rc && accuracy) {
    nms_options ao = opt;
    ao.duration_s = 10.0;
    ao.stop_after_steps = 6;
    rc = nms_bench_accuracy(m, ctrl, &ao, 0.1e-3, nacc, acc, &err);
  }
  nms_model_free(m);
  nms_controller_free(ctrl);
  if (rc) {
    fprintf(stderr, "nmsgait: %s\n", err.msg);
    return err.code ? err.code : NMS_ERR_INTERNAL;
  }
  if (json) {
    printf("{\"realtime_factor\": %.4g, \"us_per_eval\": %.4g, \"sim_seconds\": %.4g, \"episodes\": %d, "
           "\"derivative_evaluations\": %ld, \"mujoco_realtime_factor\": %.4g, \"mujoco_us_per_eval\": %.4g, "
           "\"ratio_vs_mujoco\": %.4g, \"threads\": %d, \"search_evals_per_s_1_thread\": %.4g, "
           "\"search_evals_per_s\": %.4g, \"speedup\": %.4g, \"search_eval_sim_seconds\": %.4g, "
           "\"integrator\": \"%s\", \"dt_s\": %g",
           r.realtime_factor, r.us_per_eval, r.sim_seconds, r.episodes, r.n_eval, r.mujoco_realtime_factor,
           r.mujoco_us_per_eval, r.ratio, r.threads, r.evals_per_s_1, r.evals_per_s_all, r.speedup,
           bo.eval_seconds, opt.integrator == NMS_RK4 ? "rk4" : "heun", opt.dt_s);
    if (nacc) {
      printf(", \"accuracy\": [");
      for (int k = 0; k < nacc; k++)
        printf("%s{\"integrator\": \"%s\", \"dt_s\": %g, \"rms_deg\": %.4g, \"max_deg\": %.4g, "
               "\"realtime_factor\": %.4g, \"compared_s\": %.4g}",
               k ? ", " : "", acc[k].integrator == NMS_RK4 ? "rk4" : "heun", acc[k].dt_s, acc[k].rms_deg,
               acc[k].max_deg, acc[k].realtime_factor, acc[k].compared_s);
      printf("]");
    }
    printf("}\n");
  } else {
    printf("project pipeline (1 core): realtime_factor %.1f, us_per_eval %.2f  (%.1f s simulated in %d runs, %ld evaluations)\n",
           r.realtime_factor, r.us_per_eval, r.sim_seconds, r.episodes, r.n_eval);
    printf("MuJoCo mj_forward with spatial tendons: realtime_factor %.1f, us_per_eval %.2f\n",
           r.mujoco_realtime_factor, r.mujoco_us_per_eval);
    printf("ratio project / MuJoCo: %.2f\n", r.ratio);
    printf("search: %.2f evaluations/s on 1 thread, %.2f on %d threads (speed-up %.2fx; %.1f s per evaluation)\n",
           r.evals_per_s_1, r.evals_per_s_all, r.threads, r.speedup, bo.eval_seconds);
    for (int k = 0; k < nacc; k++)
      printf("accuracy vs Heun 0.1 ms over %.2f s: %s %.1f ms: RMS %.3g deg, max %.3g deg, realtime_factor %.1f\n",
             acc[k].compared_s, acc[k].integrator == NMS_RK4 ? "rk4" : "heun", acc[k].dt_s * 1e3,
             acc[k].rms_deg, acc[k].max_deg, acc[k].realtime_factor);
  }
  return 0;
}

static int cmd_perturb(int argc, char **argv) {
  const char *model_path = NULL, *params_path = NULL, *out_dir = NULL;
  nms_options opt;
  nms_options_default(&opt);
  nms_perturb_options po;
  nms_perturb_options_default(&po);
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help")) {
      puts("usage: nmsgait perturb [--model FILE] [--params FILE] [--duration S] [--dt S]\n"
           "                       [--max-force N] --out DIR\n"
           "  pushes on the pelvis from 8 horizontal directions at 4 phases of the cycle, 0.2 s,\n"
           "  in steps of 20 N, and slopes of -3..+3 deg; writes DIR/perturb.json");
      return 0;
    }
    int known = !strcmp(a, "--model") || !strcmp(a, "--params") || !strcmp(a, "--duration") ||
                !strcmp(a, "--dt") || !strcmp(a, "--max-force") || !strcmp(a, "--out");
    if (!known) {
      fprintf(stderr, "nmsgait perturb: unknown option '%s'\n", a);
      return NMS_ERR_INPUT;
    }
    if (i + 1 >= argc) {
      fprintf(stderr, "nmsgait perturb: option %s needs a value\n", a);
      return NMS_ERR_INPUT;
    }
    const char *v = argv[++i];
    double x;
    if (!strcmp(a, "--model")) model_path = v;
    else if (!strcmp(a, "--params")) params_path = v;
    else if (!strcmp(a, "--out")) out_dir = v;
    else {
      if (parse_double(a, v, &x)) return NMS_ERR_INPUT;
      if (!strcmp(a, "--duration")) {
        if (!(x > 0 && x <= 1e5)) return fail_input("perturb: option --duration: not in (0, 1e5]");
        po.duration_s = x;
      } else if (!strcmp(a, "--dt")) {
        if (!(x > 0 && x <= 0.01)) return fail_input("perturb: option --dt: not in (0, 0.01]");
        opt.dt_s = x;
      } else if (!strcmp(a, "--max-force")) {
        if (!(x >= po.step_N && x <= 1e5)) return fail_input("perturb: option --max-force: not in [20, 1e5]");
        po.max_N = x;
      }
    }
  }
  if (!out_dir) return fail_input("perturb: --out DIR is required");
  nms_model *m;
  nms_controller *ctrl;
  int lrc = load_inputs(model_path, params_path, &m, &ctrl);
  if (lrc) return lrc;
  nms_error err = {0};
  nms_perturb_result r;
  int rc = nms_perturb(m, ctrl, &opt, &po, out_dir, &r, &err);
  nms_model_free(m);
  nms_controller_free(ctrl);
  if (rc) {
    fprintf(stderr, "nmsgait: %s\n", err.msg);
    return err.code ? err.code : NMS_ERR_INTERNAL;
  }
  if (r.base_fell) {
    printf("the base run falls at %.3f s (%s): no push tried\n", r.base_fall_time_s, r.base_fall_cause);
  } else {
    for (int k = 0; k < r.ndir; k++)
      printf("push from %5.1f deg: survives up to %.0f N at all %d phases\n", r.dir_deg[k],
             r.max_survived_N[k], po.nphase);
    for (int k = 0; k < r.nslope; k++)
      printf("slope %+.1f deg: %s\n", r.slope_deg[k], r.slope_survived[k] ? "survived" : "fell");
  }
  printf("%ld runs; %s/perturb.json\n", r.runs, out_dir);
  return 0;
}

int main(int argc, char **argv) {
  if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? NMS_ERR_INPUT : 0;
  }
  if (!strcmp(argv[1], "simulate")) return cmd_simulate(argc, argv);
  if (!strcmp(argv[1], "bench")) return cmd_bench(argc, argv);
  if (!strcmp(argv[1], "perturb")) return cmd_perturb(argc, argv);
  if (!strcmp(argv[1], "report")) return cmd_report(argc, argv);
  if (!strcmp(argv[1], "reach")) return cmd_reach(argc, argv);
  if (!strcmp(argv[1], "optimize")) return cmd_optimize(argc, argv);
  fprintf(stderr, "nmsgait: unknown command '%s' (see nmsgait --help)\n", argv[1]);
  return NMS_ERR_INPUT;
}
