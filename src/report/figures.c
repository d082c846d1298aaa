/* report/figures: Fig. 4 (stick figures), Fig. 5 (phase planes), Fig. 7 (a-d: muscle
 * tensions, joint moments, joint angles, ground reaction forces over a normalized cycle). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/internal.h"
#include "report/kinematics.h"
#include "report/plot.h"

static const rpt_rgba SIDE_COLOR[3] = {{0, 0, 0, 1}, {0.70, 0.05, 0.05, 1}, {0.10, 0.25, 0.75, 1}};

/* ------------------------------------------------------------------------ Fig. 4 */
typedef struct {
  rpt_ctx *c;
  long *rows;
  int nrows;
  double t0, t1;
  rpt_axes side, top;
  double w, h;
} fig4_ctx;

static void draw_sticks(cairo_t *cr, const fig4_ctx *f, const rpt_axes *a, int k2) {
  cairo_save(cr);
  cairo_rectangle(cr, a->x, a->y, a->w, a->h);
  cairo_clip(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (int i = 0; i < f->nrows; i++) {
    const double *P = f->c->points + f->rows[i] * RPT_NPOINT * 3;
    for (int s = 0; s < rpt_nsegment; s++) {
      const rpt_segment *sg = &rpt_segments[s];
      rpt_rgba col = SIDE_COLOR[sg->side];
      cairo_set_source_rgba(cr, col.r, col.g, col.b, 0.9);
      cairo_set_line_width(cr, sg->side == RPT_SIDE_TRUNK ? 1.4 : 1.2);
      if (sg->side == RPT_SIDE_LEFT) {
        double d[2] = {4, 3};
        cairo_set_dash(cr, d, 2, 0);
      } else {
        cairo_set_dash(cr, NULL, 0, 0);
      }
      const double *pa = P + 3 * sg->a, *pb = P + 3 * sg->b;
      cairo_move_to(cr, rpt_px(a, pa[0]), rpt_py(a, pa[k2]));
      cairo_line_to(cr, rpt_px(a, pb[0]), rpt_py(a, pb[k2]));
      cairo_stroke(cr);
    }
  }
  cairo_restore(cr);
}

static void fig4_draw(cairo_t *cr, double w, double h, void *vctx) {
  fig4_ctx *f = vctx;
  rpt_font(cr, 14, 1);
  cairo_set_source_rgb(cr, 0, 0, 0);
  char title[256];
  snprintf(title, sizeof title, "Fig. 4  Stick figures every 0.1 s, %.2f-%.2f s (side and top views)", f->t0, f->t1);
  rpt_text(cr, 20, 12, 0, 0, title);
  if (!f->c->points || f->nrows == 0) {
    rpt_axes a = {70, 60, w - 100, h - 120, 0, 1, 0, 1, 0};
    rpt_axes_draw(cr, &a, NULL, NULL, NULL);
    rpt_axes_note(cr, &a, "no kinematics: the model could not be loaded or coordinates.sto is missing", RPT_RED);
    return;
  }
  /* ground */
  cairo_save(cr);
  cairo_set_source_rgb(cr, 0.6, 0.45, 0.3);
  cairo_set_line_width(cr, 1.5);
  cairo_move_to(cr, f->side.x, rpt_py(&f->side, 0));
  cairo_line_to(cr, f->side.x + f->side.w, rpt_py(&f->side, 0));
  cairo_stroke(cr);
  cairo_restore(cr);
  rpt_axes_draw(cr, &f->side, "side view (X-Z)", NULL, "Z up (m)");
  rpt_axes_draw(cr, &f->top, "top view (X-Y)", "X forward (m)", "Y left (m)");
  draw_sticks(cr, f, &f->side, 2);
  draw_sticks(cr, f, &f->top, 1);
  rpt_legend_entry e[3] = {{"right side (solid)", SIDE_COLOR[1], 0, 0, 1.5},
                           {"left side (dashed)", SIDE_COLOR[2], 1, 0, 1.5},
                           {"trunk, head, pelvis", SIDE_COLOR[0], 0, 0, 1.5}};
  rpt_legend(cr, w - 230, 6, e, 3);
  (void)h;
}

static long nearest_row(const rpt_table *tb, double t) {
  long lo = 0, hi = tb->nrows - 1;
  if (hi < 0) return -1;
  while (hi - lo > 1) {
    long mid = (lo + hi) / 2;
    if (tb->col0[mid] <= t) lo = mid;
    else hi = mid;
  }
  return fabs(tb->col0[hi] - t) < fabs(tb->col0[lo] - t) ? hi : lo;
}

int rpt_fig4(rpt_ctx *c, nms_error *err) {
  fig4_ctx f = {0};
  f.c = c;
  double W = 1500, H = 400;
  if (c->points && c->npoint_rows > 0) {
    const rpt_table *tb = &c->run.tab[RPT_SRC_COORD];
    double ts = tb->col0[0], te = tb->col0[tb->nrows - 1];
    /* six steps = three cycles from the first averaged cycle, or the whole run (at most 6 s) */
    int first = -1, last = -1, k = 0;
    for (int i = 0; i < c->ncycle; i++)
      if (c->cycle[i].used) {
        if (first < 0) first = i;
        if (k < 3) last = i;
        k++;
      }
    if (first >= 0) {
      f.t0 = c->cycle[first].t0;
      f.t1 = c->cycle[last].t1;
    } else {
      f.t0 = ts;
      f.t1 = fmin(te, ts + 6.0);
    }
    int nmax = (int)floor((f.t1 - f.t0) / 0.1 + 1e-6) + 1;
    f.rows = malloc(sizeof(long) * (size_t)nmax);
    for (int i = 0; i < nmax; i++) {
      long r = nearest_row(tb, f.t0 + 0.1 * i);
      if (r >= 0 && (f.nrows == 0 || r != f.rows[f.nrows - 1])) f.rows[f.nrows++] = r;
    }
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY, zlo = 0, zhi = -INFINITY;
    for (int i = 0; i < f.nrows; i++)
      for (int p = 0; p < RPT_NPOINT; p++) {
        const double *P = c->points + (f.rows[i] * RPT_NPOINT + p) * 3;
        if (!isfinite(P[0]) || !isfinite(P[1]) || !isfinite(P[2])) continue;
        xlo = fmin(xlo, P[0]), xhi = fmax(xhi, P[0]);
        ylo = fmin(ylo, P[1]), yhi = fmax(yhi, P[1]);
        zlo = fmin(zlo, P[2]), zhi = fmax(zhi, P[2]);
      }
    rpt_range_finish(&xlo, &xhi, 0.03, 1.0);
    rpt_range_finish(&ylo, &yhi, 0.1, 0.6);
    rpt_range_finish(&zlo, &zhi, 0.04, 1.8);
    /* equal scale: as wide as the figure allows, at most 600 px of side-view height */
    double s = fmin(1390 / (xhi - xlo), 600 / (zhi - zlo));
    double aw = fmax(s * (xhi - xlo), 700);
    W = aw + 110;
    double hs = s * (zhi - zlo), ht = s * (yhi - ylo);
    if (ht < 110) ht = 110;
    f.side = (rpt_axes){80, 70, aw, hs, xlo, xhi, zlo, zhi, 1};
    f.top = (rpt_axes){80, 70 + hs + 60, aw, ht, xlo, xhi, ylo, yhi, 1};
    rpt_axes_equalize(&f.side);
    rpt_axes_equalize(&f.top);
    H = 70 + hs + 60 + ht + 60;
  }
  int rc = rpt_figure_save(c->dir, "fig4_stick", W, H, fig4_draw, &f, err);
  free(f.rows);
  if (!rc) c->figures_written += 2;
  return rc;
}

/* ------------------------------------------------------------------------ Fig. 5 */
typedef struct {
  rpt_ctx *c;
  const double *t;
  long n;
  double *ang[3][2], *vel[3][2];
  int have[3][2];
  int numeric_vel;
} fig5_ctx;

static const char *const F5_JOINT[3] = {"hip_flexion", "knee_flexion", "ankle_dorsiflexion"};
static const char *const F5_TITLE[3] = {"hip flexion", "knee flexion", "ankle dorsiflexion"};

static void fig5_draw(cairo_t *cr, double w, double h, void *vctx) {
  fig5_ctx *f = vctx;
  rpt_font(cr, 14, 1);
  cairo_set_source_rgb(cr, 0, 0, 0);
  char title[256];
  snprintf(title, sizeof title, "Fig. 5  Phase planes (angle vs angular velocity) over the whole run, %.2f-%.2f s%s",
           f->n ? f->t[0] : 0.0, f->n ? f->t[f->n - 1] : 0.0,
           f->numeric_vel ? " (velocities by central differences)" : "");
  rpt_text(cr, 20, 12, 0, 0, title);
  double pw = (w - 80) / 3.0;
  for (int j = 0; j < 3; j++) {
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    for (int s = 0; s < 2; s++)
      if (f->have[j][s]) {
        rpt_range_add(&xlo, &xhi, f->ang[j][s], f->n);
        rpt_range_add(&ylo, &yhi, f->vel[j][s], f->n);
      }
    rpt_range_finish(&xlo, &xhi, 0.05, 10);
    rpt_range_finish(&ylo, &yhi, 0.05, 50);
    rpt_axes a = {70 + j * pw + 20, 80, pw - 70, h - 150, xlo, xhi, ylo, yhi, 0};
    char xl[64];
    snprintf(xl, sizeof xl, "%s (deg)", F5_TITLE[j]);
    rpt_axes_draw(cr, &a, F5_TITLE[j], xl, "angular velocity (deg/s)");
    int any = 0;
    for (int s = 1; s >= 0; s--)
      if (f->have[j][s]) {
        rpt_rgba col = SIDE_COLOR[s ? 2 : 1];
        col.a = s ? 0.6 : 0.85;
        rpt_line(cr, &a, f->ang[j][s], f->vel[j][s], f->n, col, 0.9, s ? 1 : 0);
        any = 1;
      }
    if (!any) rpt_axes_note(cr, &a, "no coordinates", RPT_RED);
  }
  rpt_legend_entry e[2] = {{"right", SIDE_COLOR[1], 0, 0, 1.5}, {"left (dashed)", SIDE_COLOR[2], 1, 0, 1.5}};
  rpt_legend(cr, w - 160, 6, e, 2);
}

int rpt_fig5(rpt_ctx *c, nms_error *err) {
  fig5_ctx f = {0};
  f.c = c;
  const rpt_table *tb = c->run.have[RPT_SRC_COORD] ? &c->run.tab[RPT_SRC_COORD] : NULL;
  if (tb) {
    f.t = tb->col0;
    f.n = tb->nrows;
  }
  for (int j = 0; j < 3 && tb; j++)
    for (int s = 0; s < 2; s++) {
      char name[64];
      snprintf(name, sizeof name, "%s_%c", F5_JOINT[j], s ? 'l' : 'r');
      int k = rpt_table_find(tb, name);
      if (k < 0) continue;
      f.have[j][s] = 1;
      f.ang[j][s] = malloc(sizeof(double) * (size_t)(f.n > 0 ? f.n : 1));
      f.vel[j][s] = malloc(sizeof(double) * (size_t)(f.n > 0 ? f.n : 1));
      rpt_table_column(tb, k, f.ang[j][s]);
      int kv = c->run.have_speed && c->run.speed.nrows == f.n ? rpt_table_find(&c->run.speed, name) : -1;
      if (kv >= 0) {
        rpt_table_column(&c->run.speed, kv, f.vel[j][s]);
      } else {
        f.numeric_vel = 1;
        for (long i = 0; i < f.n; i++) {
          long a = i > 0 ? i - 1 : i, b = i + 1 < f.n ? i + 1 : i;
          double dt = f.t[b] - f.t[a];
          f.vel[j][s][i] = dt > 0 ? (f.ang[j][s][b] - f.ang[j][s][a]) / dt : NAN;
        }
      }
    }
  int rc = rpt_figure_save(c->dir, "fig5_phase", 1400, 520, fig5_draw, &f, err);
  for (int j = 0; j < 3; j++)
    for (int s = 0; s < 2; s++) free(f.ang[j][s]), free(f.vel[j][s]);
  if (!rc) c->figures_written += 2;
  return rc;
}

/* ------------------------------------------------------------------------ Fig. 7 */
#define F7_TOP 110 /* title, subtitle and legend above the panels */
typedef struct {
  rpt_ctx *c;
  const char *title;
  int idx[64];
  int n, ncols;
  double pw, ph;
  int emg; /* muscle panels: the reference is an EMG envelope, scaled */
} fig7_ctx;

static void fig7_draw(cairo_t *cr, double w, double h, void *vctx) {
  fig7_ctx *f = vctx;
  rpt_ctx *c = f->c;
  rpt_font(cr, 14, 1);
  cairo_set_source_rgb(cr, 0, 0, 0);
  rpt_text(cr, 20, 12, 0, 0, f->title);
  rpt_font(cr, 11, 0);
  char sub[400];
  snprintf(sub, sizeof sub, "time normalized from right heel strike (0 %%) to the next (100 %%); %s",
           c->complete ? c->cycles_rule : "no complete gait cycle");
  rpt_text(cr, 20, 34, 0, 0, sub);
  double x[RPT_NPT];
  for (int k = 0; k < RPT_NPT; k++) x[k] = k;
  double toe = c->complete ? 100 * c->st_mean[ST_STANCE] : NAN;
  double ref_toe = 100 * rpt_json_get(c->ref_st, "stance_fraction");
  for (int i = 0; i < f->n; i++) {
    const rpt_curve *cv = &c->curve[f->idx[i]];
    int row = i / f->ncols, col = i % f->ncols;
    double lo[RPT_NPT], hi[RPT_NPT], ref[RPT_NPT];
    double scale = 1;
    const char *ylabel = cv->unit;
    if (f->emg && cv->has_ref) {
      double mx = -INFINITY;
      for (int k = 0; k < RPT_NPT; k++)
        if (isfinite(cv->mean[k])) mx = fmax(mx, cv->mean[k]);
      if (isfinite(mx) && mx > 0) scale = mx;
      else ylabel = "EMG (0-1); N"; /* nothing simulated to scale the envelope to */
    }
    for (int k = 0; k < RPT_NPT; k++) {
      lo[k] = cv->mean[k] - cv->sd[k];
      hi[k] = cv->mean[k] + cv->sd[k];
      ref[k] = cv->ref[k] * scale;
    }
    double ylo = INFINITY, yhi = -INFINITY;
    rpt_range_add(&ylo, &yhi, cv->mean, RPT_NPT);
    rpt_range_add(&ylo, &yhi, lo, RPT_NPT);
    rpt_range_add(&ylo, &yhi, hi, RPT_NPT);
    if (cv->has_ref) rpt_range_add(&ylo, &yhi, ref, RPT_NPT);
    if (f->emg && ylo > 0) ylo = 0;
    double minspan = !strcmp(cv->unit, "deg") ? 5 : !strcmp(cv->unit, "BW") ? 0.1 : !strcmp(cv->unit, "N") ? 10 : 0.1;
    if (ylabel != cv->unit) minspan = 1;
    rpt_range_finish(&ylo, &yhi, 0.06, minspan);
    rpt_axes a = {80 + col * f->pw, F7_TOP + row * f->ph, f->pw - 95, f->ph - 75, 0, 100, ylo, yhi, 0};
    rpt_axes_draw(cr, &a, cv->label, "% gait cycle", ylabel);
    if (cv->has_ref) rpt_line(cr, &a, x, ref, RPT_NPT, (rpt_rgba){0.62, 0.62, 0.62, 1}, 3.0, 0);
    rpt_band(cr, &a, x, lo, hi, RPT_NPT, RPT_BAND);
    rpt_line(cr, &a, x, cv->mean, RPT_NPT, RPT_BLACK, 1.6, 0);
    rpt_vline(cr, &a, ref_toe, RPT_GREY, 1, 2);
    rpt_vline(cr, &a, toe, RPT_BLACK, 1, 2);
    if (!cv->available) rpt_axes_note(cr, &a, "not in this run", RPT_RED);
    else if (!c->complete) rpt_axes_note(cr, &a, "no complete gait cycle", RPT_RED);
    if (isfinite(cv->r)) {
      char s[64];
      if (isfinite(cv->rms)) snprintf(s, sizeof s, "r = %.2f, RMS = %.3g", cv->r, cv->rms);
      else snprintf(s, sizeof s, "r = %.2f", cv->r);
      rpt_axes_corner(cr, &a, s);
    }
  }
  rpt_legend_entry e[4] = {
      {f->emg ? "reference EMG envelope (other subject), scaled to the simulated peak"
              : "reference human, mean (data/gait-reference set A)",
       {0.62, 0.62, 0.62, 1}, 0, 0, 3},
      {"simulated mean", RPT_BLACK, 0, 0, 1.6},
      {"simulated mean +- SD", RPT_BAND, 0, 1, 0},
      {"toe-off: simulated (black), reference (grey)", RPT_GREY, 2, 0, 1}};
  rpt_legend_row(cr, 14, 52, e, 4);
  (void)h;
  (void)w;
}

static int fig7_one(rpt_ctx *c, const char *base, const char *title, const char *const *names,
                    int fig_kind, int ncols, nms_error *err) {
  fig7_ctx f = {0};
  f.c = c;
  f.title = title;
  f.ncols = ncols;
  f.emg = fig_kind == RPT_FIG_MUSCLE;
  if (names) {
    for (int j = 0; names[j]; j++)
      for (int i = 0; i < c->ncurve; i++)
        if (!strcmp(c->curve[i].name, names[j]) && f.n < 64) f.idx[f.n++] = i;
  } else {
    for (int i = 0; i < c->ncurve; i++)
      if (c->curve[i].fig == fig_kind && f.n < 64) f.idx[f.n++] = i;
  }
  f.pw = 330;
  f.ph = 230;
  if (f.emg) f.pw = 300, f.ph = 210;
  if (f.n > 0 && f.n < ncols) ncols = f.ncols = f.n;
  int nrows = f.n ? (f.n + ncols - 1) / ncols : 1;
  double W = 80 + ncols * f.pw, H = F7_TOP + nrows * f.ph + 10;
  if (W < 1000) W = 1000;
  int rc = rpt_figure_save(c->dir, base, W, H, fig7_draw, &f, err);
  if (!rc) c->figures_written += 2;
  return rc;
}

int rpt_fig7(rpt_ctx *c, nms_error *err) {
  static const char *const moments[] = {"hip_extension_moment_r_Nm_per_kg", "hip_abduction_moment_r_Nm_per_kg",
                                        "hip_internal_rotation_moment_r_Nm_per_kg",
                                        "knee_extension_moment_r_Nm_per_kg",
                                        "ankle_plantarflexion_moment_r_Nm_per_kg", NULL};
  static const char *const angles[] = {"pelvis_tilt_deg", "pelvis_list_deg", "pelvis_rotation_deg",
                                       "lumbar_extension_deg", "lumbar_bending_deg", "lumbar_rotation_deg",
                                       "hip_flexion_r_deg", "hip_adduction_r_deg", "hip_rotation_r_deg",
                                       "knee_flexion_r_deg", "ankle_dorsiflexion_r_deg", NULL};
  static const char *const grf[] = {"Fz_vertical_R_BW", "Fx_anteroposterior_R_BW", "Fy_mediolateral_R_BW", NULL};
  if (fig7_one(c, "fig7a_muscles", "Fig. 7(a)  Muscle tensions, right leg (N)", NULL, RPT_FIG_MUSCLE, 6, err)) return -1;
  if (fig7_one(c, "fig7b_moments", "Fig. 7(b)  Joint moments, right leg (net: muscle + passive, per kg)", moments, RPT_FIG_MOMENT, 3, err)) return -1;
  if (fig7_one(c, "fig7c_angles", "Fig. 7(c)  Joint angles: pelvis, trunk and right leg", angles, RPT_FIG_ANGLE, 4, err)) return -1;
  if (fig7_one(c, "fig7d_grf", "Fig. 7(d)  Ground reaction force, right foot (body weights)", grf, RPT_FIG_GRF, 3, err)) return -1;
  return 0;
}
