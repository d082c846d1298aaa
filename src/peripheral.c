/* peripheral: the peripheral system (paper A10).
 *
 * For one muscle group, find s >= 0 minimizing J = sum_m s_m^3 subject to A s = c (A10),
 * with A_im = r_im dF_m/ds_m (moment arm times force gain, N m per unit stimulus) and c the
 * joint moments commanded by the oscillators (A7).  The problem is solved through its dual:
 *
 *   s_m(lambda)  = sqrt(max(0, y_m) / 3),   y_m = a_m . lambda      (a_m: column m of A)
 *   (with the bound s_m <= smax of peripheral_solve_hint: min(smax, ...), and the dual's
 *   muscle term linear beyond y_m = 3 smax^2; dual_term() below)
 *   phi(lambda)  = lambda . c - (2 / (3 sqrt 3)) sum_m max(0, y_m)^(3/2)
 *                = lambda . c - (2/3) sum_m y_m s_m
 *   grad phi     = c - A s(lambda)
 *   hess phi     = -sum_{y_m > 0} w_m a_m a_m^T,   w_m = 1 / (2 sqrt(3 y_m)) = 1 / (6 s_m)
 *
 * phi is concave; its maximizer gives the optimal s, and grad phi = 0 is A s = c.
 *
 * Phase 1, the normal path: Newton's method on phi.
 *  - Start: the caller's lambda rescaled exactly along its ray (phi(t lambda) = t lambda.c -
 *    t^(3/2) F, F = (2/3) sum y s, so t* = (2 lambda.c / (3 F))^2); when that lambda is no
 *    better than 0 (or is 0: no muscle active, zero Hessian), the same along the ray of c.
 *  - Hessian: w_m = 1/(6 s_m) has no bound as s_m -> 0, so a muscle near s = 0 would freeze
 *    the step, and a muscle about to switch on is invisible.  Both get the curvature of a
 *    muscle at sigma = |g|_inf / max|A_im|, the stimulus change the residual calls for:
 *    w_m = 1/(6 max(s_m, sigma)), and 1/(6 sigma) for an inactive muscle with y_m > -3
 *    sigma^2.  sigma -> 0 with the residual, so the last steps are exact Newton steps.
 *  - Solve: Jacobi-scaled Cholesky with a pivot floor (the active columns need not span).
 *  - Line search: concave 1-D problem with kinks where muscles switch; Armijo + strong
 *    Wolfe, trials by 1-D Newton until bracketed, then regula falsi.
 *  - Infeasibility: a direction d with A^T d <= 0 and c.d > 0 (Farkas: c is outside the
 *    cone of the columns and phi is unbounded), or phi still rising linearly at 1e10 times
 *    the Newton step, ends phase 1.
 *  - Degenerate problems (c on the boundary of the cone, possible only when the columns do
 *    not positively span): see polish().
 *
 * Phase 2, only when phase 1 ends without convergence: the regularized problem
 *   min sum s^3 + |A s - c|^2 / (2 rho),  rho = PERIPHERAL_RHO_REL max_m |a_m|^2,
 * whose dual phi(lambda) - (rho/2)|lambda|^2 is strongly concave, solved by the same Newton
 * iteration; then, if that leaves c nearly met, proximal steps (the method of multipliers)
 * take the residual to zero.  Otherwise c is infeasible and this s is the best effort.
 *
 * Everything lives in fixed-size arrays on the stack (NMS_MAX_GROUP_DOF, _MUSCLE); no
 * allocation, no globals. */
#include "peripheral.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#define ND NMS_MAX_GROUP_DOF
#define NM NMS_MAX_GROUP_MUSCLE

#define P_SQRT3 1.7320508075688772935
#define P_RTOL_TARGET 1e-13 /* the iteration stops at this residual, relative to scale */
#define P_MAXIT1 40         /* Newton steps in phase 1 */
#define P_STALLIT 6         /* steps without halving the best residual: stalled */
#define P_PIVOT 1e-10       /* pivot floor of the Jacobi-scaled Cholesky factorization */
#define P_EMPTY 1e-10       /* curvature of a DOF with no active muscle, times max diag */
#define P_ARMIJO 1e-4
#define P_WOLFE 0.1
#define P_MAXLS 60          /* trials per line search */
#define P_ALPHA_MAX 1e10    /* phi still rising at this multiple of the Newton step: unbounded */
#define P_CERT_Z 1e-9       /* certificate: a_m.d <= P_CERT_Z |a_m| |d| for every m ... */
#define P_CERT_C 1e-6       /* ... and c.d >= P_CERT_C |c| |d| */
#define P_POLISH_AT 1e-6    /* polish once the residual is below this times scale, ... */
#define P_TINY 1e-6         /* ... holding muscles with s < P_TINY s_max at 0, ... */
#define P_POLISH_IT 10      /* ... for at most this many Newton steps, ... */
#define P_KKT_SLACK 1e-9    /* ... if they keep y_m <= P_KKT_SLACK 3 s_max^2 */
#define P_MAXIT2 40         /* Newton steps per phase-2 solve */
#define P_PROX_AT 1e-4      /* proximal steps when the residual is below this times scale */
#define P_RHO_PROX_REL 1e-8 /* ... with rho' = this max_m |a_m|^2 */
#define P_OUTER 20          /* proximal steps */

