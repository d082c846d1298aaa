/* nmsgait report RUN_DIR: the gait analysis of a run (src/report/report.h, docs/report.md). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "common.h"
#include "report/report.h"

int cmd_report(int argc, char **argv);

/* LeakSanitizer builds (make test-asan): fontconfig, under cairo's text, keeps its
 * configuration until FcFini, which cairo never calls; that is not a leak of nmsgait's */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libfontconfig.so\n"; }

static void report_usage(FILE *f) {
  fputs("usage: nmsgait report [--model FILE] [--reference DIR] [--web DIR] [--skip S]\n"
        "                      [--no-figures] [--no-playback] RUN_DIR\n"
        "\n"
        "  Reads RUN_DIR (written by nmsgait simulate --out RUN_DIR) and writes there:\n"
        "  gait_cycle.csv, gait.json, fig4_stick, fig5_phase, fig7a-d (.png, .svg),\n"
        "  report.html, playback.json and playback.html (3-D viewer).\n"
        "  --model FILE     model for the stick figures (default: summary.json's, else\n"
        "                   models/hase2002.xml)\n"
        "  --reference DIR  reference set (default data/gait-reference)\n"
        "  --web DIR        the viewer's files (default web)\n"
        "  --skip S         cycles starting before S seconds are not averaged (default 2)\n",
        f);
}


static const char *fmt(char *buf, size_t cap, double v, const char *f) {
  if (isfinite(v)) snprintf(buf, cap, f, v);
  else snprintf(buf, cap, "-");
  return buf;
}

int cmd_report(int argc, char **argv) {
  nms_report_options opt;
  nms_report_options_default(&opt);
  const char *dir = NULL;
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      report_usage(stdout);
      return 0;
    }
    if (!strcmp(a, "--no-figures")) {
      opt.figures = 0;
      continue;
    }
    if (!strcmp(a, "--no-playback")) {
      opt.playback = 0;
      continue;
    }
    if (!strcmp(a, "--model") || !strcmp(a, "--reference") || !strcmp(a, "--web") || !strcmp(a, "--skip")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "nmsgait report: option %s needs a value\n", a);
        return NMS_ERR_INPUT;
      }
      const char *v = argv[++i];
      if (!strcmp(a, "--model")) opt.model_path = v;
      else if (!strcmp(a, "--reference")) opt.reference_dir = v;
      else if (!strcmp(a, "--web")) opt.web_dir = v;
      else {
        char *end;
        errno = 0;
        double x = strtod(v, &end);
        if (end == v || *end || errno || !isfinite(x) || x < 0) {
          fprintf(stderr, "nmsgait report: option --skip: '%s' is not a number >= 0\n", v);
          return NMS_ERR_INPUT;
        }
        opt.skip_s = x;
      }
      continue;
    }
    if (a[0] == '-') {
      fprintf(stderr, "nmsgait report: unknown option '%s' (see nmsgait report --help)\n", a);
      return NMS_ERR_INPUT;
    }
    if (dir) {
      fprintf(stderr, "nmsgait report: one RUN_DIR only ('%s' and '%s')\n", dir, a);
      return NMS_ERR_INPUT;
    }
    dir = a;
  }
  if (!dir) {
    report_usage(stderr);
    return NMS_ERR_INPUT;
  }
  char buf[3][1100];
  if (!opt.reference_dir) opt.reference_dir = cli_find_default("data/gait-reference", buf[0], sizeof buf[0]);
  if (!opt.web_dir) opt.web_dir = cli_find_default("web", buf[1], sizeof buf[1]);
  /* --model, else summary.json's model, else this one */
  opt.default_model_path = cli_find_default("models/hase2002.xml", buf[2], sizeof buf[2]);
  nms_report_result r;
  nms_error err = {0};
  int rc = nms_report(dir, &opt, &r, &err);
  if (rc) {
    fprintf(stderr, "nmsgait report: %s\n", err.msg);
    return rc;
  }
  char b[7][32];
  printf("%s\n", r.message);
  printf("speed %s m/s, stride %s m, step width %s m, cycle %s s, cadence %s steps/min, stance %s, double support %s\n",
         fmt(b[0], 32, r.speed_mps, "%.3f"), fmt(b[1], 32, r.stride_length_m, "%.3f"),
         fmt(b[2], 32, r.step_width_m, "%.3f"), fmt(b[3], 32, r.cycle_time_s, "%.3f"),
         fmt(b[4], 32, r.cadence_steps_per_min, "%.1f"), fmt(b[5], 32, r.stance_fraction, "%.3f"),
         fmt(b[6], 32, r.double_support_fraction, "%.3f"));
  if (r.warnings[0]) printf("notes: %s\n", r.warnings);
  printf("wrote %s/gait_cycle.csv, gait.json, report.html, %d figure files%s\n", dir, r.figures_written,
         r.playback_viewer ? ", playback.html" : "");
  return 0;
}
