/* CMA-ES (search/cmaes): the random numbers, the eigendecomposition, convergence on the
 * standard test functions within stated budgets, a bounded optimum, and checkpoints that
 * round-trip bit for bit.  Budgets and seeds are fixed; docs/search.md quotes them. */
#include <stdlib.h>
#include <string.h>

#include "search/cmaes.h"
#include "testutil.h"

typedef double (*fn)(const double *x, int n);

static double sphere(const double *x, int n) {
  double s = 0;
  for (int i = 0; i < n; i++) s += x[i] * x[i];
  return s;
}

static double rosenbrock(const double *x, int n) {
  double s = 0;
  for (int i = 0; i < n - 1; i++) {
    double a = x[i + 1] - x[i] * x[i], b = 1 - x[i];
    s += 100 * a * a + b * b;
  }
  return s;
}

static double rastrigin(const double *x, int n) {
  double s = 10.0 * n;
  for (int i = 0; i < n; i++) s += x[i] * x[i] - 10 * cos(2 * M_PI * x[i]);
  return s;
}

/* optimum on the bounds of [0, 1]^10 for 4 coordinates (c < 0 or c > 1) */
static const double bcen[10] = {-0.3, 0.2, 1.5, 0.5, 0.9, -2, 0.1, 1.0001, 0.7, 0.4};
static double bounded_fn(const double *x, int n) {
  double s = 0;
  for (int i = 0; i < n; i++) s += (x[i] - bcen[i]) * (x[i] - bcen[i]);
  return s;
}

/* Runs until best f < target or max_gen generations; returns the generations used or -1. */
static int run(nms_cmaes *es, fn f, double target, int max_gen) {
  static double X[NMS_CMA_MAXLAMBDA * NMS_CMA_MAXN], F[NMS_CMA_MAXLAMBDA];
  for (int g = 0; g < max_gen; g++) {
    assert_int_equal(nms_cmaes_ask(es, X), 0);
    for (int k = 0; k < es->lambda; k++) F[k] = f(X + k * es->n, es->n);
    assert_int_equal(nms_cmaes_tell(es, F), 0);
    if (es->best_f < target) return g + 1;
  }
  return -1;
}

static void test_rng(void **st) {
  nms_rng a, b;
  nms_rng_seed(&a, 42);
  nms_rng_seed(&b, 42);
  for (int i = 0; i < 1000; i++) assert_true(nms_rng_next(&a) == nms_rng_next(&b));
  nms_rng_seed(&b, 43);
  assert_true(nms_rng_next(&a) != nms_rng_next(&b));
  /* moments: uniform mean 1/2, var 1/12; normal mean 0, var 1, 4th moment 3 (N = 1e6) */
  nms_rng_seed(&a, 7);
  const int N = 1000000;
  double su = 0, su2 = 0, sg = 0, sg2 = 0, sg4 = 0;
  int below[5] = {0};
  for (int i = 0; i < N; i++) {
    double u = nms_rng_uniform(&a);
    assert_true(u >= 0 && u < 1);
    su += u;
    su2 += u * u;
    double g = nms_rng_gauss(&a);
    sg += g;
    sg2 += g * g;
    sg4 += g * g * g * g;
    below[nms_rng_below(&a, 5)]++;
  }
  assert_close(su / N, 0.5, 2e-3);
  assert_close(su2 / N - 0.25, 1.0 / 12, 1e-3);
  assert_close(sg / N, 0.0, 5e-3);
  assert_close(sg2 / N, 1.0, 5e-3);
  assert_close(sg4 / N, 3.0, 3e-2);
  for (int k = 0; k < 5; k++) assert_close(below[k] / (double)N, 0.2, 3e-3);
}

