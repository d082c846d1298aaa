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

/* The affine method below, on either engine (the reference the tests compare with). */
void body_accelerations_locked_affine(const nms_model *m, nms_data *d, const double *qfrc,
                                      const int *locked, int n, double *qdd);

void body_accelerations_locked(const nms_model *m, nms_data *d, const double *qfrc,
                               const int *locked, int n, double *qdd) {
#ifndef FASTDYN_CRBA
  if (d->fd) {
    /* the tree dynamics welds the held joints in one articulated-body pass */
    uint64_t mask = 0;
    for (int k = 0; k < n; k++) mask |= 1ULL << locked[k]; /* qpos index = dof index */
    fd_set_locked(d->fd, mask);
    fd_accelerations(m->fd, d->fd, qfrc, qdd);
    fd_set_locked(d->fd, 0);
    for (int k = 0; k < n; k++) qdd[locked[k]] = 0.0;
    return;
  }
#endif
  body_accelerations_locked_affine(m, d, qfrc, locked, n, qdd);
}

void body_accelerations_locked_affine(const nms_model *m, nms_data *d, const double *qfrc,
                                      const int *locked, int n, double *qdd) {
  /* qdd(f) = M^-1 (f - h) is affine in f: the response to a unit moment on DOF j is
   * qdd(f + e_j) - qdd(f) = column j of M^-1.  Solve G tau = -qdd_l with G = (M^-1)_ll. */
  double f[NMS_NQ], a0[NMS_NQ], col[NMS_NQ][NMS_NQ], G[NMS_NQ][NMS_NQ + 1];
  body_accelerations(m, d, qfrc, a0);
  for (int j = 0; j < n; j++) {
    memcpy(f, qfrc, sizeof f);
    f[locked[j]] += 1.0;
    body_accelerations(m, d, f, col[j]);
    for (int i = 0; i < NMS_NQ; i++) col[j][i] -= a0[i];
  }
  for (int i = 0; i < n; i++) {
    for (int j = 0; j < n; j++) G[i][j] = col[j][locked[i]];
    G[i][n] = -a0[locked[i]];
  }
  for (int k = 0; k < n; k++) { /* Gaussian elimination, G is symmetric positive definite */
    for (int i = k + 1; i < n; i++) {
      double r = G[i][k] / G[k][k];
      for (int j = k; j <= n; j++) G[i][j] -= r * G[k][j];
    }
  }
  double tau[NMS_NQ];
  for (int i = n - 1; i >= 0; i--) {
    double v = G[i][n];
    for (int j = i + 1; j < n; j++) v -= G[i][j] * tau[j];
    tau[i] = v / G[i][i];
  }
  memcpy(qdd, a0, sizeof a0);
  for (int j = 0; j < n; j++)
    for (int i = 0; i < NMS_NQ; i++) qdd[i] += tau[j] * col[j][i];
  for (int j = 0; j < n; j++) qdd[locked[j]] = 0.0; /* exactly, not to rounding */
}
