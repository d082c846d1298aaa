/* model: loads the MJCF file and builds the immutable model (A.1-A.5). */
#include "model.h"
#include "passive.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "body.h"
#include "muscle.h"
#include "senses.h"

#define MUSCLE_RHO_KG_PER_M3 1050.0 /* A12 */

void nms_error_set(nms_error *err, int code, const char *fmt, ...) {
  if (!err) return;
  err->code = code;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->msg, sizeof err->msg, fmt, ap);
  va_end(ap);
}

static int starts_with(const char *s, const char *p) { return strncmp(s, p, strlen(p)) == 0; }

static int is_ancestor_or_self(const mjModel *mm, int anc, int body) {
  for (int b = body; b > 0; b = mm->body_parentid[b])
    if (b == anc) return 1;
  return anc == 0;
}

static int load_coords(nms_model *m, nms_error *err) {
  const mjModel *mm = m->mj;
  if (mm->njnt != NMS_NQ || mm->nq != NMS_NQ || mm->nv != NMS_NQ) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: model has %d joints (nq %d), expected %d 1-DOF joints",
                  m->path, mm->njnt, mm->nq, NMS_NQ);
    return -1;
  }
  if (mm->nuser_jnt != 8 && mm->nuser_jnt != 9) {
    nms_error_set(err, NMS_ERR_INPUT,
                  "%s: <size nuser_jnt> is %d, expected 8 (paper index + 7 passive coefficients) "
                  "or 9 (and the limits' relaxation time, s)",
                  m->path, mm->nuser_jnt);
    return -1;
  }
  int seen[NMS_NQ] = {0};
  for (int j = 0; j < mm->njnt; j++) {
    const char *name = mj_id2name(mm, mjOBJ_JOINT, j);
    const double *u = mm->jnt_user + j * mm->nuser_jnt;
    int idx = (int)u[0];
    if (u[0] != idx || idx < 1 || idx > NMS_NQ || seen[idx - 1]) {
      nms_error_set(err, NMS_ERR_INPUT,
                    "%s: joint '%s', field user[0]: paper index %g is not a new integer in 1..25",
                    m->path, name ? name : "?", u[0]);
      return -1;
    }
    int type = mm->jnt_type[j];
    if ((idx <= 22 && type != mjJNT_HINGE) || (idx > 22 && type != mjJNT_SLIDE)) {
      nms_error_set(err, NMS_ERR_INPUT, "%s: joint '%s', field type: q%d must be a %s", m->path,
                    name ? name : "?", idx, idx <= 22 ? "hinge" : "slide");
      return -1;
    }
    seen[idx - 1] = 1;
    nms_coord *c = &m->coord[idx - 1];
    c->paper_index = idx;
    c->jnt = j;
    c->qpos = mm->jnt_qposadr[j];
    c->is_angle = type == mjJNT_HINGE;
    snprintf(c->name, sizeof c->name, "%s", name ? name : "");
    const char *lab = c->name;
    if (lab[0] == 'q') {
      const char *us = strchr(lab, '_');
      if (us) lab = us + 1;
    }
    if (idx == 23) lab = "pelvis_tx";
    if (idx == 24) lab = "pelvis_ty";
    if (idx == 25) lab = "pelvis_tz";
    snprintf(c->label, sizeof c->label, "%s", lab);
    for (int k = 0; k < 7; k++) {
      c->passive[k] = u[1 + k];
      if (!isfinite(u[1 + k]) || (k != 2 && k != 5 && u[1 + k] < 0)) {
        nms_error_set(err, NMS_ERR_INPUT,
                      "%s: joint '%s', field user[%d]: passive coefficient %g must be finite%s",
                      m->path, c->name, k + 1, u[1 + k], (k != 2 && k != 5) ? " and >= 0" : "");
        return -1;
      }
    }
    passive_cap_points(c->passive, c->passive_xcap);
    c->limit_tau_s = mm->nuser_jnt == 9 ? u[8] : 0.0; /* passive.h: the limits' tissue damping */
    if (!(c->limit_tau_s >= 0.0 && c->limit_tau_s <= NMS_LIMIT_TAU_MAX_S)) {
      nms_error_set(err, NMS_ERR_INPUT,
                    "%s: joint '%s', field user[8] (limit relaxation time, s): %g is not in [0, %g]",
                    m->path, c->name, c->limit_tau_s, NMS_LIMIT_TAU_MAX_S);
      return -1;
    }
    m->coord_of_qpos[c->qpos] = idx - 1;
  }
  return 0;
}