static void test_mirror(void **st) {
  assert_close(nms_mirror01(0.3), 0.3, 0);
  assert_close(nms_mirror01(-0.25), 0.25, 1e-15);
  assert_close(nms_mirror01(1.25), 0.75, 1e-15);
  assert_close(nms_mirror01(2.25), 0.25, 1e-15);
  assert_close(nms_mirror01(-1.75), 0.25, 1e-15);
  assert_close(nms_mirror01(0.0), 0.0, 0);
  assert_close(nms_mirror01(1.0), 1.0, 0);
  assert_close(nms_mirror01(NAN), 0.5, 0);
  for (double x = -7; x < 7; x += 0.013) {
    double y = nms_mirror01(x);
    assert_true(y >= 0 && y <= 1);
  }
}

typedef int (*eigen_fn)(int n, const double A[][NMS_CMA_MAXN], double V[][NMS_CMA_MAXN],
                        double *d);

/* A V = V diag(d) and V^T V = I to rounding; returns the eigenvalues sorted in d */
static void check_eigen(eigen_fn f, int n, double A[][NMS_CMA_MAXN], double *d) {
  static double V[NMS_CMA_MAXN][NMS_CMA_MAXN];
  double norm = 0;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) norm += A[i][j] * A[i][j];
  norm = sqrt(norm);
  assert_true(f(n, (const double(*)[NMS_CMA_MAXN])A, V, d) >= 0);
  double res = 0, orth = 0, trace = 0, sumd = 0;
  for (int i = 0; i < n; i++) {
    trace += A[i][i];
    sumd += d[i];
    for (int j = 0; j < n; j++) {
      double av = 0, vv = 0;
      for (int k = 0; k < n; k++) {
        av += A[i][k] * V[k][j];
        vv += V[k][i] * V[k][j];
      }
      res = fmax(res, fabs(av - V[i][j] * d[j]));
      orth = fmax(orth, fabs(vv - (i == j)));
    }
  }
  if (!(res <= 1e-13 * norm + 1e-300) || !(orth < 1e-13))
    fail_msg("n %d: residual %g (norm %g), orthogonality %g", n, res, norm, orth);
  assert_close(sumd, trace, 1e-11 * (1 + fabs(trace)));
  for (int i = 1; i < n; i++) /* sort */
    for (int j = i; j > 0 && d[j] < d[j - 1]; j--) {
      double t = d[j];
      d[j] = d[j - 1];
      d[j - 1] = t;
    }
}

/* Householder + QL (used by CMA-ES) and Jacobi, on a random symmetric 125 x 125 matrix, a
 * matrix with a 124-fold eigenvalue (I + u u^T), a diagonal one and 1 x 1: residual and
 * orthogonality to rounding, and the same eigenvalues */
static void test_eigen(void **st) {
  static double A[NMS_CMA_MAXN][NMS_CMA_MAXN];
  double d1[NMS_CMA_MAXN], d2[NMS_CMA_MAXN];
  uint64_t s = 99;
  for (int kind = 0; kind < 4; kind++) {
    int n = kind == 3 ? 1 : 125;
    double u[NMS_CMA_MAXN];
    for (int i = 0; i < n; i++) u[i] = test_rand(&s, -1, 1);
    for (int i = 0; i < n; i++)
      for (int j = 0; j <= i; j++) {
        double a = kind == 0 ? test_rand(&s, -1, 1) + (i == j ? 3.0 * i / n : 0)
                 : kind == 1 ? (i == j) + u[i] * u[j]
                             : (i == j) * (1.0 + i);
        A[i][j] = A[j][i] = a;
      }
    check_eigen(nms_sym_eigen, n, A, d1);
    check_eigen(nms_jacobi_eigen, n, A, d2);
    for (int i = 0; i < n; i++) assert_close(d1[i], d2[i], 1e-12 * (1 + fabs(d1[i])));
    if (kind == 1) {
      double uu = 0;
      for (int i = 0; i < n; i++) uu += u[i] * u[i];
      assert_close(d1[0], 1.0, 1e-13);
      assert_close(d1[n - 2], 1.0, 1e-13);
      assert_close(d1[n - 1], 1.0 + uu, 1e-12 * uu);
    }
  }
  /* not finite: refused */
  A[3][4] = A[4][3] = NAN;
  static double V[NMS_CMA_MAXN][NMS_CMA_MAXN];
  assert_int_equal(nms_sym_eigen(10, (const double(*)[NMS_CMA_MAXN])A, V, d1), -1);
}

