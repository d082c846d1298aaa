/* search/cmaes: CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial", 2016), with the
 * small pieces the search algorithms share: a seeded random number generator, the mirror
 * that maps a point into [0, 1], and the byte buffers of the checkpoints (docs/search.md).
 *
 * The strategy MINIMIZES f.  It is used through ask/tell:
 *   nms_cmaes *es = nms_cmaes_new();  nms_cmaes_init(es, n, lambda, x0, sigma0, bounded, seed)
 *   loop: nms_cmaes_ask(es, X)   X: lambda rows of n (row k = candidate k)
 *         evaluate f[k] = f(X + k n)
 *         nms_cmaes_tell(es, f)
 * The state is one fixed-size struct without pointers, allocated once (1.3 MB); every
 * decision depends only on the seed and the f values told, so a run is reproducible bit for
 * bit, and nms_cmaes_save / nms_cmaes_load round-trip the state exactly (doubles as their
 * IEEE-754 bit patterns, little-endian).
 *
 * Bounds (bounded = 1): the candidates lie in [0, 1]^n.  The distribution lives in an
 * unbounded space (the genotype); a candidate is the mirror image nms_mirror01(x) of the
 * sample x, coordinate by coordinate (reflection at 0 and 1, period 2).  The update uses the
 * genotype samples, so the strategy is unbiased; it sees the landscape f(mirror(x)), which is
 * continuous, and an optimum on a bound is a (cone-shaped) optimum of it.  bounded = 0: the
 * candidates are the samples.
 */
#ifndef NMS_SEARCH_CMAES_H
#define NMS_SEARCH_CMAES_H

#include <stddef.h>
#include <stdint.h>

#define NMS_CMA_MAXN 128       /* dimension (the walking search has at most 125) */
#define NMS_CMA_MAXLAMBDA 512  /* population */

/* Random numbers: xoshiro256** (Blackman & Vigna 2018) seeded through splitmix64; normal
 * deviates by the Box-Muller transform, both values of a pair used (the spare is state). */
typedef struct {
  uint64_t s[4];
  int has_spare;
  double spare;
} nms_rng;

void nms_rng_seed(nms_rng *r, uint64_t seed);
uint64_t nms_rng_next(nms_rng *r);
double nms_rng_uniform(nms_rng *r);  /* [0, 1), 53 bits */
double nms_rng_gauss(nms_rng *r);    /* N(0, 1) */
int nms_rng_below(nms_rng *r, int n); /* uniform integer in 0..n-1 (n >= 1), unbiased */

/* Reflection into [0, 1]: the identity on [0, 1], mirrored at 0 and 1 (period 2).  Not
 * finite -> 0.5. */
double nms_mirror01(double x);

/* Growing byte buffer for writing, and a reader over bytes; the reader records the first
 * failure (truncated data) in err and returns zeros from then on. */
typedef struct {
  unsigned char *p;
  size_t len, cap;
  int err; /* allocation failed */
} nms_wbuf;
typedef struct {
  const unsigned char *p;
  size_t len, pos;
  int err; /* read past the end */
  int layout; /* a reader found a struct of another build's layout (optimize.c's options) */
} nms_rbuf;

void nms_wbuf_free(nms_wbuf *b);
void nms_wbuf_bytes(nms_wbuf *b, const void *src, size_t n);
void nms_wbuf_u32(nms_wbuf *b, uint32_t v);
void nms_wbuf_u64(nms_wbuf *b, uint64_t v);
void nms_wbuf_i64(nms_wbuf *b, int64_t v);
void nms_wbuf_f64(nms_wbuf *b, double v);
void nms_wbuf_f64s(nms_wbuf *b, const double *v, size_t n);
void nms_wbuf_str(nms_wbuf *b, const char *s); /* u32 length + bytes */
void nms_rbuf_bytes(nms_rbuf *b, void *dst, size_t n);
uint32_t nms_rbuf_u32(nms_rbuf *b);
uint64_t nms_rbuf_u64(nms_rbuf *b);
int64_t nms_rbuf_i64(nms_rbuf *b);
double nms_rbuf_f64(nms_rbuf *b);
void nms_rbuf_f64s(nms_rbuf *b, double *v, size_t n);
void nms_rbuf_str(nms_rbuf *b, char *dst, size_t cap); /* err if it does not fit */

