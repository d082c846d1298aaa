/* derivative: the right-hand side of the model's first-order equations (2.5):
 * x = [q (25, qpos order), qdot (25), neural states].  One evaluation runs the whole
 * pipeline: kinematics -> muscle paths -> controller (stimuli) -> muscle forces ->
 * passive moments -> ground forces -> external pushes -> accelerations. */
#ifndef NMS_DERIVATIVE_H
#define NMS_DERIVATIVE_H

#include "controller.h"
#include "model.h"

typedef struct {
  const nms_model *m;
  nms_data *d;
  const nms_options *opt;
  const nms_controller *ctrl; /* NULL: no neural system, the muscles are silent */
  int step_start;             /* set by the run loop before a step's first evaluation */
} nms_system;

/* 50 body states, plus 64 neural states with a controller (2.5: 114 equations) */
int nms_state_size(const nms_controller *ctrl);
void nms_derivative(void *system, double t, const double *x, double *dx);

#endif
