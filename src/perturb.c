/* perturb: push protocol and slopes. */
#include "perturb.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/json.h"
#include "model.h"

void nms_perturb_options_default(nms_perturb_options *o) {
  memset(o, 0, sizeof *o);
  o->duration_s = 60.0;
  o->push_dur_s = 0.2;
  o->step_N = 20.0;
  o->max_N = 200.0;
  o->ndir = 8;
  o->nphase = 4;
  o->strike = 4;
  o->nslope = 7;
  for (int i = 0; i < 7; i++) o->slope_deg[i] = i - 3.0;
}

static int write_json(const nms_perturb_options *po, const nms_perturb_result *r, const char *dir,
                      nms_error *err) {
  cJSON *o = cJSON_CreateObject();
  cJSON_AddBoolToObject(o, "base_fell", r->base_fell);
  if (r->base_fell) {
    cJSON_AddNumberToObject(o, "base_fall_time_s", r->base_fall_time_s);
    cJSON_AddStringToObject(o, "base_fall_cause", r->base_fall_cause);
    cJSON_AddStringToObject(o, "note", "the base run falls, so no push was tried");
  } else {
    cJSON_AddNumberToObject(o, "cycle_time_s", r->cycle_time_s);
    cJSON_AddNumberToObject(o, "first_push_strike_time_s", r->strike_time_s);
    cJSON_AddNumberToObject(o, "push_duration_s", po->push_dur_s);
    cJSON_AddNumberToObject(o, "phases", po->nphase);
    cJSON *dirs = cJSON_AddArrayToObject(o, "directions");
    for (int k = 0; k < r->ndir; k++) {
      cJSON *e = cJSON_CreateObject();
      cJSON_AddNumberToObject(e, "direction_deg", r->dir_deg[k]);
      cJSON_AddNumberToObject(e, "max_survived_N", r->max_survived_N[k]);
      cJSON_AddItemToArray(dirs, e);
    }
    cJSON *sl = cJSON_AddArrayToObject(o, "slopes");
    for (int k = 0; k < r->nslope; k++) {
      cJSON *e = cJSON_CreateObject();
      cJSON_AddNumberToObject(e, "slope_deg", r->slope_deg[k]);
      cJSON_AddBoolToObject(e, "survived", r->slope_survived[k]);
      if (!r->slope_survived[k]) cJSON_AddNumberToObject(e, "fall_time_s", r->slope_fall_time_s[k]);
      cJSON_AddItemToArray(sl, e);
    }
  }
  cJSON_AddNumberToObject(o, "runs", (double)r->runs);
  return nms_json_write(o, dir, "perturb.json", err);
}

int nms_perturb(const nms_model *m, const nms_controller *ctrl, const nms_options *base,
                const nms_perturb_options *po, const char *out_dir, nms_perturb_result *r,
                nms_error *err) {
  memset(r, 0, sizeof *r);
  if (po->ndir < 1 || po->ndir > NMS_PERTURB_MAX_DIR || po->nphase < 1 || !(po->step_N > 0) ||
      !(po->max_N >= po->step_N) || po->nslope < 0 || po->nslope > NMS_PERTURB_MAX_SLOPE) {
    nms_error_set(err, NMS_ERR_INPUT, "perturb: options out of range");
    return -1;
  }
  if (out_dir) {
    struct stat st;
    if (mkdir(out_dir, 0777) != 0 && (stat(out_dir, &st) != 0 || !S_ISDIR(st.st_mode))) {
      nms_error_set(err, NMS_ERR_INPUT, "%s: cannot create the output directory", out_dir);
      return -1;
    }
  }
  nms_options o = *base;
  o.duration_s = po->duration_s;
  o.capture_right_strike = po->strike;
  o.npush = 0;
  nms_result res;
  if (nms_simulate(m, ctrl, &o, NULL, &res, err)) return -1;
  r->runs++;
  if (res.fell || !res.captured || !isfinite(res.cycle_time_s)) {
    r->base_fell = 1;
    r->base_fall_time_s = res.fell ? res.fall_time_s : res.sim_time_s;
    snprintf(r->base_fall_cause, sizeof r->base_fall_cause, "%s",
             res.fell ? res.fall_cause : "no gait cycle to time the pushes by");
    return out_dir ? write_json(po, r, out_dir, err) : 0;
  }
  r->cycle_time_s = res.cycle_time_s;
  r->strike_time_s = res.captured_t_s;
  r->ndir = po->ndir;
  o.capture_right_strike = 0;
  o.npush = 1;
  for (int k = 0; k < po->ndir; k++) {
    double ang = 2 * M_PI * k / po->ndir;
    r->dir_deg[k] = 360.0 * k / po->ndir;
    for (double F = po->step_N; F <= po->max_N + 1e-9; F += po->step_N) {
      int all = 1;
      for (int p = 0; p < po->nphase && all; p++) {
        nms_push *pu = &o.push[0];
        memset(pu, 0, sizeof *pu);
        pu->body = m->pelvis_body;
        pu->t_s = r->strike_time_s + r->cycle_time_s * p / po->nphase;
        pu->dur_s = po->push_dur_s;
        pu->f_N[0] = F * cos(ang);
        pu->f_N[1] = F * sin(ang);
        if (nms_simulate(m, ctrl, &o, NULL, &res, err)) return -1;
        r->runs++;
        all = !res.fell;
      }
      if (!all) break;
      r->max_survived_N[k] = F;
    }
  }
  o.npush = 0;
  r->nslope = po->nslope;
  for (int k = 0; k < po->nslope; k++) {
    o.slope_deg = po->slope_deg[k];
    if (nms_simulate(m, ctrl, &o, NULL, &res, err)) return -1;
    r->runs++;
    r->slope_deg[k] = po->slope_deg[k];
    r->slope_survived[k] = !res.fell;
    r->slope_fall_time_s[k] = res.fell ? res.fall_time_s : NAN;
  }
  return out_dir ? write_json(po, r, out_dir, err) : 0;
}
