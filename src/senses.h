/* senses: the somatic senses that the sensory feedback of A8 reads, from the body state:
 * joint angles and rates, absolute segment angles and rates, segment origins, the centre of
 * gravity and its velocity, and the foot-contact gates g_r, g_l. */
#ifndef NMS_SENSES_H
#define NMS_SENSES_H

#include "feedback.h"
#include "model.h"

/* Absolute angles of a segment from its rotation matrix R (row-major, body axes in world
 * columns): R = Rz(theta_z) Ry(theta_y) Rx(theta_x) (yaw, pitch, roll about the global
 * axes), so theta_y > 0 turns the segment's top forward (about +Y, Y to the left).
 * Rates from the world angular velocity w. */
void senses_absolute_angles(const double R[9], const double w[3], double theta[3],
                            double thetad[3]);

/* Fills s from the last body_set_state and contact_forces (gates: a foot is on the ground
 * while one of its points is below it).  The neutral angles come from the model's standing
 * posture. */
void senses_compute(const nms_model *m, nms_data *d, const double *q, const double *qd,
                    nms_senses *s);

/* The senses of the standing posture (neutral angles). */
void senses_standing(const nms_model *m, nms_senses *s);

#endif
