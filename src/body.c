/* body: rigid-body dynamics through MuJoCo's pipeline stages (A1).
 *
 * mj_forward would also run the tendon, actuator, passive, collision and constraint stages;
 * the project computes muscle paths, passive moments and ground forces itself, so only the
 * stages that give kinematics, the mass matrix and the bias forces are called.
 */
#include "body.h"

#include <string.h>

void body_use_backend(nms_data *d, nms_backend b) {
  d->fd = (b == NMS_BACKEND_FAST) ? d->fd_own : NULL;
}

void body_set_state(const nms_model *m, nms_data *d, const double *q, const double *qd) {
  if (d->fd) {
    fd_kinematics(m->fd, d->fd, q, qd);
    return;
  }
  const mjModel *mm = m->mj;
  mjData *md = d->mj;
  memcpy(md->qpos, q, sizeof(double) * mm->nq);
  memcpy(md->qvel, qd, sizeof(double) * mm->nv);
  mj_kinematics(mm, md);
  mj_comPos(mm, md);
  mj_comVel(mm, md);
}

void body_site_velocity(const nms_model *m, nms_data *d, int site, double v[3]) {
  if (d->fd) {
    fd_point_velocity(d->fd, m->mj->site_bodyid[site], fd_site_pos(d->fd, site), v);
    return;
  }
  double res[6];
  mj_objectVelocity(m->mj, d->mj, mjOBJ_SITE, site, res, 0);
  v[0] = res[3];
  v[1] = res[4];
  v[2] = res[5];
}

void body_com(const nms_model *m, nms_data *d, double com[3], double vcom[3]) {
  if (d->fd) {
    fd_com(d->fd, com, vcom);
    return;
  }
  mj_subtreeVel(m->mj, d->mj); /* linear momentum of each subtree / its mass */
  memcpy(com, d->mj->subtree_com + 3 * m->pelvis_body, sizeof(double) * 3);
  memcpy(vcom, d->mj->subtree_linvel + 3 * m->pelvis_body, sizeof(double) * 3);
}

void body_angular_velocity(const nms_model *m, nms_data *d, int body, double w[3]) {
  if (d->fd) {
    fd_body_angvel(d->fd, body, w);
    return;
  }
  memcpy(w, d->mj->cvel + 6 * body, sizeof(double) * 3); /* rotational part, world frame */
}

void body_point_force(const nms_model *m, nms_data *d, int body, const double f[3],
                      const double p[3], double *qfrc) {
  if (d->fd) {
    fd_point_force(m->fd, d->fd, body, f, p, qfrc);
    return;
  }
  const double zero[3] = {0, 0, 0};
  mj_applyFT(m->mj, d->mj, f, zero, p, body, qfrc);
}

void body_accelerations(const nms_model *m, nms_data *d, const double *qfrc, double *qdd) {
  if (d->fd) {
    fd_accelerations(m->fd, d->fd, qfrc, qdd);
    return;
  }
  const mjModel *mm = m->mj;
  mjData *md = d->mj;
  mj_crb(mm, md);
  mj_factorM(mm, md);
  mj_rne(mm, md, 0, md->qfrc_bias);
  double rhs[NMS_NQ];
  for (int i = 0; i < mm->nv; i++) rhs[i] = qfrc[i] - md->qfrc_bias[i];
  mj_solveM(mm, md, qdd, rhs, 1);
}

double body_energy(const nms_model *m, nms_data *d) {
  if (d->fd) return fd_energy(m->fd, d->fd);
  const mjModel *mm = m->mj;
  mjData *md = d->mj;
  mj_crb(mm, md);
  double Mv[NMS_NQ];
  mj_mulM(mm, md, Mv, md->qvel);
  double T = 0;
  for (int i = 0; i < mm->nv; i++) T += 0.5 * md->qvel[i] * Mv[i];
  double V = 0;
  for (int b = 1; b < mm->nbody; b++) V += mm->body_mass[b] * NMS_GRAVITY * md->xipos[3 * b + 2];
  return T + V;
}