/* The problem, with A stored by columns and only its nonzeros: a muscle crosses a few of
 * the group's DOF, so a_m has 1-3 nonzeros in a leg, and every product below skips zeros. */
typedef struct {
  int n, nm;
  const double *c;
  int nnz[NM];          /* nonzero moment arms of muscle m ... */
  int row[NM][ND];      /* ... their DOF, ascending ... */
  double val[NM][ND];   /* ... and A_im */
  double colnorm[NM];   /* |a_m| */
  double colmax2;       /* max_m |a_m|^2 */
  double amax;          /* max |A_im| */
  double cnorm2;        /* |c|_2 */
  double smax;          /* the stimulus bound, s_m <= smax (INFINITY: none) */
  double ysat;          /* 3 smax^2: y_m above it saturates the muscle */
  uint32_t excl;        /* muscles held at s = 0 by the polish (bit m) */
} prob;

/* The iterate: multipliers and what follows from them. */
typedef struct {
  double lam[ND];
  double y[NM];   /* a_m . lambda */
  double s[NM];   /* sqrt(max(0, y) / 3) */
  double g[ND];   /* c - A s - rho (lambda - center): the ascent direction's right side */
  double resid;   /* max_i |(c - A s)_i| */
  double tol;     /* P_RTOL_TARGET * scale: where the iteration stops */
  double tol_ok;  /* PERIPHERAL_RTOL * scale: what counts as feasible */
} iterate;

enum { ST_CONVERGED, ST_CERTIFICATE, ST_FAILED };

/* y = A^T lambda */
static void eval_y(const prob *p, const double *lam, double *y) {
  for (int m = 0; m < p->nm; m++) {
    double v = 0.0;
    for (int k = 0; k < p->nnz[m]; k++) v += p->val[m][k] * lam[p->row[m][k]];
    y[m] = v;
  }
}

/* s = s(y): the minimizer over 0 <= s_m <= smax of s_m^3 - y_m s_m,
 * min(smax, sqrt(max(0, y_m)/3)) (A10, A5) */
static void eval_s(const prob *p, const double *y, double *s) {
  for (int m = 0; m < p->nm; m++)
    s[m] = y[m] <= 0.0 ? 0.0 : y[m] >= p->ysat ? p->smax : sqrt(y[m] * (1.0 / 3.0));
  if (p->excl)
    for (int m = 0; m < p->nm; m++)
      if (p->excl >> m & 1u) s[m] = 0.0;
}

/* G(y) = max over 0 <= s <= smax of (y s - s^3): the muscle's term of the dual, with
 * G' = s(y).  (2/(3 sqrt 3)) y^(3/2) up to ysat = 3 smax^2, then linear with slope smax. */
static inline double dual_term(const prob *p, double y) {
  if (y <= 0.0) return 0.0;
  if (y <= p->ysat) return (2.0 / (3.0 * P_SQRT3)) * y * sqrt(y);
  return 2.0 * p->smax * p->smax * p->smax + p->smax * (y - p->ysat);
}

/* it->g = c - A s - rho (lambda - center), it->resid = max |c - A s|, and the tolerances */
static void eval_g(const prob *p, iterate *it, double rho, const double *center) {
  double resid = 0.0, scale = 0.0, as[ND] = {0}, aabs[ND] = {0};
  for (int m = 0; m < p->nm; m++) {
    double sm = it->s[m];
    if (sm == 0.0) continue;
    for (int k = 0; k < p->nnz[m]; k++) {
      as[p->row[m][k]] += p->val[m][k] * sm;
      aabs[p->row[m][k]] += fabs(p->val[m][k]) * sm;
    }
  }
  for (int i = 0; i < p->n; i++) {
    double r = p->c[i] - as[i];
    it->g[i] = rho > 0.0 ? r - rho * (it->lam[i] - center[i]) : r;
    if (fabs(r) > resid) resid = fabs(r);
    if (aabs[i] > scale) scale = aabs[i];
    if (fabs(p->c[i]) > scale) scale = fabs(p->c[i]);
  }
  it->resid = resid;
  it->tol = P_RTOL_TARGET * scale;
  it->tol_ok = PERIPHERAL_RTOL * scale;
}

static double gmax(const prob *p, const double *g) {
  double v = 0.0;
  for (int i = 0; i < p->n; i++)
    if (fabs(g[i]) > v) v = fabs(g[i]);
  return v;
}

