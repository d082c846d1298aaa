/* integrate: Heun (improved Euler, paper 2.8) and classical RK4. */
#include "integrate.h"

void integrate_step(nms_integrator method, nms_rhs f, void *ctx, double t, double h, int n,
                    double *x, const double *k1, double *work) {
  double *xt = work, *k2 = work + n, *k3 = work + 2 * n, *k4 = work + 3 * n;
  if (method == NMS_HEUN) {
    for (int i = 0; i < n; i++) xt[i] = x[i] + h * k1[i];
    f(ctx, t + h, xt, k2);
    for (int i = 0; i < n; i++) x[i] += 0.5 * h * (k1[i] + k2[i]);
    return;
  }
  for (int i = 0; i < n; i++) xt[i] = x[i] + 0.5 * h * k1[i];
  f(ctx, t + 0.5 * h, xt, k2);
  for (int i = 0; i < n; i++) xt[i] = x[i] + 0.5 * h * k2[i];
  f(ctx, t + 0.5 * h, xt, k3);
  for (int i = 0; i < n; i++) xt[i] = x[i] + h * k3[i];
  f(ctx, t + h, xt, k4);
  for (int i = 0; i < n; i++) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}
