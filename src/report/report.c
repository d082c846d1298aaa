/* report: events, cycles, curves, gait_cycle.csv and gait.json; the figures, the page and
 * the playback are in figures.c and output.c (docs/report.md). */
#include "report/report.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "model.h"
#include "report/internal.h"
#include "report/kinematics.h"

const char *const rpt_ref_files[REF_N] = {"kinematics.csv", "grf.csv", "moments.csv",
                                          "moments_3d_partial.csv", "emg_envelope.csv"};

void nms_report_options_default(nms_report_options *o) {
  memset(o, 0, sizeof *o);
  o->skip_s = 2.0;
  o->figures = 1;
  o->playback = 1;
  o->playback_fps = 50;
}

void rpt_warn(rpt_ctx *c, const char *fmt, ...) {
  size_t l = strlen(c->warnings);
  if (l + 4 >= sizeof c->warnings) return;
  if (l) {
    snprintf(c->warnings + l, sizeof c->warnings - l, "; ");
    l += 2;
  }
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(c->warnings + l, sizeof c->warnings - l, fmt, ap);
  va_end(ap);
}

void rpt_json_num(cJSON *o, const char *key, double v) {
  if (isfinite(v)) cJSON_AddNumberToObject(o, key, v);
  else cJSON_AddNullToObject(o, key);
}

cJSON *rpt_json_read(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  if (n < 0 || n > (64L << 20)) {
    fclose(f);
    return NULL;
  }
  char *buf = malloc((size_t)n + 1);
  size_t got = fread(buf, 1, (size_t)n, f);
  fclose(f);
  buf[got] = '\0';
  cJSON *j = cJSON_Parse(buf);
  free(buf);
  return j;
}

double rpt_json_get(const cJSON *o, const char *key) {
  const cJSON *v = o ? cJSON_GetObjectItemCaseSensitive(o, key) : NULL;
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* ------------------------------------------------------------------------ events, cycles */
static void find_events(rpt_ctx *c) {
  rpt_event_rule_default(&c->rule);
  if (!c->run.have[RPT_SRC_GRF]) {
    rpt_warn(c, "grf.sto missing: no gait events");
    return;
  }
  const rpt_table *g = &c->run.tab[RPT_SRC_GRF];
  const char *col[2] = {"ground_force_r_vz", "ground_force_l_vz"};
  double *fz = malloc(sizeof(double) * (size_t)(g->nrows > 0 ? g->nrows : 1));
  for (int f = 0; f < 2; f++) {
    int k = rpt_table_find(g, col[f]);
    if (k < 0) {
      rpt_warn(c, "grf.sto has no %s", col[f]);
      continue;
    }
    rpt_table_column(g, k, fz);
    int n = rpt_contacts(g->col0, fz, g->nrows, &c->rule, c->contact[f], RPT_MAX_CONTACT);
    c->ncontact[f] = n < RPT_MAX_CONTACT ? n : RPT_MAX_CONTACT;
  }
  free(fz);
}

static int count_strikes(const rpt_ctx *c, int f) {
  int n = 0;
  for (int i = 0; i < c->ncontact[f]; i++) n += c->contact[f][i].has_on;
  return n;
}

/* the value of a stick point's coordinate at time t */
static double point_at(const rpt_ctx *c, int p, int k, double t) {
  if (!c->points) return NAN;
  const rpt_table *tb = &c->run.tab[RPT_SRC_COORD];
  long n = tb->nrows;
  if (n < 1 || !(t >= tb->col0[0]) || !(t <= tb->col0[n - 1])) return NAN;
  long lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    long mid = (lo + hi) / 2;
    if (tb->col0[mid] <= t) lo = mid;
    else hi = mid;
  }
  double a = tb->col0[hi] > tb->col0[lo] ? (t - tb->col0[lo]) / (tb->col0[hi] - tb->col0[lo]) : 0;
  if (a < 0) a = 0;
  if (a > 1) a = 1;
  double y0 = c->points[(lo * RPT_NPOINT + p) * 3 + k], y1 = c->points[(hi * RPT_NPOINT + p) * 3 + k];
  return y0 + a * (y1 - y0);
}

