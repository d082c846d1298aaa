/* report/output: report.html, playback.json and the 3-D viewer copied from web/. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "report/internal.h"
#include "report/kinematics.h"

/* ------------------------------------------------------------------------ files */
static char *read_all(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap + 1);
  size_t got;
  while ((got = fread(buf + n, 1, cap - n, f)) > 0) {
    n += got;
    if (n == cap) {
      cap *= 2;
      buf = realloc(buf, cap + 1);
    }
  }
  fclose(f);
  buf[n] = '\0';
  *len = n;
  return buf;
}

static int write_all(const char *path, const char *data, size_t len, nms_error *err) {
  char tmp[1200];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "wb");
  int ok = f && fwrite(data, 1, len, f) == len;
  if (f) ok &= fclose(f) == 0;
  if (!ok || rename(tmp, path) != 0) {
    unlink(tmp);
    nms_error_set(err, NMS_ERR_INTERNAL, "%s: writing failed", path);
    return -1;
  }
  return 0;
}

int rpt_copy_file(const char *src, const char *dst, nms_error *err) {
  size_t n;
  char *buf = read_all(src, &n);
  if (!buf) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: cannot read", src);
    return -1;
  }
  int rc = write_all(dst, buf, n, err);
  free(buf);
  return rc;
}

/* three.js r170's build/three.module.js is one file without imports and one export list at
 * its end; wrapped in a function that returns that list, it runs as a classic script, which
 * browsers also load from file:// (modules they refuse there). */
int rpt_wrap_esm(const char *src_path, const char *dst_path, nms_error *err) {
  size_t n;
  char *src = read_all(src_path, &n);
  if (!src) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: cannot read", src_path);
    return -1;
  }
  /* an import statement at the start of a line: not a single-file build */
  for (const char *q = src; q; q = strchr(q, '\n') ? strchr(q, '\n') + 1 : NULL) {
    if (!strncmp(q, "import {", 8) || !strncmp(q, "import * as", 11) || !strncmp(q, "import '", 8) ||
        !strncmp(q, "import \"", 8)) {
      nms_error_set(err, NMS_ERR_INPUT, "%s: imports other modules; use a single-file build (three r170)", src_path);
      free(src);
      return -1;
    }
  }
  char *ex = NULL;
  for (char *p = src; (p = strstr(p, "\nexport {")); p++) ex = p;
  char *end = ex ? strstr(ex, "};") : NULL;
  if (!ex || !end) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: no final export list", src_path);
    free(src);
    return -1;
  }
  char *list = ex + strlen("\nexport {");
  *end = '\0';
  char *out = NULL;
  size_t outn = 0;
  FILE *o = open_memstream(&out, &outn);
  fputs("/* three.js (MIT licence: three.LICENSE), from web/vendor/three.module.js, wrapped by\n"
        " * `nmsgait report` as a classic script that defines the global THREE. */\n"
        "var THREE = (function () {\n'use strict';\n", o);
  fwrite(src, 1, (size_t)(ex - src), o);
  fputs("\nreturn {", o);
  int first = 1;
  for (char *tok = strtok(list, ","); tok; tok = strtok(NULL, ",")) {
    char a[128] = "", as[8] = "", b[128] = "";
    int k = sscanf(tok, " %127[A-Za-z0-9_$] %7s %127[A-Za-z0-9_$]", a, as, b);
    if (k < 1) continue;
    const char *name = (k == 3 && !strcmp(as, "as")) ? b : a;
    fprintf(o, "%s%s: %s", first ? " " : ", ", name, a);
    first = 0;
  }
  fputs(" };\n})();\n", o);
  fclose(o);
  int rc = write_all(dst_path, out, outn, err);
  free(out);
  free(src);
  return rc;
}

/* ------------------------------------------------------------------------ playback */
static void jnum(FILE *f, double v, int dec) {
  if (isfinite(v)) fprintf(f, "%.*f", dec, v);
  else fputs("null", f);
}