static int load_muscles(nms_model *m, nms_error *err) {
  const mjModel *mm = m->mj;
  if (mm->ntendon > NMS_MAX_MUSCLE) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: %d tendons, at most %d muscles are supported", m->path,
                  mm->ntendon, NMS_MAX_MUSCLE);
    return -1;
  }
  if (mm->ntendon > 0 && mm->nuser_tendon < 2) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: <size nuser_tendon> is %d, expected 2 (pcsa_m2, group)",
                  m->path, mm->nuser_tendon);
    return -1;
  }
  m->nmuscle = mm->ntendon;
  for (int i = 0; i < mm->ntendon; i++) {
    nms_muscle *mu = &m->muscle[i];
    const char *name = mj_id2name(mm, mjOBJ_TENDON, i);
    snprintf(mu->name, sizeof mu->name, "%s", name ? name : "");
    const double *u = mm->tendon_user + i * mm->nuser_tendon;
    mu->pcsa_m2 = u[0];
    mu->group = (int)u[1];
    if (!(u[0] > 0 && u[0] < 0.1)) {
      nms_error_set(err, NMS_ERR_INPUT, "%s: tendon '%s', field user[0] (pcsa_m2): %g is not in (0, 0.1)",
                    m->path, mu->name, u[0]);
      return -1;
    }
    if (u[1] != mu->group || mu->group < 0 || mu->group >= NMS_NGROUP) {
      nms_error_set(err, NMS_ERR_INPUT, "%s: tendon '%s', field user[1] (group): %g is not 0..4",
                    m->path, mu->name, u[1]);
      return -1;
    }
    int adr = mm->tendon_adr[i], num = mm->tendon_num[i];
    if (num < 2 || num > NMS_MAX_POINT) {
      nms_error_set(err, NMS_ERR_INPUT, "%s: tendon '%s' has %d path points, expected 2..%d", m->path,
                    mu->name, num, NMS_MAX_POINT);
      return -1;
    }
    mu->npoint = num;
    for (int k = 0; k < num; k++) {
      if (mm->wrap_type[adr + k] != mjWRAP_SITE) {
        nms_error_set(err, NMS_ERR_INPUT,
                      "%s: tendon '%s', path element %d: only sites (straight segments) are supported",
                      m->path, mu->name, k + 1);
        return -1;
      }
      mu->site[k] = mm->wrap_objid[adr + k];
    }
    /* DOFs crossed: those that move some but not all path points */
    mu->ncross = 0;
    for (int j = 0; j < mm->njnt; j++) {
      if (mm->jnt_type[j] != mjJNT_HINGE) continue;
      unsigned moves = 0;
      for (int k = 0; k < num; k++)
        if (is_ancestor_or_self(mm, mm->jnt_bodyid[j], mm->site_bodyid[mu->site[k]])) moves |= 1u << k;
      if (moves == 0 || moves == (1u << num) - 1) continue;
      if (mu->ncross == NMS_MAX_CROSS) {
        nms_error_set(err, NMS_ERR_INPUT, "%s: tendon '%s' crosses more than %d DOF", m->path,
                      mu->name, NMS_MAX_CROSS);
        return -1;
      }
      mu->cross_jnt[mu->ncross] = j;
      mu->cross_qpos[mu->ncross] = mm->jnt_qposadr[j];
      mu->cross_moves[mu->ncross] = moves;
      mu->ncross++;
    }
    if (mu->ncross == 0) {
      nms_error_set(err, NMS_ERR_INPUT, "%s: tendon '%s' crosses no joint", m->path, mu->name);
      return -1;
    }
  }
  /* groups: the DOFs their muscles cross */
  for (int g = 0; g < NMS_NGROUP; g++)
    for (int q = 0; q < NMS_NQ; q++) m->group[g].dof_of_qpos[q] = -1;
  for (int i = 0; i < m->nmuscle; i++) {
    nms_group *g = &m->group[m->muscle[i].group];
    if (g->nmuscle == NMS_MAX_GROUP_MUSCLE) {
      nms_error_set(err, NMS_ERR_INPUT, "%s: muscle group %d has more than %d muscles", m->path,
                    m->muscle[i].group, NMS_MAX_GROUP_MUSCLE);
      return -1;
    }
    g->muscle[g->nmuscle++] = i;
    for (int c = 0; c < m->muscle[i].ncross; c++) {
      int q = m->muscle[i].cross_qpos[c], found = 0;
      for (int k = 0; k < g->ndof; k++) found |= g->qpos[k] == q;
      if (found) continue;
      if (g->ndof == NMS_MAX_GROUP_DOF) {
        nms_error_set(err, NMS_ERR_INPUT, "%s: muscle group %d spans more than %d DOF", m->path,
                      m->muscle[i].group, NMS_MAX_GROUP_DOF);
        return -1;
      }
      g->dof_of_qpos[q] = g->ndof;
      g->qpos[g->ndof++] = q;
    }
  }
  return 0;
}

