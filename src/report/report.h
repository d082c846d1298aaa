/* report: the gait analysis of a run directory (paper 3.3, Figs. 4, 5 and 7).
 *
 * nms_report reads the .sto files and summary.json that `nmsgait simulate --out DIR` wrote,
 * finds the gait events, normalizes and averages the cycles, compares them with the
 * reference set (data/gait-reference) and writes into the same directory:
 *   gait_cycle.csv, gait.json, fig4_stick.{png,svg}, fig5_phase.{png,svg},
 *   fig7a_muscles, fig7b_moments, fig7c_angles, fig7d_grf .{png,svg}, report.html,
 *   playback.json (+ playback_data.js, playback.html, playback.js, three.classic.js).
 * Any run works: without a complete gait cycle it says so and writes what it can (JSON
 * nulls, empty CSV cells).  docs/report.md describes the rules. */
#ifndef NMS_REPORT_H
#define NMS_REPORT_H

#include "nmsgait.h"

typedef struct {
  const char *model_path;    /* NULL: summary.json's "model" if readable, else default_model_path */
  const char *default_model_path; /* NULL: models/hase2002.xml */
  const char *reference_dir; /* NULL: data/gait-reference */
  const char *web_dir;       /* NULL: web (playback page and three.js); missing: no viewer */
  double skip_s;             /* cycles starting before this are not averaged (2 s) */
  int figures;               /* 1: write the figures (default) */
  int playback;              /* 1: write playback.json and the viewer (default) */
  double playback_fps;       /* frames per second of playback.json (at most the output rate; 50) */
} nms_report_options;

typedef struct {
  int complete;              /* at least one complete gait cycle was averaged */
  int cycles_total;          /* complete gait cycles found */
  int cycles_used;
  char message[320];         /* "no complete gait cycle: ..." or how the cycles were chosen */
  double mass_kg;
  double speed_mps, stride_length_m, step_width_m, cycle_time_s, cadence_steps_per_min;
  double stance_fraction, double_support_fraction; /* NaN when not known */
  int right_heel_strikes, left_heel_strikes;
  int figures_written;       /* figure files (PNG + SVG count as two) */
  int playback_viewer;       /* playback.html and its scripts were copied */
  char warnings[1024];       /* what could not be done, '; '-separated */
} nms_report_result;

void nms_report_options_default(nms_report_options *o);

/* 0 on success (also for runs without a gait cycle).  NMS_ERR_INPUT: the directory has no
 * readable run output; NMS_ERR_INTERNAL: an output could not be written. */
int nms_report(const char *run_dir, const nms_report_options *opt, nms_report_result *res,
               nms_error *err);

#endif