static double coord_at(const rpt_ctx *c, const char *name, double t) {
  if (!c->run.have[RPT_SRC_COORD]) return NAN;
  const rpt_table *tb = &c->run.tab[RPT_SRC_COORD];
  int k = rpt_table_find(tb, name);
  if (k < 0) return NAN;
  double *y = malloc(sizeof(double) * (size_t)(tb->nrows > 0 ? tb->nrows : 1));
  rpt_table_column(tb, k, y);
  double v = rpt_interp(tb->col0, y, tb->nrows, t);
  free(y);
  return v;
}

/* one spatiotemporal measure (ST_*) of a cycle */
static double cycle_measure(const rpt_cycle *cy, int q) {
  double T = cy->t1 - cy->t0;
  return q == ST_SPEED ? cy->speed : q == ST_STRIDE ? cy->stride : q == ST_WIDTH ? cy->width
       : q == ST_CYCLE ? T : q == ST_CADENCE ? 120.0 / T : q == ST_STANCE ? cy->stance / T
       : cy->dsupport / T;
}

static void find_cycles(rpt_ctx *c) {
  const rpt_contact *R = c->contact[0], *L = c->contact[1];
  int nr = c->ncontact[0], nl = c->ncontact[1];
  c->cycle = calloc((size_t)(nr > 0 ? nr : 1), sizeof *c->cycle);
  c->ncycle = 0;
  for (int i = 0; i + 1 < nr; i++) {
    if (!R[i].has_on || !R[i].has_off || !R[i + 1].has_on) continue;
    double t0 = R[i].on_s, t1 = R[i + 1].on_s, T = t1 - t0;
    if (!(T >= 0.2 && T <= 4.0)) continue;
    int l_on = 0, l_off = 0;
    for (int j = 0; j < nl; j++) {
      if (L[j].has_on && L[j].on_s > t0 && L[j].on_s < t1) l_on = 1;
      if (L[j].has_off && L[j].off_s > t0 && L[j].off_s < t1) l_off = 1;
    }
    if (!l_on || !l_off) continue;
    rpt_cycle *cy = &c->cycle[c->ncycle++];
    cy->t0 = t0;
    cy->t1 = t1;
    cy->stance = R[i].off_s - t0;
    cy->dsupport = rpt_overlap(R, nr, L, nl, t0, t1);
    cy->speed = (coord_at(c, "pelvis_tx", t1) - coord_at(c, "pelvis_tx", t0)) / T;
    double xa0 = point_at(c, RPT_P_ANKLE_R, 0, t0), xa1 = point_at(c, RPT_P_ANKLE_R, 0, t1);
    cy->stride = isfinite(xa0) && isfinite(xa1) ? xa1 - xa0 : cy->speed * T;
    /* step width: ankle centres' mediolateral distance at each heel strike in the cycle */
    double ws = 0;
    int wn = 0;
    double w0 = fabs(point_at(c, RPT_P_ANKLE_R, 1, t0) - point_at(c, RPT_P_ANKLE_L, 1, t0));
    if (isfinite(w0)) ws += w0, wn++;
    for (int j = 0; j < nl; j++)
      if (L[j].has_on && L[j].on_s > t0 && L[j].on_s < t1) {
        double w = fabs(point_at(c, RPT_P_ANKLE_R, 1, L[j].on_s) - point_at(c, RPT_P_ANKLE_L, 1, L[j].on_s));
        if (isfinite(w)) ws += w, wn++;
      }
    cy->width = wn ? ws / wn : NAN;
  }
  /* which cycles are averaged */
  c->nused = 0;
  for (int i = 0; i < c->ncycle; i++)
    if (c->cycle[i].t0 >= c->opt.skip_s) c->cycle[i].used = 1, c->nused++;
  if (c->nused) {
    snprintf(c->cycles_rule, sizeof c->cycles_rule, "cycles starting at or after %.3g s", c->opt.skip_s);
  } else if (c->ncycle >= 2) {
    for (int i = 1; i < c->ncycle; i++) c->cycle[i].used = 1, c->nused++;
    snprintf(c->cycles_rule, sizeof c->cycles_rule,
             "no cycle starts after %.3g s: all cycles but the first", c->opt.skip_s);
  } else if (c->ncycle == 1) {
    c->cycle[0].used = 1;
    c->nused = 1;
    snprintf(c->cycles_rule, sizeof c->cycles_rule,
             "only one complete cycle: it is used, start-up transient included");
  } else {
    snprintf(c->cycles_rule, sizeof c->cycles_rule, "none");
  }
  c->complete = c->nused > 0;
  if (c->complete) {
    snprintf(c->message, sizeof c->message, "%d complete gait cycle%s found, %d averaged (%s)",
             c->ncycle, c->ncycle == 1 ? "" : "s", c->nused, c->cycles_rule);
  } else {
    double tend = NAN;
    for (int s = 0; s < RPT_NSRC && !isfinite(tend); s++)
      if (c->run.have[s] && c->run.tab[s].nrows > 0) tend = c->run.tab[s].col0[c->run.tab[s].nrows - 1];
    const cJSON *cause = c->summary ? cJSON_GetObjectItemCaseSensitive(c->summary, "fall_cause") : NULL;
    const cJSON *fell = c->summary ? cJSON_GetObjectItemCaseSensitive(c->summary, "fell") : NULL;
    char fall[200] = "";
    if (cJSON_IsTrue(fell))
      snprintf(fall, sizeof fall, "; the run fell at %.3g s (%s)", rpt_json_get(c->summary, "fall_time_s"),
               cJSON_IsString(cause) ? cause->valuestring : "?");
    char span[64] = "";
    if (isfinite(tend)) snprintf(span, sizeof span, " in %.3g s of data", tend);
    if (!c->run.have[RPT_SRC_GRF])
      snprintf(c->message, sizeof c->message, "no complete gait cycle: no ground reaction forces (grf.sto)%s%s", span, fall);
    else
      snprintf(c->message, sizeof c->message, "no complete gait cycle: %d right and %d left heel strikes%s%s",
               count_strikes(c, 0), count_strikes(c, 1), span, fall);
  }
  /* spatiotemporal means and SDs over the used cycles */
  for (int q = 0; q < 7; q++) {
    double s = 0, ss = 0;
    int n = 0;
    for (int i = 0; i < c->ncycle; i++) {
      const rpt_cycle *cy = &c->cycle[i];
      if (!cy->used) continue;
      double v = cycle_measure(cy, q);
      if (isfinite(v)) s += v, n++;
    }
    c->st_mean[q] = n ? s / n : NAN;
    for (int i = 0; i < c->ncycle; i++) {
      const rpt_cycle *cy = &c->cycle[i];
      if (!cy->used) continue;
      double v = cycle_measure(cy, q);
      if (isfinite(v)) ss += (v - c->st_mean[q]) * (v - c->st_mean[q]);
    }
    c->st_sd[q] = n >= 2 ? sqrt(ss / (n - 1)) : NAN;
  }
}

