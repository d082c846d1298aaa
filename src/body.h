/* body: the one interface between the project and the rigid-body dynamics (A.1, A.2).
 *
 * State in (q, qdot in MuJoCo's qpos/qvel order), kinematics out (site positions and
 * velocities, joint axes and anchors, centre of mass), accelerations out for given
 * generalized forces (M(q) qdd + h(q, qdot) = n, A1).  MuJoCo 2.2.2 is the engine; only
 * this file and body.c touch mjData, so a specialized engine can replace it here.
 */
#ifndef NMS_BODY_H
#define NMS_BODY_H

#include "model.h"

/* Positions, orientations, joint frames, COM and velocities for (q, qd). No tendons. */
void body_set_state(const nms_model *m, nms_data *d, const double *q, const double *qd);

static inline const double *body_site_pos(const nms_data *d, int site) {
  return d->mj->site_xpos + 3 * site;
}
static inline const double *body_joint_axis(const nms_data *d, int jnt) {
  return d->mj->xaxis + 3 * jnt;
}
static inline const double *body_joint_anchor(const nms_data *d, int jnt) {
  return d->mj->xanchor + 3 * jnt;
}
static inline const double *body_xpos(const nms_data *d, int body) {
  return d->mj->xpos + 3 * body;
}
static inline const double *body_xmat(const nms_data *d, int body) {
  return d->mj->xmat + 9 * body;
}
/* Centre of mass of one body (world). */
static inline const double *body_xipos(const nms_data *d, int body) {
  return d->mj->xipos + 3 * body;
}
/* Centre of mass of the whole body (world). */
static inline const double *body_com(const nms_data *d) { return d->mj->subtree_com; }

void body_site_velocity(const nms_model *m, nms_data *d, int site, double v[3]);
void body_com_velocity(const nms_model *m, nms_data *d, double v[3]);

/* qfrc += J(p)^T f for a force f (world) at point p (world) on 'body'. */
void body_point_force(const nms_model *m, nms_data *d, int body, const double f[3],
                      const double p[3], double *qfrc);

/* qdd = M^-1 (qfrc - h).  Uses the kinematics of the last body_set_state. */
void body_accelerations(const nms_model *m, nms_data *d, const double *qfrc, double *qdd);

/* Kinetic + gravitational potential energy at the last body_set_state (for tests). */
double body_energy(const nms_model *m, nms_data *d);

#endif
