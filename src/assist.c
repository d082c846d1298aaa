/* assist: the upright-holding search aid (assist.h). */
#include "assist.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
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

void assist_forces(const nms_model *m, nms_data *d, double level, const double *cut,
                   double pitch_moment_Nm, double pitch_damping, const double *q,
                   const double *qd, double *qfrc) {
  d->assist_load = 0.0;
  d->assist_pitch_moment = 0.0;
  for (int k = 0; k < NMS_ASSIST_NPART; k++) d->assist_part_load[k] = 0.0;
  if (level == 0.0) return;
  double *part = d->assist_part_load;
  double lv[NMS_ASSIST_NPART]; /* each part's level */
  for (int k = 0; k < NMS_ASSIST_NPART; k++) lv[k] = cut ? level * (1.0 - cut[k]) : level;
  const double weight_N = m->mass_kg * NMS_GRAVITY;
  double tau[3], load = 0.0;
  const double lt = lv[NMS_ASSIST_pelvis], ly = lv[NMS_ASSIST_heading];
  const int hold = pitch_moment_Nm != 0.0 || pitch_damping != 0.0;
  if (lt != 0.0 || ly != 0.0 || hold) {
    /* the pelvis: tilt and heading from one rotation and one angular velocity */
    const double *R = body_xmat(d, m->pelvis_body);
    double w[3];
    body_angular_velocity(m, d, m->pelvis_body, w);
    tilt_torque(R, w, lt * NMS_ASSIST_PELVIS_K, lt * NMS_ASSIST_PELVIS_C, tau);
    double psi = atan2(R[3], R[0]); /* heading of the pelvis x axis */
    /* the tilt moment's roll and pitch components, about the heading's forward and lateral
     * axes; the pitch part scaled by its own share (and the moment recomposed only then, so
     * that without that part's cut the aid is the same to the bit as before it existed) */
    const double cps = cos(psi), sps = sin(psi);
    const double roll = tau[0] * cps + tau[1] * sps;
    double pitch = -tau[0] * sps + tau[1] * cps;
    if ((cut && cut[NMS_ASSIST_pelvis_pitch] != 0.0) || hold) {
      if (cut) pitch *= 1.0 - cut[NMS_ASSIST_pelvis_pitch];
      /* the pitch hold: a constant moment and a damper on the pitch rate about e_lat */
      if (hold) pitch += pitch_moment_Nm - pitch_damping * (-w[0] * sps + w[1] * cps);
      tau[0] = roll * cps - pitch * sps;
      tau[1] = roll * sps + pitch * cps;
    }
    d->assist_pitch_moment = pitch;
    tau[2] = -ly * (NMS_ASSIST_YAW_K * psi + NMS_ASSIST_YAW_C * w[2]);
    apply_moment(m, d, m->pelvis_body, tau, qfrc);
    const double tilt = hypot(tau[0], tau[1]), yaw = fabs(tau[2]);
    const double mag = hypot(tilt, yaw) / weight_N;
    load += mag;
    /* by part, the one moment's load is shared in proportion to its tilt and heading parts,
     * and the tilt's share in proportion to its roll and pitch components */
    if (tilt + yaw > 0) {
      const double t = mag * tilt / (tilt + yaw), ar = fabs(roll), ap = fabs(pitch);
      part[NMS_ASSIST_pelvis] += ar + ap > 0 ? t * ar / (ar + ap) : 0.0;
      part[NMS_ASSIST_pelvis_pitch] += ar + ap > 0 ? t * ap / (ar + ap) : 0.0;
      part[NMS_ASSIST_heading] += mag * yaw / (tilt + yaw);
    }
  }
  const double lth = lv[NMS_ASSIST_thorax];
  if (m->thorax_body > 0 && lth != 0.0) {
    assist_torque(m, d, m->thorax_body, lth * NMS_ASSIST_THORAX_K, lth * NMS_ASSIST_THORAX_C, tau);
    apply_moment(m, d, m->thorax_body, tau, qfrc);
    const double l = hypot(tau[0], tau[1]) / weight_N;
    load += l;
    part[NMS_ASSIST_thorax] += l;
  }
  /* the harness: the pelvis origin's height and rate come straight from its vertical slide */
  const double *pp = body_xpos(d, m->pelvis_body);
  double sink = NMS_ASSIST_HEIGHT_FRAC * m->stand_height_m - pp[2];
  const double lh = lv[NMS_ASSIST_harness];
  if (sink > 0 && lh != 0.0) {
    double vz = qd[m->coord[24].qpos];
    double fz = lh * (NMS_ASSIST_HEIGHT_K * sink - NMS_ASSIST_HEIGHT_C * vz);
    if (fz > 0) {
      double f[3] = {0, 0, fz};
      body_point_force(m, d, m->pelvis_body, f, pp, qfrc);
      load += fz / weight_N;
      part[NMS_ASSIST_harness] += fz / weight_N;
    }
  }
  /* the pull toward the walking speed; the pelvis origin's forward rate is its x slide's */
  const double lp = lv[NMS_ASSIST_pull];
  if (lp != 0.0) {
    double vx = qd[m->coord[22].qpos];
    double fx = lp * NMS_ASSIST_SPEED_C * (NMS_ASSIST_SPEED_MPS - vx);
    double fmax = lp * NMS_ASSIST_SPEED_FMAX;
    fx = fx > fmax ? fmax : fx < -fmax ? -fmax : fx;
    if (fx != 0.0) {
      double f[3] = {fx, 0, 0};
      body_point_force(m, d, m->pelvis_body, f, pp, qfrc);
      load += fabs(fx) / weight_N;
      part[NMS_ASSIST_pull] += fabs(fx) / weight_N;
    }
  }
  /* the thighs: hip ab/adduction and rotation held toward 0 (paper q9, q10, q14, q15) */
  const double lj = lv[NMS_ASSIST_hips];
  if (lj != 0.0) {
    static const int hip_q[4] = {9, 10, 14, 15};
    for (int k = 0; k < 4; k++) {
      int qi = m->coord[hip_q[k] - 1].qpos;
      double n = -lj * (NMS_ASSIST_HIP_K * q[qi] + NMS_ASSIST_HIP_C * qd[qi]);
      qfrc[qi] += n;
      load += fabs(n) / weight_N;
      part[NMS_ASSIST_hips] += fabs(n) / weight_N;
    }
  }
  d->assist_load = load;
}

