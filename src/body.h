/* body: the one interface between the project and the rigid-body dynamics (A.1, A.2).
 *
 * State in (q, qdot in MuJoCo's qpos/qvel order), kinematics out (site positions and
 * velocities, joint axes and anchors, centre of mass), accelerations out for given
 * generalized forces (M(q) qdd + h(q, qdot) = n, A1).  MuJoCo 2.2.2 is the engine; only
 * this file and body.c touch mjData, so a specialized engine can replace it here.
 */
#ifndef NMS_BODY_H
#define NMS_BODY_H

#include "fastdyn.h"
#include "model.h"

/* Positions, orientations, joint frames, COM and velocities for (q, qd). No tendons. */
void body_set_state(const nms_model *m, nms_data *d, const double *q, const double *qd);

/* The engine behind the interface: the project's tree dynamics (fastdyn.c, the default) or
 * MuJoCo's own stages (the reference the tests compare with). */
typedef enum { NMS_BACKEND_FAST = 0, NMS_BACKEND_MUJOCO = 1 } nms_backend;
void body_use_backend(nms_data *d, nms_backend b);

/* World site positions, joint axes and anchors, 3 doubles per id (as in MuJoCo's mjData), whole
 * or one id */
static inline const double *body_site_pos_all(const nms_data *d) {
  return d->fd ? fd_site_pos_all(d->fd) : d->mj->site_xpos;
}
static inline const double *body_joint_axis_all(const nms_data *d) {
  return d->fd ? fd_joint_axis_all(d->fd) : d->mj->xaxis;
}
static inline const double *body_joint_anchor_all(const nms_data *d) {
  return d->fd ? fd_joint_anchor_all(d->fd) : d->mj->xanchor;
}
static inline const double *body_site_pos(const nms_data *d, int site) {
  return body_site_pos_all(d) + 3 * site;
}
static inline const double *body_joint_axis(const nms_data *d, int jnt) {
  return body_joint_axis_all(d) + 3 * jnt;
}
static inline const double *body_joint_anchor(const nms_data *d, int jnt) {
  return body_joint_anchor_all(d) + 3 * jnt;
}
static inline const double *body_xpos(const nms_data *d, int body) {
  return d->fd ? fd_body_xpos(d->fd, body) : d->mj->xpos + 3 * body;
}
static inline const double *body_xmat(const nms_data *d, int body) {
  return d->fd ? fd_body_xmat(d->fd, body) : d->mj->xmat + 9 * body;
}
/* Centre of mass of one body (world). */
static inline const double *body_xipos(const nms_data *d, int body) {
  return d->fd ? fd_body_xipos(d->fd, body) : d->mj->xipos + 3 * body;
}

/* Whole-body centre of mass and its velocity (world). */
void body_com(const nms_model *m, nms_data *d, double com[3], double vcom[3]);
/* Angular velocity of a body (world frame). */
void body_angular_velocity(const nms_model *m, nms_data *d, int body, double w[3]);
void body_site_velocity(const nms_model *m, nms_data *d, int site, double v[3]);

/* qfrc += J(p)^T f for a force f (world) at point p (world) on 'body'. */
void body_point_force(const nms_model *m, nms_data *d, int body, const double f[3],
                      const double p[3], double *qfrc);

/* qdd = M^-1 (qfrc - h).  Uses the kinematics of the last body_set_state. */
void body_accelerations(const nms_model *m, nms_data *d, const double *qfrc, double *qdd);

/* The same with the DOF of 'locked' (qpos indices, n of them) held: their accelerations are
 * zero and the constraint moments on them are implied (an exact constrained system).  The
 * tree dynamics welds the held joints in one articulated-body pass; MuJoCo's stages use the
 * affine method below. */
void body_accelerations_locked(const nms_model *m, nms_data *d, const double *qfrc,
                               const int *locked, int n, double *qdd);
/* The same by the affine method (one solve per held DOF plus one): the reference. */
void body_accelerations_locked_affine(const nms_model *m, nms_data *d, const double *qfrc,
                                      const int *locked, int n, double *qdd);

/* Kinetic + gravitational potential energy at the last body_set_state (for tests). */
double body_energy(const nms_model *m, nms_data *d);

#endif
