/* report/plot: a small 2-D plotting layer on cairo (axes, ticks, labels, legends, lines,
 * bands), drawn once per output: a PNG (image surface) and an SVG (SVG surface). */
#ifndef NMS_REPORT_PLOT_H
#define NMS_REPORT_PLOT_H

#include <cairo.h>

#include "nmsgait.h"

typedef struct {
  double r, g, b, a;
} rpt_rgba;

typedef struct {
  double x, y, w, h;            /* the data area in device units */
  double xmin, xmax, ymin, ymax;
  int equal;                    /* 1: equal scale on both axes (stick figures) */
} rpt_axes;

typedef void (*rpt_draw_fn)(cairo_t *cr, double w, double h, void *ctx);

/* Writes dir/base.png and dir/base.svg, w x h (device units = PNG pixels). */
int rpt_figure_save(const char *dir, const char *base, double w, double h, rpt_draw_fn draw,
                    void *ctx, nms_error *err);

void rpt_font(cairo_t *cr, double size, int bold);
/* ax: 0 left, 0.5 centre, 1 right; ay: 0 top, 0.5 middle, 1 bottom of the text's ink box */
void rpt_text(cairo_t *cr, double x, double y, double ax, double ay, const char *s);
void rpt_text_rotated(cairo_t *cr, double x, double y, const char *s); /* vertical, centred */

/* Data range helpers: grow [lo, hi] by the finite values; finish with padding, and a
 * minimum span when the data are (nearly) constant or absent. */
void rpt_range_add(double *lo, double *hi, const double *v, long n);
void rpt_range_finish(double *lo, double *hi, double pad_frac, double min_span);

/* Widens one range so that both axes have the same scale (a->equal). */
void rpt_axes_equalize(rpt_axes *a);

double rpt_px(const rpt_axes *a, double x);
double rpt_py(const rpt_axes *a, double y);

/* Frame, ticks with round numbers, light grid, tick labels, axis labels and a title. */
void rpt_axes_draw(cairo_t *cr, const rpt_axes *a, const char *title, const char *xlabel,
                   const char *ylabel);

/* Polyline through the finite points (breaks at NaN), clipped to the axes. dash: 0 solid,
 * 1 dashed, 2 dotted. */
void rpt_line(cairo_t *cr, const rpt_axes *a, const double *x, const double *y, long n,
              rpt_rgba c, double width, int dash);
/* Filled band lo..hi (breaks at NaN). */
void rpt_band(cairo_t *cr, const rpt_axes *a, const double *x, const double *lo, const double *hi,
              long n, rpt_rgba c);
void rpt_vline(cairo_t *cr, const rpt_axes *a, double x, rpt_rgba c, double width, int dash);

/* Legend box at (x, y) (top-left), one row per entry; kind 0 line, 1 filled patch. */
typedef struct {
  const char *label;
  rpt_rgba c;
  int dash;
  int patch;
  double width;
} rpt_legend_entry;
void rpt_legend(cairo_t *cr, double x, double y, const rpt_legend_entry *e, int n);
/* The same entries side by side on one row, starting at (x, y) (top-left). */
void rpt_legend_row(cairo_t *cr, double x, double y, const rpt_legend_entry *e, int n);
/* Small text in a white box at the top right corner inside the axes. */
void rpt_axes_corner(cairo_t *cr, const rpt_axes *a, const char *s);

/* Message in the middle of the axes (e.g. "no complete gait cycle"). */
void rpt_axes_note(cairo_t *cr, const rpt_axes *a, const char *s, rpt_rgba c);

extern const rpt_rgba RPT_BLACK, RPT_GREY, RPT_LIGHTGREY, RPT_RED, RPT_BLUE, RPT_BAND, RPT_DARKRED;

#endif
