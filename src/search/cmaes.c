/* search/cmaes: CMA-ES after Hansen's tutorial (2016), docs/search.md. */
#include "search/cmaes.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Random numbers ------------------------------------------------------------------------- */

static uint64_t splitmix64(uint64_t *x) {
  uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

void nms_rng_seed(nms_rng *r, uint64_t seed) {
  uint64_t x = seed;
  for (int i = 0; i < 4; i++) r->s[i] = splitmix64(&x);
  r->has_spare = 0;
  r->spare = 0.0;
}

static inline uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

uint64_t nms_rng_next(nms_rng *r) {
  uint64_t *s = r->s;
  uint64_t result = rotl(s[1] * 5, 7) * 9;
  uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

double nms_rng_uniform(nms_rng *r) { return (nms_rng_next(r) >> 11) * 0x1.0p-53; }

double nms_rng_gauss(nms_rng *r) {
  if (r->has_spare) {
    r->has_spare = 0;
    return r->spare;
  }
  double u1;
  do u1 = nms_rng_uniform(r);
  while (u1 <= 0.0);
  double u2 = nms_rng_uniform(r);
  double rad = sqrt(-2.0 * log(u1)), ang = 2.0 * M_PI * u2;
  r->spare = rad * sin(ang);
  r->has_spare = 1;
  return rad * cos(ang);
}

int nms_rng_below(nms_rng *r, int n) {
  if (n <= 1) return 0;
  uint64_t un = (uint64_t)n, lim = UINT64_MAX - UINT64_MAX % un, v;
  do v = nms_rng_next(r);
  while (v >= lim);
  return (int)(v % un);
}

double nms_mirror01(double x) {
  if (!isfinite(x)) return 0.5;
  if (x >= 0.0 && x <= 1.0) return x;
  double y = fmod(fabs(x), 2.0); /* exact */
  return y <= 1.0 ? y : 2.0 - y;
}

/* Byte buffers ------------------------------------------------------------------------------ */

void nms_wbuf_free(nms_wbuf *b) {
  free(b->p);
  memset(b, 0, sizeof *b);
}

void nms_wbuf_bytes(nms_wbuf *b, const void *src, size_t n) {
  if (b->err) return;
  if (b->len + n > b->cap) {
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->len + n) cap *= 2;
    unsigned char *p = realloc(b->p, cap);
    if (!p) {
      b->err = 1;
      return;
    }
    b->p = p;
    b->cap = cap;
  }
  if (n) memcpy(b->p + b->len, src, n);
  b->len += n;
}

void nms_wbuf_u64(nms_wbuf *b, uint64_t v) {
  unsigned char c[8];
  for (int i = 0; i < 8; i++) c[i] = (unsigned char)(v >> (8 * i));
  nms_wbuf_bytes(b, c, 8);
}
void nms_wbuf_u32(nms_wbuf *b, uint32_t v) {
  unsigned char c[4];
  for (int i = 0; i < 4; i++) c[i] = (unsigned char)(v >> (8 * i));
  nms_wbuf_bytes(b, c, 4);
}
void nms_wbuf_i64(nms_wbuf *b, int64_t v) { nms_wbuf_u64(b, (uint64_t)v); }
void nms_wbuf_f64(nms_wbuf *b, double v) {
  uint64_t u;
  memcpy(&u, &v, 8);
  nms_wbuf_u64(b, u);
}
void nms_wbuf_f64s(nms_wbuf *b, const double *v, size_t n) {
  for (size_t i = 0; i < n; i++) nms_wbuf_f64(b, v[i]);
}
void nms_wbuf_str(nms_wbuf *b, const char *s) {
  size_t n = strlen(s);
  nms_wbuf_u32(b, (uint32_t)n);
  nms_wbuf_bytes(b, s, n);
}

void nms_rbuf_bytes(nms_rbuf *b, void *dst, size_t n) {
  if (b->err || n > b->len - b->pos) {
    b->err = 1;
    memset(dst, 0, n);
    return;
  }
  memcpy(dst, b->p + b->pos, n);
  b->pos += n;
}
uint64_t nms_rbuf_u64(nms_rbuf *b) {
  unsigned char c[8];
  nms_rbuf_bytes(b, c, 8);
  uint64_t v = 0;
  for (int i = 0; i < 8; i++) v |= (uint64_t)c[i] << (8 * i);
  return v;
}
uint32_t nms_rbuf_u32(nms_rbuf *b) {
  unsigned char c[4];
  nms_rbuf_bytes(b, c, 4);
  uint32_t v = 0;
  for (int i = 0; i < 4; i++) v |= (uint32_t)c[i] << (8 * i);
  return v;
}
int64_t nms_rbuf_i64(nms_rbuf *b) { return (int64_t)nms_rbuf_u64(b); }
double nms_rbuf_f64(nms_rbuf *b) {
  uint64_t u = nms_rbuf_u64(b);
  double v;
  memcpy(&v, &u, 8);
  return v;
}
void nms_rbuf_f64s(nms_rbuf *b, double *v, size_t n) {
  for (size_t i = 0; i < n; i++) v[i] = nms_rbuf_f64(b);
}
void nms_rbuf_str(nms_rbuf *b, char *dst, size_t cap) {
  uint32_t n = nms_rbuf_u32(b);
  if (b->err || n >= cap || n > b->len - b->pos) {
    b->err = 1;
    if (cap) dst[0] = '\0';
    return;
  }
  memcpy(dst, b->p + b->pos, n);
  dst[n] = '\0';
  b->pos += n;
}

uint64_t nms_fnv1a64(const void *p, size_t n) {
  const unsigned char *c = p;
  uint64_t h = 0xcbf29ce484222325ULL;
  for (size_t i = 0; i < n; i++) {
    h ^= c[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

/* Ranking ------------------------------------------------------------------------------------ */

/* a before b: a number before a non-number, smaller first, then lower index */
static int before(const double *f, int a, int b) {
  int na = isnan(f[a]), nb = isnan(f[b]);
  if (na != nb) return nb;
  if (!na && f[a] != f[b]) return f[a] < f[b];
  return a < b;
}

void nms_rank_ascending(const double *f, int n, int *idx) {
  for (int i = 0; i < n; i++) idx[i] = i;
  /* insertion sort: n <= a few hundred, and the order is total */
  for (int i = 1; i < n; i++) {
    int k = idx[i], j = i - 1;
    while (j >= 0 && before(f, k, idx[j])) {
      idx[j + 1] = idx[j];
      j--;
    }
    idx[j + 1] = k;
  }
}

/* Eigendecomposition --------------------------------------------------------------------- */

int nms_jacobi_eigen(int n, const double A[][NMS_CMA_MAXN], double V[][NMS_CMA_MAXN],
                     double *d) {
  double(*a)[NMS_CMA_MAXN] = malloc(sizeof(double[NMS_CMA_MAXN][NMS_CMA_MAXN]));
  if (!a) return -2;
  for (int i = 0; i < n; i++) {
    for (int j = 0; j < n; j++) {
      a[i][j] = 0.5 * (A[i][j] + A[j][i]);
      V[i][j] = i == j;
    }
  }
  int sweep, converged = 0;
  for (sweep = 1; sweep <= 100; sweep++) {
    double off = 0.0, diag = 0.0;
    for (int p = 0; p < n; p++) {
      diag += a[p][p] * a[p][p];
      for (int q = p + 1; q < n; q++) off += a[p][q] * a[p][q];
    }
    if (off == 0.0 || off <= 1e-30 * diag) {
      converged = 1;
      break;
    }
    for (int p = 0; p < n - 1; p++) {
      for (int q = p + 1; q < n; q++) {
        double apq = a[p][q];
        if (apq == 0.0) continue;
        double app = a[p][p], aqq = a[q][q];
        /* negligible against both diagonal entries: set to zero (after the first sweeps) */
        double g = 100.0 * fabs(apq);
        if (sweep > 3 && fabs(app) + g == fabs(app) && fabs(aqq) + g == fabs(aqq)) {
          a[p][q] = a[q][p] = 0.0;
          continue;
        }
        double theta = (aqq - app) / (2.0 * apq), t;
        if (fabs(theta) > 1e150) t = 0.5 / theta;
        else t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
        double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
        /* A' = J^T A J with J the rotation in the (p, q) plane */
        for (int k = 0; k < n; k++) {
          if (k == p || k == q) continue;
          double akp = a[k][p], akq = a[k][q];
          a[k][p] = a[p][k] = c * akp - s * akq;
          a[k][q] = a[q][k] = s * akp + c * akq;
        }
        a[p][p] = app - t * apq;
        a[q][q] = aqq + t * apq;
        a[p][q] = a[q][p] = 0.0;
        for (int k = 0; k < n; k++) {
          double vkp = V[k][p], vkq = V[k][q];
          V[k][p] = c * vkp - s * vkq;
          V[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
  for (int i = 0; i < n; i++) d[i] = a[i][i];
  free(a);
  return converged ? sweep : -1;
}

/* Householder tridiagonalization and the implicit QL method (tred2 / tql2 of EISPACK, in the
 * 0-based form of JAMA's EigenvalueDecomposition). */
int nms_sym_eigen(int n, const double A[][NMS_CMA_MAXN], double V[][NMS_CMA_MAXN], double *d) {
  double e[NMS_CMA_MAXN];
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      double a = 0.5 * (A[i][j] + A[j][i]);
      if (!isfinite(a)) return -1;
      V[i][j] = a;
    }
  /* tred2 */
  for (int j = 0; j < n; j++) d[j] = V[n - 1][j];
  for (int i = n - 1; i > 0; i--) {
    double scale = 0.0, h = 0.0;
    for (int k = 0; k < i; k++) scale += fabs(d[k]);
    if (scale == 0.0) {
      e[i] = d[i - 1];
      for (int j = 0; j < i; j++) {
        d[j] = V[i - 1][j];
        V[i][j] = 0.0;
        V[j][i] = 0.0;
      }
    } else {
      for (int k = 0; k < i; k++) {
        d[k] /= scale;
        h += d[k] * d[k];
      }
      double f = d[i - 1], g = sqrt(h);
      if (f > 0) g = -g;
      e[i] = scale * g;
      h -= f * g;
      d[i - 1] = f - g;
      for (int j = 0; j < i; j++) e[j] = 0.0;
      for (int j = 0; j < i; j++) {
        f = d[j];
        V[j][i] = f;
        g = e[j] + V[j][j] * f;
        for (int k = j + 1; k <= i - 1; k++) {
          g += V[k][j] * d[k];
          e[k] += V[k][j] * f;
        }
        e[j] = g;
      }
      f = 0.0;
      for (int j = 0; j < i; j++) {
        e[j] /= h;
        f += e[j] * d[j];
      }
      double hh = f / (h + h);
      for (int j = 0; j < i; j++) e[j] -= hh * d[j];
      for (int j = 0; j < i; j++) {
        f = d[j];
        g = e[j];
        for (int k = j; k <= i - 1; k++) V[k][j] -= (f * e[k] + g * d[k]);
        d[j] = V[i - 1][j];
        V[i][j] = 0.0;
      }
    }
    d[i] = h;
  }
  for (int i = 0; i < n - 1; i++) {
    V[n - 1][i] = V[i][i];
    V[i][i] = 1.0;
    double h = d[i + 1];
    if (h != 0.0) {
      for (int k = 0; k <= i; k++) d[k] = V[k][i + 1] / h;
      for (int j = 0; j <= i; j++) {
        double g = 0.0;
        for (int k = 0; k <= i; k++) g += V[k][i + 1] * V[k][j];
        for (int k = 0; k <= i; k++) V[k][j] -= g * d[k];
      }
    }
    for (int k = 0; k <= i; k++) V[k][i + 1] = 0.0;
  }
  for (int j = 0; j < n; j++) {
    d[j] = V[n - 1][j];
    V[n - 1][j] = 0.0;
  }
  V[n - 1][n - 1] = 1.0;
  e[0] = 0.0;
  /* tql2 */
  for (int i = 1; i < n; i++) e[i - 1] = e[i];
  e[n - 1] = 0.0;
  double f = 0.0, tst1 = 0.0;
  const double eps = 0x1.0p-52;
  int total_iter = 0;
  for (int l = 0; l < n; l++) {
    tst1 = fmax(tst1, fabs(d[l]) + fabs(e[l]));
    int m = l;
    while (m < n - 1 && !(fabs(e[m]) <= eps * tst1)) m++;
    if (m > l) {
      do {
        if (++total_iter > 60 * n) return -1;
        double g = d[l];
        double p = (d[l + 1] - g) / (2.0 * e[l]);
        double r = hypot(p, 1.0);
        if (p < 0) r = -r;
        d[l] = e[l] / (p + r);
        d[l + 1] = e[l] * (p + r);
        double dl1 = d[l + 1];
        double h = g - d[l];
        for (int i = l + 2; i < n; i++) d[i] -= h;
        f += h;
        p = d[m];
        double c = 1.0, c2 = c, c3 = c, el1 = e[l + 1], s = 0.0, s2 = 0.0;
        for (int i = m - 1; i >= l; i--) {
          c3 = c2;
          c2 = c;
          s2 = s;
          g = c * e[i];
          h = c * p;
          r = hypot(p, e[i]);
          e[i + 1] = s * r;
          s = e[i] / r;
          c = p / r;
          p = c * d[i] - s * g;
          d[i + 1] = h + s * (c * g + s * d[i]);
          for (int k = 0; k < n; k++) {
            h = V[k][i + 1];
            V[k][i + 1] = s * V[k][i] + c * h;
            V[k][i] = c * V[k][i] - s * h;
          }
        }
        p = -s * s2 * c3 * el1 * e[l] / dl1;
        e[l] = s * p;
        d[l] = c * p;
      } while (fabs(e[l]) > eps * tst1);
    }
    d[l] += f;
    e[l] = 0.0;
  }
  return 0;
}

/* CMA-ES ---------------------------------------------------------------------------------- */

int nms_cmaes_default_lambda(int n) { return 4 + (int)floor(3.0 * log((double)n)); }

nms_cmaes *nms_cmaes_new(void) { return calloc(1, sizeof(nms_cmaes)); }

int nms_cmaes_init(nms_cmaes *es, int n, int lambda, const double *x0, double sigma0,
                   int bounded, uint64_t seed) {
  if (n < 1 || n > NMS_CMA_MAXN || !(sigma0 > 0) || !isfinite(sigma0)) return -1;
  if (lambda == 0) lambda = nms_cmaes_default_lambda(n);
  if (lambda < 2 || lambda > NMS_CMA_MAXLAMBDA) return -1;
  for (int i = 0; i < n; i++)
    if (!isfinite(x0[i])) return -1;
  memset(es, 0, sizeof *es);
  es->n = n;
  es->lambda = lambda;
  es->mu = lambda / 2;
  es->bounded = bounded ? 1 : 0;
  /* weights (tutorial eq. 49, positive part): w'_i = ln((lambda + 1)/2) - ln i, i <= mu */
  double sw = 0, sw2 = 0;
  for (int i = 0; i < es->mu; i++) {
    es->w[i] = log((lambda + 1) / 2.0) - log(i + 1.0);
    sw += es->w[i];
  }
  for (int i = 0; i < es->mu; i++) {
    es->w[i] /= sw;
    sw2 += es->w[i] * es->w[i];
  }
  es->mueff = 1.0 / sw2;
  double N = n, me = es->mueff;
  es->cs = (me + 2.0) / (N + me + 5.0);
  es->ds = 1.0 + 2.0 * fmax(0.0, sqrt((me - 1.0) / (N + 1.0)) - 1.0) + es->cs;
  es->cc = (4.0 + me / N) / (N + 4.0 + 2.0 * me / N);
  const double alpha_cov = 2.0;
  es->c1 = alpha_cov / ((N + 1.3) * (N + 1.3) + me);
  es->cmu = fmin(1.0 - es->c1,
                 alpha_cov * (me - 2.0 + 1.0 / me) / ((N + 2.0) * (N + 2.0) + alpha_cov * me / 2.0));
  es->chin = sqrt(N) * (1.0 - 1.0 / (4.0 * N) + 1.0 / (21.0 * N * N));
  es->cm = 1.0;
  es->sigma = sigma0;
  for (int i = 0; i < n; i++) {
    es->m[i] = x0[i];
    es->C[i][i] = 1.0;
    es->B[i][i] = 1.0;
    es->D[i] = 1.0;
  }
  nms_rng_seed(&es->rng, seed);
  es->best_f = INFINITY;
  es->best_gen = -1;
  return 0;
}

static double candidate(const nms_cmaes *es, int k, int i) {
  double x = es->m[i] + es->sigma * es->ary[k][i];
  return es->bounded ? nms_mirror01(x) : x;
}

int nms_cmaes_ask(nms_cmaes *es, double *X) {
  int n = es->n;
  if (!es->asked) {
    for (int k = 0; k < es->lambda; k++) {
      double *z = es->arz[k], *y = es->ary[k];
      for (int i = 0; i < n; i++) z[i] = nms_rng_gauss(&es->rng);
      for (int i = 0; i < n; i++) {
        double s = 0;
        for (int j = 0; j < n; j++) s += es->B[i][j] * (es->D[j] * z[j]);
        y[i] = s;
      }
    }
    es->asked = 1;
  }
  for (int k = 0; k < es->lambda; k++)
    for (int i = 0; i < n; i++) X[k * n + i] = candidate(es, k, i);
  return 0;
}

static void update_eigen(nms_cmaes *es) {
  int n = es->n;
  double d[NMS_CMA_MAXN];
  /* C is symmetric by construction (upper triangle mirrored in tell) */
  if (nms_sym_eigen(n, (const double(*)[NMS_CMA_MAXN])es->C, es->B, d) < 0) {
    /* not finite or no convergence: keep the last B, D (the guard below handles d) */
    for (int i = 0; i < n; i++) d[i] = es->D[i] * es->D[i];
  }
  double dmax = 0;
  for (int i = 0; i < n; i++) dmax = fmax(dmax, d[i]);
  if (!(dmax > 0)) dmax = 1.0;
  /* guard: eigenvalues that rounding made tiny or negative, condition number <= 1e14 */
  double dmin = dmax * 1e-14;
  int fixed = 0;
  for (int i = 0; i < n; i++)
    if (!(d[i] >= dmin)) fixed = 1;
  if (fixed) {
    double add = dmin;
    for (int i = 0; i < n; i++) {
      es->C[i][i] += add;
      d[i] = fmax(d[i] + add, dmin);
    }
  }
  /* Only sigma^2 C matters: when C's scale drifts far from 1 (sigma grows while C shrinks on
   * a fitness flat to rounding), move the scale into sigma.  The updates are homogeneous in
   * (C, p_c p_c^T, y y^T) with y = B D z, so this leaves the algorithm unchanged. */
  dmax = 0;
  for (int i = 0; i < n; i++) dmax = fmax(dmax, d[i]);
  if (dmax > 1e20 || dmax < 1e-20) {
    double r = sqrt(dmax);
    for (int i = 0; i < n; i++) {
      for (int j = 0; j < n; j++) es->C[i][j] /= dmax;
      d[i] /= dmax;
      es->pc[i] /= r;
    }
    es->sigma *= r;
  }
  for (int i = 0; i < n; i++) es->D[i] = sqrt(d[i]);
  es->eigeneval = es->counteval;
  es->eigen_updates++;
}

int nms_cmaes_tell(nms_cmaes *es, const double *f) {
  if (!es->asked) return -1;
  int n = es->n, lambda = es->lambda, mu = es->mu;
  int idx[NMS_CMA_MAXLAMBDA];
  nms_rank_ascending(f, lambda, idx);
  if (!isnan(f[idx[0]]) && f[idx[0]] < es->best_f) {
    es->best_f = f[idx[0]];
    for (int i = 0; i < n; i++) es->best_x[i] = candidate(es, idx[0], i);
    es->best_gen = es->gen;
  }
  /* recombination */
  double yw[NMS_CMA_MAXN], zw[NMS_CMA_MAXN], bz[NMS_CMA_MAXN];
  for (int i = 0; i < n; i++) {
    double sy = 0, sz = 0;
    for (int r = 0; r < mu; r++) {
      sy += es->w[r] * es->ary[idx[r]][i];
      sz += es->w[r] * es->arz[idx[r]][i];
    }
    yw[i] = sy;
    zw[i] = sz;
  }
  for (int i = 0; i < n; i++) es->m[i] += es->cm * es->sigma * yw[i];
  /* step-size path: C^(-1/2) y_w = B z_w */
  for (int i = 0; i < n; i++) {
    double s = 0;
    for (int j = 0; j < n; j++) s += es->B[i][j] * zw[j];
    bz[i] = s;
  }
  double csn = sqrt(es->cs * (2.0 - es->cs) * es->mueff), psn2 = 0;
  for (int i = 0; i < n; i++) {
    es->ps[i] = (1.0 - es->cs) * es->ps[i] + csn * bz[i];
    psn2 += es->ps[i] * es->ps[i];
  }
  double psn = sqrt(psn2);
  double hden = sqrt(1.0 - pow(1.0 - es->cs, 2.0 * (double)(es->gen + 1)));
  int hsig = psn / hden < (1.4 + 2.0 / (n + 1.0)) * es->chin;
  /* covariance path and matrix */
  double ccn = sqrt(es->cc * (2.0 - es->cc) * es->mueff);
  for (int i = 0; i < n; i++) es->pc[i] = (1.0 - es->cc) * es->pc[i] + (hsig ? ccn * yw[i] : 0.0);
  double dh = hsig ? 0.0 : es->cc * (2.0 - es->cc);
  double keep = 1.0 + es->c1 * dh - es->c1 - es->cmu; /* sum of the weights is 1 */
  for (int i = 0; i < n; i++) {
    for (int j = i; j < n; j++) {
      double rmu = 0;
      for (int r = 0; r < mu; r++) rmu += es->w[r] * es->ary[idx[r]][i] * es->ary[idx[r]][j];
      double c = keep * es->C[i][j] + es->c1 * es->pc[i] * es->pc[j] + es->cmu * rmu;
      es->C[i][j] = es->C[j][i] = c;
    }
  }
  /* step size (the exponent capped at 1, as pycma does) */
  es->sigma *= exp(fmin(1.0, (es->cs / es->ds) * (psn / es->chin - 1.0)));
  /* flat fitness: the best and the ceil(0.1 + lambda/4)-th best are equal */
  int kflat = (int)ceil(0.1 + lambda / 4.0) - 1;
  if (kflat >= lambda) kflat = lambda - 1;
  if (f[idx[0]] == f[idx[kflat]]) es->sigma *= exp(0.2 + es->cs / es->ds);
  if (!isfinite(es->sigma) || es->sigma > 1e100) es->sigma = 1e100;
  es->gen++;
  es->counteval += lambda;
  es->asked = 0;
  /* lazy eigendecomposition (tutorial B.2): every lambda / (c1 + cmu) / n / 10 evaluations */
  if ((double)(es->counteval - es->eigeneval) > lambda / (es->c1 + es->cmu) / n / 10.0)
    update_eigen(es);
  return 0;
}

void nms_cmaes_mean(const nms_cmaes *es, double *x) {
  for (int i = 0; i < es->n; i++) x[i] = es->bounded ? nms_mirror01(es->m[i]) : es->m[i];
}

double nms_cmaes_axis_ratio(const nms_cmaes *es) {
  double lo = INFINITY, hi = 0;
  for (int i = 0; i < es->n; i++) {
    lo = fmin(lo, es->D[i]);
    hi = fmax(hi, es->D[i]);
  }
  return hi / lo;
}

/* Checkpoint --------------------------------------------------------------------------------- */

#define CMA_TAG 0x31414d43u /* "CMA1" */

void nms_cmaes_save(const nms_cmaes *es, nms_wbuf *b) {
  int n = es->n, L = es->lambda;
  nms_wbuf_u32(b, CMA_TAG);
  nms_wbuf_u32(b, (uint32_t)n);
  nms_wbuf_u32(b, (uint32_t)L);
  nms_wbuf_u32(b, (uint32_t)es->mu);
  nms_wbuf_u32(b, (uint32_t)es->bounded);
  nms_wbuf_f64s(b, es->w, (size_t)L);
  double k[] = {es->mueff, es->cs, es->ds, es->cc, es->c1, es->cmu, es->chin, es->cm, es->sigma};
  nms_wbuf_f64s(b, k, sizeof k / sizeof *k);
  nms_wbuf_f64s(b, es->m, (size_t)n);
  nms_wbuf_f64s(b, es->ps, (size_t)n);
  nms_wbuf_f64s(b, es->pc, (size_t)n);
  for (int i = 0; i < n; i++) nms_wbuf_f64s(b, es->C[i], (size_t)n);
  for (int i = 0; i < n; i++) nms_wbuf_f64s(b, es->B[i], (size_t)n);
  nms_wbuf_f64s(b, es->D, (size_t)n);
  nms_wbuf_i64(b, es->gen);
  nms_wbuf_i64(b, es->counteval);
  nms_wbuf_i64(b, es->eigeneval);
  nms_wbuf_i64(b, es->eigen_updates);
  for (int i = 0; i < 4; i++) nms_wbuf_u64(b, es->rng.s[i]);
  nms_wbuf_u32(b, (uint32_t)es->rng.has_spare);
  nms_wbuf_f64(b, es->rng.spare);
  nms_wbuf_u32(b, (uint32_t)es->asked);
  if (es->asked) {
    for (int k2 = 0; k2 < L; k2++) nms_wbuf_f64s(b, es->arz[k2], (size_t)n);
    for (int k2 = 0; k2 < L; k2++) nms_wbuf_f64s(b, es->ary[k2], (size_t)n);
  }
  nms_wbuf_f64(b, es->best_f);
  nms_wbuf_f64s(b, es->best_x, (size_t)n);
  nms_wbuf_i64(b, es->best_gen);
}

int nms_cmaes_load(nms_cmaes *es, nms_rbuf *b, char *why, size_t cap) {
  if (nms_rbuf_u32(b) != CMA_TAG) {
    snprintf(why, cap, "CMA-ES state: bad tag");
    return -1;
  }
  int n = (int)nms_rbuf_u32(b), L = (int)nms_rbuf_u32(b), mu = (int)nms_rbuf_u32(b);
  int bounded = (int)nms_rbuf_u32(b);
  if (b->err || n < 1 || n > NMS_CMA_MAXN || L < 2 || L > NMS_CMA_MAXLAMBDA || mu != L / 2 ||
      bounded > 1) {
    snprintf(why, cap, "CMA-ES state: bad sizes (n %d, lambda %d, mu %d)", n, L, mu);
    return -1;
  }
  memset(es, 0, sizeof *es);
  es->n = n;
  es->lambda = L;
  es->mu = mu;
  es->bounded = bounded;
  nms_rbuf_f64s(b, es->w, (size_t)L);
  double k[9];
  nms_rbuf_f64s(b, k, 9);
  es->mueff = k[0], es->cs = k[1], es->ds = k[2], es->cc = k[3], es->c1 = k[4], es->cmu = k[5];
  es->chin = k[6], es->cm = k[7], es->sigma = k[8];
  nms_rbuf_f64s(b, es->m, (size_t)n);
  nms_rbuf_f64s(b, es->ps, (size_t)n);
  nms_rbuf_f64s(b, es->pc, (size_t)n);
  for (int i = 0; i < n; i++) nms_rbuf_f64s(b, es->C[i], (size_t)n);
  for (int i = 0; i < n; i++) nms_rbuf_f64s(b, es->B[i], (size_t)n);
  nms_rbuf_f64s(b, es->D, (size_t)n);
  es->gen = nms_rbuf_i64(b);
  es->counteval = nms_rbuf_i64(b);
  es->eigeneval = nms_rbuf_i64(b);
  es->eigen_updates = nms_rbuf_i64(b);
  for (int i = 0; i < 4; i++) es->rng.s[i] = nms_rbuf_u64(b);
  es->rng.has_spare = (int)nms_rbuf_u32(b);
  es->rng.spare = nms_rbuf_f64(b);
  es->asked = (int)nms_rbuf_u32(b);
  if (es->asked) {
    for (int k2 = 0; k2 < L; k2++) nms_rbuf_f64s(b, es->arz[k2], (size_t)n);
    for (int k2 = 0; k2 < L; k2++) nms_rbuf_f64s(b, es->ary[k2], (size_t)n);
  }
  es->best_f = nms_rbuf_f64(b);
  nms_rbuf_f64s(b, es->best_x, (size_t)n);
  es->best_gen = nms_rbuf_i64(b);
  if (b->err) {
    snprintf(why, cap, "CMA-ES state: truncated");
    return -1;
  }
  if (!(es->sigma > 0) || es->gen < 0 || es->asked > 1 || es->rng.has_spare > 1) {
    snprintf(why, cap, "CMA-ES state: inconsistent values (sigma %g, generation %lld)", es->sigma,
             (long long)es->gen);
    return -1;
  }
  return 0;
}