static void jstr(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    unsigned char ch = (unsigned char)*s;
    if (ch == '"' || ch == '\\') fprintf(f, "\\%c", ch);
    else if (ch < 0x20) fprintf(f, "\\u%04x", ch);
    else fputc(ch, f);
  }
  fputc('"', f);
}

static void jtimes(FILE *f, const char *key, const rpt_contact *ct, int n, int on, int last) {
  fprintf(f, "\"%s\":[", key);
  int first = 1;
  for (int i = 0; i < n; i++)
    if (on ? ct[i].has_on : ct[i].has_off) {
      fprintf(f, "%s%.4f", first ? "" : ",", on ? ct[i].on_s : ct[i].off_s);
      first = 0;
    }
  fprintf(f, "]%s", last ? "" : ",");
}

int rpt_write_playback(rpt_ctx *c, nms_error *err) {
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  const rpt_table *tb = c->points ? &c->run.tab[RPT_SRC_COORD] : NULL;
  long n = tb ? tb->nrows : 0, step = 1;
  if (n >= 2) {
    double dt = (tb->col0[n - 1] - tb->col0[0]) / (n - 1);
    if (dt > 0) step = (long)fmax(1, floor(1.0 / c->opt.playback_fps / dt + 0.5));
  }
  long nf = n > 0 ? (n + step - 1) / step : 0;
  fputs("{\"format\":\"nmsgait-playback-1\",\"run_dir\":", f);
  jstr(f, c->dir);
  fputs(",\"message\":", f);
  jstr(f, c->points ? c->message : "no kinematics: the model could not be loaded or coordinates.sto is missing");
  fprintf(f, ",\"complete_gait_cycle\":%s,\"n_frames\":%ld,\"dt_s\":", c->complete ? "true" : "false", nf);
  jnum(f, n >= 2 ? (tb->col0[n - 1] - tb->col0[0]) / (n - 1) * step : NAN, 5);
  fputs(",\"frame\":\"model frame: X forward, Y left, Z up (m)\",\"points\":[", f);
  for (int p = 0; p < RPT_NPOINT; p++) fprintf(f, "%s\"%s\"", p ? "," : "", rpt_point_names[p]);
  fputs("],\"segments\":[", f);
  for (int s = 0; s < rpt_nsegment; s++)
    fprintf(f, "%s[%d,%d,%d]", s ? "," : "", rpt_segments[s].a, rpt_segments[s].b, rpt_segments[s].side);
  fputs("],\"sides\":[\"trunk\",\"right\",\"left\"],\"body_weight_N\":", f);
  jnum(f, c->mass_kg * 9.81, 2);
  fputs(",\"events_s\":{", f);
  jtimes(f, "right_heel_strike", c->contact[0], c->ncontact[0], 1, 0);
  jtimes(f, "right_toe_off", c->contact[0], c->ncontact[0], 0, 0);
  jtimes(f, "left_heel_strike", c->contact[1], c->ncontact[1], 1, 0);
  jtimes(f, "left_toe_off", c->contact[1], c->ncontact[1], 0, 1);
  fputs("},\"t\":[", f);
  for (long i = 0; i < nf; i++) {
    if (i) fputc(',', f);
    jnum(f, tb->col0[i * step], 4);
  }
  fputs("],\"frames\":[", f);
  for (long i = 0; i < nf; i++) {
    const double *P = c->points + i * step * RPT_NPOINT * 3;
    fputs(i ? ",[" : "[", f);
    for (int k = 0; k < RPT_NPOINT * 3; k++) {
      if (k) fputc(',', f);
      jnum(f, P[k], 4);
    }
    fputc(']', f);
  }
  fputs("],\"grf\":", f);
  const rpt_table *g = c->run.have[RPT_SRC_GRF] ? &c->run.tab[RPT_SRC_GRF] : NULL;
  static const char *const gcol[10] = {"ground_force_r_px", "ground_force_r_py", "ground_force_r_vx",
                                       "ground_force_r_vy", "ground_force_r_vz", "ground_force_l_px",
                                       "ground_force_l_py", "ground_force_l_vx", "ground_force_l_vy",
                                       "ground_force_l_vz"};
  int gk[10], gok = g != NULL && nf > 0;
  for (int k = 0; k < 10 && gok; k++)
    if ((gk[k] = rpt_table_find(g, gcol[k])) < 0) gok = 0;
  if (!gok) {
    fputs("null", f);
  } else {
    double *col = malloc(sizeof(double) * 10 * (size_t)g->nrows);
    for (int k = 0; k < 10; k++) rpt_table_column(g, gk[k], col + k * g->nrows);
    fputs("{\"columns\":[", f);
    for (int k = 0; k < 10; k++) fprintf(f, "%s\"%s\"", k ? "," : "", gcol[k]);
    fputs("],\"rows\":[", f);
    for (long i = 0; i < nf; i++) {
      double t = tb->col0[i * step];
      fputs(i ? ",[" : "[", f);
      for (int k = 0; k < 10; k++) {
        if (k) fputc(',', f);
        jnum(f, rpt_interp(g->col0, col + k * g->nrows, g->nrows, t), k % 5 < 2 ? 4 : 1);
      }
      fputc(']', f);
    }
    fputs("]}", f);
    free(col);
  }
  fputs("}\n", f);
  fclose(f);
  char path[1200];
  snprintf(path, sizeof path, "%s/playback.json", c->dir);
  int rc = write_all(path, buf, len, err);
  if (!rc) {
    /* the same data as a script, for a page opened from the file system (no fetch there) */
    const char *pre = "window.NMS_PLAYBACK = ";
    size_t pl = strlen(pre);
    char *js = malloc(pl + len + 4);
    memcpy(js, pre, pl);
    memcpy(js + pl, buf, len);
    while (len > 0 && (js[pl + len - 1] == '\n')) len--;
    memcpy(js + pl + len, ";\n", 3);
    snprintf(path, sizeof path, "%s/playback_data.js", c->dir);
    rc = write_all(path, js, pl + len + 2, err);
    free(js);
  }
  free(buf);
  if (rc) return rc;
  /* the viewer */
  char src[1200], dst[1200];
  static const char *const copy[][2] = {{"playback.html", "playback.html"},
                                        {"playback.js", "playback.js"},
                                        {"vendor/three.LICENSE", "three.LICENSE"}};
  for (size_t i = 0; i < sizeof copy / sizeof copy[0]; i++) {
    nms_error e = {0};
    snprintf(src, sizeof src, "%s/%s", c->web_dir, copy[i][0]);
    snprintf(dst, sizeof dst, "%s/%s", c->dir, copy[i][1]);
    if (rpt_copy_file(src, dst, &e)) {
      rpt_warn(c, "3-D viewer not copied: %s", e.msg);
      return 0;
    }
  }
  nms_error e = {0};
  snprintf(src, sizeof src, "%s/vendor/three.module.js", c->web_dir);
  snprintf(dst, sizeof dst, "%s/three.classic.js", c->dir);
  if (rpt_wrap_esm(src, dst, &e)) {
    rpt_warn(c, "3-D viewer incomplete: %s", e.msg);
    return 0;
  }
  c->playback_viewer = 1;
  return 0;
}

