/* report/plot: axes, ticks, labels, legends, lines and bands with cairo. */
#include "report/plot.h"

#include <cairo-svg.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

const rpt_rgba RPT_BLACK = {0, 0, 0, 1};
const rpt_rgba RPT_GREY = {0.55, 0.55, 0.55, 1};
const rpt_rgba RPT_LIGHTGREY = {0.85, 0.85, 0.85, 1};
const rpt_rgba RPT_RED = {0.80, 0.10, 0.10, 1};
const rpt_rgba RPT_DARKRED = {0.55, 0.05, 0.05, 1};
const rpt_rgba RPT_BLUE = {0.10, 0.25, 0.75, 1};
const rpt_rgba RPT_BAND = {0.35, 0.55, 0.90, 0.30};

static void set(cairo_t *cr, rpt_rgba c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

int rpt_figure_save(const char *dir, const char *base, double w, double h, rpt_draw_fn draw,
                    void *ctx, nms_error *err) {
  char path[1200];
  /* PNG */
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, (int)ceil(w), (int)ceil(h));
  cairo_t *cr = cairo_create(s);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  draw(cr, w, h, ctx);
  cairo_status_t st = cairo_status(cr);
  cairo_destroy(cr);
  snprintf(path, sizeof path, "%s/%s.png", dir, base);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_write_to_png(s, path);
  cairo_surface_destroy(s);
  if (st != CAIRO_STATUS_SUCCESS) {
    nms_error_set(err, NMS_ERR_INTERNAL, "%s: cairo: %s", path, cairo_status_to_string(st));
    return -1;
  }
  /* SVG */
  snprintf(path, sizeof path, "%s/%s.svg", dir, base);
  s = cairo_svg_surface_create(path, w, h);
  cr = cairo_create(s);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  draw(cr, w, h, ctx);
  st = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(s);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(s);
  cairo_surface_destroy(s);
  if (st != CAIRO_STATUS_SUCCESS) {
    nms_error_set(err, NMS_ERR_INTERNAL, "%s: cairo: %s", path, cairo_status_to_string(st));
    return -1;
  }
  return 0;
}

void rpt_font(cairo_t *cr, double size, int bold) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

void rpt_text(cairo_t *cr, double x, double y, double ax, double ay, const char *s) {
  cairo_text_extents_t e;
  cairo_font_extents_t fe;
  cairo_text_extents(cr, s, &e);
  cairo_font_extents(cr, &fe);
  /* vertical placement on the font's ascent/descent, so that labels line up */
  double top = -fe.ascent * 0.8, bottom = fe.descent * 0.3;
  cairo_move_to(cr, x - ax * e.x_advance, y - top - ay * (bottom - top));
  cairo_show_text(cr, s);
}

void rpt_text_rotated(cairo_t *cr, double x, double y, const char *s) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -M_PI / 2);
  rpt_text(cr, 0, 0, 0.5, 0.5, s);
  cairo_restore(cr);
}

void rpt_range_add(double *lo, double *hi, const double *v, long n) {
  for (long i = 0; i < n; i++)
    if (isfinite(v[i])) {
      if (!(v[i] >= *lo)) *lo = v[i];
      if (!(v[i] <= *hi)) *hi = v[i];
    }
}

void rpt_range_finish(double *lo, double *hi, double pad_frac, double min_span) {
  if (!isfinite(*lo) || !isfinite(*hi) || *lo > *hi) {
    *lo = -0.5 * min_span;
    *hi = 0.5 * min_span;
    return;
  }
  double span = *hi - *lo;
  if (span < min_span) {
    double c = 0.5 * (*lo + *hi);
    *lo = c - 0.5 * min_span;
    *hi = c + 0.5 * min_span;
    span = min_span;
  }
  *lo -= pad_frac * span;
  *hi += pad_frac * span;
}

void rpt_axes_equalize(rpt_axes *a) {
  double sx = a->w / (a->xmax - a->xmin), sy = a->h / (a->ymax - a->ymin);
  if (sx > sy) {
    double c = 0.5 * (a->xmin + a->xmax), half = 0.5 * a->w / sy;
    a->xmin = c - half;
    a->xmax = c + half;
  } else {
    double c = 0.5 * (a->ymin + a->ymax), half = 0.5 * a->h / sx;
    a->ymin = c - half;
    a->ymax = c + half;
  }
}

double rpt_px(const rpt_axes *a, double x) { return a->x + (x - a->xmin) / (a->xmax - a->xmin) * a->w; }
double rpt_py(const rpt_axes *a, double y) { return a->y + a->h - (y - a->ymin) / (a->ymax - a->ymin) * a->h; }

static double nice_step(double span, int n) {
  double raw = span / n;
  if (!(raw > 0)) return 1;
  double mag = pow(10, floor(log10(raw)));
  double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
}