static void test_defaults(void **st) {
  assert_int_equal(nms_cmaes_default_lambda(10), 10);
  assert_int_equal(nms_cmaes_default_lambda(125), 18); /* LINEAGE.md: 18 for n = 125 */
  nms_cmaes *es = nms_cmaes_new();
  double x0[10] = {0};
  assert_int_equal(nms_cmaes_init(es, 10, 0, x0, 0.5, 0, 1), 0);
  assert_int_equal(es->lambda, 10);
  assert_int_equal(es->mu, 5);
  double sw = 0;
  for (int i = 0; i < es->mu; i++) sw += es->w[i];
  assert_close(sw, 1.0, 1e-15);
  /* tutorial Table 1 for n = 10, lambda = 10: mueff = 3.1672 */
  assert_close(es->mueff, 3.16722, 1e-4);
  assert_close(es->cs, (es->mueff + 2) / (10 + es->mueff + 5), 1e-15);
  assert_close(es->c1, 2 / (11.3 * 11.3 + es->mueff), 1e-15);
  assert_close(es->chin, sqrt(10) * (1 - 1 / 40.0 + 1 / 2100.0), 1e-15);
  /* bad arguments */
  assert_int_equal(nms_cmaes_init(es, 0, 0, x0, 0.5, 0, 1), -1);
  assert_int_equal(nms_cmaes_init(es, 10, 1, x0, 0.5, 0, 1), -1);
  assert_int_equal(nms_cmaes_init(es, 10, 0, x0, 0.0, 0, 1), -1);
  assert_int_equal(nms_cmaes_tell(es, x0), -1); /* not asked */
  free(es);
}

/* sphere, n = 10, x0 = (1, ..., 1), sigma0 = 0.5, default lambda 10: f < 1e-10 within 250
 * generations (2500 evaluations) for seeds 1..5 (measured 148-182) */
static void test_sphere(void **st) {
  nms_cmaes *es = nms_cmaes_new();
  double x0[10];
  for (int s = 1; s <= 5; s++) {
    for (int i = 0; i < 10; i++) x0[i] = 1.0;
    assert_int_equal(nms_cmaes_init(es, 10, 0, x0, 0.5, 0, (uint64_t)s), 0);
    int g = run(es, sphere, 1e-10, 250);
    if (g < 0) fail_msg("sphere seed %d: f = %g after 250 generations", s, es->best_f);
    for (int i = 0; i < 10; i++) assert_true(fabs(es->best_x[i]) < 1e-5);
  }
  free(es);
}

/* Rosenbrock, n = 10, x0 = 0, sigma0 = 0.5: f < 1e-8 within 1200 generations (12 000
 * evaluations) for seeds 1..3 (measured 566-644); the optimum is all ones */
static void test_rosenbrock(void **st) {
  nms_cmaes *es = nms_cmaes_new();
  double x0[10] = {0};
  for (int s = 1; s <= 3; s++) {
    assert_int_equal(nms_cmaes_init(es, 10, 0, x0, 0.5, 0, (uint64_t)s), 0);
    int g = run(es, rosenbrock, 1e-8, 1200);
    if (g < 0) fail_msg("rosenbrock seed %d: f = %g after 1200 generations", s, es->best_f);
    for (int i = 0; i < 10; i++) assert_close(es->best_x[i], 1.0, 1e-3);
  }
  free(es);
}

/* Rastrigin, n = 5, lambda = 200, x0 uniform in [-5, 5]^5 (nms_rng seeded 1000 + seed),
 * sigma0 = 3: the global optimum (f < 1e-6) within 150 generations (30 000 evaluations) in at
 * least 14 of the seeds 1..20 (the success rate over seeds 1..100 is 89 %) */
