/* simulate: one run from the standing posture, with its outputs (paper 2.5, 2.7, 2.8). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "assist.h"
#include "body.h"
#include "contact.h"
#include "passive.h"
#include "controller.h"
#include "derivative.h"
#include "energy.h"
#include "integrate.h"
#include "io/json.h"
#include "io/sto.h"

#define HEEL_STRIKE_N 20.0   /* a foot is on the ground while its vertical force exceeds this */
#define RUNAWAY_SPEED 1e3    /* rad/s or m/s: beyond this a state has run away */

void nms_options_default(nms_options *opt) {
  memset(opt, 0, sizeof *opt);
  opt->duration_s = 10.0;
  opt->dt_s = 0.4e-3;
  opt->integrator = NMS_HEUN;
  opt->friction_mu = 0.0;
  opt->output_dt_s = 0.01;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* ---------------------------------------------------------------------------- outputs */
enum { OUT_COORD, OUT_SPEED, OUT_GRF, OUT_MOMENT, OUT_MUSCLE, OUT_NEURAL, OUT_N };

typedef struct {
  sto_writer w[OUT_N];
  int open;
} outputs;

#define MAX_COLS (4 * NMS_MAX_MUSCLE + 4)
_Static_assert(MAX_COLS >= 2 * NMS_NOSC + 19 + NMS_NGROUP, "column buffer");
_Static_assert(2 * NMS_NPAIR == NMS_NOSC, "a pair is two oscillators");

static int outputs_open(const nms_model *m, int neural, const char *dir, outputs *o, nms_error *err) {
  memset(o, 0, sizeof *o);
  char names[MAX_COLS][80];
  const char *cols[MAX_COLS], *units[MAX_COLS];
  int n;
  for (int i = 0; i < MAX_COLS; i++) cols[i] = names[i];
  /* coordinates and speeds, paper order */
  for (int pass = 0; pass < 2; pass++) {
    for (int i = 0; i < NMS_NQ; i++) {
      snprintf(names[i], 80, "%s", m->coord[i].label);
      units[i] = m->coord[i].is_angle ? (pass ? "deg/s" : "deg") : (pass ? "m/s" : "m");
    }
    if (sto_open(&o->w[pass ? OUT_SPEED : OUT_COORD], dir, pass ? "speeds" : "coordinates", NMS_NQ,
                 cols, units, 1, err))
      goto fail;
  }
  /* ground reaction force per foot, with the centre of pressure */
  n = 0;
  for (int f = 0; f < 2; f++) {
    const char side = f ? 'l' : 'r';
    const char *q[] = {"vx", "vy", "vz", "px", "py"};
    for (int k = 0; k < 5; k++) {
      snprintf(names[n], 80, "ground_force_%c_%s", side, q[k]);
      units[n++] = k < 3 ? "N" : "m";
    }
  }
  if (sto_open(&o->w[OUT_GRF], dir, "grf", n, cols, units, 0, err)) goto fail;
  /* joint moments on the anatomical DOF: muscle and passive */
  n = 0;
  for (int i = 3; i < 22; i++) {
    snprintf(names[n], 80, "%s_muscle_moment", m->coord[i].label);
    units[n++] = "Nm";
    snprintf(names[n], 80, "%s_passive_moment", m->coord[i].label);
    units[n++] = "Nm";
  }
  if (sto_open(&o->w[OUT_MOMENT], dir, "moments", n, cols, units, 0, err)) goto fail;
  /* muscles: force, stimulus, length */
  n = 0;
  for (int i = 0; i < m->nmuscle; i++) {
    snprintf(names[n], 80, "%s_force", m->muscle[i].name);
    units[n++] = "N";
    snprintf(names[n], 80, "%s_stim", m->muscle[i].name);
    units[n++] = "-";
    snprintf(names[n], 80, "%s_length", m->muscle[i].name);
    units[n++] = "m";
    snprintf(names[n], 80, "%s_velocity", m->muscle[i].name);
    units[n++] = "m/s";
  }
  if (sto_open(&o->w[OUT_MUSCLE], dir, "muscles", n, cols, units, 0, err)) goto fail;
  /* neural system: oscillator states (A6) and combined stimuli c_i (A7) */
  if (neural) {
    n = 0;
    for (int k = 1; k <= NMS_NOSC; k++) {
      snprintf(names[n], 80, "u_%d", k);
      units[n++] = "-";
    }
    for (int k = 1; k <= NMS_NOSC; k++) {
      snprintf(names[n], 80, "z_%d", k);
      units[n++] = "-";
    }
    for (int i = 4; i <= 22; i++) {
      snprintf(names[n], 80, "c_%d_%s", i, m->coord[i - 1].label);
      units[n++] = "Nm";
    }
    for (int g = 0; g < NMS_NGROUP; g++) {
      snprintf(names[n], 80, "infeasible_%s", nms_group_name[g]);
      units[n++] = "flag";
    }
    if (sto_open(&o->w[OUT_NEURAL], dir, "neural", n, cols, units, 0, err)) goto fail;
  }
  o->open = 1;
  return 0;
fail:
  for (int i = 0; i < OUT_N; i++) sto_abort(&o->w[i]);
  return -1;
}

static void outputs_row(const nms_model *m, const nms_data *d, outputs *o, double t,
                        const double *x) {
  double v[MAX_COLS];
  const double rad2deg = 180.0 / M_PI;
  for (int pass = 0; pass < 2; pass++) {
    for (int i = 0; i < NMS_NQ; i++) {
      const nms_coord *c = &m->coord[i];
      double val = x[pass * NMS_NQ + c->qpos];
      if (c->is_angle) val *= rad2deg;
      else if (!pass) val += m->mj->body_pos[3 * m->pelvis_body + (c->paper_index - 23)];
      v[i] = val;
    }
    sto_row(&o->w[pass ? OUT_SPEED : OUT_COORD], t, v);
  }
  int n = 0;
  for (int f = 0; f < 2; f++) {
    for (int k = 0; k < 3; k++) v[n++] = d->grf[f][k];
    v[n++] = d->cop[f][0];
    v[n++] = d->cop[f][1];
  }
  sto_row(&o->w[OUT_GRF], t, v);
  n = 0;
  for (int i = 3; i < 22; i++) {
    v[n++] = d->moment_muscle[m->coord[i].qpos];
    v[n++] = d->moment_passive[m->coord[i].qpos];
  }
  sto_row(&o->w[OUT_MOMENT], t, v);
  n = 0;
  for (int i = 0; i < m->nmuscle; i++) {
    v[n++] = d->force_N[i];
    v[n++] = d->stim[i];
    v[n++] = d->length_m[i];
    v[n++] = d->lengthening_mps[i];
  }
  sto_row(&o->w[OUT_MUSCLE], t, v);
  if (o->w[OUT_NEURAL].f) {
    n = 0;
    for (int k = 0; k < 2 * NMS_NOSC; k++) v[n++] = x[2 * NMS_NQ + k];
    for (int i = 4; i <= 22; i++) v[n++] = d->c_joint[i];
    for (int g = 0; g < NMS_NGROUP; g++) v[n++] = d->infeasible_now[g];
    sto_row(&o->w[OUT_NEURAL], t, v);
  }
}

static int outputs_close(outputs *o, nms_error *err) {
  int rc = 0;
  for (int i = 0; i < OUT_N; i++)
    if (sto_close(&o->w[i], err)) rc = -1;
  return rc;
}

static void outputs_abort(outputs *o) {
  for (int i = 0; i < OUT_N; i++) sto_abort(&o->w[i]);
}

/* ------------------------------------------------------------------------ gait events */
/* A foot is on the ground while its vertical force exceeds HEEL_STRIKE_N.  A heel strike is
 * a foot coming down after at least MIN_SWING_S in the air, so a bouncing foot does not count;
 * a step is a heel strike of the other foot than the last one (walking alternates). */
#define MIN_SWING_S 0.1

typedef struct {
  int on[2];
  double off_since[2];
  int last_foot;                /* -1 before the first step */
  int nstrike;                  /* steps, both feet */
  double last_t[2], last_x[2];
  int have_last[2];
  double cycle_sum, stride_sum;
  int ncycle;
  double width_sum;
  int nwidth;
  int nright;
  /* the anatomical angles at the last right heel strike, for the stride-to-stride change */
  double strike_q[NMS_NQ];
  double change_sum;
  int nchange;
} gait_events;

static void gait_start(const nms_data *d, gait_events *g) {
  memset(g, 0, sizeof *g);
  g->last_foot = -1;
  for (int f = 0; f < 2; f++) {
    g->on[f] = d->grf[f][2] > HEEL_STRIKE_N;
    g->off_since[f] = g->on[f] ? INFINITY : -INFINITY;
  }
}

/* returns 1 when this call saw a right heel strike that counted as a step; x: the state */
static int gait_update(const nms_model *m, const nms_data *d, gait_events *g, double t,
                       const double *x) {
  int right_strike = 0;
  for (int f = 0; f < 2; f++) {
    int on = d->grf[f][2] > HEEL_STRIKE_N;
    if (!on && g->on[f]) g->off_since[f] = t;
    if (on && !g->on[f] && t - g->off_since[f] >= MIN_SWING_S && f != g->last_foot) {
      const double *p = body_xpos(d, m->foot_body[f]);
      const double *p_other = body_xpos(d, m->foot_body[1 - f]);
      g->nstrike++;
      g->last_foot = f;
      g->width_sum += fabs(p[1] - p_other[1]);
      g->nwidth++;
      if (g->have_last[f] && f == 0) {
        g->cycle_sum += t - g->last_t[f];
        g->stride_sum += p[0] - g->last_x[f];
        g->ncycle++;
      }
      g->have_last[f] = 1;
      g->last_t[f] = t;
      g->last_x[f] = p[0];
      if (f == 0) {
        /* on a limit cycle every right heel strike finds the body in the same posture */
        double e2 = 0.0;
        int na = 0;
        for (int i = 0; i < NMS_NQ; i++) {
          const nms_coord *c = &m->coord[i];
          if (c->paper_index < 4 || c->paper_index > 22) continue;
          double dq = x[c->qpos] - g->strike_q[i];
          e2 += dq * dq;
          na++;
          g->strike_q[i] = x[c->qpos];
        }
        if (g->nright > 0) g->change_sum += sqrt(e2 / na), g->nchange++;
        g->nright++, right_strike = 1;
      }
    }
    g->on[f] = on;
  }
  return right_strike;
}

/* ------------------------------------------------------------------------ summary */
static void json_num(cJSON *o, const char *key, double v) {
  if (isfinite(v)) cJSON_AddNumberToObject(o, key, v);
  else cJSON_AddNullToObject(o, key);
}

static int write_summary(const nms_model *m, const nms_controller *ctrl, const nms_options *opt,
                         const nms_result *r, const char *dir, nms_error *err) {
  cJSON *o = cJSON_CreateObject();
  cJSON_AddBoolToObject(o, "fell", r->fell);
  json_num(o, "fall_time_s", r->fell ? r->fall_time_s : NAN);
  if (r->fell) cJSON_AddStringToObject(o, "fall_cause", r->fall_cause);
  else cJSON_AddNullToObject(o, "fall_cause");
  cJSON_AddBoolToObject(o, "diverged", r->diverged);
  json_num(o, "sim_time_s", r->sim_time_s);
  cJSON_AddNumberToObject(o, "steps", r->steps);
  json_num(o, "distance_m", r->distance_m);
  json_num(o, "speed_mps", r->speed_mps);
  json_num(o, "stride_length_m", r->stride_length_m);
  json_num(o, "step_width_m", r->step_width_m);
  json_num(o, "cycle_time_s", r->cycle_time_s);
  json_num(o, "specific_power", r->specific_power);
  json_num(o, "tension_rate", r->tension_rate);
  json_num(o, "criterion", r->criterion);
  json_num(o, "cost_of_transport_J_per_kg_m", r->cost_of_transport);
  json_num(o, "wall_time_s", r->wall_time_s);
  json_num(o, "realtime_factor", r->realtime_factor);
  cJSON_AddNumberToObject(o, "derivative_evaluations", (double)r->n_eval);
  cJSON_AddStringToObject(o, "model", m->path);
  if (ctrl) {
    cJSON_AddStringToObject(o, "params", ctrl->path);
    cJSON_AddNumberToObject(o, "omega", ctrl->par.omega);
  } else {
    cJSON_AddStringToObject(o, "params", "none: no neural system, muscles silent");
  }
  cJSON *inf = cJSON_AddObjectToObject(o, "static_optimization_infeasible_evaluations");
  for (int g = 0; g < NMS_NGROUP; g++)
    cJSON_AddNumberToObject(inf, nms_group_name[g], (double)r->infeasible[g]);
  cJSON_AddStringToObject(o, "integrator", opt->integrator == NMS_RK4 ? "rk4" : "heun");
  cJSON_AddNumberToObject(o, "dt_s", opt->dt_s);
  cJSON_AddStringToObject(o, "static_optimization", opt->so_per_step ? "once per step (paper 2.4)" : "every derivative evaluation");
  if (opt->locked)
    cJSON_AddStringToObject(o, "held_dof",
                            opt->locked == NMS_LOCK_SAGITTAL     ? "sagittal stage: frontal and transverse DOF held"
                            : opt->locked == NMS_LOCK_TRANSVERSE ? "frontal stage: transverse DOF held"
                                                                 : "some DOF held");
  else cJSON_AddStringToObject(o, "held_dof", "none (full 3-D model)");
  /* a run with the search aid on is never mistaken for the paper's model */
  cJSON_AddNumberToObject(o, "assist_level", opt->assist);
  {
    char off[256];
    assist_format_off(opt->assist_cut, off, sizeof off);
    cJSON_AddStringToObject(o, "assist_off", off);
  }
  cJSON_AddNumberToObject(o, "assist_mean_load", r->assist_mean_load);
  {
    cJSON *by = cJSON_AddObjectToObject(o, "assist_mean_load_by_part");
#define X(name, index, what) cJSON_AddNumberToObject(by, #name, r->assist_mean_part_load[index]);
    NMS_ASSIST_PARTS(X)
#undef X
  }
  cJSON_AddNumberToObject(o, "assist_pitch_moment_Nm", opt->assist_pitch_moment_Nm);
  cJSON_AddNumberToObject(o, "assist_pitch_damping", opt->assist_pitch_damping);
  json_num(o, "assist_mean_pitch_moment_Nm", r->assist_mean_pitch_moment_Nm);
  cJSON_AddNumberToObject(o, "limit_mean_load", r->limit_mean_load);
  json_num(o, "stride_change_deg", r->stride_change_rad * 180.0 / M_PI);
  if (ctrl) {
    cJSON *pairs = cJSON_AddArrayToObject(o, "oscillator_pairs");
    for (int j = 0; j < NMS_NPAIR; j++) {
      cJSON *e = cJSON_CreateObject();
      char name[16];
      snprintf(name, sizeof name, "%d/%d", 2 * j + 1, 2 * j + 2);
      cJSON_AddStringToObject(e, "oscillators", name);
      /* the pair 31/32 drives both shoulders, the left in antiphase (cpg.c) */
      char drives[96];
      snprintf(drives, sizeof drives, "%s%s", m->coord[nms_osc_joint(2 * j + 1) - 1].label,
               2 * j + 1 == 31 ? " (and the left shoulder in antiphase)" : "");
      cJSON_AddStringToObject(e, "drives", drives);
      cJSON *a = cJSON_AddArrayToObject(e, "active_fraction");
      cJSON_AddItemToArray(a, cJSON_CreateNumber(r->pair_active[j][0]));
      cJSON_AddItemToArray(a, cJSON_CreateNumber(r->pair_active[j][1]));
      cJSON_AddNumberToObject(e, "switches_per_s", r->pair_switch_hz[j]);
      cJSON_AddItemToArray(pairs, e);
    }
  }
  json_num(o, "fall_height_frac", opt->fall_height_frac > 0 ? opt->fall_height_frac : 0.5);
  json_num(o, "fall_tilt_deg", opt->fall_tilt_deg > 0 ? opt->fall_tilt_deg : NAN);
  json_num(o, "fall_yaw_deg", opt->fall_yaw_deg > 0 ? opt->fall_yaw_deg : NAN);
  json_num(o, "fall_pelvis_deg", opt->fall_pelvis_deg > 0 ? opt->fall_pelvis_deg : NAN);
  json_num(o, "fall_twist_deg", opt->fall_twist_deg > 0 ? opt->fall_twist_deg : NAN);
  json_num(o, "fall_stall_mps", opt->fall_stall_mps > 0 ? opt->fall_stall_mps : NAN);
  json_num(o, "fall_flight_s", opt->fall_flight_s > 0 ? opt->fall_flight_s : NAN);
  if (opt->friction_mu > 0) cJSON_AddNumberToObject(o, "friction_mu", opt->friction_mu);
  else cJSON_AddStringToObject(o, "friction_mu", "off (paper model: no friction limit)");
  cJSON *pushes = cJSON_AddArrayToObject(o, "pushes");
  for (int i = 0; i < opt->npush; i++) {
    cJSON *p = cJSON_CreateObject();
    cJSON_AddNumberToObject(p, "t_s", opt->push[i].t_s);
    cJSON_AddNumberToObject(p, "dur_s", opt->push[i].dur_s);
    cJSON_AddItemToObject(p, "f_N", cJSON_CreateDoubleArray(opt->push[i].f_N, 3));
    cJSON_AddStringToObject(p, "body", mj_id2name(m->mj, mjOBJ_BODY, opt->push[i].body));
    cJSON_AddItemToArray(pushes, p);
  }
  return nms_json_write(o, dir, "summary.json", err);
}

/* ------------------------------------------------------------------------ the run */
static int check_state(const nms_model *m, const double *x, const double *dx, int n, char *cause,
                       size_t cap) {
  for (int i = 0; i < n; i++) {
    int bad = !isfinite(x[i]) || !isfinite(dx[i]);
    if (!bad && i >= NMS_NQ && i < 2 * NMS_NQ) bad = fabs(x[i]) > RUNAWAY_SPEED;
    if (bad) {
      const char *what = i < NMS_NQ ? "position" : i < 2 * NMS_NQ ? "velocity" : "neural state";
      const char *name = i < 2 * NMS_NQ ? m->coord[m->coord_of_qpos[i % NMS_NQ]].name : "";
      snprintf(cause, cap, "diverged: %s of %s (state %d) is %g", what, name, i, x[i]);
      return -1;
    }
  }
  return 0;
}

/* the angle of a body's z axis from the vertical (every body is upright when standing) */
static double tilt_deg(const nms_data *d, int body) {
  const double *R = body_xmat(d, body);
  return acos(fmax(-1.0, fmin(1.0, R[8]))) * 180.0 / M_PI;
}

static int check_fall(const nms_model *m, const nms_options *opt, const nms_data *d,
                      const double *x, double flight_s, char *cause, size_t cap) {
  double hp = body_xpos(d, m->pelvis_body)[2];
  double frac = opt->fall_height_frac > 0 ? opt->fall_height_frac : 0.5;
  double hmin = opt->fall_height_frac > 0 ? frac * m->stand_height_m : m->fall_pelvis_height_m;
  if (hp < hmin) {
    snprintf(cause, cap, "pelvis below %.3f m (%.2f of its standing height)", hmin, frac);
    return 1;
  }
  double tilt;
  if (opt->fall_tilt_deg > 0 && m->thorax_body > 0 &&
      (tilt = tilt_deg(d, m->thorax_body)) > opt->fall_tilt_deg) {
    snprintf(cause, cap, "thorax tilted %.1f deg from the vertical (limit %.1f)", tilt,
             opt->fall_tilt_deg);
    return 1;
  }
  if (opt->fall_pelvis_deg > 0 && (tilt = tilt_deg(d, m->pelvis_body)) > opt->fall_pelvis_deg) {
    snprintf(cause, cap, "pelvis tilted %.1f deg from upright (limit %.1f)", tilt,
             opt->fall_pelvis_deg);
    return 1;
  }
  double twist; /* q5, the lumbar rotation (coord[] is in paper order) */
  if (opt->fall_twist_deg > 0 &&
      fabs(twist = x[m->coord[5 - 1].qpos] * 180.0 / M_PI) > opt->fall_twist_deg) {
    snprintf(cause, cap, "lumbar spine twisted %.1f deg (limit %.1f)", twist, opt->fall_twist_deg);
    return 1;
  }
  if (opt->fall_flight_s > 0 && flight_s > opt->fall_flight_s) {
    snprintf(cause, cap, "both feet off the ground for over %.3f s (a flight phase: not walking)",
             opt->fall_flight_s);
    return 1;
  }
  if (opt->fall_yaw_deg > 0) {
    const double *R = body_xmat(d, m->pelvis_body);
    double yaw = atan2(R[3], R[0]) * 180.0 / M_PI;
    if (fabs(yaw) > opt->fall_yaw_deg) {
      snprintf(cause, cap, "pelvis turned %.1f deg from the walking direction (limit %.1f)", yaw,
               opt->fall_yaw_deg);
      return 1;
    }
  }
  for (int k = 0; k < m->nfallcheck; k++) {
    int s = m->fallcheck_site[k];
    if (body_site_pos(d, s)[2] < 0.0) {
      snprintf(cause, cap, "%s touched the ground (site %s)",
               mj_id2name(m->mj, mjOBJ_BODY, m->mj->site_bodyid[s]), mj_id2name(m->mj, mjOBJ_SITE, s));
      return 1;
    }
  }
  return 0;
}

static int validate_options(const nms_model *m, const nms_options *opt, nms_error *err) {
  if (!(opt->duration_s > 0 && opt->duration_s <= 1e6)) {
    nms_error_set(err, NMS_ERR_INPUT, "option --duration: %g s is not in (0, 1e6]", opt->duration_s);
    return -1;
  }
  if (!(opt->dt_s > 0 && opt->dt_s <= 0.01)) {
    nms_error_set(err, NMS_ERR_INPUT, "option --dt: %g s is not in (0, 0.01]", opt->dt_s);
    return -1;
  }
  if (!(opt->output_dt_s >= opt->dt_s)) {
    nms_error_set(err, NMS_ERR_INPUT, "option --output-rate: output interval %g s is below the step %g s",
                  opt->output_dt_s, opt->dt_s);
    return -1;
  }
  if (!(opt->friction_mu >= 0 && isfinite(opt->friction_mu))) {
    nms_error_set(err, NMS_ERR_INPUT, "option --friction: %g is not >= 0", opt->friction_mu);
    return -1;
  }
  if (!(opt->assist >= 0 && opt->assist <= 10)) {
    nms_error_set(err, NMS_ERR_INPUT, "option --assist: %g is not in [0, 10]", opt->assist);
    return -1;
  }
  if (!(opt->fall_height_frac >= 0 && opt->fall_height_frac < 1)) {
    nms_error_set(err, NMS_ERR_INPUT, "option --fall-height: %g is not in [0, 1)", opt->fall_height_frac);
    return -1;
  }
  if (!(opt->fall_flight_s >= 0 && opt->fall_flight_s <= 1e6)) {
    nms_error_set(err, NMS_ERR_INPUT, "option --fall-flight: %g is not >= 0 s", opt->fall_flight_s);
    return -1;
  }
  if (!(opt->fall_yaw_deg >= 0 && opt->fall_yaw_deg <= 180)) {
    nms_error_set(err, NMS_ERR_INPUT, "option --fall-yaw: %g is not in [0, 180] deg", opt->fall_yaw_deg);
    return -1;
  }
  if (!(opt->fall_pelvis_deg >= 0 && opt->fall_pelvis_deg <= 180)) {
    nms_error_set(err, NMS_ERR_INPUT, "option --fall-pelvis: %g is not in [0, 180] deg",
                  opt->fall_pelvis_deg);
    return -1;
  }
  if (!(opt->fall_twist_deg >= 0 && opt->fall_twist_deg <= 180)) {
    nms_error_set(err, NMS_ERR_INPUT, "option --fall-twist: %g is not in [0, 180] deg",
                  opt->fall_twist_deg);
    return -1;
  }
  if (!(opt->fall_stall_mps >= 0 && opt->fall_stall_mps <= 100)) {
    nms_error_set(err, NMS_ERR_INPUT, "option --fall-stall: %g is not in [0, 100] m/s",
                  opt->fall_stall_mps);
    return -1;
  }
  if (!(fabs(opt->assist_pitch_moment_Nm) <= 1000)) {
    nms_error_set(err, NMS_ERR_INPUT, "option --assist-pitch-moment: %g is not in [-1000, 1000] N m",
                  opt->assist_pitch_moment_Nm);
    return -1;
  }
  if (!(opt->assist_pitch_damping >= 0 && opt->assist_pitch_damping <= 1000)) {
    nms_error_set(err, NMS_ERR_INPUT, "option --assist-pitch-damping: %g is not in [0, 1000] N m s/rad",
                  opt->assist_pitch_damping);
    return -1;
  }
  if ((opt->assist_pitch_moment_Nm != 0 || opt->assist_pitch_damping != 0) && !(opt->assist > 0)) {
    nms_error_set(err, NMS_ERR_INPUT,
                  "options --assist-pitch-moment, --assist-pitch-damping: the pitch hold is a part of "
                  "the aid and needs --assist > 0");
    return -1;
  }
  if (!(opt->fall_tilt_deg >= 0 && opt->fall_tilt_deg <= 180)) {
    nms_error_set(err, NMS_ERR_INPUT, "option --fall-tilt: %g is not in [0, 180] deg", opt->fall_tilt_deg);
    return -1;
  }
  for (int i = 0; i < opt->npush; i++)
    if (opt->push[i].body <= 0 || opt->push[i].body >= m->mj->nbody) {
      nms_error_set(err, NMS_ERR_INPUT, "push %d: field 'body': invalid segment", i + 1);
      return -1;
    }
  return 0;
}

/* Initial state: the parameter file's, else standing still with the default neural state. */
static void initial_state(const nms_model *m, const nms_controller *ctrl, double *x) {
  memcpy(x, m->q_stand, sizeof(double) * NMS_NQ);
  memset(x + NMS_NQ, 0, sizeof(double) * NMS_NQ);
  if (!ctrl) return;
  const nms_params *p = &ctrl->par;
  for (int i = 1; i <= NMS_NQ; i++) {
    const nms_coord *c = &m->coord[i - 1];
    if (p->init_q_set >> i & 1)
      x[c->qpos] = p->init_q[i] - (i > 22 ? m->mj->body_pos[3 * m->pelvis_body + (i - 23)] : 0.0);
    if (p->init_qd_set >> i & 1) x[NMS_NQ + c->qpos] = p->init_qd[i];
  }
  nms_controller_initial(ctrl, x + 2 * NMS_NQ - 1, x + 2 * NMS_NQ - 1 + NMS_NOSC);
}

/* held DOF start at their standing value, at rest */
static void hold_locked(const nms_model *m, unsigned long locked, double *x) {
  for (int i = 1; i <= NMS_NQ; i++)
    if (locked >> i & 1) {
      int q = m->coord[i - 1].qpos;
      x[q] = m->q_stand[q];
      x[NMS_NQ + q] = 0.0;
    }
}

int nms_simulate(const nms_model *m, const nms_controller *ctrl, const nms_options *opt,
                 const char *out_dir, nms_result *res, nms_error *err) {
  memset(res, 0, sizeof *res);
  if (validate_options(m, opt, err)) return -1;
  if (out_dir) {
    struct stat st;
    if (mkdir(out_dir, 0777) != 0 && (stat(out_dir, &st) != 0 || !S_ISDIR(st.st_mode))) {
      nms_error_set(err, NMS_ERR_INPUT, "%s: cannot create the output directory", out_dir);
      return -1;
    }
  }
  nms_data *d = nms_data_make(m, err);
  if (!d) return -1;
  const int n = nms_state_size(ctrl);
  double *x = calloc(n, sizeof *x), *k1 = calloc(n, sizeof *k1);
  double *work = calloc(NMS_INTEGRATE_WORK(n), sizeof *work);
  double force_prev[NMS_MAX_MUSCLE];
  outputs out;
  memset(&out, 0, sizeof out);
  int rc = -1;
  if (!x || !k1 || !work) {
    nms_error_set(err, NMS_ERR_INTERNAL, "out of memory");
    goto done;
  }
  if (out_dir && outputs_open(m, ctrl != NULL, out_dir, &out, err)) goto done;

  initial_state(m, ctrl, x);
  hold_locked(m, opt->locked, x);
  contact_reset(d);
  nms_system sys = {m, d, opt, ctrl, 1};
  gait_events gait;
  const double h = opt->dt_s;
  const long nsteps = (long)floor(opt->duration_s / h + 0.5);
  const long out_every = (long)floor(opt->output_dt_s / h + 0.5);
  double energy_J = 0, tension_int = 0, assist_int = 0, limit_int = 0, x0 = 0, flight_s = 0;
  /* the stall criterion: the pelvis's x at the start of the window, and the window in steps */
  double stall_x = 0;
  const long stall_every = (long)floor(NMS_STALL_WINDOW_S / h + 0.5);
  double assist_part_int[NMS_ASSIST_NPART] = {0}, pitch_int = 0;
  double pair_on[NMS_NPAIR][2] = {{0}};
  long pair_switches[NMS_NPAIR] = {0};
  int pair_lead[NMS_NPAIR];
  const double basal_W = energy_basal_rate(m->mass_kg);
  double t0_wall = now_s();
  long step;
  double t = 0;
  for (step = 0;; step++) {
    t = step * h;
    sys.step_start = 1;
    nms_derivative(&sys, t, x, k1);
    if (check_state(m, x, k1, n, res->fall_cause, sizeof res->fall_cause)) {
      res->diverged = res->fell = 1;
      res->fall_time_s = t;
      break;
    }
    if (step == 0) stall_x = x0 = body_xpos(d, m->pelvis_body)[0];
    if (step == 0) gait_start(d, &gait);
    if (gait_update(m, d, &gait, t, x) && gait.nright == opt->capture_right_strike) {
      res->captured = 1;
      res->captured_t_s = t;
      memcpy(res->captured_x, x, sizeof(double) * n);
    }
    if (step % out_every == 0) {
      if (out_dir) outputs_row(m, d, &out, t, x);
      if (opt->on_sample) opt->on_sample(opt->on_sample_ctx, t, x, n);
    }
    /* time since a foot last bore weight */
    flight_s = (d->grf[0][2] > 0.0 || d->grf[1][2] > 0.0) ? 0.0 : flight_s + h;
    if (check_fall(m, opt, d, x, flight_s, res->fall_cause, sizeof res->fall_cause)) {
      res->fell = 1;
      res->fall_time_s = t;
      break;
    }
    if (opt->fall_stall_mps > 0 && step > 0 && step % stall_every == 0) {
      const double px = body_xpos(d, m->pelvis_body)[0];
      if (px - stall_x < opt->fall_stall_mps * NMS_STALL_WINDOW_S) {
        snprintf(res->fall_cause, sizeof res->fall_cause,
                 "pelvis went %.3f m forward in %.1f s (at least %.3f m: stalled)", px - stall_x,
                 NMS_STALL_WINDOW_S, opt->fall_stall_mps * NMS_STALL_WINDOW_S);
        res->fell = 1;
        res->fall_time_s = t;
        break;
      }
      stall_x = px;
    }
    res->distance_m = body_xpos(d, m->pelvis_body)[0] - x0;
    if (step == nsteps || (opt->stop_after_steps > 0 && gait.nstrike >= opt->stop_after_steps)) break;
    /* eq. 2 and 3: energy and tension-rate integrals over this step */
    energy_J += (energy_muscles_rate(m, d) + basal_W) * h;
    assist_int += d->assist_load * h;
    if (ctrl) /* the oscillator pairs' activity (u_n is x[2 NQ - 1 + n]) */
      for (int j = 0; j < NMS_NPAIR; j++) {
        const double ua = x[2 * NMS_NQ + 2 * j], ub = x[2 * NMS_NQ + 2 * j + 1];
        if (ua > 0) pair_on[j][0] += h;
        if (ub > 0) pair_on[j][1] += h;
        const int lead = ua > ub;
        if (step > 0 && lead != pair_lead[j]) pair_switches[j]++;
        pair_lead[j] = lead;
      }
    for (int k = 0; k < NMS_ASSIST_NPART; k++) assist_part_int[k] += d->assist_part_load[k] * h;
    pitch_int += d->assist_pitch_moment * h;
    /* the joint-limit load (passive.h: passive_limit_load), from this evaluation's passive
     * moments less their damping (A2's, and the limits' where the model has it) */
    {
      double lim = 0.0;
      for (int i = 0; i < NMS_NQ; i++) {
        const nms_coord *c = &m->coord[i];
        if (c->paper_index < 4 || c->paper_index > 22) continue;
        lim += c->limit_tau_s > 0.0
                   ? fabs(passive_moment_capped(c->passive, c->passive_xcap, 0.0, x[c->qpos], 0.0))
                   : fabs(d->moment_passive[c->qpos] + c->passive[6] * x[NMS_NQ + c->qpos]);
      }
      limit_int += lim / (m->mass_kg * NMS_GRAVITY) * h;
    }
    if (step > 0)
      for (int i = 0; i < m->nmuscle; i++) {
        double r = (d->force_N[i] - force_prev[i]) / h / m->muscle[i].pcsa_m2;
        tension_int += r * r * h;
      }
    for (int i = 0; i < m->nmuscle; i++) force_prev[i] = d->force_N[i];
    contact_commit(m, d, opt->friction_mu);
    integrate_step(opt->integrator, nms_derivative, &sys, t, h, n, x, k1, work);
  }
  res->wall_time_s = now_s() - t0_wall;
  res->sim_time_s = t;
  res->realtime_factor = res->wall_time_s > 0 ? t / res->wall_time_s : NAN;
  res->n_eval = d->n_eval;
  res->assist_mean_load = t > 0 ? assist_int / t : 0.0;
  for (int k = 0; k < NMS_ASSIST_NPART; k++)
    res->assist_mean_part_load[k] = t > 0 ? assist_part_int[k] / t : 0.0;
  res->assist_mean_pitch_moment_Nm = t > 0 ? pitch_int / t : 0.0;
  res->limit_mean_load = t > 0 ? limit_int / t : 0.0;
  for (int j = 0; j < NMS_NPAIR; j++) {
    for (int k = 0; k < 2; k++) res->pair_active[j][k] = t > 0 ? pair_on[j][k] / t : 0.0;
    res->pair_switch_hz[j] = t > 0 ? pair_switches[j] / t : 0.0;
  }
  res->stride_change_rad = gait.nchange ? gait.change_sum / gait.nchange : NAN;
  res->steps = gait.nstrike;
  res->speed_mps = t > 0 ? res->distance_m / t : NAN;
  res->cycle_time_s = gait.ncycle ? gait.cycle_sum / gait.ncycle : NAN;
  res->stride_length_m = gait.ncycle ? gait.stride_sum / gait.ncycle : NAN;
  res->step_width_m = gait.nwidth ? gait.width_sum / gait.nwidth : NAN;
  /* S is defined for forward travel only; D needs a period; C needs omega (controller) */
  res->specific_power = res->distance_m > 0.01 ? energy_J / (NMS_GRAVITY * m->mass_kg * res->distance_m) : NAN;
  res->cost_of_transport = res->specific_power * NMS_GRAVITY;
  res->tension_rate = t > 0 ? tension_int / t : NAN;
  res->criterion = ctrl && isfinite(res->specific_power)
                       ? 1.0 / (res->specific_power + ctrl->par.omega * res->tension_rate)
                       : NAN;
  for (int g = 0; g < NMS_NGROUP; g++) res->infeasible[g] = d->infeasible[g];
  if (out_dir) {
    rc = outputs_close(&out, err);
    if (!rc) rc = write_summary(m, ctrl, opt, res, out_dir, err);
  } else {
    rc = 0;
  }
done:
  if (rc && out_dir) outputs_abort(&out);
  free(x);
  free(k1);
  free(work);
  nms_data_free(d);
  return rc;
}