static int load_sites(nms_model *m, nms_error *err) {
  const mjModel *mm = m->mj;
  int nc[2] = {0, 0};
  m->foot_body[0] = m->foot_body[1] = -1;
  for (int s = 0; s < mm->nsite; s++) {
    const char *name = mj_id2name(mm, mjOBJ_SITE, s);
    if (!name) continue;
    if (starts_with(name, "contact_r_") || starts_with(name, "contact_l_")) {
      int foot = name[8] == 'l';
      int k = nc[0] + nc[1];
      if (nc[foot] == NMS_NCONTACT / 2) {
        nms_error_set(err, NMS_ERR_INPUT, "%s: site '%s': more than 4 contact points on a foot", m->path, name);
        return -1;
      }
      int body = mm->site_bodyid[s];
      if (m->foot_body[foot] >= 0 && m->foot_body[foot] != body) {
        nms_error_set(err, NMS_ERR_INPUT, "%s: site '%s': contact points of a foot must share one body",
                      m->path, name);
        return -1;
      }
      m->foot_body[foot] = body;
      m->contact_site[k] = s;
      m->contact_foot[k] = foot;
      nc[foot]++;
    } else if (starts_with(name, "fallcheck_")) {
      if (m->nfallcheck == NMS_MAX_FALLCHECK) {
        nms_error_set(err, NMS_ERR_INPUT, "%s: more than %d fallcheck_ sites", m->path, NMS_MAX_FALLCHECK);
        return -1;
      }
      m->fallcheck_site[m->nfallcheck++] = s;
    }
  }
  if (nc[0] != 4 || nc[1] != 4) {
    nms_error_set(err, NMS_ERR_INPUT,
                  "%s: expected 4 sites named contact_r_* and 4 named contact_l_*, found %d and %d",
                  m->path, nc[0], nc[1]);
    return -1;
  }
  return 0;
}

