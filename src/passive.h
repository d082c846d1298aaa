/* passive: visco-elastic joint moments of soft tissue (A2, A3). */
#ifndef NMS_PASSIVE_H
#define NMS_PASSIVE_H

#include "model.h"

/* A2 in the canonical form of passive_joints.csv:
 * n = A1 exp(-B1 (q - C1)) - A2 exp(-B2 (C2 - q)) - D qd,  k = {A1 B1 C1 A2 B2 C2 D}.
 * The paper's kappa_1..7 are (-A1, B1, C1, -A2, B2, C2, -D). */
double passive_moment(const double k[7], double q, double qd);

/* Passive moments on every DOF (qpos order); zero on the six pelvis DOFs. */
void passive_moments(const nms_model *m, const double *q, const double *qd, double *n);

#endif