static void test_rastrigin(void **st) {
  nms_cmaes *es = nms_cmaes_new();
  int ok = 0;
  char log[512] = "";
  for (int s = 1; s <= 20; s++) {
    nms_rng r;
    nms_rng_seed(&r, 1000 + (uint64_t)s);
    double x0[5];
    for (int i = 0; i < 5; i++) x0[i] = -5 + 10 * nms_rng_uniform(&r);
    assert_int_equal(nms_cmaes_init(es, 5, 200, x0, 3.0, 0, (uint64_t)s), 0);
    int g = run(es, rastrigin, 1e-6, 150);
    ok += g > 0;
    if (g < 0) {
      size_t l = strlen(log);
      snprintf(log + l, sizeof log - l, " %d", s);
    }
  }
  printf("rastrigin n=5 lambda=200: global optimum in %d of seeds 1..20 (local optimum:%s)\n", ok,
         log[0] ? log : " none");
  assert_true(ok >= 14);
  free(es);
}

/* Bounded [0, 1]^10 with the optimum on the bound for 4 coordinates; x0 = 0.5, sigma0 = 0.3,
 * default lambda: f - f* < 1e-12 within 2500 generations for seeds 1..3 (measured 1285-1372);
 * every candidate lies in [0, 1] */
static void test_bounded(void **st) {
  nms_cmaes *es = nms_cmaes_new();
  double fopt = 0, xopt[10];
  for (int i = 0; i < 10; i++) {
    xopt[i] = fmin(1, fmax(0, bcen[i]));
    fopt += (xopt[i] - bcen[i]) * (xopt[i] - bcen[i]);
  }
  static double X[NMS_CMA_MAXLAMBDA * NMS_CMA_MAXN];
  double F[NMS_CMA_MAXLAMBDA];
  for (int s = 1; s <= 3; s++) {
    double x0[10];
    for (int i = 0; i < 10; i++) x0[i] = 0.5;
    assert_int_equal(nms_cmaes_init(es, 10, 0, x0, 0.3, 1, (uint64_t)s), 0);
    int g;
    for (g = 0; g < 2500 && es->best_f - fopt >= 1e-12; g++) {
      nms_cmaes_ask(es, X);
      for (int k = 0; k < es->lambda; k++) {
        for (int i = 0; i < 10; i++) assert_true(X[k * 10 + i] >= 0 && X[k * 10 + i] <= 1);
        F[k] = bounded_fn(X + k * 10, 10);
      }
      nms_cmaes_tell(es, F);
    }
    if (es->best_f - fopt >= 1e-12)
      fail_msg("bounded seed %d: f - f* = %g after 2500 generations", s, es->best_f - fopt);
    for (int i = 0; i < 10; i++) assert_close(es->best_x[i], xopt[i], 1e-6);
    assert_close(es->best_x[0], 0.0, 1e-11); /* on the bound: f - f* ~ 0.6 |x0 - 0| */
    assert_close(es->best_x[5], 0.0, 1e-11);
  }
  free(es);
}

/* the eigendecomposition is lazy: for n = 125, lambda 18, every lambda / (c1 + cmu) / n / 10
 * = 25.3 evaluations, i.e. every second generation */
static void test_lazy_eigen(void **st) {
  nms_cmaes *es = nms_cmaes_new();
  double x0[125];
  for (int i = 0; i < 125; i++) x0[i] = 1;
  assert_int_equal(nms_cmaes_init(es, 125, 0, x0, 0.3, 0, 5), 0);
  assert_close(es->lambda / (es->c1 + es->cmu) / 125 / 10, 25.32, 0.01);
  run(es, sphere, -1, 60);
  assert_int_equal(es->eigen_updates, 30);
  free(es);
}

static void save_bytes(const nms_cmaes *es, nms_wbuf *b) {
  memset(b, 0, sizeof *b);
  nms_cmaes_save(es, b);
  assert_false(b->err);
}

/* Checkpoint round trip: save, load, save gives the same bytes, and the loaded copy continues
 * exactly like the original, also when saved between ask and tell. */
