/* muscle: path geometry (2.3) and Hatze's force-length-velocity model (A5). */
#ifndef NMS_MUSCLE_H
#define NMS_MUSCLE_H

#include "model.h"

/* A5: Hatze force-length, f_L(1) = 1. l = L / L_bar. */
double muscle_fl(double l);
/* A5: force-velocity, v = dL/dt / V_MAX (negative while shortening), clipped at 0. */
double muscle_fv(double l, double v);

/* Length and moment arms r = -dL/dq (one per crossed DOF) of muscle i from the site
 * positions of the last body_set_state.  Straight segments between the path points. */
void muscle_path(const nms_model *m, const nms_data *d, int i, double *length,
                 double *arm);

/* All muscles: lengths, moment arms, lengthening rates, f_L, and the force gains
 * dF/ds = A eta f_L f_v at the current state (qd in qpos order). */
void muscle_geometry(const nms_model *m, nms_data *d, const double *qd);

/* Forces F_m = gain_m s_m and the generalized muscle moments n_M = sum r F (A3, A5). */
void muscle_forces(const nms_model *m, nms_data *d);

#endif