/* lambda <- t lambda, with y and s */
static void ray_scale(const prob *p, iterate *it, double lc, double F) {
  double q = 2.0 * lc / (3.0 * F), t = q * q; /* t* = q^2 (of the unbounded problem) */
  for (int i = 0; i < p->n; i++) it->lam[i] *= t;
  for (int m = 0; m < p->nm; m++) it->y[m] *= t;
  eval_s(p, it->y, it->s);
}

/* Start of phase 1, from it->lam (y and s consistent with it).  phi(t lambda) = t lambda.c -
 * t^(3/2) F(lambda) with F = (2/3) sum_m y_m s_m, maximal at t* = (2 lambda.c / (3 F))^2: the
 * warm start is rescaled to t* lambda.  It is dropped for the cold start t* c (the same
 * along the ray of c) when lambda.c <= 0, when no muscle is active, or when its residual is
 * worse than that of s = 0 (max |c_i|): a lambda from another problem, e.g. the large
 * multipliers of an infeasible step.  Returns 1 when A^T c <= 0 and c != 0: no muscle can
 * move towards c, a certificate of infeasibility. */
static int ray_start(const prob *p, iterate *it, double cmax) {
  double lc = 0.0, F = 0.0;
  for (int i = 0; i < p->n; i++) lc += it->lam[i] * p->c[i];
  for (int m = 0; m < p->nm; m++) F += it->y[m] * it->s[m];
  F *= 2.0 / 3.0;
  if (lc > 0.0 && F > 0.0 && isfinite(lc) && isfinite(F)) {
    ray_scale(p, it, lc, F);
    eval_g(p, it, 0.0, NULL);
    if (it->resid <= cmax) return 0;
  }
  memcpy(it->lam, p->c, sizeof(double) * p->n);
  eval_y(p, it->lam, it->y);
  eval_s(p, it->y, it->s);
  lc = 0.0;
  F = 0.0;
  for (int i = 0; i < p->n; i++) lc += p->c[i] * p->c[i];
  for (int m = 0; m < p->nm; m++) F += it->y[m] * it->s[m];
  F *= 2.0 / 3.0;
  if (!(F > 0.0)) return 1;
  ray_scale(p, it, lc, F);
  return 0;
}

/* Solves M d = g for the n x n symmetric positive semidefinite M (upper triangle used) by
 * Cholesky after Jacobi scaling, with pivots floored at P_PIVOT; a DOF with a negligible
 * diagonal gets the curvature P_EMPTY * max diag.  noise: the size of g (N m) below which a
 * dependent direction gets no step.  Returns 0 if M = 0. */
static int psd_solve(int n, double M[ND][ND], const double *g, double noise, double *d) {
  double mmax = 0.0;
  for (int j = 0; j < n; j++)
    if (M[j][j] > mmax) mmax = M[j][j];
  if (!(mmax > 0.0)) return 0;
  double q[ND], L[ND][ND];
  int empty[ND], floored[ND];
  for (int j = 0; j < n; j++) {
    empty[j] = !(M[j][j] > P_EMPTY * mmax);
    q[j] = 1.0 / sqrt(empty[j] ? P_EMPTY * mmax : M[j][j]);
  }
  for (int j = 0; j < n; j++) {
    double piv = 1.0; /* the scaled diagonal */
    for (int k = 0; k < j; k++) piv -= L[j][k] * L[j][k];
    floored[j] = piv < P_PIVOT;
    if (floored[j]) piv = P_PIVOT;
    double ljj = sqrt(piv);
    L[j][j] = ljj;
    for (int i = j + 1; i < n; i++) {
      double v = (empty[i] || empty[j]) ? 0.0 : M[j][i] * q[i] * q[j];
      for (int k = 0; k < j; k++) v -= L[i][k] * L[j][k];
      L[i][j] = v / ljj;
    }
  }
  double u[ND];
  for (int i = 0; i < n; i++) {
    double v = g[i] * q[i];
    for (int k = 0; k < i; k++) v -= L[i][k] * u[k];
    /* a dependent direction whose share of g is below the noise: no step along it (the
     * floored pivot would blow rounding errors up into a long, useless step) */
    u[i] = (floored[i] && fabs(v) <= noise * q[i]) ? 0.0 : v / L[i][i];
  }
  for (int i = n - 1; i >= 0; i--) {
    double v = u[i];
    for (int k = i + 1; k < n; k++) v -= L[k][i] * u[k];
    u[i] = v / L[i][i];
  }
  for (int i = 0; i < n; i++) d[i] = u[i] * q[i];
  return 1;
}

