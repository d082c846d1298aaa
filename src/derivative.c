/* derivative: one evaluation of the whole model. */
#include "derivative.h"

#include <math.h>
#include <string.h>

#include "assist.h"
#include "body.h"
#include "contact.h"
#include "muscle.h"
#include "passive.h"

int nms_state_size(const nms_controller *ctrl) { return 2 * NMS_NQ + (ctrl ? NMS_NNEURAL : 0); }

void nms_derivative(void *system, double t, const double *x, double *dx) {
  nms_system *s = system;
  const nms_model *m = s->m;
  nms_data *d = s->d;
  const double *q = x, *qd = x + NMS_NQ;
  d->n_eval++;

  double *n = d->gen_force;
  memset(n, 0, sizeof(double) * NMS_NQ);
  body_set_state(m, d, q, qd);
  muscle_geometry(m, d, qd);
  contact_forces(m, d, s->opt->friction_mu, n); /* A4; the foot gates of A8 come from it */
  if (s->ctrl) {
    /* neural states u_1..u_32, z_1..z_32 follow q and qd; the 1-based views start one
     * element before them */
    const double *u = x + 2 * NMS_NQ - 1, *z = u + NMS_NOSC;
    double *du = dx + 2 * NMS_NQ - 1, *dz = du + NMS_NOSC;
    nms_controller_eval(m, s->ctrl, d, q, qd, u, z, du, dz, s->opt->locked,
                        !s->opt->so_per_step || s->step_start);
    s->step_start = 0;
  } else {
    memset(d->stim, 0, sizeof d->stim);
  }
  muscle_forces(m, d);
  passive_moments(m, q, qd, d->moment_passive);
  for (int i = 0; i < NMS_NQ; i++) n[i] += d->moment_muscle[i] + d->moment_passive[i]; /* A3 */
  if (s->opt->slope_deg != 0.0) {
    /* gravity tilted by the slope: g' = g (-sin a, 0, -cos a); add m_b (g' - g) at each COM */
    double a = s->opt->slope_deg * M_PI / 180.0;
    for (int b = 1; b < m->mj->nbody; b++) {
      double mb = m->mj->body_mass[b] * NMS_GRAVITY;
      double f[3] = {-mb * sin(a), 0.0, mb * (1.0 - cos(a))};
      body_point_force(m, d, b, f, body_xipos(d, b), n);
    }
  }
  for (int p = 0; p < s->opt->npush; p++) {
    const nms_push *pu = &s->opt->push[p];
    if (t >= pu->t_s && t < pu->t_s + pu->dur_s)
      body_point_force(m, d, pu->body, pu->f_N, body_xipos(d, pu->body), n);
  }
  /* a search aid; 0 in the paper's model */
  assist_forces(m, d, s->opt->assist, s->opt->assist_cut, s->opt->assist_pitch_moment_Nm,
                s->opt->assist_pitch_damping, q, qd, n);
  memcpy(dx, qd, sizeof(double) * NMS_NQ);
  if (s->opt->locked) {
    int lk[NMS_NQ], nl = 0;
    for (int i = 1; i <= NMS_NQ; i++)
      if (s->opt->locked >> i & 1) lk[nl++] = m->coord[i - 1].qpos;
    body_accelerations_locked(m, d, n, lk, nl, dx + NMS_NQ);
    for (int k = 0; k < nl; k++) dx[lk[k]] = 0.0;
  } else {
    body_accelerations(m, d, n, dx + NMS_NQ);
  }
}