static void tick_label(char *buf, size_t cap, double v, double step) {
  int dec = (int)fmax(0, -floor(log10(step) + 1e-9));
  if (fabs(v) < 0.5 * step * 1e-6) v = 0;
  snprintf(buf, cap, "%.*f", dec, v);
  if (!strcmp(buf, "-0")) snprintf(buf, cap, "0");
}

void rpt_axes_draw(cairo_t *cr, const rpt_axes *a, const char *title, const char *xlabel,
                   const char *ylabel) {
  cairo_save(cr);
  const double fs = 11;
  rpt_font(cr, fs, 0);
  cairo_set_line_width(cr, 1);
  char buf[64];
  /* y ticks and grid */
  int ny = a->h > 160 ? 6 : 4, nx = a->w > 300 ? 8 : 5;
  double sy = nice_step(a->ymax - a->ymin, ny), sx = nice_step(a->xmax - a->xmin, nx);
  double maxw = 0;
  for (double v = ceil(a->ymin / sy - 1e-9) * sy; v <= a->ymax + 1e-9 * sy; v += sy) {
    double y = rpt_py(a, v);
    set(cr, (rpt_rgba){0.92, 0.92, 0.92, 1});
    cairo_move_to(cr, a->x, y);
    cairo_line_to(cr, a->x + a->w, y);
    cairo_stroke(cr);
    set(cr, RPT_BLACK);
    cairo_move_to(cr, a->x - 4, y);
    cairo_line_to(cr, a->x, y);
    cairo_stroke(cr);
    tick_label(buf, sizeof buf, v, sy);
    cairo_text_extents_t e;
    cairo_text_extents(cr, buf, &e);
    if (e.x_advance > maxw) maxw = e.x_advance;
    rpt_text(cr, a->x - 6, y, 1, 0.5, buf);
  }
  for (double v = ceil(a->xmin / sx - 1e-9) * sx; v <= a->xmax + 1e-9 * sx; v += sx) {
    double x = rpt_px(a, v);
    set(cr, (rpt_rgba){0.92, 0.92, 0.92, 1});
    cairo_move_to(cr, x, a->y);
    cairo_line_to(cr, x, a->y + a->h);
    cairo_stroke(cr);
    set(cr, RPT_BLACK);
    cairo_move_to(cr, x, a->y + a->h);
    cairo_line_to(cr, x, a->y + a->h + 4);
    cairo_stroke(cr);
    tick_label(buf, sizeof buf, v, sx);
    rpt_text(cr, x, a->y + a->h + 6, 0.5, 0, buf);
  }
  /* frame */
  set(cr, RPT_BLACK);
  cairo_rectangle(cr, a->x, a->y, a->w, a->h);
  cairo_stroke(cr);
  if (xlabel) rpt_text(cr, a->x + 0.5 * a->w, a->y + a->h + 8 + fs * 1.3, 0.5, 0, xlabel);
  if (ylabel) rpt_text_rotated(cr, a->x - maxw - 10 - 0.6 * fs, a->y + 0.5 * a->h, ylabel);
  if (title) {
    rpt_font(cr, fs + 1, 1);
    rpt_text(cr, a->x + 0.5 * a->w, a->y - 6, 0.5, 1, title);
  }
  cairo_restore(cr);
}

static void set_dash(cairo_t *cr, int dash, double width) {
  if (dash == 1) {
    double d[2] = {7 * fmax(1, width / 1.5), 4 * fmax(1, width / 1.5)};
    cairo_set_dash(cr, d, 2, 0);
  } else if (dash == 2) {
    double d[2] = {2, 3};
    cairo_set_dash(cr, d, 2, 0);
  } else {
    cairo_set_dash(cr, NULL, 0, 0);
  }
}