/* A^T d <= 0 up to rounding and c.d > 0 clearly: phi grows without bound along d. */
static int is_certificate(const prob *p, const double *d, const double *z) {
  double dn = 0.0, cd = 0.0;
  for (int i = 0; i < p->n; i++) {
    dn += d[i] * d[i];
    cd += p->c[i] * d[i];
  }
  dn = sqrt(dn);
  if (!(cd > P_CERT_C * p->cnorm2 * dn)) return 0;
  if (isinf(p->smax)) {
    for (int m = 0; m < p->nm; m++)
      if (z[m] > P_CERT_Z * p->colnorm[m] * dn) return 0;
    return 1;
  }
  /* with s <= smax, phi grows along d at the rate c.d - smax sum_m max(0, a_m.d): positive,
   * c lies beyond every s of the box in the direction d */
  double up = 0.0;
  for (int m = 0; m < p->nm; m++)
    if (z[m] > 0.0) up += p->smax * z[m];
  return cd - up > P_CERT_C * p->cnorm2 * dn;
}

/* Line search along d: phi(alpha) = phi(lambda + alpha d) - (rho/2)|...|^2, concave, with
 * phi'(0) = gd > 0.  Accepts the first alpha with the Armijo increase and a strong Wolfe
 * slope, |phi'(alpha)| <= P_WOLFE gd.  A muscle that the step switches on or off is not
 * seen by the Hessian that made d, so d can be off by orders of magnitude and phi' has
 * kinks of infinite slope; the trials are 1-D Newton steps on phi' only while the maximum
 * is not bracketed, then regula falsi (Illinois) on the bracket, as phi' is monotone.
 * Returns alpha; 0 on failure, -1 when phi still rises at alpha = P_ALPHA_MAX (unbounded). */
static double line_search(const prob *p, const iterate *it, const double *z, double gd,
                          double cd, double rho, double pd, double dd) {
  const int nm = p->nm;
  const uint32_t excl = p->excl;
  double alpha = 1.0, lo = 0.0, slo = gd, hi = INFINITY, shi = 0.0, best = 0.0;
  int side = 0; /* which end regula falsi moved last: +1 lo, -1 hi */
  for (int k = 0; k < P_MAXLS; k++) {
    /* increase of the objective without cancellation: for y, y' > 0,
     * y'^(3/2) - y^(3/2) = (y' - y)(y' + sqrt(y y') + y) / (sqrt y' + sqrt y) */
    double dF = 0.0, sz = 0.0;
    for (int m = 0; m < nm; m++) {
      double dy = alpha * z[m], y0 = it->y[m], y1 = y0 + dy;
      if (excl >> m & 1u) continue;
      if (y0 < p->ysat && y1 < p->ysat) { /* below saturation, as without a bound */
        double r1 = y1 > 0.0 ? sqrt(y1) : 0.0, r0 = y0 > 0.0 ? sqrt(y0) : 0.0;
        double s1 = r1 * (1.0 / P_SQRT3);
        if (y1 > 0.0 && y0 > 0.0)
          dF += (2.0 / (3.0 * P_SQRT3)) * dy * (y1 + r0 * r1 + y0) / (r0 + r1);
        else
          dF += (2.0 / (3.0 * P_SQRT3)) * (r1 * r1 * r1 - r0 * r0 * r0);
        sz += s1 * z[m];
      } else if (y0 >= p->ysat && y1 >= p->ysat) { /* saturated at both ends: linear */
        dF += p->smax * dy;
        sz += p->smax * z[m];
      } else {
        dF += dual_term(p, y1) - dual_term(p, y0);
        sz += (y1 >= p->ysat ? p->smax : y1 > 0.0 ? sqrt(y1 * (1.0 / 3.0)) : 0.0) * z[m];
      }
    }
    double gain = alpha * cd - dF - rho * (alpha * pd + 0.5 * alpha * alpha * dd);
    double slope = cd - sz - rho * (pd + alpha * dd);
    if (!isfinite(gain) || !isfinite(slope)) {
      hi = alpha;
      shi = -gd;
      alpha = 0.5 * (lo + hi);
      continue;
    }
    int armijo = gain >= P_ARMIJO * alpha * gd;
    if (armijo && fabs(slope) <= P_WOLFE * gd) {
      best = alpha;
      break;
    }
    if (slope > 0.0) {
      if (gain > 0.0) best = alpha;
      if (side == 1 && hi < INFINITY) shi *= 0.5; /* Illinois */
      lo = alpha;
      slo = slope;
      side = 1;
    } else {
      if (side == -1) slo *= 0.5;
      hi = alpha;
      shi = slope;
      side = -1;
    }
    if (hi == INFINITY) {
      /* phi still rising linearly far beyond the Newton step: unbounded along d */
      if (rho == 0.0 && alpha >= P_ALPHA_MAX) return -1.0;
      /* not bracketed yet: Newton on phi' (phi'' = -sum_active z^2/(6 s) - rho |d|^2), at
       * least doubling, at most x1000 */
      double curv = rho * dd;
      for (int m = 0; m < nm; m++) {
        double y1 = it->y[m] + alpha * z[m];
        if (y1 > 0.0 && y1 < p->ysat && !(excl >> m & 1u))
          curv += z[m] * z[m] / (6.0 * sqrt(y1 * (1.0 / 3.0)));
      }
      double an = curv > 0.0 ? alpha + slope / curv : 4.0 * alpha;
      if (!(an >= 2.0 * alpha)) an = 2.0 * alpha;
      if (an > 1e3 * alpha) an = 1e3 * alpha;
      alpha = an;
    } else {
      double w = hi - lo;
      /* the maximum sits at a kink (a muscle switching on): the gain no longer changes */
      if (best > 0.0 && w <= 1e-9 * hi) break;
      double an = lo + w * slo / (slo - shi);
      if (!(an > lo + 1e-3 * w && an < hi - 1e-3 * w)) an = lo + 0.5 * w;
      alpha = an;
    }
  }
  return best;
}

