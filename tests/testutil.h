/* Shared helpers for the cmocka tests. */
#ifndef NMS_TESTUTIL_H
#define NMS_TESTUTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>

/* |a - b| <= tol, with both values in the message when it fails */
#define assert_close(a, b, tol)                                                            \
  do {                                                                                     \
    double a_ = (a), b_ = (b), t_ = (tol);                                                 \
    if (!(fabs(a_ - b_) <= t_))                                                            \
      fail_msg("%s = %.12g, expected %s = %.12g (tol %.3g, diff %.3g)", #a, a_, #b, b_, t_, \
               fabs(a_ - b_));                                                             \
  } while (0)

/* the whole of a file, 0-terminated, or NULL if it cannot be opened; len: its size, or NULL */
static inline char *slurp_len(const char *path, size_t *len) {
  if (len) *len = 0;
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)n + 1);
  size_t got = fread(s, 1, (size_t)n, f);
  s[got] = '\0';
  fclose(f);
  if (len) *len = got;
  return s;
}
static inline char *slurp_or_null(const char *path) { return slurp_len(path, NULL); }
/* the same, and a test fails if it cannot be read */
static inline char *slurp(const char *path, size_t *len) {
  char *s = slurp_len(path, len);
  if (!s) fail_msg("cannot open %s", path);
  return s;
}

/* The model used by the tests; make test runs from the repository root. */
#define TEST_MODEL "models/hase2002.xml"

/* A group fixture that loads TEST_MODEL into a file-scope M once for all tests of a program:
 * NMS_TEST_MODEL_FIXTURE; ... cmocka_run_group_tests_name(name, tests, setup, teardown). */
#define NMS_TEST_MODEL_FIXTURE                                                              \
  static nms_model *M;                                                                      \
  static int setup(void **st) {                                                             \
    (void)st;                                                                               \
    nms_error err;                                                                          \
    M = nms_model_load(TEST_MODEL, &err);                                                   \
    if (!M) fprintf(stderr, "%s\n", err.msg);                                              \
    return M ? 0 : -1;                                                                      \
  }                                                                                         \
  static int teardown(void **st) {                                                          \
    (void)st;                                                                               \
    nms_model_free(M);                                                                      \
    return 0;                                                                               \
  }

/* Deterministic pseudo-random numbers in [lo, hi) (xorshift64*). */
static inline double test_rand(uint64_t *s, double lo, double hi) {
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  uint64_t r = *s * 2685821657736338717ULL;
  return lo + (hi - lo) * ((r >> 11) * (1.0 / 9007199254740992.0));
}

#endif