nms_model *nms_model_load(const char *path, nms_error *err) {
  FILE *f = fopen(path, "r");
  if (!f) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: cannot open the model file", path);
    return NULL;
  }
  fclose(f);
  nms_model *m = calloc(1, sizeof *m);
  if (!m) {
    nms_error_set(err, NMS_ERR_INTERNAL, "out of memory");
    return NULL;
  }
  snprintf(m->path, sizeof m->path, "%s", path);
  char mjerr[1000] = "";
  m->mj = mj_loadXML(path, NULL, mjerr, sizeof mjerr);
  if (!m->mj) {
    for (char *p = mjerr; *p; p++)
      if (*p == '\n') *p = ' ';
    nms_error_set(err, NMS_ERR_INPUT, "%s: not a valid MJCF model: %s", path, mjerr);
    free(m);
    return NULL;
  }
  m->pelvis_body = mj_name2id(m->mj, mjOBJ_BODY, "pelvis");
  if (m->pelvis_body != 1) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: the first body must be named 'pelvis' (the root)", path);
    goto fail;
  }
  m->thorax_body = mj_name2id(m->mj, mjOBJ_BODY, "thorax");
  if (load_coords(m, err) || load_muscles(m, err) || load_sites(m, err)) goto fail;
  m->fd = fd_model_make(m->mj);
  if (!m->fd) {
    const char *why = fd_model_why(m->mj);
    nms_error_set(err, NMS_ERR_INPUT, "%s: the model's tree is not supported: %s", path, why ? why : "?");
    goto fail;
  }
  for (int b = 0; b < m->mj->nbody; b++) m->mass_kg += m->mj->body_mass[b];

  /* standing posture: all angles 0, pelvis lowered onto the static deflection of the 8
   * ground springs, M g / (8 xi1) (A4) */
  nms_data *d = nms_data_make(m, err);
  if (!d) goto fail;
  double zero[NMS_NQ] = {0};
  body_set_state(m, d, zero, zero);
  double zmin = INFINITY;
  for (int k = 0; k < NMS_NCONTACT; k++) zmin = fmin(zmin, body_site_pos(d, m->contact_site[k])[2]);
  memset(m->q_stand, 0, sizeof m->q_stand);
  m->q_stand[m->coord[24].qpos] = -zmin - m->mass_kg * NMS_GRAVITY / (NMS_NCONTACT * NMS_XI1_N_PER_M);
  body_set_state(m, d, m->q_stand, zero);
  m->stand_height_m = body_xpos(d, m->pelvis_body)[2];
  m->fall_pelvis_height_m = 0.5 * m->stand_height_m;
  /* A5: rest length = length in the standing posture; A12: muscle mass */
  for (int i = 0; i < m->nmuscle; i++) {
    double arm[NMS_MAX_CROSS];
    muscle_path(m, d, i, &m->muscle[i].rest_length_m, arm);
    m->muscle[i].mass_kg = m->muscle[i].pcsa_m2 * m->muscle[i].rest_length_m * MUSCLE_RHO_KG_PER_M3;
  }
  nms_data_free(d);
  /* A8: neutral angles of the standing posture */
  nms_senses st;
  senses_standing(m, &st);
  memcpy(m->qbar, st.q, sizeof m->qbar);
  memcpy(m->thetabar, st.theta, sizeof m->thetabar);
  return m;
fail:
  fd_model_free(m->fd);
  mj_deleteModel(m->mj);
  free(m);
  return NULL;
}

void nms_model_free(nms_model *m) {
  if (!m) return;
  fd_model_free(m->fd);
  mj_deleteModel(m->mj);
  free(m);
}

int nms_model_body_id(const nms_model *m, const char *name) {
  int id = mj_name2id(m->mj, mjOBJ_BODY, name);
  return id > 0 ? id : -1;
}
int nms_model_nmuscle(const nms_model *m) { return m->nmuscle; }

const char *const nms_group_name[NMS_NGROUP] = {"right_leg", "left_leg", "trunk", "right_arm",
                                                "left_arm"};
double nms_model_mass(const nms_model *m) { return m->mass_kg; }

nms_data *nms_data_make(const nms_model *m, nms_error *err) {
  nms_data *d = calloc(1, sizeof *d);
  if (!d) {
    nms_error_set(err, NMS_ERR_INTERNAL, "out of memory");
    return NULL;
  }
  d->m = m;
  d->mj = mj_makeData(m->mj);
  d->fd_own = d->fd = m->fd ? fd_data_make(m->fd) : NULL;
  if (!d->mj || (m->fd && !d->fd)) {
    if (d->mj) mj_deleteData(d->mj);
    free(d);
    nms_error_set(err, NMS_ERR_INTERNAL, "could not allocate the simulation data");
    return NULL;
  }
  return d;
}

void nms_data_free(nms_data *d) {
  if (!d) return;
  fd_data_free(d->fd_own);
  mj_deleteData(d->mj);
  free(d);
}