/* ------------------------------------------------------------------------ curves */
static void curve_cycles(rpt_ctx *c, rpt_curve *cv) {
  double *y;
  const double *t;
  long n;
  for (int k = 0; k < RPT_NPT; k++) cv->mean[k] = cv->sd[k] = NAN;
  if (rpt_series(&c->run, cv->name, &y, &t, &n)) {
    cv->available = 0;
    return;
  }
  cv->available = 1;
  if (c->nused) {
    double *cyc = malloc(sizeof(double) * RPT_NPT * (size_t)c->nused);
    int j = 0;
    for (int i = 0; i < c->ncycle; i++)
      if (c->cycle[i].used) rpt_normalize(t, y, n, c->cycle[i].t0, c->cycle[i].t1, cyc + RPT_NPT * j++);
    rpt_mean_sd(cyc, c->nused, cv->mean, cv->sd);
    free(cyc);
  }
  free(y);
}

static void curve_reference(rpt_ctx *c, rpt_curve *cv, int ref, const char *col) {
  cv->has_ref = 0;
  cv->r = cv->rms = NAN;
  for (int k = 0; k < RPT_NPT; k++) cv->ref[k] = NAN;
  if (ref < 0 || !c->have_ref[ref]) return;
  int k = rpt_table_find(&c->ref[ref], col);
  if (k < 0) return;
  const rpt_table *tb = &c->ref[ref];
  double *y = malloc(sizeof(double) * (size_t)(tb->nrows > 0 ? tb->nrows : 1));
  rpt_table_column(tb, k, y);
  rpt_resample(tb->col0, y, (int)tb->nrows, cv->ref);
  free(y);
  cv->has_ref = 1;
  snprintf(cv->ref_file, sizeof cv->ref_file, "%.47s", rpt_ref_files[ref]);
  snprintf(cv->ref_col, sizeof cv->ref_col, "%.95s", col);
  cv->r = rpt_pearson(cv->mean, cv->ref, RPT_NPT, &cv->npair);
  cv->rms = ref == REF_EMG ? NAN : rpt_rms_diff(cv->mean, cv->ref, RPT_NPT);
}

