/* Shared helpers for the cmocka tests. */
#ifndef NMS_TESTUTIL_H
#define NMS_TESTUTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

/* |a - b| <= tol, with both values in the message when it fails */
#define assert_close(a, b, tol)                                                            \
  do {                                                                                     \
    double a_ = (a), b_ = (b), t_ = (tol);                                                 \
    if (!(fabs(a_ - b_) <= t_))                                                            \
      fail_msg("%s = %.12g, expected %s = %.12g (tol %.3g, diff %.3g)", #a, a_, #b, b_, t_, \
               fabs(a_ - b_));                                                             \
  } while (0)

/* The model used by the tests; make test runs from the repository root. */
#define TEST_MODEL "models/hase2002.xml"

/* Deterministic pseudo-random numbers in [lo, hi) (xorshift64*). */
static inline double test_rand(uint64_t *s, double lo, double hi) {
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  uint64_t r = *s * 2685821657736338717ULL;
  return lo + (hi - lo) * ((r >> 11) * (1.0 / 9007199254740992.0));
}

#endif
