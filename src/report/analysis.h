/* report/analysis: gait events, cycle normalization and the statistics of the gait report
 * (docs/report.md).  Pure functions on arrays; no files. */
#ifndef NMS_REPORT_ANALYSIS_H
#define NMS_REPORT_ANALYSIS_H

#define RPT_NPT 101 /* points of a normalized cycle: 0, 1, ..., 100 % */

/* Contact detection on one foot's vertical force. */
typedef struct {
  double threshold_N;  /* 20 N: heel strike = upward crossing, toe-off = downward crossing */
  double hysteresis_N; /* the foot switches on only above threshold + h, off only below threshold - h */
  double min_off_s;    /* gaps (swing) shorter than this are bridged: the contacts merge */
  double min_on_s;     /* contacts shorter than this (after merging) are dropped */
} rpt_event_rule;

void rpt_event_rule_default(rpt_event_rule *r);

/* One contact (stance) interval.  on_s / off_s are the threshold crossings, linearly
 * interpolated between samples.  has_on = 0: the foot was already on at the first sample
 * (on_s = t[0]); has_off = 0: still on at the last sample (off_s = t[n-1]). */
typedef struct {
  double on_s, off_s;
  int has_on, has_off;
} rpt_contact;

/* Finds the contacts of a foot; returns how many (at most max are stored, the count is
 * the true number). */
int rpt_contacts(const double *t, const double *fz, long n, const rpt_event_rule *rule,
                 rpt_contact *out, int max);

/* Linear interpolation of (t, y) at tt; t increasing.  NaN outside [t[0], t[n-1]]. */
double rpt_interp(const double *t, const double *y, long n, double tt);

/* The cycle [t0, t1] resampled at RPT_NPT points (0..100 %, linear interpolation). */
void rpt_normalize(const double *t, const double *y, long n, double t0, double t1,
                   double out[RPT_NPT]);

/* Mean and sample SD (n - 1) of ncyc cycles (row-major ncyc x RPT_NPT), point by point,
 * over the finite values; NaN where none (SD: where fewer than 2). */
void rpt_mean_sd(const double *cycles, int ncyc, double mean[RPT_NPT], double sd[RPT_NPT]);

/* A curve given at x (percent of the cycle, increasing, NaN cells allowed) resampled at
 * 0..100 %; NaN where a bracketing value is missing or x does not cover the point. */
void rpt_resample(const double *x, const double *y, int n, double out[RPT_NPT]);

/* Pearson correlation and RMS difference over the pairs where both are finite.
 * NaN with fewer than 3 pairs (Pearson: also with zero variance). *npair may be NULL. */
double rpt_pearson(const double *a, const double *b, int n, int *npair);
double rpt_rms_diff(const double *a, const double *b, int n);

/* Time both feet are on the ground within [t0, t1], from each foot's contacts. */
double rpt_overlap(const rpt_contact *a, int na, const rpt_contact *b, int nb, double t0, double t1);

#endif
