/* controller: the paper's neuronal system (2.4, A6-A10) as one stage of the derivative:
 * senses -> sensory feedback (A8) -> rhythm generator (A6) -> combined stimuli c_i (A7) ->
 * peripheral static optimization per muscle group (A10) -> muscle stimuli s_m. */
#ifndef NMS_CONTROLLER_H
#define NMS_CONTROLLER_H

#include "cpg.h"
#include "io/params.h"
#include "model.h"

/* Immutable during a simulation; shared read-only by the threads of a search. */
struct nms_controller {
  nms_params par;
  nms_cpg cpg;
  char path[1024]; /* the parameter file */
};

/* Neural states: u_1..u_32, z_1..z_32 after q and qd in the state vector. */
#define NMS_NNEURAL (2 * NMS_NOSC)

int nms_controller_make(const nms_params *p, nms_controller *c, nms_error *err);

/* Initial neural state (u, z: 1-based, NMS_NOSC + 1 each) from the parameter file, or the
 * default: u_odd = 0.1, u_even = 0, z = 0 (a small asymmetry that starts every pair). */
void nms_controller_initial(const nms_controller *c, double *u, double *z);

/* A10's problem of group g at the data's posture: A (row-major, rows x the group's muscles)
 * with A_im = r_im dF_m/ds_m (N m per unit stimulus) and, if c is not NULL, the commands c_i
 * of d->c_joint, for the group's DOF in order less those held (bit = paper index); returns
 * the number of rows.  The controller's and `nmsgait reach`'s one assembly. */
int nms_group_matrix(const nms_model *m, const nms_data *d, int g, unsigned long held,
                     double *A, double *c);

/* The neural part of one derivative evaluation, after body_set_state, muscle_geometry and
 * contact_forces: sets d->stim, d->c_joint and the neural derivatives du, dz (1-based).
 * held: DOF held by a constraint (nms_options.locked), left out of the static optimization.
 * solve 0: keep the stimuli of the last solve (nms_options.so_per_step). */
void nms_controller_eval(const nms_model *m, const nms_controller *c, nms_data *d,
                         const double *q, const double *qd, const double *u, const double *z,
                         double *du, double *dz, unsigned long held, int solve);

#endif
