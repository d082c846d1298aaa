/* A contact-free, muscle-free body with no passive moments, moving under gravity alone,
 * conserves kinetic + potential energy; the drift shrinks with the integrator's order. */
#include <string.h>

#include "body.h"
#include "integrate.h"
#include "model.h"
#include "testutil.h"

static nms_model *M;

typedef struct {
  nms_data *d;
} ctx_t;

static void rhs(void *ctx, double t, const double *x, double *dx) {
  ctx_t *c = ctx;
  double zero[NMS_NQ] = {0};
  body_set_state(M, c->d, x, x + NMS_NQ);
  memcpy(dx, x + NMS_NQ, sizeof(double) * NMS_NQ);
  body_accelerations(M, c->d, zero, dx + NMS_NQ);
}

static double run(nms_integrator method, double h, double T) {
  nms_error err;
  ctx_t c = {nms_data_make(M, &err)};
  double x[2 * NMS_NQ], k1[2 * NMS_NQ], work[NMS_INTEGRATE_WORK(2 * NMS_NQ)];
  uint64_t seed = 2024;
  for (int i = 0; i < NMS_NQ; i++) {
    x[i] = test_rand(&seed, -0.3, 0.3);
    x[NMS_NQ + i] = test_rand(&seed, -2, 2);
  }
  body_set_state(M, c.d, x, x + NMS_NQ);
  double E0 = body_energy(M, c.d), worst = 0;
  long n = (long)(T / h + 0.5);
  for (long s = 0; s < n; s++) {
    rhs(&c, s * h, x, k1);
    integrate_step(method, rhs, &c, s * h, h, 2 * NMS_NQ, x, k1, work);
    body_set_state(M, c.d, x, x + NMS_NQ);
    double E = body_energy(M, c.d);
    if (fabs(E - E0) > worst) worst = fabs(E - E0);
  }
  nms_data_free(c.d);
  return worst / fabs(E0);
}

static void test_conservation(void **st) {
  nms_error err;
  M = nms_model_load(TEST_MODEL, &err);
  assert_non_null(M);
  double heun = run(NMS_HEUN, 0.4e-3, 1.0);
  double heun_half = run(NMS_HEUN, 0.2e-3, 1.0);
  double rk4 = run(NMS_RK4, 0.4e-3, 1.0);
  printf("  relative energy drift over 1 s: Heun 0.4 ms %.3g, Heun 0.2 ms %.3g, RK4 0.4 ms %.3g\n", heun,
         heun_half, rk4);
  assert_true(heun < 5e-6);
  assert_true(rk4 < 1e-10);
  /* second order: halving the step divides the error by about 4 */
  assert_true(heun / heun_half > 3.0 && heun / heun_half < 5.0);
  nms_model_free(M);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_conservation)};
  return cmocka_run_group_tests_name("energy_conservation", tests, NULL, NULL);
}