/* 64-bit FNV-1a of n bytes (the checksums of the checkpoint). */
uint64_t nms_fnv1a64(const void *p, size_t n);

/* Sorts idx[0..n-1] = 0..n-1 by f ascending; a value that is not a number ranks last; ties
 * keep the lower index first (the order is total, so it never depends on the sort). */
void nms_rank_ascending(const double *f, int n, int *idx);

/* Default population 4 + floor(3 ln n) (tutorial Table 1). */
int nms_cmaes_default_lambda(int n);

typedef struct {
  /* setting */
  int n, lambda, mu, bounded;
  double w[NMS_CMA_MAXLAMBDA]; /* recombination weights w_1..w_mu (sum 1), 0 beyond mu */
  double mueff, cs, ds, cc, c1, cmu, chin, cm;
  /* state */
  double sigma;
  double m[NMS_CMA_MAXN], ps[NMS_CMA_MAXN], pc[NMS_CMA_MAXN];
  double C[NMS_CMA_MAXN][NMS_CMA_MAXN]; /* covariance (kept symmetric) */
  double B[NMS_CMA_MAXN][NMS_CMA_MAXN]; /* eigenvectors of C in the columns */
  double D[NMS_CMA_MAXN];               /* square roots of the eigenvalues */
  int64_t gen, counteval, eigeneval, eigen_updates;
  nms_rng rng;
  int asked;                                     /* 1 between ask and tell */
  double arz[NMS_CMA_MAXLAMBDA][NMS_CMA_MAXN];   /* z_k ~ N(0, I) of the last ask */
  double ary[NMS_CMA_MAXLAMBDA][NMS_CMA_MAXN];   /* y_k = B D z_k */
  double best_f;                                 /* best f told so far (+inf none) */
  double best_x[NMS_CMA_MAXN];                   /* its candidate */
  int64_t best_gen;
} nms_cmaes;

nms_cmaes *nms_cmaes_new(void); /* zeroed, or NULL; free() it */

/* n 1..NMS_CMA_MAXN; lambda 0 = default, else 2..NMS_CMA_MAXLAMBDA; x0 the initial mean
 * (genotype; in [0,1] when bounded); sigma0 > 0.  Returns 0, -1 on bad arguments. */
int nms_cmaes_init(nms_cmaes *es, int n, int lambda, const double *x0, double sigma0,
                   int bounded, uint64_t seed);

/* Writes lambda candidates (row-major lambda x n).  Returns 0, -1 if not told since the last
 * ask (asking again without telling returns the same candidates). */
int nms_cmaes_ask(nms_cmaes *es, double *X);

/* Updates with the values of the last candidates (lower is better; NaN = worst).  Returns 0,
 * -1 if nothing was asked. */
int nms_cmaes_tell(nms_cmaes *es, const double *f);

/* The candidate of the current mean (mirrored when bounded). */
void nms_cmaes_mean(const nms_cmaes *es, double *x);

/* Largest / smallest axis length sigma * D_i of the distribution. */
double nms_cmaes_axis_ratio(const nms_cmaes *es);

/* Checkpoint of the state: exactly the bytes of one state; load fills es from them.  load
 * returns 0, or -1 with a reason in why. */
void nms_cmaes_save(const nms_cmaes *es, nms_wbuf *b);
int nms_cmaes_load(nms_cmaes *es, nms_rbuf *b, char *why, size_t cap);

/* Eigendecomposition of the symmetric n x n matrix A (row stride NMS_CMA_MAXN) by Householder
 * tridiagonalization and the implicit QL method (EISPACK tred2/tql2), the one CMA-ES uses:
 * V gets the eigenvectors in its columns, d the eigenvalues (unsorted).  Returns 0, -1 when A
 * is not finite or the iteration did not converge. */
int nms_sym_eigen(int n, const double A[][NMS_CMA_MAXN], double V[][NMS_CMA_MAXN], double *d);

/* The same by cyclic Jacobi rotations until the off-diagonal part vanishes to rounding
 * (slower; a cross-check in the tests).  Returns the number of sweeps, -1 if it did not
 * converge in 100 sweeps (the result is then the last iterate). */
int nms_jacobi_eigen(int n, const double A[][NMS_CMA_MAXN], double V[][NMS_CMA_MAXN],
                     double *d);

#endif