static int newton(prob *p, iterate *it, double rho, const double *center, int maxit,
                  int *iters);

/* Polish for degenerate problems (c on the boundary of the cone of the columns): there the
 * dual optimum is not unique and Newton's method creeps towards the edge of the optimal set
 * with muscles at y_m -> 0+, whose s_m = sqrt(y_m/3) converge only linearly.  Hold those
 * muscles (0 < s_m < P_TINY s_max) at s = 0 and solve the rest; keep the result only if it
 * converges and the held muscles keep y_m <= P_KKT_SLACK 3 s_max^2: the optimality
 * condition 3 s_m^2 - a_m.lambda >= 0 of a muscle at s_m = 0 then holds to that slack
 * (relative to the largest y).  Returns 1 when kept. */
static int polish(prob *p, iterate *it, int *iters, int *tries) {
  double smax = 0.0;
  for (int m = 0; m < p->nm; m++)
    if (it->s[m] > smax) smax = it->s[m];
  uint32_t T = 0;
  for (int m = 0; m < p->nm; m++)
    if (it->s[m] > 0.0 && it->s[m] < P_TINY * smax) T |= 1u << m;
  if (!T) return 0;
  (*tries)++;
  iterate save = *it;
  p->excl = T;
  eval_s(p, it->y, it->s);
  if (newton(p, it, 0.0, NULL, P_POLISH_IT, iters) == ST_CONVERGED) {
    double ylim = P_KKT_SLACK * 3.0 * smax * smax;
    int ok = 1;
    for (int m = 0; m < p->nm; m++)
      if ((T >> m & 1u) && it->y[m] > ylim) ok = 0;
    if (ok) return 1;
  }
  p->excl = 0;
  *it = save;
  return 0;
}

/* Newton's method on phi(lambda) - (rho/2) |lambda - center|^2 (rho = 0: phase 1), from
 * it (y and s consistent with lam).  Stops when max |g| <= tol. */