static int ref_index(const char *file) {
  for (int r = 0; r < REF_N; r++)
    if (file && !strcmp(file, rpt_ref_files[r])) return r;
  return -1;
}

static void build_curves(rpt_ctx *c) {
  char mus[NMS_MAX_MUSCLE][64];
  int nm = rpt_right_leg_muscles(&c->run, mus, NMS_MAX_MUSCLE);
  c->curve = calloc((size_t)(rpt_nspec + nm), sizeof *c->curve);
  c->ncurve = 0;
  for (int i = 0; i < rpt_nspec; i++) {
    rpt_curve *cv = &c->curve[c->ncurve++];
    const rpt_spec *sp = &rpt_specs[i];
    cv->spec = sp;
    snprintf(cv->name, sizeof cv->name, "%s", sp->name);
    snprintf(cv->unit, sizeof cv->unit, "%s", sp->unit);
    snprintf(cv->label, sizeof cv->label, "%s", sp->label);
    cv->fig = sp->fig;
    curve_cycles(c, cv);
    curve_reference(c, cv, ref_index(sp->ref_file), sp->name);
  }
  for (int i = 0; i < nm; i++) {
    rpt_curve *cv = &c->curve[c->ncurve++];
    snprintf(cv->name, sizeof cv->name, "%.63s_N", mus[i]);
    snprintf(cv->unit, sizeof cv->unit, "N");
    snprintf(cv->label, sizeof cv->label, "%.63s", mus[i]);
    cv->fig = RPT_FIG_MUSCLE;
    curve_cycles(c, cv);
    const char *emg = rpt_emg_for_muscle(mus[i]);
    curve_reference(c, cv, emg ? REF_EMG : -1, emg ? emg : "");
  }
}

/* ------------------------------------------------------------------------ outputs */
static FILE *open_tmp(const char *dir, const char *name, char *tmp, char *path, size_t cap,
                      nms_error *err) {
  snprintf(path, cap, "%s/%s", dir, name);
  snprintf(tmp, cap, "%s/.%s.tmp", dir, name);
  FILE *f = fopen(tmp, "w");
  if (!f) nms_error_set(err, NMS_ERR_INTERNAL, "%s: cannot write", tmp);
  return f;
}

static int close_tmp(FILE *f, const char *tmp, const char *path, nms_error *err) {
  int bad = ferror(f);
  bad |= fclose(f) != 0;
  if (bad || rename(tmp, path) != 0) {
    unlink(tmp);
    nms_error_set(err, NMS_ERR_INTERNAL, "%s: writing failed", path);
    return -1;
  }
  return 0;
}

static void csv_num(FILE *f, double v) {
  if (isfinite(v)) fprintf(f, ",%.6g", v);
  else fputc(',', f);
}