void rpt_line(cairo_t *cr, const rpt_axes *a, const double *x, const double *y, long n,
              rpt_rgba c, double width, int dash) {
  cairo_save(cr);
  cairo_rectangle(cr, a->x, a->y, a->w, a->h);
  cairo_clip(cr);
  set(cr, c);
  cairo_set_line_width(cr, width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  set_dash(cr, dash, width);
  int pen = 0;
  for (long i = 0; i < n; i++) {
    if (!isfinite(x[i]) || !isfinite(y[i])) {
      pen = 0;
      continue;
    }
    if (pen) cairo_line_to(cr, rpt_px(a, x[i]), rpt_py(a, y[i]));
    else cairo_move_to(cr, rpt_px(a, x[i]), rpt_py(a, y[i]));
    pen = 1;
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void rpt_band(cairo_t *cr, const rpt_axes *a, const double *x, const double *lo, const double *hi,
              long n, rpt_rgba c) {
  cairo_save(cr);
  cairo_rectangle(cr, a->x, a->y, a->w, a->h);
  cairo_clip(cr);
  set(cr, c);
  long i = 0;
  while (i < n) {
    while (i < n && !(isfinite(x[i]) && isfinite(lo[i]) && isfinite(hi[i]))) i++;
    long j = i;
    while (j < n && isfinite(x[j]) && isfinite(lo[j]) && isfinite(hi[j])) j++;
    if (j - i >= 2) {
      cairo_move_to(cr, rpt_px(a, x[i]), rpt_py(a, hi[i]));
      for (long k = i + 1; k < j; k++) cairo_line_to(cr, rpt_px(a, x[k]), rpt_py(a, hi[k]));
      for (long k = j - 1; k >= i; k--) cairo_line_to(cr, rpt_px(a, x[k]), rpt_py(a, lo[k]));
      cairo_close_path(cr);
      cairo_fill(cr);
    }
    i = j;
  }
  cairo_restore(cr);
}

void rpt_vline(cairo_t *cr, const rpt_axes *a, double x, rpt_rgba c, double width, int dash) {
  if (!isfinite(x) || x < a->xmin || x > a->xmax) return;
  cairo_save(cr);
  set(cr, c);
  cairo_set_line_width(cr, width);
  set_dash(cr, dash, width);
  cairo_move_to(cr, rpt_px(a, x), a->y);
  cairo_line_to(cr, rpt_px(a, x), a->y + a->h);
  cairo_stroke(cr);
  cairo_restore(cr);
}

void rpt_legend(cairo_t *cr, double x, double y, const rpt_legend_entry *e, int n) {
  cairo_save(cr);
  rpt_font(cr, 11, 0);
  double wmax = 0;
  for (int i = 0; i < n; i++) {
    cairo_text_extents_t te;
    cairo_text_extents(cr, e[i].label, &te);
    if (te.x_advance > wmax) wmax = te.x_advance;
  }
  const double row = 17, sw = 30;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
  cairo_rectangle(cr, x, y, wmax + sw + 22, n * row + 8);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 0.8);
  cairo_stroke(cr);
  for (int i = 0; i < n; i++) {
    double yy = y + 4 + row * (i + 0.5);
    set(cr, e[i].c);
    if (e[i].patch) {
      cairo_rectangle(cr, x + 6, yy - 5, sw, 10);
      cairo_fill(cr);
    } else {
      cairo_set_line_width(cr, e[i].width > 0 ? e[i].width : 2);
      set_dash(cr, e[i].dash, e[i].width);
      cairo_move_to(cr, x + 6, yy);
      cairo_line_to(cr, x + 6 + sw, yy);
      cairo_stroke(cr);
      cairo_set_dash(cr, NULL, 0, 0);
    }
    set(cr, RPT_BLACK);
    rpt_text(cr, x + sw + 12, yy, 0, 0.5, e[i].label);
  }
  cairo_restore(cr);
}

static void legend_swatch(cairo_t *cr, const rpt_legend_entry *e, double x, double yy, double sw) {
  set(cr, e->c);
  if (e->patch) {
    cairo_rectangle(cr, x, yy - 5, sw, 10);
    cairo_fill(cr);
  } else {
    cairo_set_line_width(cr, e->width > 0 ? e->width : 2);
    set_dash(cr, e->dash, e->width);
    cairo_move_to(cr, x, yy);
    cairo_line_to(cr, x + sw, yy);
    cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0);
  }
}

void rpt_legend_row(cairo_t *cr, double x, double y, const rpt_legend_entry *e, int n) {
  cairo_save(cr);
  rpt_font(cr, 11, 0);
  const double sw = 30;
  double xx = x + 6, yy = y + 10;
  for (int i = 0; i < n; i++) {
    cairo_text_extents_t te;
    cairo_text_extents(cr, e[i].label, &te);
    legend_swatch(cr, &e[i], xx, yy, sw);
    set(cr, RPT_BLACK);
    rpt_text(cr, xx + sw + 6, yy, 0, 0.5, e[i].label);
    xx += sw + 6 + te.x_advance + 22;
  }
  cairo_restore(cr);
}

void rpt_axes_corner(cairo_t *cr, const rpt_axes *a, const char *s) {
  cairo_save(cr);
  rpt_font(cr, 10, 0);
  cairo_text_extents_t te;
  cairo_text_extents(cr, s, &te);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, a->x + a->w - te.x_advance - 8, a->y + 1, te.x_advance + 7, 15);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
  rpt_text(cr, a->x + a->w - 4, a->y + 3, 1, 0, s);
  cairo_restore(cr);
}

void rpt_axes_note(cairo_t *cr, const rpt_axes *a, const char *s, rpt_rgba c) {
  cairo_save(cr);
  rpt_font(cr, 12, 1);
  set(cr, c);
  rpt_text(cr, a->x + 0.5 * a->w, a->y + 0.5 * a->h, 0.5, 0.5, s);
  cairo_restore(cr);
}
