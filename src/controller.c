/* controller: A6-A10 wired together. */
#include "controller.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "feedback.h"
#include "peripheral.h"
#include "senses.h"

int nms_controller_make(const nms_params *p, nms_controller *c, nms_error *err) {
  memset(c, 0, sizeof *c);
  c->par = *p;
  if (cpg_expand(&c->cpg, p->p.tau, p->p.tau2, p->p.lambda, p->p.beta, p->p.u0,
                 (const double(*)[NMS_NOSC + 1])p->delta)) {
    nms_error_set(err, NMS_ERR_INPUT, "parameters: a time constant is not a positive number");
    return -1;
  }
  return 0;
}

nms_controller *nms_controller_load(const char *par_path, nms_error *err) {
  nms_params p;
  if (nms_params_read(par_path, &p, err)) return NULL;
  nms_controller *c = malloc(sizeof *c);
  if (!c) {
    nms_error_set(err, NMS_ERR_INTERNAL, "out of memory");
    return NULL;
  }
  if (nms_controller_make(&p, c, err)) {
    free(c);
    return NULL;
  }
  snprintf(c->path, sizeof c->path, "%s", par_path);
  return c;
}

void nms_controller_free(nms_controller *c) { free(c); }

void nms_controller_initial(const nms_controller *c, double *u, double *z) {
  for (int n = 1; n <= NMS_NOSC; n++) {
    u[n] = (c->par.init_u_set >> n & 1) ? c->par.init_u[n] : (n % 2 ? 0.1 : 0.0);
    z[n] = (c->par.init_z_set >> n & 1) ? c->par.init_z[n] : 0.0;
  }
}

int nms_group_matrix(const nms_model *m, const nms_data *d, int g, unsigned long held,
                     double *A, double *c) {
  const nms_group *G = &m->group[g];
  /* rows: the group's DOF, less those held by a constraint (the sagittal stage), whose
   * moments the constraint supplies */
  int row[NMS_MAX_GROUP_DOF], nrow = 0;
  for (int i = 0; i < G->ndof; i++) {
    int paper = m->coord[m->coord_of_qpos[G->qpos[i]]].paper_index;
    row[i] = (held >> paper & 1) ? -1 : nrow;
    if (row[i] < 0) continue;
    if (c) c[nrow] = d->c_joint[paper];
    for (int k = 0; k < G->nmuscle; k++) A[nrow * G->nmuscle + k] = 0.0;
    nrow++;
  }
  for (int k = 0; k < G->nmuscle; k++) {
    int mi = G->muscle[k];
    const nms_muscle *mu = &m->muscle[mi];
    for (int cc = 0; cc < mu->ncross; cc++) {
      int r = row[G->dof_of_qpos[mu->cross_qpos[cc]]];
      if (r >= 0) A[r * G->nmuscle + k] = d->arm_m[mi][cc] * d->gain_N[mi];
    }
  }
  return nrow;
}

void nms_controller_eval(const nms_model *m, const nms_controller *c, nms_data *d,
                         const double *q, const double *qd, const double *u, const double *z,
                         double *du, double *dz, unsigned long held, int solve) {
  nms_senses s;
  double feed[NMS_NOSC + 1], fe_r, fe_l;
  senses_compute(m, d, q, qd, &s);
  feedback_compute(c->par.p.alpha, &s, feed, &fe_r, &fe_l); /* A8 */
  cpg_derivative(&c->cpg, u, z, feed, du, dz);               /* A6 */
  cpg_output(&c->cpg, u, fe_r, fe_l, d->c_joint);           /* A7 */
  if (!solve) return;
  /* A10, one group at a time: A_im = r_im dF_m/ds_m, c_i from the oscillators */
  for (int g = 0; g < NMS_NGROUP; g++) {
    const nms_group *G = &m->group[g];
    double A[NMS_MAX_GROUP_DOF * NMS_MAX_GROUP_MUSCLE], cg[NMS_MAX_GROUP_DOF];
    double sg[NMS_MAX_GROUP_MUSCLE];
    int nrow = nms_group_matrix(m, d, g, held, A, cg);
    peripheral_result pr;
    /* s_m is the normalized stimulus of A5: at most 1 */
    int rc = peripheral_solve_hint(nrow, G->nmuscle, A, cg, NMS_STIM_MAX, sg, d->lambda[g],
                                   d->infeasible_now[g], &pr);
    int infeasible = peripheral_out_of_reach(rc, &pr, nrow, cg);
    d->infeasible_now[g] = infeasible != 0;
    if (infeasible) d->infeasible[g]++;
    for (int k = 0; k < G->nmuscle; k++) d->stim[G->muscle[k]] = sg[k];
  }
}
