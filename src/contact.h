/* contact: spring-damper feet, four points each (A4). */
#ifndef NMS_CONTACT_H
#define NMS_CONTACT_H

#include "model.h"

/* Ground forces at the contact points from the last body_set_state; adds their
 * generalized forces to qfrc.  mu > 0 limits the horizontal force to mu Fz (Coulomb, not in
 * the paper). */
void contact_forces(const nms_model *m, nms_data *d, double mu, double *qfrc);

/* Once per accepted step, after contact_forces at the step's start: a point that has just
 * touched down keeps its touchdown position as the spring's rest point; a point that has
 * left the ground forgets it; a slipping point drags its rest point along. */
void contact_commit(const nms_model *m, nms_data *d, double mu);

/* Forget all rest points (start of a run). */
void contact_reset(nms_data *d);

#endif