static int write_cycle_csv(rpt_ctx *c, nms_error *err) {
  char tmp[1200], path[1200];
  FILE *f = open_tmp(c->dir, "gait_cycle.csv", tmp, path, sizeof path, err);
  if (!f) return -1;
  fprintf(f, "cycle_pct");
  for (int i = 0; i < c->ncurve; i++) fprintf(f, ",%s,%s_sd", c->curve[i].name, c->curve[i].name);
  fputc('\n', f);
  for (int k = 0; k < RPT_NPT; k++) {
    fprintf(f, "%d", k);
    for (int i = 0; i < c->ncurve; i++) {
      csv_num(f, c->curve[i].mean[k]);
      csv_num(f, c->curve[i].sd[k]);
    }
    fputc('\n', f);
  }
  return close_tmp(f, tmp, path, err);
}

static void add_times(cJSON *o, const char *key, const rpt_contact *ct, int n, int on) {
  cJSON *a = cJSON_AddArrayToObject(o, key);
  for (int i = 0; i < n; i++)
    if (on ? ct[i].has_on : ct[i].has_off) cJSON_AddItemToArray(a, cJSON_CreateNumber(on ? ct[i].on_s : ct[i].off_s));
}

static void copy_json_num(cJSON *dst, const char *dkey, const cJSON *src, const char *skey) {
  rpt_json_num(dst, dkey, rpt_json_get(src, skey));
}

