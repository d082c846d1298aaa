/* report/analysis: gait events, normalization, statistics (docs/report.md). */
#include "report/analysis.h"

#include <math.h>
#include <stdlib.h>

void rpt_event_rule_default(rpt_event_rule *r) {
  r->threshold_N = 20.0;
  r->hysteresis_N = 5.0;
  r->min_off_s = 0.05;
  r->min_on_s = 0.05;
}

static double cross_time(double t0, double f0, double t1, double f1, double thr) {
  double d = f1 - f0;
  if (d == 0) return t1;
  return t0 + (thr - f0) / d * (t1 - t0);
}

int rpt_contacts(const double *t, const double *fz, long n, const rpt_event_rule *rule,
                 rpt_contact *out, int max) {
  if (n < 1) return 0;
  const double thr = rule->threshold_N, h = rule->hysteresis_N;
  rpt_contact *raw = malloc(sizeof *raw * (size_t)(n / 2 + 2));
  long nraw = 0;
  int on = fz[0] > thr;
  double start = t[0], last_up = t[0], last_down = t[0];
  int start_known = 0;
  for (long i = 1; i < n; i++) {
    double f0 = fz[i - 1], f1 = fz[i];
    if (!isfinite(f0) || !isfinite(f1)) continue;
    if (f0 < thr && f1 >= thr) last_up = cross_time(t[i - 1], f0, t[i], f1, thr);
    if (f0 > thr && f1 <= thr) last_down = cross_time(t[i - 1], f0, t[i], f1, thr);
    if (!on && f1 >= thr + h) {
      on = 1;
      start = last_up;
      start_known = 1;
    } else if (on && f1 <= thr - h) {
      on = 0;
      raw[nraw++] = (rpt_contact){start, last_down, start_known, 1};
    }
  }
  if (on) raw[nraw++] = (rpt_contact){start, t[n - 1], start_known, 0};
  /* bridge short gaps, then drop short contacts */
  long nm = 0;
  for (long k = 0; k < nraw; k++) {
    if (nm > 0 && raw[nm - 1].has_off && raw[k].on_s - raw[nm - 1].off_s < rule->min_off_s) {
      raw[nm - 1].off_s = raw[k].off_s;
      raw[nm - 1].has_off = raw[k].has_off;
    } else {
      raw[nm++] = raw[k];
    }
  }
  int nout = 0;
  for (long k = 0; k < nm; k++) {
    if (raw[k].off_s - raw[k].on_s < rule->min_on_s) continue;
    if (nout < max) out[nout] = raw[k];
    nout++;
  }
  free(raw);
  return nout;
}

double rpt_interp(const double *t, const double *y, long n, double tt) {
  if (n < 1 || !(tt >= t[0]) || !(tt <= t[n - 1])) return NAN;
  if (n == 1) return y[0];
  long lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    long mid = (lo + hi) / 2;
    if (t[mid] <= tt) lo = mid;
    else hi = mid;
  }
  if (tt == t[lo]) return y[lo];
  if (tt == t[hi]) return y[hi];
  double dt = t[hi] - t[lo];
  if (dt <= 0) return y[lo];
  double a = (tt - t[lo]) / dt;
  return y[lo] + a * (y[hi] - y[lo]);
}

void rpt_normalize(const double *t, const double *y, long n, double t0, double t1,
                   double out[RPT_NPT]) {
  for (int k = 0; k < RPT_NPT; k++)
    out[k] = rpt_interp(t, y, n, t0 + (t1 - t0) * k / (RPT_NPT - 1.0));
}

void rpt_mean_sd(const double *cycles, int ncyc, double mean[RPT_NPT], double sd[RPT_NPT]) {
  for (int k = 0; k < RPT_NPT; k++) {
    double s = 0;
    int cnt = 0;
    for (int c = 0; c < ncyc; c++) {
      double v = cycles[c * RPT_NPT + k];
      if (isfinite(v)) s += v, cnt++;
    }
    mean[k] = cnt ? s / cnt : NAN;
    double ss = 0;
    for (int c = 0; c < ncyc; c++) {
      double v = cycles[c * RPT_NPT + k];
      if (isfinite(v)) ss += (v - mean[k]) * (v - mean[k]);
    }
    sd[k] = cnt >= 2 ? sqrt(ss / (cnt - 1)) : NAN;
  }
}

void rpt_resample(const double *x, const double *y, int n, double out[RPT_NPT]) {
  for (int k = 0; k < RPT_NPT; k++) {
    double p = (double)k;
    out[k] = NAN;
    for (int j = 0; j < n; j++) {
      if (x[j] == p) {
        out[k] = y[j];
        break;
      }
      if (j + 1 < n && x[j] < p && p < x[j + 1]) {
        if (isfinite(y[j]) && isfinite(y[j + 1]))
          out[k] = y[j] + (p - x[j]) / (x[j + 1] - x[j]) * (y[j + 1] - y[j]);
        break;
      }
    }
  }
}

double rpt_pearson(const double *a, const double *b, int n, int *npair) {
  double sa = 0, sb = 0;
  int m = 0;
  for (int i = 0; i < n; i++)
    if (isfinite(a[i]) && isfinite(b[i])) sa += a[i], sb += b[i], m++;
  if (npair) *npair = m;
  if (m < 3) return NAN;
  double ma = sa / m, mb = sb / m, sab = 0, saa = 0, sbb = 0;
  for (int i = 0; i < n; i++)
    if (isfinite(a[i]) && isfinite(b[i])) {
      double da = a[i] - ma, db = b[i] - mb;
      sab += da * db;
      saa += da * da;
      sbb += db * db;
    }
  /* a constant curve (relative to its size) has no correlation */
  double scale_a = fabs(ma) + 1e-300, scale_b = fabs(mb) + 1e-300;
  if (saa <= 1e-24 * m * scale_a * scale_a || sbb <= 1e-24 * m * scale_b * scale_b) return NAN;
  if (saa <= 0 || sbb <= 0) return NAN;
  double r = sab / sqrt(saa * sbb);
  return r > 1 ? 1 : r < -1 ? -1 : r;
}

double rpt_rms_diff(const double *a, const double *b, int n) {
  double s = 0;
  int m = 0;
  for (int i = 0; i < n; i++)
    if (isfinite(a[i]) && isfinite(b[i])) s += (a[i] - b[i]) * (a[i] - b[i]), m++;
  return m >= 3 ? sqrt(s / m) : NAN;
}

double rpt_overlap(const rpt_contact *a, int na, const rpt_contact *b, int nb, double t0, double t1) {
  double tot = 0;
  for (int i = 0; i < na; i++)
    for (int j = 0; j < nb; j++) {
      double lo = fmax(fmax(a[i].on_s, b[j].on_s), t0);
      double hi = fmin(fmin(a[i].off_s, b[j].off_s), t1);
      if (hi > lo) tot += hi - lo;
    }
  return tot;
}