static const char *const assist_part_name[NMS_ASSIST_NPART] = {
#define X(name, index, what) [index] = #name,
    NMS_ASSIST_PARTS(X)
#undef X
};

int assist_parse_off(const char *list, double cut[NMS_ASSIST_NPART], nms_error *err) {
  double c[NMS_ASSIST_NPART] = {0};
  int named[NMS_ASSIST_NPART] = {0};
  const char *p = list ? list : "";
  if (!strcmp(p, "none")) p = "";
  while (*p) {
    size_t n = strcspn(p, ","), nn = strcspn(p, ",=");
    int k = -1;
    for (int j = 0; j < NMS_ASSIST_NPART; j++)
      if (strlen(assist_part_name[j]) == nn && !strncmp(p, assist_part_name[j], nn)) k = j;
    if (k < 0) {
      char known[128] = "";
      for (int j = 0; j < NMS_ASSIST_NPART; j++)
        snprintf(known + strlen(known), sizeof known - strlen(known), "%s%s", j ? ", " : "",
                 assist_part_name[j]);
      if (nn == 0)
        nms_error_set(err, NMS_ERR_INPUT, "an empty item in '%s' (parts: %s, or none)", list, known);
      else
        nms_error_set(err, NMS_ERR_INPUT, "'%.*s' is not a part of the aid (%s, or none)", (int)nn,
                      p, known);
      return -1;
    }
    if (named[k]) {
      nms_error_set(err, NMS_ERR_INPUT, "'%s' is named twice", assist_part_name[k]);
      return -1;
    }
    named[k] = 1;
    double f = 1.0;
    if (nn < n) { /* name=F */
      char num[64], *end;
      size_t len = n - nn - 1;
      if (len == 0 || len >= sizeof num || p[nn + 1] == ' ') f = NAN;
      else {
        memcpy(num, p + nn + 1, len);
        num[len] = '\0';
        f = strtod(num, &end);
        if (*end) f = NAN;
      }
      if (!(f >= 0.0 && f <= 1.0)) {
        nms_error_set(err, NMS_ERR_INPUT, "'%.*s': the share taken away must be a number in [0, 1]",
                      (int)n, p);
        return -1;
      }
    }
    c[k] = f;
    p += n;
    if (*p == ',') {
      p++;
      if (!*p) { /* a trailing comma: an empty last item */
        nms_error_set(err, NMS_ERR_INPUT, "an empty item at the end of '%s'", list);
        return -1;
      }
    }
  }
  memcpy(cut, c, sizeof c);
  return 0;
}

void assist_format_off(const double cut[NMS_ASSIST_NPART], char *buf, size_t cap) {
  size_t len = 0;
  if (cap == 0) return;
  buf[0] = '\0';
  for (int k = 0; k < NMS_ASSIST_NPART; k++) {
    if (!(cut[k] != 0.0)) continue;
    char item[64];
    if (cut[k] == 1.0) {
      snprintf(item, sizeof item, "%s", assist_part_name[k]);
    } else {
      /* the shortest form that reads back as the same share (0.5, not 0.50000000000000000) */
      int prec = 6;
      snprintf(item, sizeof item, "%s=%.*g", assist_part_name[k], prec, cut[k]);
      while (prec < 17 && strtod(strchr(item, '=') + 1, NULL) != cut[k])
        snprintf(item, sizeof item, "%s=%.*g", assist_part_name[k], ++prec, cut[k]);
    }
    size_t need = strlen(item) + (len ? 1 : 0);
    if (len + need + 4 > cap) { /* no room: say so rather than end on a part of an item */
      if (len + 4 <= cap) memcpy(buf + len, "...", 4);
      return;
    }
    snprintf(buf + len, cap - len, "%s%s", len ? "," : "", item);
    len += need;
  }
  if (!len) snprintf(buf, cap, "none");
}
