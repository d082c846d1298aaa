/* peripheral: the peripheral system (paper A.8, eq. A10), the static optimization that
 * divides the joint moments commanded by the neural oscillators among the muscles of a
 * group.  Method, tolerance, infeasible handling and timings: docs/peripheral.md. */
#ifndef NMS_PERIPHERAL_H
#define NMS_PERIPHERAL_H

#include "nmsgait.h"

/* Feasible means max_i |(A s - c)_i| <= PERIPHERAL_RTOL * scale, where
 * scale = max(max_i |c_i|, max_i sum_m |A_im| s_m) is the size of the terms summed in A s.
 * The iteration itself stops at 1e-13 * scale (rounding is ~1e-15 * scale); the looser
 * figure only matters for degenerate groups (docs/peripheral.md). */
#define PERIPHERAL_RTOL 1e-10

/* A command out of reach gets the minimizer of sum s^3 + |A s - c|^2 / (2 rho),
 * rho = PERIPHERAL_RHO_REL max_m |a_m|^2 (docs/peripheral.md, "Infeasible groups").  A s is
 * then the reachable moment nearest c to about this relative size; a smaller rho is closer
 * but stretches the dual (the multipliers grow as 1/rho) and costs the solver line-search
 * trials (1e-8: 5.1 trials a Newton step on a walk, 1e-6: 2.6). */
#define PERIPHERAL_RHO_REL 1e-6

/* The bound on the normalized stimulus the controller solves with (A5). */
#define NMS_STIM_MAX 1.0

typedef struct {
  int iterations;
  int feasible;        /* 1: constraints met to tol; 0: infeasible, s is the best effort */
  double residual;     /* max_i |(A s - c)_i| */
} peripheral_result;

/* A10: min sum s^3  s.t.  A s = c, s >= 0.  A is row-major ndof x nmus (row i = DOF i, stride nmus).
 * lambda: in, a warm start (zeros if none); out, the multipliers.  Returns 0 when feasible,
 * 1 when infeasible (flagged, s finite). */
int peripheral_solve(int ndof, int nmus, const double *A, const double *c, double *s,
                     double *lambda, peripheral_result *res);

/* The same with the stimuli bounded, 0 <= s_m <= smax (smax = INFINITY: no bound, as
 * peripheral_solve), and told whether the last solve of this group was out of reach
 * (was_infeasible): then phase 2 runs first, warm from lambda (that solve's phase-2
 * multipliers), and its answer is kept when the command is clearly out of reach (a miss above
 * 1e-4 of the scale); otherwise the solve goes on from a cold start.  Either way the result
 * solves the same problem: the test compares it with the cold solve.
 *
 * With the bound, s_m(lambda) = min(smax, sqrt(max(0, y_m)/3)); the dual's muscle term is
 * linear beyond y_m = 3 smax^2 (a saturated muscle has no curvature); c is out of reach when
 * no s in the box meets it, and the certificate is a direction d with
 * c.d > smax sum_m max(0, a_m.d).  The controller uses smax = 1: s_m is the normalized
 * stimulus of A5 (docs/peripheral.md, "Bound"). */
int peripheral_solve_hint(int ndof, int nmus, const double *A, const double *c, double smax,
                          double *s, double *lambda, int was_infeasible, peripheral_result *res);

/* The controller's test of a solve (rc and r from peripheral_solve_hint for the command c):
 * out of reach when the moments miss c by more than 1e-6 relative (and 1e-6 N m).  The solver
 * flags a solve it could not bring to 1e-10 of the scale; in degenerate directions (one or
 * two active muscles) it may stop at 1e-7 N m, which is not a miss. */
int peripheral_out_of_reach(int rc, const peripheral_result *r, int ndof, const double *c);

/* 1 when the command c is within the group's reach (0 <= s_m <= smax) by that test.  A cold
 * solve can stop short of a command near the edge of the reach: of a random 3-DOF group's
 * pure commands up to its capacity of 20.6 N m, those of 15.5, 16.5 and 18.5 N m ended
 * flagged with misses of 0.011-0.016 N m from a cold start, and were met from the multipliers
 * of a command within reach nearby.  So lambda (NULL: none) is a warm start, tried first, and
 * then a cold one; when c is within reach lambda gets its multipliers. */
int peripheral_reachable(int ndof, int nmus, const double *A, const double *c, double smax,
                         double *lambda);

/* The largest pure moment the group gives about its DOF `dof` in the direction `sign` (+1 or
 * -1), the other DOF's moments 0: max t s.t. A s = sign t e_dof, 0 <= s_m <= smax (N m).  By
 * bisection on peripheral_reachable (the reachable commands are a convex set that holds 0, so
 * along a ray an interval), each step warm from the last command within reach and, if that
 * solve is flagged, by continuation from it in eight steps; 0 below 1e-5 N m (the test's
 * floor is 1e-6 N m).  tests/test_peripheral.c: within 1e-3 (2e-4 at worst) of the exact LP
 * on 1018 capacities of 200 random groups.  Where the muscles' moment arms all turn one way
 * (the trunk at 20 deg of lumbar rotation) it is 0 in the other.  -1 for bad sizes, a sign other than +-1, a NULL
 * A, a non-finite row or smax <= 0.  No allocation. */
double peripheral_capacity(int ndof, int nmus, const double *A, double smax, int dof,
                           int sign);

/* Details of the contract:
 *  - Units: A_im = r_im dF_m/ds_m in N m per unit stimulus, c in N m, s dimensionless,
 *    lambda in 1/(N m).  The returned s is s_m = min(smax, sqrt(max(0, a_m . lambda) / 3)) for the
 *    returned lambda (a_m: column m), except in the degenerate case where a muscle is held
 *    at exactly 0 (docs/peripheral.md).
 *  - Infeasible (no s >= 0 meets A s = c): s minimizes sum s^3 + |A s - c|^2 / (2 rho),
 *    rho = PERIPHERAL_RHO_REL max_m |a_m|^2, i.e. A s is nearly the point of the cone of the
 *    columns (of the box, with smax) nearest to c, and the cubic cost picks among the s that
 *    reach it; residual is that distance (max norm).  lambda then holds that problem's
 *    multipliers (c - A s) / rho, which are large;
 *    a later call detects such a warm start (its residual is worse than s = 0) and starts
 *    cold instead.
 *  - c = 0 gives s = 0, lambda = 0.  Zero columns get s_m = 0.
 *  - Sizes: 0 <= ndof <= NMS_MAX_GROUP_DOF, 0 <= nmus <= NMS_MAX_GROUP_MUSCLE; other sizes
 *    or a NULL A, c or s return -1 and touch nothing; a non-finite entry in A or c returns
 *    -1 with s = 0 and lambda = 0.  A non-finite warm start is ignored.  lambda and res may
 *    be NULL.  (A caller testing for nonzero counts -1 as infeasible.)
 *  - iterations counts Newton steps; a warm start at the solution takes 0.
 *  - No allocation, no globals: safe to call from any number of threads. */

#endif
