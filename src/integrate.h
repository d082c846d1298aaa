/* integrate: one step of the improved Euler (Heun) method of the paper (2.8), or RK4,
 * over the whole state vector. */
#ifndef NMS_INTEGRATE_H
#define NMS_INTEGRATE_H

#include "nmsgait.h"

typedef void (*nms_rhs)(void *ctx, double t, const double *x, double *dx);

/* Work space for a state of size n: 5 n doubles. */
#define NMS_INTEGRATE_WORK(n) (5 * (n))

/* Advances x from t to t + h.  k1 = f(t, x) has already been evaluated by the caller (the
 * simulation records outputs and commits contact events from that evaluation). */
void integrate_step(nms_integrator method, nms_rhs f, void *ctx, double t, double h, int n,
                    double *x, const double *k1, double *work);

#endif
