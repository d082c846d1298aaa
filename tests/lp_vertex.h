/* A second method for a group's pure-moment capacity (peripheral_capacity): the linear
 * program  max t  s.t.  A s = sign t e_dof, 0 <= s_m <= smax,  solved by enumerating its basic
 * solutions.  t is free, so it is basic at every vertex; the other ndof - 1 basic variables
 * are muscles, and each of the rest sits at 0 or at smax.  Each choice gives an ndof x ndof
 * system, solved by Gaussian elimination; the largest t whose basic stimuli lie in [0, smax]
 * is the optimum (an LP's optimum is at a vertex).  Cost C(nmus, ndof - 1) 2^(nmus - ndof + 1)
 * solves: for the trunk (14 muscles, 5 DOF) a million; too many for a leg.  Rows of zeros
 * are dropped first; other rank-deficient groups are outside its domain
 * (lp_vertex_full_rank). */
#ifndef NMS_TEST_LP_VERTEX_H
#define NMS_TEST_LP_VERTEX_H

#include <math.h>
#include <string.h>

/* solves M x = b (n x n, row-major, both overwritten); 0 if singular */
static int lpv_solve(int n, double *M, double *b, double *x) {
  double scale = 0.0;
  for (int k = 0; k < n * n; k++) scale = fmax(scale, fabs(M[k]));
  for (int c = 0; c < n; c++) {
    int p = c;
    for (int r = c + 1; r < n; r++)
      if (fabs(M[r * n + c]) > fabs(M[p * n + c])) p = r;
    if (!(fabs(M[p * n + c]) > 1e-10 * scale)) return 0;
    if (p != c) {
      for (int k = 0; k < n; k++) {
        double t = M[c * n + k];
        M[c * n + k] = M[p * n + k];
        M[p * n + k] = t;
      }
      double t = b[c];
      b[c] = b[p];
      b[p] = t;
    }
    for (int r = c + 1; r < n; r++) {
      double f = M[r * n + c] / M[c * n + c];
      for (int k = c; k < n; k++) M[r * n + k] -= f * M[c * n + k];
      b[r] -= f * b[c];
    }
  }
  for (int r = n - 1; r >= 0; r--) {
    double s = b[r];
    for (int k = r + 1; k < n; k++) s -= M[r * n + k] * x[k];
    x[r] = s / M[r * n + r];
  }
  return 1;
}

static double lp_vertex_capacity_full(int ndof, int nmus, const double *A, double smax,
                                      int dof, int sign);

/* 1 if the rows of A (ndof x nmus) that are not all zero are linearly independent: the
 * enumeration's domain */
static int lp_vertex_full_rank(int ndof, int nmus, const double *A) {
  double M[8 * 64], scale = 0.0;
  int nr = 0;
  for (int r = 0; r < ndof; r++) {
    int any = 0;
    for (int m = 0; m < nmus; m++) any |= A[r * nmus + m] != 0.0;
    if (!any) continue;
    memcpy(M + nr * nmus, A + r * nmus, sizeof(double) * (size_t)nmus);
    nr++;
  }
  for (int k = 0; k < nr * nmus; k++) scale = fmax(scale, fabs(M[k]));
  for (int r = 0; r < nr; r++) {
    int pc = -1;
    double best = 1e-9 * scale;
    for (int m = 0; m < nmus; m++)
      if (fabs(M[r * nmus + m]) > best) best = fabs(M[r * nmus + m]), pc = m;
    if (pc < 0) return 0;
    for (int q = r + 1; q < nr; q++) {
      double f = M[q * nmus + pc] / M[r * nmus + pc];
      for (int m = 0; m < nmus; m++) M[q * nmus + m] -= f * M[r * nmus + m];
    }
  }
  return 1;
}
/* a DOF no muscle crosses is a constraint 0 = 0: dropped (the enumeration needs full rank) */
static double lp_vertex_capacity(int ndof, int nmus, const double *A, double smax, int dof,
                                 int sign) {
  double B[8 * 64];
  int nr = 0, d2 = -1;
  for (int r = 0; r < ndof; r++) {
    int any = 0;
    for (int m = 0; m < nmus; m++) any |= A[r * nmus + m] != 0.0;
    if (!any && r != dof) continue;
    if (r == dof) d2 = nr;
    memcpy(B + nr * nmus, A + r * nmus, sizeof(double) * (size_t)nmus);
    nr++;
  }
  return lp_vertex_capacity_full(nr, nmus, B, smax, d2, sign);
}

static double lp_vertex_capacity_full(int ndof, int nmus, const double *A, double smax,
                                      int dof, int sign) {
  double best = 0.0; /* s = 0, t = 0 is feasible */
  int nb = ndof - 1;
  int basis[16];
  for (int i = 0; i < nb; i++) basis[i] = i;
  if (nb > nmus) return best;
  for (;;) {
    int isb[64] = {0};
    for (int i = 0; i < nb; i++) isb[basis[i]] = 1;
    int nonb[64], nn = 0;
    for (int m = 0; m < nmus; m++)
      if (!isb[m]) nonb[nn++] = m;
    for (unsigned long bits = 0; bits < (1ul << nn); bits++) {
      double M[64], b[8], x[8];
      for (int r = 0; r < ndof; r++) {
        double rhs = 0.0;
        for (int j = 0; j < nn; j++)
          if (bits >> j & 1) rhs -= A[r * nmus + nonb[j]] * smax;
        b[r] = rhs;
        for (int i = 0; i < nb; i++) M[r * ndof + i] = A[r * nmus + basis[i]];
        M[r * ndof + nb] = r == dof ? -sign : 0.0;
      }
      if (!lpv_solve(ndof, M, b, x)) continue;
      int ok = 1;
      for (int i = 0; i < nb; i++) ok &= x[i] >= -1e-9 * smax && x[i] <= smax * (1 + 1e-9);
      if (ok && x[nb] > best) best = x[nb];
    }
    /* the next basis, in lexicographic order */
    int i = nb - 1;
    while (i >= 0 && basis[i] == nmus - nb + i) i--;
    if (i < 0) break;
    basis[i]++;
    for (int j = i + 1; j < nb; j++) basis[j] = basis[j - 1] + 1;
  }
  return best;
}

#endif