/* ------------------------------------------------------------------------ report.html */
static void esc(FILE *f, const char *s) {
  for (; s && *s; s++) {
    switch (*s) {
    case '<': fputs("&lt;", f); break;
    case '>': fputs("&gt;", f); break;
    case '&': fputs("&amp;", f); break;
    case '"': fputs("&quot;", f); break;
    default: fputc(*s, f);
    }
  }
}

static void cell(FILE *f, double v, int dec) {
  if (isfinite(v)) fprintf(f, "<td>%.*f</td>", dec, v);
  else fputs("<td class=na>&ndash;</td>", f);
}

static void cell_msd(FILE *f, double m, double sd, int dec) {
  if (!isfinite(m)) {
    fputs("<td class=na>&ndash;</td>", f);
    return;
  }
  if (isfinite(sd)) fprintf(f, "<td>%.*f &plusmn; %.*f</td>", dec, m, dec, sd);
  else fprintf(f, "<td>%.*f</td>", dec, m);
}

int rpt_write_html(rpt_ctx *c, nms_error *err) {
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  fputs("<!DOCTYPE html>\n<html lang=en><head><meta charset=utf-8><title>nmsgait gait report</title>\n"
        "<style>body{font-family:DejaVu Sans,Arial,sans-serif;margin:24px;max-width:1600px;color:#111}"
        "table{border-collapse:collapse;margin:8px 0 18px}td,th{border:1px solid #bbb;padding:3px 9px;text-align:right}"
        "th{background:#eee}td:first-child,th:first-child{text-align:left}.na{color:#999;text-align:center}"
        ".bad{background:#fdd;border:1px solid #c66;padding:8px 12px}.ok{background:#efe;border:1px solid #6a6;padding:8px 12px}"
        "img{max-width:100%;border:1px solid #ddd;margin:4px 0 14px}.side{display:flex;gap:28px;flex-wrap:wrap}"
        "small{color:#555}</style></head><body>\n<h1>nmsgait gait report</h1>\n<p>Run: <code>", f);
  esc(f, c->dir);
  fputs("</code>. Hase &amp; Yamazaki (2002), section 3.3 and Figs. 4, 5, 7. Rules: <code>docs/report.md</code>.</p>\n", f);
  fprintf(f, "<p class=%s><b>", c->complete ? "ok" : "bad");
  esc(f, c->message);
  fputs("</b></p>\n", f);
  if (c->warnings[0]) {
    fputs("<p><small>Notes: ", f);
    esc(f, c->warnings);
    fputs("</small></p>\n", f);
  }
  if (c->playback_viewer)
    fputs("<p><a href=\"playback.html\"><b>3-D playback</b></a> (drag to turn, wheel to zoom; opens from the file "
          "system or a local server)</p>\n", f);
  /* gait table */
  const cJSON *st = c->ref_st;
  fputs("<div class=side><div><h2>Gait parameters</h2><table><tr><th>quantity</th><th>simulated (mean &plusmn; SD)</th>"
        "<th>paper (H&amp;Y 2002)</th><th>reference set A</th></tr>\n", f);
  struct {
    const char *label;
    int q;
    double paper;
    const char *ref;
    int dec;
  } rows[] = {{"speed (m/s)", ST_SPEED, PAPER_SPEED_MPS, "speed_m_per_s", 2},
              {"stride length (m)", ST_STRIDE, PAPER_STRIDE_M, "stride_length_m", 2},
              {"step width (m)", ST_WIDTH, PAPER_STEP_WIDTH_M, "step_width_m", 3},
              {"cycle time (s)", ST_CYCLE, PAPER_CYCLE_S, "stride_time_s", 3},
              {"cadence (steps/min)", ST_CADENCE, 120.0 / PAPER_CYCLE_S, "cadence_steps_per_min", 1},
              {"stance fraction", ST_STANCE, NAN, "stance_fraction", 3},
              {"double-support fraction", ST_DSUPPORT, NAN, "double_support_fraction_total", 3}};
  for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
    fprintf(f, "<tr><td>%s%s</td>", rows[i].label, rows[i].q == ST_CADENCE ? " <small>(paper: 2/cycle time)</small>" : "");
    cell_msd(f, c->st_mean[rows[i].q], c->st_sd[rows[i].q], rows[i].dec);
    cell(f, rows[i].paper, rows[i].dec);
    cell(f, rpt_json_get(st, rows[i].ref), rows[i].dec);
    fputs("</tr>\n", f);
  }
  fputs("<tr><td>cost of transport (J/(kg m))</td>", f);
  cell(f, rpt_json_get(c->summary, "cost_of_transport_J_per_kg_m"), 2);
  cell(f, NAN, 0);
  cell(f, rpt_json_get(c->ref_met, "cost_of_transport_J_per_kg_per_m"), 1);
  fputs("</tr>\n<tr><td>S, specific power (eq. 2)</td>", f);
  cell(f, rpt_json_get(c->summary, "specific_power"), 4);
  fputs("<td class=na>&ndash;</td><td class=na>&ndash;</td></tr>\n<tr><td>D, tension rate (eq. 3)</td>", f);
  double D = rpt_json_get(c->summary, "tension_rate");
  if (isfinite(D)) fprintf(f, "<td>%.4g</td>", D);
  else cell(f, NAN, 0);
  fputs("<td class=na>&ndash;</td><td class=na>&ndash;</td></tr>\n<tr><td>C, criterion (eq. 1)</td>", f);
  double C = rpt_json_get(c->summary, "criterion");
  if (isfinite(C)) fprintf(f, "<td>%.4g</td>", C);
  else cell(f, NAN, 0);
  fprintf(f, "<td class=na>&ndash;</td><td class=na>&ndash;</td></tr>\n<tr><td>cycles averaged</td><td>%d of %d</td>"
             "<td class=na>&ndash;</td><td>1</td></tr>\n</table>\n", c->nused, c->ncycle);
  fprintf(f, "<p><small>Body mass %.2f kg (", c->mass_kg);
  esc(f, c->mass_source);
  fputs("); the reference subject's is 72.6 kg. Reference speed, stride length and step width are derived (SOURCES.md); "
        "its cost of transport is a secondary, low-confidence value.</small></p></div>\n", f);
  /* correlations */
  fputs("<div><h2>Curves against the reference</h2><table><tr><th>curve</th><th>unit</th><th>reference</th>"
        "<th>Pearson r</th><th>RMS difference</th></tr>\n", f);
  for (int i = 0; i < c->ncurve; i++) {
    const rpt_curve *cv = &c->curve[i];
    if (!cv->has_ref) continue;
    fputs("<tr><td>", f);
    esc(f, cv->name);
    fputs("</td><td>", f);
    esc(f, cv->unit);
    fputs("</td><td>", f);
    esc(f, cv->ref_file);
    fputs("</td>", f);
    cell(f, cv->r, 2);
    cell(f, cv->rms, 3);
    fputs("</tr>\n", f);
  }
  fputs("</table><p><small>Muscle forces are compared (r only) with EMG envelopes of another subject. "
        "The subtalar angles of the reference have no counterpart in the model.</small></p></div></div>\n", f);
  /* figures */
  static const char *const figs[][2] = {
      {"fig4_stick", "Fig. 4: stick figures every 0.1 s, side and top views (right solid, left dashed)"},
      {"fig5_phase", "Fig. 5: phase planes of hip, knee and ankle over the whole run"},
      {"fig7a_muscles", "Fig. 7(a): right-leg muscle tensions"},
      {"fig7b_moments", "Fig. 7(b): joint moments"},
      {"fig7c_angles", "Fig. 7(c): joint angles"},
      {"fig7d_grf", "Fig. 7(d): ground reaction forces"}};
  if (c->opt.figures) {
    fputs("<h2>Figures</h2>\n", f);
    for (size_t i = 0; i < sizeof figs / sizeof figs[0]; i++)
      fprintf(f, "<h3>%s <small>(<a href=\"%s.svg\">SVG</a>)</small></h3>\n<img src=\"%s.png\" alt=\"%s\">\n",
              figs[i][1], figs[i][0], figs[i][0], figs[i][0]);
  }
  fputs("<p><small>Files: gait_cycle.csv (101 points, reference column names and signs, _sd columns), gait.json, "
        "playback.json. Written by <code>nmsgait report</code>.</small></p>\n</body></html>\n", f);
  fclose(f);
  char path[1200];
  snprintf(path, sizeof path, "%s/report.html", c->dir);
  int rc = write_all(path, buf, len, err);
  free(buf);
  (void)errno;
  return rc;
}
