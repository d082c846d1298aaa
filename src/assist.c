/* assist: the upright-holding search aid (assist.h). */
#include "assist.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "body.h"

/* the tilt spring-damper of assist.h from the body's rotation R and angular velocity w */
static void tilt_torque(const double *R, const double w[3], double K, double C, double tau[3]) {
  /* b_z x e_z = (bz_y, -bz_x, 0), b_z = (R[2], R[5], R[8]) the body's z axis in the world */
  tau[0] = K * R[5] - C * w[0];
  tau[1] = -K * R[2] - C * w[1];
  tau[2] = 0.0;
}

void assist_torque(const nms_model *m, nms_data *d, int body, double K, double C, double tau[3]) {
  double w[3];
  body_angular_velocity(m, d, body, w);
  tilt_torque(body_xmat(d, body), w, K, C, tau);
}

/* A pure moment as a couple of point forces (the body interface takes forces at points):
 * f = tau_k e_j at p + e_l and -f at p, with e_l x e_j = e_k, has moment tau_k e_k about any
 * point and no net force. */
static void apply_moment(const nms_model *m, nms_data *d, int body, const double tau[3],
                         double *qfrc) {
  const double *p = body_xipos(d, body);
  static const int l_of[3] = {1, 2, 0}, j_of[3] = {2, 0, 1};
  for (int k = 0; k < 3; k++) {
    if (tau[k] == 0.0) continue;
    double f[3] = {0, 0, 0}, nf[3] = {0, 0, 0}, a[3] = {p[0], p[1], p[2]};
    f[j_of[k]] = tau[k];
    nf[j_of[k]] = -tau[k];
    a[l_of[k]] += 1.0;
    body_point_force(m, d, body, f, a, qfrc);
    body_point_force(m, d, body, nf, p, qfrc);
  }
}

void assist_forces(const nms_model *m, nms_data *d, double level, unsigned off, const double *q,
                   const double *qd, double *qfrc) {
  d->assist_load = 0.0;
  if (level == 0.0) return;
  const double weight_N = m->mass_kg * NMS_GRAVITY;
  double tau[3], load = 0.0;
  if ((off & (NMS_ASSIST_pelvis | NMS_ASSIST_heading)) != (NMS_ASSIST_pelvis | NMS_ASSIST_heading)) {
    /* the pelvis: tilt and heading from one rotation and one angular velocity */
    const double *R = body_xmat(d, m->pelvis_body);
    double w[3];
    body_angular_velocity(m, d, m->pelvis_body, w);
    double lt = off & NMS_ASSIST_pelvis ? 0.0 : level, ly = off & NMS_ASSIST_heading ? 0.0 : level;
    tilt_torque(R, w, lt * NMS_ASSIST_PELVIS_K, lt * NMS_ASSIST_PELVIS_C, tau);
    double psi = atan2(R[3], R[0]); /* heading of the pelvis x axis */
    tau[2] = -ly * (NMS_ASSIST_YAW_K * psi + NMS_ASSIST_YAW_C * w[2]);
    apply_moment(m, d, m->pelvis_body, tau, qfrc);
    load += sqrt(tau[0] * tau[0] + tau[1] * tau[1] + tau[2] * tau[2]) / weight_N;
  }
  if (m->thorax_body > 0 && !(off & NMS_ASSIST_thorax)) {
    assist_torque(m, d, m->thorax_body, level * NMS_ASSIST_THORAX_K, level * NMS_ASSIST_THORAX_C,
                  tau);
    apply_moment(m, d, m->thorax_body, tau, qfrc);
    load += hypot(tau[0], tau[1]) / weight_N;
  }
  /* the harness: the pelvis origin's height and rate come straight from its vertical slide */
  const double *pp = body_xpos(d, m->pelvis_body);
  double sink = NMS_ASSIST_HEIGHT_FRAC * m->stand_height_m - pp[2];
  if (sink > 0 && !(off & NMS_ASSIST_harness)) {
    double vz = qd[m->coord[24].qpos];
    double fz = level * (NMS_ASSIST_HEIGHT_K * sink - NMS_ASSIST_HEIGHT_C * vz);
    if (fz > 0) {
      double f[3] = {0, 0, fz};
      body_point_force(m, d, m->pelvis_body, f, pp, qfrc);
      load += fz / weight_N;
    }
  }
  /* the pull toward the walking speed; the pelvis origin's forward rate is its x slide's */
  if (!(off & NMS_ASSIST_pull)) {
    double vx = qd[m->coord[22].qpos];
    double fx = level * NMS_ASSIST_SPEED_C * (NMS_ASSIST_SPEED_MPS - vx);
    double fmax = level * NMS_ASSIST_SPEED_FMAX;
    fx = fx > fmax ? fmax : fx < -fmax ? -fmax : fx;
    if (fx != 0.0) {
      double f[3] = {fx, 0, 0};
      body_point_force(m, d, m->pelvis_body, f, pp, qfrc);
      load += fabs(fx) / weight_N;
    }
  }
  /* the thighs: hip ab/adduction and rotation held toward 0 (paper q9, q10, q14, q15) */
  if (!(off & NMS_ASSIST_hips)) {
    static const int hip_q[4] = {9, 10, 14, 15};
    for (int k = 0; k < 4; k++) {
      int qi = m->coord[hip_q[k] - 1].qpos;
      double n = -level * (NMS_ASSIST_HIP_K * q[qi] + NMS_ASSIST_HIP_C * qd[qi]);
      qfrc[qi] += n;
      load += fabs(n) / weight_N;
    }
  }
  d->assist_load = load;
}

static const struct {
  const char *name;
  unsigned bit;
} assist_part[] = {
#define X(name, bit, what) {#name, NMS_ASSIST_##name},
    NMS_ASSIST_PARTS(X)
#undef X
};
#define NPART (sizeof assist_part / sizeof *assist_part)

int assist_parse_off(const char *list, unsigned *mask, nms_error *err) {
  unsigned m = 0;
  const char *p = list ? list : "";
  if (!strcmp(p, "none")) p = "";
  while (*p) {
    size_t n = strcspn(p, ",");
    unsigned bit = 0;
    for (size_t k = 0; k < NPART; k++)
      if (strlen(assist_part[k].name) == n && !strncmp(p, assist_part[k].name, n))
        bit = assist_part[k].bit;
    if (!bit) {
      char known[128];
      assist_format_off(~0u, known, sizeof known);
      nms_error_set(err, NMS_ERR_INPUT, "'%.*s' is not a part of the aid (%s, or none)", (int)n, p,
                    known);
      return -1;
    }
    m |= bit;
    p += n;
    if (*p == ',') p++;
  }
  *mask = m;
  return 0;
}

void assist_format_off(unsigned mask, char *buf, size_t cap) {
  size_t len = 0;
  if (cap == 0) return;
  buf[0] = '\0';
  for (size_t k = 0; k < NPART; k++)
    if (mask & assist_part[k].bit)
      len += (size_t)snprintf(buf + (len < cap ? len : cap - 1), len < cap ? cap - len : 1, "%s%s",
                              len ? "," : "", assist_part[k].name);
  if (!len) snprintf(buf, cap, "none");
}