static void test_checkpoint(void **st) {
  nms_cmaes *a = nms_cmaes_new(), *b = nms_cmaes_new();
  double x0[12] = {0};
  assert_int_equal(nms_cmaes_init(a, 12, 0, x0, 0.5, 1, 77), 0);
  run(a, rosenbrock, -1, 30);
  static double XA[NMS_CMA_MAXLAMBDA * NMS_CMA_MAXN], XB[NMS_CMA_MAXLAMBDA * NMS_CMA_MAXN];
  double F[NMS_CMA_MAXLAMBDA];
  for (int mid = 0; mid < 2; mid++) {
    if (mid) nms_cmaes_ask(a, XA); /* save between ask and tell */
    nms_wbuf b1, b2;
    save_bytes(a, &b1);
    nms_rbuf r = {b1.p, b1.len, 0, 0, 0};
    char why[200];
    assert_int_equal(nms_cmaes_load(b, &r, why, sizeof why), 0);
    assert_int_equal(r.pos, b1.len);
    save_bytes(b, &b2);
    assert_int_equal(b1.len, b2.len);
    assert_memory_equal(b1.p, b2.p, b1.len);
    for (int g = 0; g < 25; g++) {
      nms_cmaes_ask(a, XA);
      nms_cmaes_ask(b, XB);
      assert_memory_equal(XA, XB, sizeof(double) * a->lambda * a->n);
      for (int k = 0; k < a->lambda; k++) F[k] = rosenbrock(XA + k * 12, 12);
      nms_cmaes_tell(a, F);
      nms_cmaes_tell(b, F);
    }
    nms_wbuf_free(&b2);
    save_bytes(b, &b2);
    nms_wbuf_free(&b1);
    save_bytes(a, &b1);
    assert_memory_equal(b1.p, b2.p, b1.len);
    /* truncated and damaged states are refused */
    for (size_t cut = 0; cut < b1.len; cut += b1.len / 7 + 1) {
      nms_rbuf t = {b1.p, cut, 0, 0, 0};
      assert_int_equal(nms_cmaes_load(b, &t, why, sizeof why), -1);
    }
    b1.p[0] ^= 1;
    nms_rbuf t = {b1.p, b1.len, 0, 0, 0};
    assert_int_equal(nms_cmaes_load(b, &t, why, sizeof why), -1);
    assert_non_null(strstr(why, "tag"));
    nms_wbuf_free(&b1);
    nms_wbuf_free(&b2);
  }
  free(a);
  free(b);
}

/* Same seed, same run; the candidates do not depend on anything else */
static void test_determinism(void **st) {
  nms_cmaes *a = nms_cmaes_new(), *b = nms_cmaes_new();
  double x0[8] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
  nms_cmaes_init(a, 8, 0, x0, 0.2, 1, 3);
  nms_cmaes_init(b, 8, 0, x0, 0.2, 1, 3);
  run(a, sphere, -1, 40);
  run(b, sphere, -1, 40);
  nms_wbuf b1, b2;
  save_bytes(a, &b1);
  save_bytes(b, &b2);
  assert_memory_equal(b1.p, b2.p, b1.len);
  nms_cmaes_init(b, 8, 0, x0, 0.2, 1, 4);
  run(b, sphere, -1, 40);
  nms_wbuf_free(&b2);
  save_bytes(b, &b2);
  assert_true(b1.len != b2.len || memcmp(b1.p, b2.p, b1.len) != 0);
  nms_wbuf_free(&b1);
  nms_wbuf_free(&b2);
  free(a);
  free(b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rng),        cmocka_unit_test(test_mirror),
      cmocka_unit_test(test_eigen),     cmocka_unit_test(test_defaults),
      cmocka_unit_test(test_sphere),     cmocka_unit_test(test_rosenbrock),
      cmocka_unit_test(test_rastrigin),  cmocka_unit_test(test_bounded),
      cmocka_unit_test(test_lazy_eigen), cmocka_unit_test(test_checkpoint),
      cmocka_unit_test(test_determinism),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
