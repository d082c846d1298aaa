/* senses: what the feedback of A8 reads (paper A.7 "where" paragraph). */
#include "senses.h"

#include <math.h>
#include <string.h>

#include "body.h"

void senses_absolute_angles(const double R[9], const double w[3], double theta[3],
                            double thetad[3]) {
  /* R = Rz(psi) Ry(th) Rx(phi): R20 = -sin th, R21 = cos th sin phi, R22 = cos th cos phi,
   * R10 = sin psi cos th, R00 = cos psi cos th */
  double s20 = fmax(-1.0, fmin(1.0, -R[6]));
  double th = asin(s20), phi = atan2(R[7], R[8]), psi = atan2(R[3], R[0]);
  theta[0] = phi;
  theta[1] = th;
  theta[2] = psi;
  /* w = psid ez + thd Rz ey + phid Rz Ry ex:
   * wx = -sin psi thd + cos psi cos th phid, wy = cos psi thd + sin psi cos th phid,
   * wz = psid - sin th phid */
  double cps = cos(psi), sps = sin(psi), cth = cos(th);
  double phid = cth > 1e-9 ? (cps * w[0] + sps * w[1]) / cth : 0.0;
  thetad[0] = phid;
  thetad[1] = -sps * w[0] + cps * w[1];
  thetad[2] = w[2] + sin(th) * phid;
}

/* The body that carries paper segment i (A.1: joint number = segment number; an imaginary
 * segment of a multi-DOF joint sits in the real segment that follows it). */
static int segment_body(const nms_model *m, int i) {
  if (i < 1 || i > 22) return -1;
  return m->mj->jnt_bodyid[m->coord[i - 1].jnt];
}

static void fill(const nms_model *m, nms_data *d, const double *q, const double *qd,
                 nms_senses *s) {
  memset(s, 0, sizeof *s);
  for (int i = 1, prev = -1; i <= 22; i++) {
    int qi = m->coord[i - 1].qpos;
    s->q[i] = q[qi];
    s->qd[i] = qd[qi];
    int b = segment_body(m, i);
    if (b == prev) { /* the segments of a multi-DOF joint share a body, listed in a row */
      memcpy(s->theta[i], s->theta[i - 1], sizeof s->theta[i]);
      memcpy(s->thetad[i], s->thetad[i - 1], sizeof s->thetad[i]);
      memcpy(s->p[i], s->p[i - 1], sizeof s->p[i]);
      continue;
    }
    prev = b;
    const double *R = body_xmat(d, b);
    double w[3];
    body_angular_velocity(m, d, b, w);
    senses_absolute_angles(R, w, s->theta[i], s->thetad[i]);
    memcpy(s->p[i], body_xpos(d, b), sizeof s->p[i]);
  }
  s->qy = q[m->coord[23].qpos] + m->mj->body_pos[3 * m->pelvis_body + 1];
  body_com(m, d, s->cog, s->cogd);
  for (int j = 0; j < NMS_NCONTACT; j++) {
    if (d->contact_pos[j][2] < 0.0) {
      if (m->contact_foot[j] == 0) s->gr = 1.0;
      else s->gl = 1.0;
    }
  }
}

void senses_compute(const nms_model *m, nms_data *d, const double *q, const double *qd,
                    nms_senses *s) {
  fill(m, d, q, qd, s);
  memcpy(s->qbar, m->qbar, sizeof s->qbar);
  memcpy(s->thetabar, m->thetabar, sizeof s->thetabar);
}

void senses_standing(const nms_model *m, nms_senses *s) {
  nms_error err;
  nms_data *d = nms_data_make(m, &err);
  double zero[NMS_NQ] = {0};
  if (!d) {
    memset(s, 0, sizeof *s);
    return;
  }
  body_set_state(m, d, m->q_stand, zero);
  for (int j = 0; j < NMS_NCONTACT; j++) d->contact_pos[j][2] = 1.0;
  fill(m, d, m->q_stand, zero, s);
  nms_data_free(d);
}
