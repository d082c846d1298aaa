/* The real-coded GA (search/ga): accuracy on a sphere and a shifted sphere within stated
 * budgets, bounds, elitism, determinism and checkpoints that round-trip bit for bit. */
#include <stdlib.h>
#include <string.h>

#include "search/ga.h"
#include "testutil.h"

static double cen[10];
static double sphere_c(const double *x, int n) {
  double s = 0;
  for (int i = 0; i < n; i++) s += (x[i] - cen[i]) * (x[i] - cen[i]);
  return s;
}

static double X[NMS_GA_MAXPOP * NMS_GA_MAXN], F[NMS_GA_MAXPOP];

static void generation(nms_ga *ga) {
  assert_int_equal(nms_ga_ask(ga, X), 0);
  for (int k = 0; k < ga->pop; k++) {
    for (int i = 0; i < ga->n; i++) assert_true(X[k * ga->n + i] >= 0 && X[k * ga->n + i] <= 1);
    F[k] = sphere_c(X + k * ga->n, ga->n);
  }
  assert_int_equal(nms_ga_tell(ga, F), 0);
}

/* n = 10 in [0, 1]^10, population 40 (default), 500 generations (20 000 evaluations), sigma0
 * 0.3: best f < 1e-6 for seeds 1..3, on the centred sphere (optimum 0.5, start 0.1 + 0.08 i)
 * and on a shifted one (optimum 0.05 + 0.1 i, start 0.5); measured 1.4e-9 .. 4.9e-8 */
static void run_sphere(int shifted) {
  nms_ga *ga = nms_ga_new();
  for (int s = 1; s <= 3; s++) {
    double x0[10];
    for (int i = 0; i < 10; i++) {
      cen[i] = shifted ? 0.05 + 0.1 * i : 0.5;
      x0[i] = shifted ? 0.5 : 0.1 + 0.08 * i;
    }
    assert_int_equal(nms_ga_init(ga, 10, NULL, x0, 0.3, (uint64_t)s), 0);
    assert_int_equal(ga->pop, 40);
    for (int g = 0; g < 500; g++) generation(ga);
    if (!(ga->best_f < 1e-6)) fail_msg("%s sphere seed %d: f = %g", shifted ? "shifted" : "centred", s, ga->best_f);
    for (int i = 0; i < 10; i++) assert_close(ga->best_x[i], cen[i], 1e-3);
  }
  free(ga);
}

static void test_sphere(void **st) { run_sphere(0); }
static void test_shifted_sphere(void **st) { run_sphere(1); }

/* generation 0 holds x0; the elite of a generation passes unchanged into the next */
static void test_elitism(void **st) {
  nms_ga *ga = nms_ga_new();
  double x0[6] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  for (int i = 0; i < 6; i++) cen[i] = 0.9;
  nms_ga_setting s;
  nms_ga_setting_default(&s);
  s.pop = 60;
  assert_int_equal(nms_ga_init(ga, 6, &s, x0, 0.2, 5), 0);
  assert_int_equal(ga->elite, 3);
  nms_ga_ask(ga, X);
  assert_memory_equal(X, x0, sizeof x0);
  for (int g = 0; g < 10; g++) {
    nms_ga_ask(ga, X);
    double prev[NMS_GA_MAXPOP * 6], fprev[NMS_GA_MAXPOP];
    for (int k = 0; k < ga->pop; k++) F[k] = sphere_c(X + k * 6, 6);
    memcpy(prev, X, sizeof(double) * ga->pop * 6);
    memcpy(fprev, F, sizeof(double) * ga->pop);
    nms_ga_tell(ga, F);
    int idx[NMS_GA_MAXPOP];
    nms_rank_ascending(fprev, ga->pop, idx);
    nms_ga_ask(ga, X);
    for (int e = 0; e < ga->elite; e++) assert_memory_equal(X + e * 6, prev + idx[e] * 6, 6 * sizeof(double));
    /* the best never gets worse */
    assert_true(ga->best_f <= fprev[idx[0]]);
  }
  /* bad settings */
  s.pop = 2;
  assert_int_equal(nms_ga_init(ga, 6, &s, x0, 0.2, 5), -1);
  s.pop = 10;
  x0[0] = 1.5;
  assert_int_equal(nms_ga_init(ga, 6, &s, x0, 0.2, 5), -1);
  free(ga);
}

static void save_bytes(const nms_ga *ga, nms_wbuf *b) {
  memset(b, 0, sizeof *b);
  nms_ga_save(ga, b);
  assert_false(b->err);
}

/* save, load, save: same bytes; the copy continues exactly like the original (also when
 * saved between ask and tell); same seed same run, another seed another run */
static void test_checkpoint(void **st) {
  nms_ga *a = nms_ga_new(), *b = nms_ga_new();
  double x0[10];
  for (int i = 0; i < 10; i++) x0[i] = 0.5, cen[i] = 0.3;
  nms_ga_init(a, 10, NULL, x0, 0.3, 11);
  for (int g = 0; g < 20; g++) generation(a);
  for (int mid = 0; mid < 2; mid++) {
    if (mid) nms_ga_ask(a, X);
    nms_wbuf b1, b2;
    save_bytes(a, &b1);
    nms_rbuf r = {b1.p, b1.len, 0, 0, 0};
    char why[200];
    assert_int_equal(nms_ga_load(b, &r, why, sizeof why), 0);
    save_bytes(b, &b2);
    assert_int_equal(b1.len, b2.len);
    assert_memory_equal(b1.p, b2.p, b1.len);
    static double XB[NMS_GA_MAXPOP * NMS_GA_MAXN];
    for (int g = 0; g < 15; g++) {
      nms_ga_ask(a, X);
      nms_ga_ask(b, XB);
      assert_memory_equal(X, XB, sizeof(double) * a->pop * a->n);
      for (int k = 0; k < a->pop; k++) F[k] = sphere_c(X + k * 10, 10);
      nms_ga_tell(a, F);
      nms_ga_tell(b, F);
    }
    nms_wbuf_free(&b1);
    nms_wbuf_free(&b2);
    save_bytes(a, &b1);
    save_bytes(b, &b2);
    assert_memory_equal(b1.p, b2.p, b1.len);
    nms_rbuf t = {b1.p, b1.len - 3, 0, 0, 0};
    assert_int_equal(nms_ga_load(b, &t, why, sizeof why), -1);
    assert_non_null(strstr(why, "truncated"));
    nms_wbuf_free(&b1);
    nms_wbuf_free(&b2);
  }
  nms_ga_init(a, 10, NULL, x0, 0.3, 11);
  nms_ga_init(b, 10, NULL, x0, 0.3, 12);
  double XA[NMS_GA_MAXPOP * 10];
  nms_ga_ask(a, XA);
  nms_ga_ask(b, X);
  assert_memory_equal(XA, X, sizeof(double) * 10);                /* both start at x0 */
  assert_true(memcmp(XA + 10, X + 10, sizeof(double) * 10) != 0); /* mutants differ */
  free(a);
  free(b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sphere),
      cmocka_unit_test(test_shifted_sphere),
      cmocka_unit_test(test_elitism),
      cmocka_unit_test(test_checkpoint),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