static int newton(prob *p, iterate *it, double rho, const double *center, int maxit,
                  int *iters) {
  const int n = p->n, nm = p->nm;
  int restarts = 0, since_best = 0, st = ST_FAILED, polish_tries = 0;
  double best = INFINITY, best_lam[ND];
  for (int k = 0;; k++) {
    eval_g(p, it, rho, center);
    double gm = gmax(p, it->g);
    if (gm <= it->tol) return ST_CONVERGED;
    /* keep the best iterate; a degenerate problem (c on the boundary of the cone, muscles
     * sitting at y = 0) can stall Newton's method at rounding level */
    if (gm < 0.5 * best) since_best = 0;
    else since_best++;
    if (gm < best) {
      best = gm;
      memcpy(best_lam, it->lam, sizeof(double) * n);
    }
    if (k >= maxit || (best <= it->tol_ok && since_best > P_STALLIT)) break;
    if (rho == 0.0 && !p->excl && polish_tries < 2 &&
        gm <= P_POLISH_AT * it->tol / P_RTOL_TARGET && polish(p, it, iters, &polish_tries))
      return ST_CONVERGED;
    /* Hessian (negated): M = sum_active w_m a_m a_m^T + rho I, w_m = 1/(6 s_m) (A10 dual),
     * with the curvature floor of the file comment */
    double M[ND][ND];
    int nact = 0;
    double sigma = gm / p->amax;
    for (int i = 0; i < n; i++)
      for (int j = i; j < n; j++) M[i][j] = 0.0;
    for (int m = 0; m < nm; m++) {
      double w = 0.0;
      if (it->y[m] >= p->ysat) w = 0.0; /* saturated: phi is linear in its direction */
      else if (it->s[m] > 0.0) w = 1.0 / (6.0 * (it->s[m] > sigma ? it->s[m] : sigma));
      else if (rho == 0.0 && it->y[m] > -3.0 * sigma * sigma && !(p->excl >> m & 1u))
        w = 1.0 / (6.0 * sigma);
      nact += it->s[m] > 0.0;
      if (w == 0.0) continue;
      const int *r = p->row[m];
      const double *v = p->val[m];
      for (int k1 = 0; k1 < p->nnz[m]; k1++) {
        double wv = w * v[k1];
        for (int k2 = k1; k2 < p->nnz[m]; k2++) M[r[k1]][r[k2]] += wv * v[k2];
      }
    }
    if (nact == 0 && rho == 0.0) {
      /* nothing active: zero Hessian; restart along the ray of c (phase 1 only) */
      if (restarts++ > 0) break;
      memset(it->lam, 0, sizeof it->lam);
      memset(it->y, 0, sizeof it->y);
      memset(it->s, 0, sizeof it->s);
      if (ray_start(p, it, INFINITY)) return ST_CERTIFICATE;
      continue;
    }
    for (int i = 0; i < n; i++) M[i][i] += rho;
    double d[ND], z[NM];
    if (!psd_solve(n, M, it->g, it->tol, d)) break;
    eval_y(p, d, z); /* z = A^T d */
    double gd = 0.0, cd = 0.0, pd = 0.0, dd = 0.0;
    for (int i = 0; i < n; i++) {
      gd += it->g[i] * d[i];
      cd += p->c[i] * d[i];
      if (rho > 0.0) {
        pd += (it->lam[i] - center[i]) * d[i];
        dd += d[i] * d[i];
      }
    }
    if (!(gd > 0.0) || !isfinite(gd)) break;
    if (rho == 0.0 && is_certificate(p, d, z)) {
      st = ST_CERTIFICATE;
      break;
    }

    double alpha = line_search(p, it, z, gd, cd, rho, pd, dd);
    if (alpha < 0.0 && rho == 0.0) {
      st = ST_CERTIFICATE;
      break;
    }
    if (!(alpha > 0.0)) break;
    /* y and s afresh from lambda, not y + alpha z: s = sqrt(y/3) magnifies the rounding of a
     * y near 0, and the returned s must be the one that lambda gives */
    double step = 0.0, lmax = 0.0;
    for (int i = 0; i < n; i++) {
      it->lam[i] += alpha * d[i];
      if (fabs(alpha * d[i]) > step) step = fabs(alpha * d[i]);
      if (fabs(it->lam[i]) > lmax) lmax = fabs(it->lam[i]);
    }
    eval_y(p, it->lam, it->y);
    eval_s(p, it->y, it->s);
    (*iters)++;
    if (step <= 1e-15 * lmax) break; /* lambda no longer moves: rounding level */
  }
  /* not converged: back to the best iterate if that one is acceptable */
  eval_g(p, it, rho, center);
  if (best <= it->tol_ok && gmax(p, it->g) > best && st != ST_CERTIFICATE) {
    memcpy(it->lam, best_lam, sizeof(double) * n);
    eval_y(p, it->lam, it->y);
    eval_s(p, it->y, it->s);
    eval_g(p, it, rho, center);
  }
  return st;
}

static int all_finite(int len, const double *v) {
  for (int k = 0; k < len; k++)
    if (!isfinite(v[k])) return 0;
  return 1;
}

int peripheral_solve(int ndof, int nmus, const double *A, const double *c, double *s,
                     double *lambda, peripheral_result *res) {
  return peripheral_solve_hint(ndof, nmus, A, c, INFINITY, s, lambda, 0, res);
}

