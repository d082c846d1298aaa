/* muscle: paths through via points and Hatze's muscle model (paper 2.3, A5). */
#include "muscle.h"

#include <math.h>
#include <string.h>

#include "body.h"

/* A5: Hatze force-length */
double muscle_fl(double l) {
  return 0.32 + 0.71 * exp(-1.112 * (l - 1.0)) * sin(3.722 * (l - 0.656));
}

/* A5: force-velocity, as decoded in READING-NOTES: (1 + tanh(3 v))/0.99 - 0.01 exp(-2.6 (l-1)).
 * It equals 1.0001 at v = 0, l = 1 and would dip below zero for fast shortening at long
 * lengths; a muscle cannot push, so it is clipped at 0. */
double muscle_fv(double l, double v) {
  double f = (1.0 + tanh(3.0 * v)) / 0.99 - 0.01 * exp(-2.6 * (l - 1.0));
  return f > 0.0 ? f : 0.0;
}

void muscle_path(const nms_model *m, const nms_data *d, int i, double *length, double *arm) {
  const nms_muscle *mu = &m->muscle[i];
  const double *site = body_site_pos_all(d), *axis = body_joint_axis_all(d),
               *anchor = body_joint_anchor_all(d);
  const double *pt[NMS_MAX_POINT];
  for (int k = 0; k < mu->npoint; k++) pt[k] = site + 3 * mu->site[k];
  /* w_k: derivative of the length with respect to the position of point k */
  double w[NMS_MAX_POINT][3];
  w[0][0] = w[0][1] = w[0][2] = 0.0;
  double L = 0;
  for (int k = 0; k + 1 < mu->npoint; k++) {
    const double *a = pt[k], *b = pt[k + 1];
    double e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double len = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    L += len;
    for (int c = 0; c < 3; c++) {
      double u = len > 0 ? e[c] / len : 0.0;
      w[k][c] -= u;
      w[k + 1][c] = u;
    }
  }
  *length = L;
  /* dL/dq_j = axis_j . sum_{k moved by j} (p_k - anchor_j) x w_k ; r = -dL/dq */
  for (int c = 0; c < mu->ncross; c++) {
    const double *ax = axis + 3 * mu->cross_jnt[c], *o = anchor + 3 * mu->cross_jnt[c];
    double s[3] = {0, 0, 0};
    for (unsigned bits = mu->cross_moves[c] & ((1u << mu->npoint) - 1); bits; bits &= bits - 1) {
      int k = __builtin_ctz(bits);
      const double *p = pt[k];
      double r[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
      s[0] += r[1] * w[k][2] - r[2] * w[k][1];
      s[1] += r[2] * w[k][0] - r[0] * w[k][2];
      s[2] += r[0] * w[k][1] - r[1] * w[k][0];
    }
    arm[c] = -(ax[0] * s[0] + ax[1] * s[1] + ax[2] * s[2]);
  }
}

void muscle_geometry(const nms_model *m, nms_data *d, const double *qd) {
  for (int i = 0; i < m->nmuscle; i++) {
    const nms_muscle *mu = &m->muscle[i];
    muscle_path(m, d, i, &d->length_m[i], d->arm_m[i]);
    double Ldot = 0;
    for (int c = 0; c < mu->ncross; c++) Ldot -= d->arm_m[i][c] * qd[mu->cross_qpos[c]];
    d->lengthening_mps[i] = Ldot;
    double l = d->length_m[i] / mu->rest_length_m;
    d->fl[i] = muscle_fl(l);
    d->gain_N[i] = mu->pcsa_m2 * NMS_ETA_N_PER_M2 * d->fl[i] * muscle_fv(l, Ldot / NMS_VMAX_M_PER_S);
  }
}

void muscle_forces(const nms_model *m, nms_data *d) {
  memset(d->moment_muscle, 0, sizeof d->moment_muscle);
  for (int i = 0; i < m->nmuscle; i++) {
    const nms_muscle *mu = &m->muscle[i];
    d->force_N[i] = d->gain_N[i] * d->stim[i];
    for (int c = 0; c < mu->ncross; c++)
      d->moment_muscle[mu->cross_qpos[c]] += d->arm_m[i][c] * d->force_N[i];
  }
}