static int write_gait_json(rpt_ctx *c, nms_error *err) {
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "run_dir", c->dir);
  cJSON_AddBoolToObject(o, "complete_gait_cycle", c->complete);
  cJSON_AddStringToObject(o, "message", c->message);
  cJSON_AddNumberToObject(o, "n_cycles_used", c->nused);
  cJSON_AddNumberToObject(o, "n_cycles_found", c->ncycle);
  cJSON_AddStringToObject(o, "cycles_rule", c->cycles_rule);
  cJSON_AddNumberToObject(o, "skip_s", c->opt.skip_s);
  rpt_json_num(o, "body_mass_kg", c->mass_kg);
  cJSON_AddStringToObject(o, "body_mass_source", c->mass_source);
  static const char *const key[7] = {"speed_m_per_s", "stride_length_m", "step_width_m", "cycle_time_s",
                                     "cadence_steps_per_min", "stance_fraction", "double_support_fraction"};
  for (int q = 0; q < 7; q++) {
    char k[80];
    rpt_json_num(o, key[q], c->st_mean[q]);
    snprintf(k, sizeof k, "%s_sd", key[q]);
    rpt_json_num(o, k, c->st_sd[q]);
  }
  copy_json_num(o, "cost_of_transport_J_per_kg_m", c->summary, "cost_of_transport_J_per_kg_m");
  copy_json_num(o, "S_specific_power", c->summary, "specific_power");
  copy_json_num(o, "D_tension_rate", c->summary, "tension_rate");
  copy_json_num(o, "C_criterion", c->summary, "criterion");
  cJSON *run = cJSON_AddObjectToObject(o, "run");
  const cJSON *fell = c->summary ? cJSON_GetObjectItemCaseSensitive(c->summary, "fell") : NULL;
  if (cJSON_IsBool(fell)) cJSON_AddBoolToObject(run, "fell", cJSON_IsTrue(fell));
  else cJSON_AddNullToObject(run, "fell");
  copy_json_num(run, "fall_time_s", c->summary, "fall_time_s");
  copy_json_num(run, "sim_time_s", c->summary, "sim_time_s");
  copy_json_num(run, "distance_m", c->summary, "distance_m");
  cJSON_AddBoolToObject(run, "summary_json_found", c->summary != NULL);
  cJSON_AddStringToObject(run, "model", c->model ? c->model_path : "");
  /* events and cycles */
  cJSON *ev = cJSON_AddObjectToObject(o, "events_s");
  add_times(ev, "right_heel_strike", c->contact[0], c->ncontact[0], 1);
  add_times(ev, "right_toe_off", c->contact[0], c->ncontact[0], 0);
  add_times(ev, "left_heel_strike", c->contact[1], c->ncontact[1], 1);
  add_times(ev, "left_toe_off", c->contact[1], c->ncontact[1], 0);
  cJSON *rule = cJSON_AddObjectToObject(o, "event_rule");
  cJSON_AddNumberToObject(rule, "threshold_N", c->rule.threshold_N);
  cJSON_AddNumberToObject(rule, "hysteresis_N", c->rule.hysteresis_N);
  cJSON_AddNumberToObject(rule, "min_off_s", c->rule.min_off_s);
  cJSON_AddNumberToObject(rule, "min_on_s", c->rule.min_on_s);
  cJSON *cyc = cJSON_AddArrayToObject(o, "cycles");
  for (int i = 0; i < c->ncycle; i++) {
    const rpt_cycle *cy = &c->cycle[i];
    cJSON *e = cJSON_CreateObject();
    rpt_json_num(e, "start_s", cy->t0);
    rpt_json_num(e, "end_s", cy->t1);
    rpt_json_num(e, "stance_fraction", cy->stance / (cy->t1 - cy->t0));
    rpt_json_num(e, "double_support_fraction", cy->dsupport / (cy->t1 - cy->t0));
    rpt_json_num(e, "speed_m_per_s", cy->speed);
    rpt_json_num(e, "stride_length_m", cy->stride);
    rpt_json_num(e, "step_width_m", cy->width);
    cJSON_AddBoolToObject(e, "used", cy->used);
    cJSON_AddItemToArray(cyc, e);
  }
  /* paper and reference */
  cJSON *p = cJSON_AddObjectToObject(o, "paper");
  cJSON_AddNumberToObject(p, "speed_m_per_s", PAPER_SPEED_MPS);
  cJSON_AddNumberToObject(p, "stride_length_m", PAPER_STRIDE_M);
  cJSON_AddNumberToObject(p, "step_width_m", PAPER_STEP_WIDTH_M);
  cJSON_AddNumberToObject(p, "cycle_time_s", PAPER_CYCLE_S);
  cJSON_AddStringToObject(p, "source", "Hase & Yamazaki (2002), section 3.3");
  cJSON *r = cJSON_AddObjectToObject(o, "reference");
  copy_json_num(r, "speed_m_per_s", c->ref_st, "speed_m_per_s");
  copy_json_num(r, "stride_length_m", c->ref_st, "stride_length_m");
  copy_json_num(r, "step_width_m", c->ref_st, "step_width_m");
  copy_json_num(r, "cycle_time_s", c->ref_st, "stride_time_s");
  copy_json_num(r, "cadence_steps_per_min", c->ref_st, "cadence_steps_per_min");
  copy_json_num(r, "stance_fraction", c->ref_st, "stance_fraction");
  copy_json_num(r, "double_support_fraction", c->ref_st, "double_support_fraction_total");
  copy_json_num(r, "cost_of_transport_J_per_kg_m", c->ref_met, "cost_of_transport_J_per_kg_per_m");
  copy_json_num(r, "body_mass_kg", c->ref_st, "body_mass_kg");
  cJSON_AddStringToObject(r, "source", "data/gait-reference (set A, OpenSim subject01_walk1; SOURCES.md)");
  /* curves */
  cJSON *cu = cJSON_AddObjectToObject(o, "curves");
  for (int i = 0; i < c->ncurve; i++) {
    const rpt_curve *cv = &c->curve[i];
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "unit", cv->unit);
    cJSON_AddBoolToObject(e, "available", cv->available);
    if (cv->has_ref) {
      cJSON_AddStringToObject(e, "reference_file", cv->ref_file);
      cJSON_AddStringToObject(e, "reference_column", cv->ref_col);
    } else {
      cJSON_AddNullToObject(e, "reference_file");
      cJSON_AddNullToObject(e, "reference_column");
    }
    rpt_json_num(e, "pearson_r", cv->r);
    rpt_json_num(e, "rms_difference", cv->rms);
    cJSON_AddNumberToObject(e, "n_points_compared", cv->has_ref ? cv->npair : 0);
    if (cv->spec) cJSON_AddStringToObject(e, "conversion", cv->spec->rule);
    else if (cv->has_ref)
      cJSON_AddStringToObject(e, "conversion", "muscle force in N; compared by Pearson r only with the reference EMG envelope (another subject, normalized)");
    else cJSON_AddStringToObject(e, "conversion", "muscle force in N");
    cJSON_AddItemToObject(cu, cv->name, e);
  }
  cJSON *om = cJSON_AddObjectToObject(o, "reference_columns_without_counterpart");
  cJSON_AddStringToObject(om, "subtalar_angle_r_deg", "the model's foot has no subtalar joint");
  cJSON_AddStringToObject(om, "subtalar_angle_l_deg", "the model's foot has no subtalar joint");
  cJSON_AddStringToObject(o, "warnings", c->warnings);
  char *text = cJSON_Print(o);
  cJSON_Delete(o);
  char tmp[1200], path[1200];
  FILE *f = open_tmp(c->dir, "gait.json", tmp, path, sizeof path, err);
  if (!f) {
    free(text);
    return -1;
  }
  fputs(text ? text : "{}", f);
  fputc('\n', f);
  free(text);
  return close_tmp(f, tmp, path, err);
}