int peripheral_solve_hint(int ndof, int nmus, const double *A, const double *c, double smax,
                          double *s, double *lambda, int was_infeasible, peripheral_result *res) {
  peripheral_result dummy;
  if (!res) res = &dummy;
  res->iterations = 0;
  res->feasible = 0;
  res->residual = INFINITY;
  if (ndof < 0 || ndof > ND || nmus < 0 || nmus > NM || (ndof > 0 && !c) ||
      (ndof > 0 && nmus > 0 && !A) || (nmus > 0 && !s))
    return -1;
  /* A by columns, nonzeros only (no zero-initialization of the whole struct: it is large) */
  prob p;
  p.n = ndof;
  p.nm = nmus;
  p.c = c;
  p.excl = 0;
  p.smax = smax > 0.0 ? smax : INFINITY;
  p.ysat = isinf(p.smax) ? INFINITY : 3.0 * p.smax * p.smax;
  p.amax = 0.0;
  p.colmax2 = 0.0;
  int finite = all_finite(ndof, c);
  for (int m = 0; m < nmus; m++) {
    int k = 0;
    double nrm = 0.0;
    for (int i = 0; i < ndof; i++) {
      double a = A[(size_t)i * nmus + m];
      if (!isfinite(a)) finite = 0;
      if (a != 0.0) {
        p.row[m][k] = i;
        p.val[m][k++] = a;
        nrm += a * a;
        if (fabs(a) > p.amax) p.amax = fabs(a);
      }
    }
    p.nnz[m] = k;
    p.colnorm[m] = sqrt(nrm);
    if (nrm > p.colmax2) p.colmax2 = nrm;
  }
  if (!finite) {
    for (int m = 0; m < nmus; m++) s[m] = 0.0;
    if (lambda)
      for (int i = 0; i < ndof; i++) lambda[i] = 0.0;
    return -1;
  }
  double cmax = 0.0, c2 = 0.0;
  for (int i = 0; i < ndof; i++) {
    c2 += c[i] * c[i];
    if (fabs(c[i]) > cmax) cmax = fabs(c[i]);
  }
  p.cnorm2 = sqrt(c2);

  iterate it;
  memset(&it, 0, sizeof it);
  /* c = 0: s = 0 is optimal, lambda = 0 a multiplier */
  if (cmax == 0.0) {
    for (int m = 0; m < nmus; m++) s[m] = 0.0;
    if (lambda)
      for (int i = 0; i < ndof; i++) lambda[i] = 0.0;
    res->feasible = 1;
    res->residual = 0.0;
    return 0;
  }

  int warm = lambda && all_finite(ndof, lambda);
  if (warm) memcpy(it.lam, lambda, sizeof(double) * ndof);
  eval_y(&p, it.lam, it.y);
  eval_s(&p, it.y, it.s);

  int iters = 0;
  if (warm && was_infeasible && p.colmax2 > 0.0) {
    /* Phase 2 first, from the last step's phase-2 multipliers: a command out of reach at
     * the last step usually still is, and phase 1 would only spend its iterations finding
     * that out again.  Kept when the answer is clearly out of reach (residual above
     * P_PROX_AT of the scale, where phase 2b would not start) and the regularized problem
     * is solved (its gradient at the feasibility tolerance: after a jump of the command,
     * the old multipliers can leave Newton's steps far from the optimum when they run out,
     * with a large residual that would pass for out of reach); otherwise the normal path
     * from a cold start, as if there had been no hint. */
    double zero[ND] = {0}, rho = PERIPHERAL_RHO_REL * p.colmax2;
    newton(&p, &it, rho, zero, P_MAXIT2, &iters);
    eval_y(&p, it.lam, it.y);
    eval_s(&p, it.y, it.s);
    eval_g(&p, &it, rho, zero);
    int solved = gmax(&p, it.g) <= it.tol_ok;
    eval_g(&p, &it, 0.0, NULL);
    if (solved && all_finite(ndof, it.lam) && it.resid > P_PROX_AT * it.tol / P_RTOL_TARGET) {
      memcpy(s, it.s, sizeof(double) * nmus);
      memcpy(lambda, it.lam, sizeof(double) * ndof);
      res->iterations = iters;
      res->residual = it.resid;
      res->feasible = 0;
      return 1;
    }
    memset(it.lam, 0, sizeof it.lam);
    eval_y(&p, it.lam, it.y);
    eval_s(&p, it.y, it.s);
  }
  int st = ray_start(&p, &it, cmax) ? ST_CERTIFICATE
                                   : newton(&p, &it, 0.0, NULL, P_MAXIT1, &iters);

  if (st == ST_CERTIFICATE || (st == ST_FAILED && !(it.resid <= it.tol_ok))) {
    /* Phase 2: a regularized problem that is always solvable. */
    double rho = PERIPHERAL_RHO_REL * p.colmax2;
    p.excl = 0;
    /* start from phase 1's multipliers only when they nearly made it (a hard feasible case) */
    if (st == ST_CERTIFICATE || !all_finite(ndof, it.lam) || !(it.resid <= 1e-3 * cmax))
      memset(it.lam, 0, sizeof it.lam);
    if (!(rho > 0.0)) {
      /* every column is zero: s = 0 is all there is */
      memset(it.lam, 0, sizeof it.lam);
    } else {
      /* 2a: the regularized problem  min sum s^3 + |A s - c|^2 / (2 rho),  whose dual
       * phi(lambda) - (rho/2)|lambda|^2 is strongly concave and bounded: always solvable,
       * with c - A s = rho lambda.  For small rho, A s is the point of the cone nearest c and
       * the cubic cost picks s among those reaching it. */
      double zero[ND] = {0};
      eval_y(&p, it.lam, it.y);
      eval_s(&p, it.y, it.s);
      newton(&p, &it, rho, zero, P_MAXIT2, &iters);
      eval_y(&p, it.lam, it.y);
      eval_s(&p, it.y, it.s);
      eval_g(&p, &it, 0.0, NULL);
      /* 2b: nearly feasible: proximal steps (rho' |lambda - lambda_k|^2) remove the residual
       * that the regularization leaves, converging fast as rho' is small; rho' is the
       * smaller P_RHO_PROX_REL (the problem is feasible here, so the dual is not stretched:
       * with rho' = rho = 1e-6 the degenerate cases of the tests stopped 30 times further
       * from c) */
      if (it.resid <= P_PROX_AT * it.tol / P_RTOL_TARGET) {
        double center[ND], rprev = INFINITY, rho_prox = P_RHO_PROX_REL * p.colmax2;
        for (int k = 0; k < P_OUTER && it.resid > it.tol; k++) {
          memcpy(center, it.lam, sizeof center);
          newton(&p, &it, rho_prox, center, P_MAXIT2, &iters);
          eval_y(&p, it.lam, it.y);
          eval_s(&p, it.y, it.s);
          eval_g(&p, &it, 0.0, NULL);
          if (!(it.resid < 0.5 * rprev)) break; /* stalled: infeasible by about this much */
          rprev = it.resid;
        }
      }
    }
  }

  /* Final: s from lambda exactly (s_m = min(smax, sqrt(max(0, a_m.lambda)/3)), A10), residual
   * of that s */
  eval_y(&p, it.lam, it.y);
  eval_s(&p, it.y, it.s);
  eval_g(&p, &it, 0.0, NULL);
  if (!all_finite(nmus, it.s) || !all_finite(ndof, it.lam)) {
    memset(it.lam, 0, sizeof it.lam);
    memset(it.s, 0, sizeof it.s);
    eval_g(&p, &it, 0.0, NULL);
    it.tol_ok = -1.0;
  }
  memcpy(s, it.s, sizeof(double) * nmus);
  if (lambda) memcpy(lambda, it.lam, sizeof(double) * ndof);
  res->iterations = iters;
  res->residual = it.resid;
  res->feasible = it.resid <= it.tol_ok;
  return res->feasible ? 0 : 1;
}

