/* derivative: the right-hand side of the model's first-order equations (2.5):
 * x = [q (25, qpos order), qdot (25), neural states].  One evaluation runs the whole
 * pipeline: kinematics -> muscle paths -> controller (stimuli) -> muscle forces ->
 * passive moments -> ground forces -> external pushes -> accelerations. */
#ifndef NMS_DERIVATIVE_H
#define NMS_DERIVATIVE_H

#include "model.h"

typedef struct {
  const nms_model *m;
  nms_data *d;
  const nms_options *opt;
} nms_system;

int nms_state_size(const nms_model *m);
void nms_derivative(void *system, double t, const double *x, double *dx);

#endif