/* ------------------------------------------------------------------------ entry */
static int readable(const char *p) { return p && access(p, R_OK) == 0; }

static void load_reference(rpt_ctx *c) {
  char path[1200];
  for (int r = 0; r < REF_N; r++) {
    nms_error e = {0};
    snprintf(path, sizeof path, "%s/%s", c->ref_dir, rpt_ref_files[r]);
    c->have_ref[r] = rpt_table_read_csv(&c->ref[r], path, &e) == 0;
    if (!c->have_ref[r]) rpt_warn(c, "reference %s not readable", path);
  }
  snprintf(path, sizeof path, "%s/spatiotemporal.json", c->ref_dir);
  c->ref_st = rpt_json_read(path);
  snprintf(path, sizeof path, "%s/metabolic_cost.json", c->ref_dir);
  c->ref_met = rpt_json_read(path);
}

static void load_model(rpt_ctx *c) {
  const char *p = c->opt.model_path;
  const cJSON *sm = c->summary ? cJSON_GetObjectItemCaseSensitive(c->summary, "model") : NULL;
  if (!p && cJSON_IsString(sm) && readable(sm->valuestring)) p = sm->valuestring;
  if (!p) p = c->opt.default_model_path ? c->opt.default_model_path : "models/hase2002.xml";
  snprintf(c->model_path, sizeof c->model_path, "%s", p);
  nms_error e = {0};
  c->model = readable(p) ? nms_model_load(p, &e) : NULL;
  if (!c->model) rpt_warn(c, "model %s not loaded (%s): no stick figures or playback", p, readable(p) ? e.msg : "not readable");
}