int peripheral_out_of_reach(int rc, const peripheral_result *r, int ndof, const double *c) {
  double cmax = 0.0;
  for (int i = 0; i < ndof; i++) cmax = fmax(cmax, fabs(c[i]));
  return rc < 0 || (rc > 0 && r->residual > 1e-6 * (1.0 + cmax));
}

int peripheral_reachable(int ndof, int nmus, const double *A, const double *c, double smax,
                         double *lambda) {
  double s[NMS_MAX_GROUP_MUSCLE], lam[NMS_MAX_GROUP_DOF];
  peripheral_result r;
  /* warm from the caller's multipliers first, then cold */
  for (int attempt = lambda ? 0 : 1; attempt < 2; attempt++) {
    if (attempt == 0) memcpy(lam, lambda, sizeof(double) * (size_t)ndof);
    else memset(lam, 0, sizeof lam);
    int rc = peripheral_solve_hint(ndof, nmus, A, c, smax, s, lam, 0, &r);
    if (!peripheral_out_of_reach(rc, &r, ndof, c)) {
      if (lambda) memcpy(lambda, lam, sizeof(double) * (size_t)ndof);
      return 1;
    }
  }
  return 0;
}

double peripheral_capacity(int ndof, int nmus, const double *A, double smax, int dof,
                           int sign) {
  if (ndof < 1 || ndof > NMS_MAX_GROUP_DOF || nmus < 0 || nmus > NMS_MAX_GROUP_MUSCLE ||
      dof < 0 || dof >= ndof || (sign != 1 && sign != -1) || !A || !(smax > 0 && isfinite(smax)))
    return -1.0;
  /* no stimulus gives more than every muscle pulling its way on this DOF at the bound */
  double hi = 0.0, c[NMS_MAX_GROUP_DOF] = {0};
  for (int k = 0; k < nmus; k++) {
    if (!isfinite(A[dof * nmus + k])) return -1.0;
    hi += fmax(0.0, sign * A[dof * nmus + k]) * smax;
  }
  double lo = 0.0, lambda[NMS_MAX_GROUP_DOF] = {0};
  for (int it = 0; it < 60 && hi - lo > 1e-9 * (1.0 + hi); it++) {
    double mid = 0.5 * (lo + hi);
    c[dof] = sign * mid;
    /* warm from the last command within reach; if that fails, by continuation from it in
     * eight steps, each warm from the one before (a flagged solve near the edge of the reach
     * need not mean the command is out of it) */
    int ok = peripheral_reachable(ndof, nmus, A, c, smax, lambda);
    if (!ok) {
      double lam[NMS_MAX_GROUP_DOF];
      memcpy(lam, lambda, sizeof lam);
      ok = 1;
      for (int k = 1; k <= 8 && ok; k++) {
        c[dof] = sign * (lo + (mid - lo) * k / 8.0);
        ok = peripheral_reachable(ndof, nmus, A, c, smax, lam);
      }
      if (ok) memcpy(lambda, lam, sizeof lam);
    }
    if (ok) lo = mid;
    else hi = mid;
  }
  /* the test's floor: a miss of 1e-6 N m is no miss, so below 1e-5 N m nothing is resolved */
  return lo > 1e-5 ? lo : 0.0;
}