int nms_report(const char *run_dir, const nms_report_options *opt, nms_report_result *res,
               nms_error *err) {
  memset(res, 0, sizeof *res);
  struct stat sb;
  if (!run_dir || stat(run_dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: not a directory", run_dir ? run_dir : "(null)");
    return NMS_ERR_INPUT;
  }
  rpt_ctx *c = calloc(1, sizeof *c);
  if (!c) {
    nms_error_set(err, NMS_ERR_INTERNAL, "out of memory");
    return NMS_ERR_INTERNAL;
  }
  c->dir = run_dir;
  if (opt) c->opt = *opt;
  else nms_report_options_default(&c->opt);
  if (!(c->opt.playback_fps > 0)) c->opt.playback_fps = 50;
  int rc = 0;
  if (rpt_run_load(&c->run, run_dir, err)) {
    rc = NMS_ERR_INPUT;
    goto done;
  }
  if (c->run.missing[0]) rpt_warn(c, "missing or unreadable: %s", c->run.missing);
  char path[1200];
  snprintf(path, sizeof path, "%s/summary.json", run_dir);
  c->summary = rpt_json_read(path);
  if (!c->summary) rpt_warn(c, "summary.json missing: no S, D, C or cost of transport");
  load_model(c);
  double ms = rpt_json_get(c->summary, "body_mass_kg");
  if (isfinite(ms) && ms > 0) {
    c->mass_kg = ms;
    snprintf(c->mass_source, sizeof c->mass_source, "summary.json");
  } else if (c->model) {
    c->mass_kg = nms_model_mass(c->model);
    snprintf(c->mass_source, sizeof c->mass_source, "model %.100s", c->model_path);
  } else {
    c->mass_kg = 68.0;
    snprintf(c->mass_source, sizeof c->mass_source, "default 68 kg (models/hase2002.xml)");
  }
  c->run.mass_kg = c->mass_kg;
  snprintf(c->ref_dir, sizeof c->ref_dir, "%s", c->opt.reference_dir ? c->opt.reference_dir : "data/gait-reference");
  snprintf(c->web_dir, sizeof c->web_dir, "%s", c->opt.web_dir ? c->opt.web_dir : "web");
  load_reference(c);

  if (c->model && c->run.have[RPT_SRC_COORD]) {
    c->npoint_rows = c->run.tab[RPT_SRC_COORD].nrows;
    c->points = malloc(sizeof(double) * 3 * RPT_NPOINT * (size_t)(c->npoint_rows > 0 ? c->npoint_rows : 1));
    nms_error e = {0};
    if (rpt_stick_points(c->model, &c->run.tab[RPT_SRC_COORD], c->points, &e)) {
      rpt_warn(c, "kinematics failed: %s", e.msg);
      free(c->points);
      c->points = NULL;
      c->npoint_rows = 0;
    }
  }
  find_events(c);
  find_cycles(c);
  build_curves(c);
  if (write_cycle_csv(c, err) || write_gait_json(c, err)) {
    rc = NMS_ERR_INTERNAL;
    goto done;
  }
  if (c->opt.figures) {
    if (rpt_fig4(c, err) || rpt_fig5(c, err) || rpt_fig7(c, err)) {
      rc = NMS_ERR_INTERNAL;
      goto done;
    }
  }
  if (c->opt.playback && rpt_write_playback(c, err)) {
    rc = NMS_ERR_INTERNAL;
    goto done;
  }
  if (rpt_write_html(c, err)) {
    rc = NMS_ERR_INTERNAL;
    goto done;
  }
  /* gait.json again, now with the warnings of the figures and the playback */
  if (write_gait_json(c, err)) rc = NMS_ERR_INTERNAL;
done:
  res->complete = c->complete;
  res->cycles_total = c->ncycle;
  res->cycles_used = c->nused;
  snprintf(res->message, sizeof res->message, "%s", c->message);
  res->mass_kg = c->mass_kg;
  res->speed_mps = c->st_mean[ST_SPEED];
  res->stride_length_m = c->st_mean[ST_STRIDE];
  res->step_width_m = c->st_mean[ST_WIDTH];
  res->cycle_time_s = c->st_mean[ST_CYCLE];
  res->cadence_steps_per_min = c->st_mean[ST_CADENCE];
  res->stance_fraction = c->st_mean[ST_STANCE];
  res->double_support_fraction = c->st_mean[ST_DSUPPORT];
  res->right_heel_strikes = count_strikes(c, 0);
  res->left_heel_strikes = count_strikes(c, 1);
  res->figures_written = c->figures_written;
  res->playback_viewer = c->playback_viewer;
  snprintf(res->warnings, sizeof res->warnings, "%s", c->warnings);
  if (!c->ncycle && !c->complete && rc == 0 && !c->message[0]) snprintf(res->message, sizeof res->message, "no complete gait cycle");
  rpt_run_free(&c->run);
  for (int r = 0; r < REF_N; r++)
    if (c->have_ref[r]) rpt_table_free(&c->ref[r]);
  cJSON_Delete(c->summary);
  cJSON_Delete(c->ref_st);
  cJSON_Delete(c->ref_met);
  if (c->model) nms_model_free(c->model);
  free(c->points);
  free(c->cycle);
  free(c->curve);
  free(c);
  return rc;
}
