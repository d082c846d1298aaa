/* fastdyn: rigid-body dynamics of one fixed tree (see fastdyn.h; method and timings in
 * docs/fastdyn.md).
 *
 * Conventions.  Every spatial quantity is in world coordinates and taken about one point,
 * ref = the origin of body 1 (so it moves with the model and no precision is lost far from
 * the world origin).  Motion vectors are [w; v] (v = velocity of the body point at ref),
 * force vectors [n; f] (n = moment about ref).  A joint's motion subspace is
 * S = [a; (anchor - ref) x a] for a hinge and [0; a] for a slide.  With one frame for all,
 * no spatial transforms are needed between bodies: composite and articulated quantities just
 * add.  A body with several joints is a chain of massless links, one per joint (MuJoCo's
 * convention too).
 *
 * Accelerations: the articulated-body algorithm (Featherstone), one 6x6 projection per dof,
 * written with 2-wide vectors (GCC vector extensions; SSE2 on x86-64, NEON on arm64).
 * -DFASTDYN_CRBA selects the alternative measured in docs/fastdyn.md: RNEA bias forces,
 * CRBA mass matrix and a tree-sparse LTDL factorization.
 *
 * Must not be built with -ffast-math: the sine/cosine range reduction relies on IEEE
 * rounding.
 */
#include "fastdyn.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#if defined(__FAST_MATH__)
#error "fastdyn.c relies on IEEE arithmetic; build it without -ffast-math"
#endif

#define FD_MAXBODY 32 /* bodies including the world */
#define FD_MAXDOF 48
#define FD_MAXROW (FD_MAXDOF * (FD_MAXDOF + 1) / 2)

typedef double v2d __attribute__((vector_size(16), may_alias));
typedef unsigned long long v2u __attribute__((vector_size(16), may_alias));

static inline v2d bc(double x) { return (v2d){x, x}; }
static inline double hsum(v2d a) { return a[0] + a[1]; }
static inline v2d ld(const double *p) {
  v2d r;
  memcpy(&r, p, sizeof r);
  return r;
}
static inline void st(double *p, v2d v) { memcpy(p, &v, sizeof v); }

enum { AX_X = 0, AX_Y = 1, AX_Z = 2, AX_GEN = 3 };

struct fd_model {
  int nbody, ndof, nsite;
  double gravity[3]; /* zero when mjDSBL_GRAVITY */
  double totalmass;
  /* bodies, MuJoCo's ids (0 = world); parent < child */
  int parent[FD_MAXBODY];
  int dofadr[FD_MAXBODY], dofnum[FD_MAXBODY];
  int lastdof[FD_MAXBODY]; /* deepest dof on the path root..body, -1 if none */
  int pathadr[FD_MAXBODY], pathnum[FD_MAXBODY]; /* the dofs moving a body: path[pathadr..] */
  unsigned char path[FD_MAXBODY * FD_MAXDOF];
  int siteadr[FD_MAXBODY], sitenum[FD_MAXBODY];
  /* traversal orders of bodies 1..nbody-1: down = by depth (parents first), up = by height
   * (children first); consecutive bodies then tend to be independent, so their dependency
   * chains overlap in the processor */
  int down[FD_MAXBODY], up[FD_MAXBODY];
  unsigned char has_quat[FD_MAXBODY], has_iquat[FD_MAXBODY];
  _Alignas(64) double pos[FD_MAXBODY][3];
  double rot[FD_MAXBODY][9];     /* body_quat as a row-major matrix */
  double ipos[FD_MAXBODY][3];
  double irot[FD_MAXBODY][9];    /* body_iquat as a matrix */
  double mass[FD_MAXBODY];
  double inertia[FD_MAXBODY][3]; /* principal, in the ipos/iquat frame */
  /* joints = dofs (all 1-DOF, so joint j is dof j and qpos j) */
  unsigned char slide[FD_MAXDOF];
  unsigned char axkind[FD_MAXDOF];    /* AX_X/Y/Z: the local axis is +-unit vector */
  unsigned char jpos_zero[FD_MAXDOF];
  unsigned char pred_world[FD_MAXDOF]; /* the link before this dof is the world */
  double axsign[FD_MAXDOF];
  double axis[FD_MAXDOF][3];
  double jpos[FD_MAXDOF][3];
  _Alignas(16) double qpos0[FD_MAXDOF];
  double armature[FD_MAXDOF];
  int dparent[FD_MAXDOF];
#ifdef FASTDYN_CRBA
  int dbody[FD_MAXDOF], depth[FD_MAXDOF], rowadr[FD_MAXDOF];
  int chain[FD_MAXROW]; /* chain[rowadr[i] + e]: ancestor of dof i at depth e */
#endif
  /* site positions in their body's frame; within a body, consecutive pairs (A, B) are
   * stored interleaved as A0 B0 A1 B1 A2 B2, a last odd one as is */
  _Alignas(64) double site_local[];
};

struct fd_data {
  const fd_model *fm; /* the model it was made for (fd_com reads the masses) */
  uint64_t locked;    /* dofs held (bit j): welded in fd_accelerations, qacc_j = 0 */
  /* kinematics */
  _Alignas(64) double xmat[FD_MAXBODY][9];
  _Alignas(64) double xpos[FD_MAXBODY][3];
  _Alignas(64) double xipos[FD_MAXBODY][3];
  _Alignas(64) double xaxis[FD_MAXDOF][3];
  _Alignas(64) double xanchor[FD_MAXDOF][3];
  _Alignas(64) double ref[4];          /* the point spatial vectors are taken about */
  _Alignas(64) double S[FD_MAXDOF][6]; /* motion subspace [w; v at ref] */
  _Alignas(64) double vel[FD_MAXBODY][6];
  _Alignas(64) double qvel[FD_MAXDOF];
  _Alignas(64) double sn[FD_MAXDOF + 2], cs[FD_MAXDOF + 2]; /* of the hinge angles */
  /* dynamics */
  _Alignas(64) double acc[FD_MAXBODY][6];
  _Alignas(64) double cb[FD_MAXDOF][6];  /* velocity-product acceleration of each dof */
  /* articulated-body algorithm: 6x6 articulated inertias (row-major, 3 pairs a row) and
   * bias forces per body; per dof U = IA S, 1 / D, u - U'c */
  _Alignas(64) v2d IA[FD_MAXBODY][18];
  _Alignas(64) v2d pA[FD_MAXBODY][3];
  _Alignas(64) v2d U[FD_MAXDOF][3];
  _Alignas(64) double invD[FD_MAXDOF];
  _Alignas(64) double uu[FD_MAXDOF];
#ifdef FASTDYN_CRBA
  _Alignas(64) double I[FD_MAXBODY][10]; /* m, h = m c, I about ref (xx yy zz xy xz yz) */
  _Alignas(64) double Ic[FD_MAXBODY][10];
  _Alignas(64) double frc[FD_MAXBODY][6];
  _Alignas(64) double tau[FD_MAXDOF];
  _Alignas(64) double M[FD_MAXROW];
#endif
  _Alignas(64) double site_xpos[]; /* nsite x 3 */
};

/* ------------------------------------------------------------------ small helpers */

static inline void cross3(double r[3], const double a[3], const double b[3]) {
  double x = a[1] * b[2] - a[2] * b[1];
  double y = a[2] * b[0] - a[0] * b[2];
  double z = a[0] * b[1] - a[1] * b[0];
  r[0] = x;
  r[1] = y;
  r[2] = z;
}
static inline double dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline double dot6(const double a[6], const double b[6]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5];
}
static inline void matmul(double C[9], const double A[9], const double B[9]) {
  double T[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      T[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
  memcpy(C, T, sizeof T);
}
static void quat2mat(double R[9], const double q[4]) {
  double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  R[0] = w * w + x * x - y * y - z * z;
  R[1] = 2 * (x * y - w * z);
  R[2] = 2 * (x * z + w * y);
  R[3] = 2 * (x * y + w * z);
  R[4] = w * w - x * x + y * y - z * z;
  R[5] = 2 * (y * z - w * x);
  R[6] = 2 * (x * z - w * y);
  R[7] = 2 * (y * z + w * x);
  R[8] = w * w - x * x - y * y + z * z;
}
static int quat_is_identity(const double q[4]) {
  return q[0] == 1 && q[1] == 0 && q[2] == 0 && q[3] == 0;
}

/* spatial inertia (10 numbers) times motion [w; v]: [I w + h x v; m v - h x w] */
static inline void inertia_mul(double r[6], const double I[10], const double m[6]) {
  const double *h = I + 1, *J = I + 4, *w = m, *v = m + 3;
  r[0] = J[0] * w[0] + J[3] * w[1] + J[4] * w[2] + h[1] * v[2] - h[2] * v[1];
  r[1] = J[3] * w[0] + J[1] * w[1] + J[5] * w[2] + h[2] * v[0] - h[0] * v[2];
  r[2] = J[4] * w[0] + J[5] * w[1] + J[2] * w[2] + h[0] * v[1] - h[1] * v[0];
  r[3] = I[0] * v[0] - h[1] * w[2] + h[2] * w[1];
  r[4] = I[0] * v[1] - h[2] * w[0] + h[0] * w[2];
  r[5] = I[0] * v[2] - h[0] * w[1] + h[1] * w[0];
}
/* ------------------------------------------------------------------ setup */

const char *fd_model_why(const mjModel *m) {
  if (!m) return "no model";
  for (int j = 0; j < m->njnt; j++)
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE)
      return "a free or ball joint (only hinges and slides are supported)";
  if (m->nmocap > 0) return "mocap bodies";
  if (m->nbody < 2) return "no bodies";
  if (m->nbody > FD_MAXBODY) return "more bodies than FD_MAXBODY";
  if (m->nv > FD_MAXDOF) return "more dofs than FD_MAXDOF";
  if (m->nq != m->nv || m->njnt != m->nv) return "joint, qpos and dof counts differ";
  for (int j = 0; j < m->njnt; j++)
    if (m->jnt_qposadr[j] != j || m->jnt_dofadr[j] != j) return "unexpected joint addresses";
  for (int b = 1; b < m->nbody; b++) {
    if (m->body_parentid[b] >= b) return "bodies not in topological order";
    if (m->body_jntnum[b] != m->body_dofnum[b]) return "joint and dof counts differ";
    if (m->body_jntnum[b] > 0 && m->body_jntadr[b] != m->body_dofadr[b])
      return "unexpected dof addresses";
  }
  for (int j = 1; j < m->njnt; j++)
    if (m->jnt_bodyid[j] < m->jnt_bodyid[j - 1]) return "joints not in body order";
  for (int s = 1; s < m->nsite; s++)
    if (m->site_bodyid[s] < m->site_bodyid[s - 1]) return "sites not in body order";
  return NULL;
}

fd_model *fd_model_make(const mjModel *m) {
  if (fd_model_why(m)) return NULL;
  size_t size = sizeof(fd_model) + sizeof(double) * 3 * (size_t)m->nsite;
  size = (size + 63) / 64 * 64;
  fd_model *fm = aligned_alloc(64, size);
  if (!fm) return NULL;
  memset(fm, 0, size);
  fm->nbody = m->nbody;
  fm->ndof = m->nv;
  fm->nsite = m->nsite;
  if (!(m->opt.disableflags & mjDSBL_GRAVITY))
    for (int k = 0; k < 3; k++) fm->gravity[k] = m->opt.gravity[k];
  for (int b = 0; b < m->nbody; b++) {
    fm->parent[b] = b ? m->body_parentid[b] : -1;
    fm->dofadr[b] = m->body_dofadr[b];
    fm->dofnum[b] = m->body_dofnum[b];
    fm->lastdof[b] = b == 0 ? -1
                     : m->body_dofnum[b] ? m->body_dofadr[b] + m->body_dofnum[b] - 1
                                         : fm->lastdof[m->body_parentid[b]];
    fm->has_quat[b] = !quat_is_identity(m->body_quat + 4 * b);
    fm->has_iquat[b] = !quat_is_identity(m->body_iquat + 4 * b);
    memcpy(fm->pos[b], m->body_pos + 3 * b, sizeof(double) * 3);
    quat2mat(fm->rot[b], m->body_quat + 4 * b);
    memcpy(fm->ipos[b], m->body_ipos + 3 * b, sizeof(double) * 3);
    quat2mat(fm->irot[b], m->body_iquat + 4 * b);
    fm->mass[b] = m->body_mass[b];
    memcpy(fm->inertia[b], m->body_inertia + 3 * b, sizeof(double) * 3);
    if (b) fm->totalmass += m->body_mass[b];
  }
  {
    int depth[FD_MAXBODY] = {0}, height[FD_MAXBODY] = {0}, k = 0;
    for (int b = 1; b < m->nbody; b++) depth[b] = depth[m->body_parentid[b]] + 1;
    for (int b = m->nbody - 1; b >= 1; b--) {
      int p = m->body_parentid[b];
      if (p > 0 && height[p] < height[b] + 1) height[p] = height[b] + 1;
    }
    for (int d = 1; d < m->nbody; d++)
      for (int b = 1; b < m->nbody; b++)
        if (depth[b] == d) fm->down[k++] = b;
    k = 0;
    for (int h = 0; h < m->nbody; h++)
      for (int b = 1; b < m->nbody; b++)
        if (height[b] == h) fm->up[k++] = b;
  }
  for (int b = 0, k = 0; b < m->nbody; b++) {
    fm->pathadr[b] = k;
    for (int j = fm->lastdof[b]; j >= 0; j = m->dof_parentid[j]) fm->path[k++] = j;
    fm->pathnum[b] = k - fm->pathadr[b];
  }
  for (int s = m->nsite - 1; s >= 0; s--) {
    int b = m->site_bodyid[s];
    fm->siteadr[b] = s;
    fm->sitenum[b]++;
  }
  for (int b = 0; b < m->nbody; b++) {
    const double *l = m->site_pos + 3 * fm->siteadr[b];
    double *o = fm->site_local + 3 * fm->siteadr[b];
    int s = 0;
    for (; s + 1 < fm->sitenum[b]; s += 2, l += 6, o += 6)
      for (int k = 0; k < 3; k++) {
        o[2 * k] = l[k];
        o[2 * k + 1] = l[3 + k];
      }
    if (s < fm->sitenum[b]) memcpy(o, l, sizeof(double) * 3);
  }
  for (int j = 0; j < m->nv; j++) {
    const double *a = m->jnt_axis + 3 * j;
    fm->slide[j] = m->jnt_type[j] == mjJNT_SLIDE;
    fm->axkind[j] = AX_GEN;
    fm->axsign[j] = 1;
    for (int k = 0; k < 3; k++) {
      int i1 = (k + 1) % 3, i2 = (k + 2) % 3;
      if (a[i1] == 0 && a[i2] == 0 && fabs(a[k]) == 1) {
        fm->axkind[j] = k;
        fm->axsign[j] = a[k];
      }
    }
    memcpy(fm->axis[j], a, sizeof(double) * 3);
    memcpy(fm->jpos[j], m->jnt_pos + 3 * j, sizeof(double) * 3);
    fm->jpos_zero[j] =
        m->jnt_pos[3 * j] == 0 && m->jnt_pos[3 * j + 1] == 0 && m->jnt_pos[3 * j + 2] == 0;
    fm->qpos0[j] = m->qpos0[j];
    fm->armature[j] = m->dof_armature[j];
    fm->dparent[j] = m->dof_parentid[j];
    const int b = m->dof_bodyid[j];
    fm->pred_world[j] = j == m->body_dofadr[b] && m->body_parentid[b] == 0;
#ifdef FASTDYN_CRBA
    fm->dbody[j] = b;
    int p = fm->dparent[j];
    fm->depth[j] = p < 0 ? 0 : fm->depth[p] + 1;
    fm->rowadr[j] = j ? fm->rowadr[j - 1] + fm->depth[j - 1] + 1 : 0;
    if (p >= 0)
      memcpy(fm->chain + fm->rowadr[j], fm->chain + fm->rowadr[p],
             sizeof(int) * (fm->depth[p] + 1));
    fm->chain[fm->rowadr[j] + fm->depth[j]] = j;
#endif
  }
  return fm;
}

void fd_model_free(fd_model *fm) { free(fm); }

static inline void body_sites(const double *restrict l, double *restrict o, int ns,
                              const double R[9], const double x[3]);

void fd_set_locked(fd_data *fd, uint64_t mask) { fd->locked = mask; }

fd_data *fd_data_make(const fd_model *fm) {
  if (!fm) return NULL;
  size_t size = sizeof(fd_data) + sizeof(double) * 3 * (size_t)fm->nsite;
  size = (size + 63) / 64 * 64;
  fd_data *fd = aligned_alloc(64, size);
  if (!fd) return NULL;
  memset(fd, 0, size);
  fd->fm = fm;
  for (int b = 0; b < FD_MAXBODY; b++) fd->xmat[b][0] = fd->xmat[b][4] = fd->xmat[b][8] = 1;
  /* sites on the world body never move */
  body_sites(fm->site_local + 3 * fm->siteadr[0], fd->site_xpos + 3 * fm->siteadr[0],
             fm->sitenum[0], fd->xmat[0], fd->xpos[0]);
  return fd;
}

void fd_data_free(fd_data *fd) { free(fd); }

/* ------------------------------------------------------------------ kinematics */

/* sin and cos of a pair: Cody-Waite reduction by pi/2 and the fdlibm kernel polynomials on
 * [-pi/4, pi/4] (error about 1e-16); libm beyond |x| = 1e5 */
static inline void sincos2(v2d xv, double *s, double *c) {
  const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
               S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
               S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
               C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
               C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double TWO_OVER_PI = 6.36619772367581382433e-01;
  const double PIO2_1 = 1.57079632673412561417e+00, PIO2_1T = 6.07710050650619224932e-11;
  const double MAGIC = 6755399441055744.0; /* 1.5 * 2^52: adding it rounds to an integer */
  const v2d ax = (v2d)((v2u)xv & 0x7fffffffffffffffULL);
  const v2u big = (v2u)(ax > 1e5); /* NaN goes on and comes out NaN */
  if (big[0] | big[1]) {
    for (int k = 0; k < 2; k++) {
      s[k] = sin(xv[k]);
      c[k] = cos(xv[k]);
    }
    return;
  }
  const v2d t = xv * TWO_OVER_PI + MAGIC;
  const v2d k = t - MAGIC;
  const v2d r = (xv - k * PIO2_1) - k * PIO2_1T;
  const v2d z = r * r, z2 = z * z;
  /* Estrin-like split of the polynomials: shorter dependency chains */
  const v2d ps = (S2 + z * S3) + z2 * ((S4 + z * S5) + z2 * S6);
  const v2d pc = (C1 + z * C2) + z2 * ((C3 + z * C4) + z2 * (C5 + z * C6));
  const v2d sp = r + r * z * (S1 + z * ps);
  const v2d cp = 1.0 - (0.5 * z - z2 * pc);
  const v2u q = (v2u)t; /* the integer k (mod 2^51) sits in the low mantissa bits */
  const v2u swap = -(q & 1), si = (v2u)sp, ci = (v2u)cp;
  v2u so = (si & ~swap) | (ci & swap), co = (ci & ~swap) | (si & swap);
  so ^= (q & 2) << 62;
  co ^= ((q + 1) & 2) << 62;
  st(s, (v2d)so);
  st(c, (v2d)co);
}

/* world positions of a body's sites: o = x + R l, two sites at a time */
static inline void body_sites(const double *restrict l, double *restrict o, int ns,
                              const double R[9], const double x[3]) {
  /* R and x are passed by value (a local copy): reading them back from the stores that
   * just wrote xmat and xpos would stall on store forwarding */
  const v2d c0 = {R[0], R[3]}, c1 = {R[1], R[4]}, c2 = {R[2], R[5]};
  const v2d z0 = {R[6], R[0]}, z1 = {R[7], R[1]}, z2 = {R[8], R[2]};
  const v2d y0 = {R[3], R[6]}, y1 = {R[4], R[7]}, y2 = {R[5], R[8]};
  const v2d xy = {x[0], x[1]}, zx = {x[2], x[0]}, yz = {x[1], x[2]};
  int s = 0;
  for (; s + 1 < ns; s += 2, l += 6, o += 6) {
    st(o, xy + (c0 * bc(l[0]) + c1 * bc(l[2])) + c2 * bc(l[4]));
    st(o + 2, zx + (z0 * ld(l) + z1 * ld(l + 2)) + z2 * ld(l + 4));
    st(o + 4, yz + (y0 * bc(l[1]) + y1 * bc(l[3])) + y2 * bc(l[5]));
  }
  if (s < ns) {
    st(o, xy + (c0 * bc(l[0]) + c1 * bc(l[1])) + c2 * bc(l[2]));
    o[2] = x[2] + R[6] * l[0] + R[7] * l[1] + R[8] * l[2];
  }
}

/* R = R * Rot(u, th) for a general unit axis u */
static void rotate_general(double R[9], const double u[3], double s, double c) {
  double t = 1 - c, Q[9];
  Q[0] = c + t * u[0] * u[0];
  Q[1] = t * u[0] * u[1] - s * u[2];
  Q[2] = t * u[0] * u[2] + s * u[1];
  Q[3] = t * u[0] * u[1] + s * u[2];
  Q[4] = c + t * u[1] * u[1];
  Q[5] = t * u[1] * u[2] - s * u[0];
  Q[6] = t * u[0] * u[2] - s * u[1];
  Q[7] = t * u[1] * u[2] + s * u[0];
  Q[8] = c + t * u[2] * u[2];
  matmul(R, R, Q);
}

/* columns i and j of R (9 scalars r0..r8) turn by (s, c): R * Rot(e_k, th), (k, i, j)
 * cyclic */
#define ROT2(a, b, s, c)                  \
  do {                                    \
    const double a_ = a, b_ = b;          \
    a = c * a_ + s * b_;                  \
    b = c * b_ - s * a_;                  \
  } while (0)

void fd_kinematics(const fd_model *restrict fm, fd_data *restrict fd,
                   const double *restrict qpos, const double *restrict qvel) {
  const int nb = fm->nbody, n = fm->ndof;
  int j = 0;
  for (; j + 1 < n; j += 2) sincos2(ld(qpos + j) - ld(fm->qpos0 + j), fd->sn + j, fd->cs + j);
  if (j < n) sincos2((v2d){qpos[j] - fm->qpos0[j], 0}, fd->sn + j, fd->cs + j);
  memcpy(fd->qvel, qvel, sizeof(double) * n);
  for (int b = 1; b < nb; b++) {
    const int p = fm->parent[b];
    double r0, r1, r2, r3, r4, r5, r6, r7, r8, x0, x1, x2;
    {
      const double *Rp = p ? fd->xmat[p] : fm->rot[b], *bp = fm->pos[b];
      if (p) {
        const double *xp = fd->xpos[p];
        x0 = xp[0] + Rp[0] * bp[0] + Rp[1] * bp[1] + Rp[2] * bp[2];
        x1 = xp[1] + Rp[3] * bp[0] + Rp[4] * bp[1] + Rp[5] * bp[2];
        x2 = xp[2] + Rp[6] * bp[0] + Rp[7] * bp[1] + Rp[8] * bp[2];
      } else {
        x0 = bp[0], x1 = bp[1], x2 = bp[2];
      }
      double T[9];
      if (p && fm->has_quat[b]) {
        matmul(T, Rp, fm->rot[b]);
        Rp = T;
      }
      r0 = Rp[0], r1 = Rp[1], r2 = Rp[2], r3 = Rp[3], r4 = Rp[4], r5 = Rp[5], r6 = Rp[6],
      r7 = Rp[7], r8 = Rp[8];
    }
    const int j0 = fm->dofadr[b], j1 = j0 + fm->dofnum[b];
    for (int j = j0; j < j1; j++) {
      double *ax = fd->xaxis[j], *an = fd->xanchor[j];
      const int k = fm->axkind[j];
      const double sg = fm->axsign[j];
      switch (k) {
        case AX_X: ax[0] = sg * r0, ax[1] = sg * r3, ax[2] = sg * r6; break;
        case AX_Y: ax[0] = sg * r1, ax[1] = sg * r4, ax[2] = sg * r7; break;
        case AX_Z: ax[0] = sg * r2, ax[1] = sg * r5, ax[2] = sg * r8; break;
        default: {
          const double *u = fm->axis[j];
          ax[0] = r0 * u[0] + r1 * u[1] + r2 * u[2];
          ax[1] = r3 * u[0] + r4 * u[1] + r5 * u[2];
          ax[2] = r6 * u[0] + r7 * u[1] + r8 * u[2];
        }
      }
      const double *jp = fm->jpos[j];
      const int off = !fm->jpos_zero[j];
      if (off) {
        an[0] = x0 + r0 * jp[0] + r1 * jp[1] + r2 * jp[2];
        an[1] = x1 + r3 * jp[0] + r4 * jp[1] + r5 * jp[2];
        an[2] = x2 + r6 * jp[0] + r7 * jp[1] + r8 * jp[2];
      } else {
        an[0] = x0, an[1] = x1, an[2] = x2;
      }
      if (fm->slide[j]) {
        const double th = qpos[j] - fm->qpos0[j];
        x0 += ax[0] * th, x1 += ax[1] * th, x2 += ax[2] * th;
        continue;
      }
      const double s = sg * fd->sn[j], c = fd->cs[j];
      switch (k) {
        case AX_X: ROT2(r1, r2, s, c); ROT2(r4, r5, s, c); ROT2(r7, r8, s, c); break;
        case AX_Y: ROT2(r2, r0, s, c); ROT2(r5, r3, s, c); ROT2(r8, r6, s, c); break;
        case AX_Z: ROT2(r0, r1, s, c); ROT2(r3, r4, s, c); ROT2(r6, r7, s, c); break;
        default: {
          double T[9] = {r0, r1, r2, r3, r4, r5, r6, r7, r8};
          rotate_general(T, fm->axis[j], fd->sn[j], c);
          r0 = T[0], r1 = T[1], r2 = T[2], r3 = T[3], r4 = T[4], r5 = T[5], r6 = T[6],
          r7 = T[7], r8 = T[8];
        }
      }
      if (off) {
        x0 = an[0] - (r0 * jp[0] + r1 * jp[1] + r2 * jp[2]);
        x1 = an[1] - (r3 * jp[0] + r4 * jp[1] + r5 * jp[2]);
        x2 = an[2] - (r6 * jp[0] + r7 * jp[1] + r8 * jp[2]);
      }
    }
    double *R = fd->xmat[b], *x = fd->xpos[b];
    R[0] = r0, R[1] = r1, R[2] = r2, R[3] = r3, R[4] = r4, R[5] = r5, R[6] = r6, R[7] = r7,
    R[8] = r8;
    x[0] = x0, x[1] = x1, x[2] = x2;
    const double *ip = fm->ipos[b];
    double *xi = fd->xipos[b];
    xi[0] = x0 + r0 * ip[0] + r1 * ip[1] + r2 * ip[2];
    xi[1] = x1 + r3 * ip[0] + r4 * ip[1] + r5 * ip[2];
    xi[2] = x2 + r6 * ip[0] + r7 * ip[1] + r8 * ip[2];
    const int s0 = fm->siteadr[b];
    {
      const double Rl[9] = {r0, r1, r2, r3, r4, r5, r6, r7, r8}, xl[3] = {x0, x1, x2};
      body_sites(fm->site_local + 3 * s0, fd->site_xpos + 3 * s0, fm->sitenum[b], Rl, xl);
    }
    /* motion subspaces about ref and the body's velocity */
    if (b == 1) fd->ref[0] = x0, fd->ref[1] = x1, fd->ref[2] = x2;
    const double *vp = fd->vel[p];
    double w0 = vp[0], w1 = vp[1], w2 = vp[2], v0 = vp[3], v1 = vp[4], v2 = vp[5];
    for (int j = j0; j < j1; j++) {
      double *S = fd->S[j];
      const double *ax = fd->xaxis[j], qd = qvel[j];
      double l0, l1, l2;
      if (fm->slide[j]) {
        S[0] = S[1] = S[2] = 0;
        l0 = ax[0], l1 = ax[1], l2 = ax[2];
      } else {
        const double *an = fd->xanchor[j];
        const double d0 = an[0] - fd->ref[0], d1 = an[1] - fd->ref[1], d2 = an[2] - fd->ref[2];
        S[0] = ax[0], S[1] = ax[1], S[2] = ax[2];
        l0 = d1 * ax[2] - d2 * ax[1];
        l1 = d2 * ax[0] - d0 * ax[2];
        l2 = d0 * ax[1] - d1 * ax[0];
        w0 += ax[0] * qd, w1 += ax[1] * qd, w2 += ax[2] * qd;
      }
      S[3] = l0, S[4] = l1, S[5] = l2;
      v0 += l0 * qd, v1 += l1 * qd, v2 += l2 * qd;
    }
    double *V = fd->vel[b];
    V[0] = w0, V[1] = w1, V[2] = w2, V[3] = v0, V[4] = v1, V[5] = v2;
  }
}

const double *fd_site_pos(const fd_data *fd, int site) { return fd->site_xpos + 3 * site; }
const double *fd_body_xpos(const fd_data *fd, int body) { return fd->xpos[body]; }
const double *fd_body_xmat(const fd_data *fd, int body) { return fd->xmat[body]; }
const double *fd_body_xipos(const fd_data *fd, int body) { return fd->xipos[body]; }
const double *fd_joint_axis(const fd_data *fd, int jnt) { return fd->xaxis[jnt]; }
const double *fd_joint_anchor(const fd_data *fd, int jnt) { return fd->xanchor[jnt]; }
const double *fd_site_pos_all(const fd_data *fd) { return fd->site_xpos; }
const double *fd_joint_axis_all(const fd_data *fd) { return &fd->xaxis[0][0]; }
const double *fd_joint_anchor_all(const fd_data *fd) { return &fd->xanchor[0][0]; }

void fd_body_angvel(const fd_data *fd, int body, double w[3]) {
  memcpy(w, fd->vel[body], sizeof(double) * 3);
}

void fd_point_velocity(const fd_data *fd, int body, const double p[3], double v[3]) {
  const double *V = fd->vel[body];
  const double r[3] = {p[0] - fd->ref[0], p[1] - fd->ref[1], p[2] - fd->ref[2]};
  v[0] = V[3] + V[1] * r[2] - V[2] * r[1];
  v[1] = V[4] + V[2] * r[0] - V[0] * r[2];
  v[2] = V[5] + V[0] * r[1] - V[1] * r[0];
}

void fd_com(const fd_data *fd, double com[3], double vcom[3]) {
  const fd_model *fm = fd->fm;
  double c[3] = {0, 0, 0}, p[3] = {0, 0, 0};
  for (int b = 1; b < fm->nbody; b++) {
    const double m = fm->mass[b], *V = fd->vel[b];
    const double r[3] = {fd->xipos[b][0] - fd->ref[0], fd->xipos[b][1] - fd->ref[1],
                         fd->xipos[b][2] - fd->ref[2]};
    double t[3];
    cross3(t, V, r);
    for (int k = 0; k < 3; k++) {
      c[k] += m * r[k];
      p[k] += m * (V[3 + k] + t[k]);
    }
  }
  const double inv = fm->totalmass > 0 ? 1.0 / fm->totalmass : 0.0;
  for (int k = 0; k < 3; k++) {
    com[k] = fd->ref[k] + c[k] * inv;
    vcom[k] = p[k] * inv;
  }
}

/* ------------------------------------------------------------------ forces */

void fd_point_force(const fd_model *fm, const fd_data *fd, int body, const double f[3],
                    const double p[3], double *qfrc) {
  const double r[3] = {p[0] - fd->ref[0], p[1] - fd->ref[1], p[2] - fd->ref[2]};
  const v2d w0 = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2]};
  const v2d w1 = {r[0] * f[1] - r[1] * f[0], f[0]};
  const v2d w2 = {f[1], f[2]};
  const unsigned char *path = fm->path + fm->pathadr[body];
  for (int k = 0, n = fm->pathnum[body]; k < n; k++) {
    const int j = path[k];
    const double *S = fd->S[j];
    qfrc[j] += hsum(ld(S) * w0 + ld(S + 2) * w1 + ld(S + 4) * w2);
  }
}

/* ------------------------------------------------------------------ dynamics */

/* spatial inertia of body b about ref, world frame, as 10 numbers:
 * m, h = m c (c = COM - ref), I about ref (xx yy zz xy xz yz) */
static inline void body_inertia(const fd_model *fm, const fd_data *fd, int b, double I[10]) {
  double Rb[9];
  const double *R = fd->xmat[b];
  if (fm->has_iquat[b]) {
    matmul(Rb, fd->xmat[b], fm->irot[b]);
    R = Rb;
  }
  const double *d = fm->inertia[b], m = fm->mass[b];
  const double c[3] = {fd->xipos[b][0] - fd->ref[0], fd->xipos[b][1] - fd->ref[1],
                       fd->xipos[b][2] - fd->ref[2]};
  const double mc[3] = {m * c[0], m * c[1], m * c[2]};
  /* R diag(d) R^T + m (|c|^2 E - c c^T) */
  const double a0 = d[0] * R[0], a1 = d[1] * R[1], a2 = d[2] * R[2];
  const double b0 = d[0] * R[3], b1 = d[1] * R[4], b2 = d[2] * R[5];
  I[0] = m;
  I[1] = mc[0];
  I[2] = mc[1];
  I[3] = mc[2];
  I[4] = a0 * R[0] + a1 * R[1] + a2 * R[2] + mc[1] * c[1] + mc[2] * c[2];
  I[5] = b0 * R[3] + b1 * R[4] + b2 * R[5] + mc[0] * c[0] + mc[2] * c[2];
  I[6] = d[0] * R[6] * R[6] + d[1] * R[7] * R[7] + d[2] * R[8] * R[8] + mc[0] * c[0] +
         mc[1] * c[1];
  I[7] = a0 * R[3] + a1 * R[4] + a2 * R[5] - mc[0] * c[1];
  I[8] = a0 * R[6] + a1 * R[7] + a2 * R[8] - mc[0] * c[2];
  I[9] = b0 * R[6] + b1 * R[7] + b2 * R[8] - mc[1] * c[2];
}

#ifndef FASTDYN_CRBA
/* X = A x for the symmetric 6x6 A (rows of 3 pairs): the sum of A's rows weighted by x */
static inline void mat6_vec(const v2d *restrict A, const double *x, v2d X[3]) {
  v2d p0[3], p1[3], p2[3];
#pragma GCC unroll 3
  for (int r = 0; r < 3; r++) {
    const v2d *a = A + 6 * r, *e = A + 6 * r + 3;
    const v2d s0 = bc(x[2 * r]), s1 = bc(x[2 * r + 1]);
    p0[r] = a[0] * s0 + e[0] * s1, p1[r] = a[1] * s0 + e[1] * s1, p2[r] = a[2] * s0 + e[2] * s1;
  }
  X[0] = p0[0] + (p0[1] + p0[2]), X[1] = p1[0] + (p1[1] + p1[2]);
  X[2] = p2[0] + (p2[1] + p2[2]);
}
/* X = A x and Y = A y in one sweep over A */
static inline void mat6_vec2(const v2d *restrict A, const double *x, const double *y, v2d X[3],
                             v2d Y[3]) {
  v2d p0[3], p1[3], p2[3], q0[3], q1[3], q2[3];
#pragma GCC unroll 3
  for (int r = 0; r < 3; r++) {
    const v2d *a = A + 6 * r, *e = A + 6 * r + 3;
    const v2d s0 = bc(x[2 * r]), s1 = bc(x[2 * r + 1]);
    const v2d k0 = bc(y[2 * r]), k1 = bc(y[2 * r + 1]);
    p0[r] = a[0] * s0 + e[0] * s1, p1[r] = a[1] * s0 + e[1] * s1, p2[r] = a[2] * s0 + e[2] * s1;
    q0[r] = a[0] * k0 + e[0] * k1, q1[r] = a[1] * k0 + e[1] * k1, q2[r] = a[2] * k0 + e[2] * k1;
  }
  X[0] = p0[0] + (p0[1] + p0[2]), X[1] = p1[0] + (p1[1] + p1[2]);
  X[2] = p2[0] + (p2[1] + p2[2]);
  Y[0] = q0[0] + (q0[1] + q0[2]), Y[1] = q1[0] + (q1[1] + q1[2]);
  Y[2] = q2[0] + (q2[1] + q2[2]);
}

void fd_accelerations(const fd_model *restrict fm, fd_data *restrict fd,
                      const double *qfrc, double *qacc) {
  const int nb = fm->nbody;
  /* pass 1, root to leaves: velocity-product accelerations c_j = v x (S_j qd_j) with v the
   * velocity of the link before the joint; body inertias; bias forces v x* I v */
  for (int i = 0; i < nb - 1; i++) {
    const int b = fm->down[i];
    const double *vp = fd->vel[fm->parent[b]];
    double w0 = vp[0], w1 = vp[1], w2 = vp[2], v0 = vp[3], v1 = vp[4], v2 = vp[5];
    const int j0 = fm->dofadr[b], j1 = j0 + fm->dofnum[b];
    for (int j = j0; j < j1; j++) {
      const double *S = fd->S[j], qd = fd->qvel[j];
      const double a0 = S[0] * qd, a1 = S[1] * qd, a2 = S[2] * qd;
      const double l0 = S[3] * qd, l1 = S[4] * qd, l2 = S[5] * qd;
      /* [w x a; w x l + v x a] */
      const v2d c0 = {w1 * a2 - w2 * a1, w2 * a0 - w0 * a2};
      const v2d c1 = {w0 * a1 - w1 * a0, (w1 * l2 - w2 * l1) + (v1 * a2 - v2 * a1)};
      const v2d c2 = {(w2 * l0 - w0 * l2) + (v2 * a0 - v0 * a2),
                      (w0 * l1 - w1 * l0) + (v0 * a1 - v1 * a0)};
      double *c = fd->cb[j];
      st(c, c0), st(c + 2, c1), st(c + 4, c2);
      w0 += a0, w1 += a1, w2 += a2, v0 += l0, v1 += l1, v2 += l2;
    }
    double I[10];
    body_inertia(fm, fd, b, I);
    const double m = I[0], h0 = I[1], h1 = I[2], h2 = I[3];
    const double Jxx = I[4], Jyy = I[5], Jzz = I[6], Jxy = I[7], Jxz = I[8], Jyz = I[9];
    v2d *A = fd->IA[b];
    A[0] = (v2d){Jxx, Jxy}, A[1] = (v2d){Jxz, 0}, A[2] = (v2d){-h2, h1};
    A[3] = (v2d){Jxy, Jyy}, A[4] = (v2d){Jyz, h2}, A[5] = (v2d){0, -h0};
    A[6] = (v2d){Jxz, Jyz}, A[7] = (v2d){Jzz, -h1}, A[8] = (v2d){h0, 0};
    A[9] = (v2d){0, h2}, A[10] = (v2d){-h1, m}, A[11] = (v2d){0, 0};
    A[12] = (v2d){-h2, 0}, A[13] = (v2d){h0, 0}, A[14] = (v2d){m, 0};
    A[15] = (v2d){h1, -h0}, A[16] = (v2d){0, 0}, A[17] = (v2d){0, m};
    /* momentum I v = [n; f], then v x* [n; f] = [w x n + v x f; w x f] */
    const double n0 = Jxx * w0 + Jxy * w1 + Jxz * w2 + h1 * v2 - h2 * v1;
    const double n1 = Jxy * w0 + Jyy * w1 + Jyz * w2 + h2 * v0 - h0 * v2;
    const double n2 = Jxz * w0 + Jyz * w1 + Jzz * w2 + h0 * v1 - h1 * v0;
    const double f0 = m * v0 - h1 * w2 + h2 * w1;
    const double f1 = m * v1 - h2 * w0 + h0 * w2;
    const double f2 = m * v2 - h0 * w1 + h1 * w0;
    v2d *P = fd->pA[b];
    P[0] = (v2d){(w1 * n2 - w2 * n1) + (v1 * f2 - v2 * f1),
                 (w2 * n0 - w0 * n2) + (v2 * f0 - v0 * f2)};
    P[1] = (v2d){(w0 * n1 - w1 * n0) + (v0 * f1 - v1 * f0), w1 * f2 - w2 * f1};
    P[2] = (v2d){w2 * f0 - w0 * f2, w0 * f1 - w1 * f0};
  }
  /* pass 2, leaves to root: project the articulated inertia through each joint,
   *   U = IA S, D = S'U, u = tau - S'pA, IA' = IA - U U'/D, pA' = pA + IA' c + U u/D,
   * with IA' c = IA c - U (U'c)/D.  Within a body, the next joint's U' = IA' S' is formed
   * as IA S' - U (U'S')/D, so the matrix products need not wait for the division (the
   * latency chain is D, 1/D, U'); the last projection adds straight into the parent. */
  for (int i = 0; i < nb - 1; i++) {
    const int b = fm->up[i], p = fm->parent[b], nd = fm->dofnum[b];
    v2d *restrict A = fd->IA[b];
    v2d P0 = fd->pA[b][0], P1 = fd->pA[b][1], P2 = fd->pA[b][2];
    if (nd == 0) {
      if (p > 0) {
        for (int k = 0; k < 18; k++) fd->IA[p][k] += A[k];
        fd->pA[p][0] += P0, fd->pA[p][1] += P1, fd->pA[p][2] += P2;
      }
      continue;
    }
    v2d *restrict Ap = fd->IA[p]; /* the world's slot is never written: see pred_world */
    const int j0 = fm->dofadr[b];
    int j = j0 + nd - 1;
    v2d Y[3];
    mat6_vec(A, fd->S[j], Y);
    for (;; j--) {
      if (fd->locked >> j & 1) {
        /* a held dof: the joint is welded, so the articulated inertia passes through it
         * unprojected and the bias force gains only IA c (no U u / D); pass 3 then gives
         * qacc_j = 0 from U = 0, 1/D = 0, u = 0 */
        const double *cd = fd->cb[j];
        fd->U[j][0] = fd->U[j][1] = fd->U[j][2] = (v2d){0, 0};
        fd->invD[j] = 0.0;
        fd->uu[j] = 0.0;
        if (fm->pred_world[j]) break;
        v2d W[3];
        mat6_vec(A, cd, W);
        P0 += W[0], P1 += W[1], P2 += W[2];
        if (j > j0) {
          mat6_vec(A, fd->S[j - 1], Y);
          continue;
        }
        for (int k = 0; k < 18; k++) Ap[k] += A[k];
        fd->pA[p][0] += P0, fd->pA[p][1] += P1, fd->pA[p][2] += P2;
        break;
      }
      const double *Sd = fd->S[j], *cd = fd->cb[j];
      const v2d S0 = ld(Sd), S1 = ld(Sd + 2), S2 = ld(Sd + 4);
      const v2d U0 = Y[0], U1 = Y[1], U2 = Y[2];
      const double iD = 1.0 / (hsum(S0 * U0 + S1 * U1 + S2 * U2) + fm->armature[j]);
      const double u = qfrc[j] - hsum(S0 * P0 + S1 * P1 + S2 * P2);
      const double uc = u - hsum(U0 * ld(cd) + U1 * ld(cd + 2) + U2 * ld(cd + 4));
      fd->U[j][0] = U0, fd->U[j][1] = U1, fd->U[j][2] = U2;
      fd->invD[j] = iD;
      fd->uu[j] = uc; /* u - U'c: pass 3 needs U'(a + c) */
      if (fm->pred_world[j]) break; /* nothing to pass on to the world */
      v2d W[3], Yn[3];
      double t = 0;
      if (j > j0) {
        const double *Sn = fd->S[j - 1];
        mat6_vec2(A, cd, Sn, W, Yn);
        t = hsum(U0 * ld(Sn) + U1 * ld(Sn + 2) + U2 * ld(Sn + 4));
      } else {
        mat6_vec(A, cd, W);
      }
      const v2d g = bc(uc * iD);
      P0 += W[0] + U0 * g, P1 += W[1] + U1 * g, P2 += W[2] + U2 * g;
      const v2d V0 = U0 * iD, V1 = U1 * iD, V2 = U2 * iD;
      const v2d f[6] = {bc(V0[0]), bc(V0[1]), bc(V1[0]), bc(V1[1]), bc(V2[0]), bc(V2[1])};
      if (j > j0) {
#pragma GCC unroll 6
        for (int r = 0; r < 6; r++) {
          A[3 * r] -= f[r] * U0;
          A[3 * r + 1] -= f[r] * U1;
          A[3 * r + 2] -= f[r] * U2;
        }
        const v2d tt = bc(t);
        Y[0] = Yn[0] - V0 * tt, Y[1] = Yn[1] - V1 * tt, Y[2] = Yn[2] - V2 * tt;
      } else {
#pragma GCC unroll 6
        for (int r = 0; r < 6; r++) {
          Ap[3 * r] += A[3 * r] - f[r] * U0;
          Ap[3 * r + 1] += A[3 * r + 1] - f[r] * U1;
          Ap[3 * r + 2] += A[3 * r + 2] - f[r] * U2;
        }
        fd->pA[p][0] += P0, fd->pA[p][1] += P1, fd->pA[p][2] += P2;
        break;
      }
    }
  }
  /* pass 3, root to leaves: accelerations (the world accelerates by -gravity) */
  double *a_w = fd->acc[0];
  st(a_w, (v2d){0, 0});
  st(a_w + 2, (v2d){0, -fm->gravity[0]});
  st(a_w + 4, (v2d){-fm->gravity[1], -fm->gravity[2]});
  for (int i = 0; i < nb - 1; i++) {
    const int b = fm->down[i];
    const double *ap = fd->acc[fm->parent[b]];
    v2d a0 = ld(ap), a1 = ld(ap + 2), a2 = ld(ap + 4);
    const int j0 = fm->dofadr[b], j1 = j0 + fm->dofnum[b];
    for (int j = j0; j < j1; j++) {
      const double *Sd = fd->S[j], *cd = fd->cb[j];
      const v2d *U = fd->U[j];
      const double qdd = (fd->uu[j] - hsum(U[0] * a0 + U[1] * a1 + U[2] * a2)) * fd->invD[j];
      a0 += ld(cd), a1 += ld(cd + 2), a2 += ld(cd + 4);
      const v2d q2 = bc(qdd);
      a0 += ld(Sd) * q2, a1 += ld(Sd + 2) * q2, a2 += ld(Sd + 4) * q2;
      qacc[j] = qdd;
    }
    double *ab = fd->acc[b];
    st(ab, a0), st(ab + 2, a1), st(ab + 4, a2);
  }
}

#else /* FASTDYN_CRBA */

void fd_accelerations(const fd_model *fm, fd_data *fd, const double *qfrc, double *qacc) {
  const int nb = fm->nbody, n = fm->ndof;
  /* RNEA with qacc = 0: bias forces; composite inertias on the way back */
  double *a_w = fd->acc[0];
  a_w[0] = a_w[1] = a_w[2] = 0;
  a_w[3] = -fm->gravity[0], a_w[4] = -fm->gravity[1], a_w[5] = -fm->gravity[2];
  for (int i = 0; i < nb - 1; i++) {
    const int b = fm->down[i];
    body_inertia(fm, fd, b, fd->I[b]);
    const double *vp = fd->vel[fm->parent[b]], *ap = fd->acc[fm->parent[b]];
    double w0 = vp[0], w1 = vp[1], w2 = vp[2], v0 = vp[3], v1 = vp[4], v2 = vp[5];
    double b0 = ap[0], b1 = ap[1], b2 = ap[2], e0 = ap[3], e1 = ap[4], e2 = ap[5];
    const int j0 = fm->dofadr[b], j1 = j0 + fm->dofnum[b];
    for (int j = j0; j < j1; j++) {
      const double *S = fd->S[j], qd = fd->qvel[j];
      const double a0 = S[0] * qd, a1 = S[1] * qd, a2 = S[2] * qd;
      const double l0 = S[3] * qd, l1 = S[4] * qd, l2 = S[5] * qd;
      b0 += w1 * a2 - w2 * a1, b1 += w2 * a0 - w0 * a2, b2 += w0 * a1 - w1 * a0;
      e0 += (w1 * l2 - w2 * l1) + (v1 * a2 - v2 * a1);
      e1 += (w2 * l0 - w0 * l2) + (v2 * a0 - v0 * a2);
      e2 += (w0 * l1 - w1 * l0) + (v0 * a1 - v1 * a0);
      w0 += a0, w1 += a1, w2 += a2, v0 += l0, v1 += l1, v2 += l2;
    }
    double *ab = fd->acc[b];
    ab[0] = b0, ab[1] = b1, ab[2] = b2, ab[3] = e0, ab[4] = e1, ab[5] = e2;
    const double *I = fd->I[b], m = I[0], h0 = I[1], h1 = I[2], h2 = I[3];
    const double Jxx = I[4], Jyy = I[5], Jzz = I[6], Jxy = I[7], Jxz = I[8], Jyz = I[9];
    /* I a + v x* (I v) */
    const double n0 = Jxx * w0 + Jxy * w1 + Jxz * w2 + h1 * v2 - h2 * v1;
    const double n1 = Jxy * w0 + Jyy * w1 + Jyz * w2 + h2 * v0 - h0 * v2;
    const double n2 = Jxz * w0 + Jyz * w1 + Jzz * w2 + h0 * v1 - h1 * v0;
    const double f0 = m * v0 - h1 * w2 + h2 * w1;
    const double f1 = m * v1 - h2 * w0 + h0 * w2;
    const double f2 = m * v2 - h0 * w1 + h1 * w0;
    double *F = fd->frc[b];
    F[0] = Jxx * b0 + Jxy * b1 + Jxz * b2 + h1 * e2 - h2 * e1 + (w1 * n2 - w2 * n1) +
           (v1 * f2 - v2 * f1);
    F[1] = Jxy * b0 + Jyy * b1 + Jyz * b2 + h2 * e0 - h0 * e2 + (w2 * n0 - w0 * n2) +
           (v2 * f0 - v0 * f2);
    F[2] = Jxz * b0 + Jyz * b1 + Jzz * b2 + h0 * e1 - h1 * e0 + (w0 * n1 - w1 * n0) +
           (v0 * f1 - v1 * f0);
    F[3] = m * e0 - h1 * b2 + h2 * b1 + (w1 * f2 - w2 * f1);
    F[4] = m * e1 - h2 * b0 + h0 * b2 + (w2 * f0 - w0 * f2);
    F[5] = m * e2 - h0 * b1 + h1 * b0 + (w0 * f1 - w1 * f0);
    memcpy(fd->Ic[b], fd->I[b], sizeof fd->Ic[b]);
  }
  for (int i = 0; i < nb - 1; i++) {
    const int b = fm->up[i], p = fm->parent[b];
    const int j0 = fm->dofadr[b], j1 = j0 + fm->dofnum[b];
    for (int j = j0; j < j1; j++) fd->tau[j] = dot6(fd->S[j], fd->frc[b]);
    if (p > 0) {
      for (int k = 0; k < 6; k++) fd->frc[p][k] += fd->frc[b][k];
      for (int k = 0; k < 10; k++) fd->Ic[p][k] += fd->Ic[b][k];
    }
  }
  /* CRBA: rows of M along each dof's chain */
  for (int i = 0; i < n; i++) {
    double F[6];
    inertia_mul(F, fd->Ic[fm->dbody[i]], fd->S[i]);
    const v2d F0 = ld(F), F1 = ld(F + 2), F2 = ld(F + 4);
    double *row = fd->M + fm->rowadr[i];
    const int *ch = fm->chain + fm->rowadr[i];
    const int d = fm->depth[i];
    for (int e = 0; e < d; e++) {
      const double *Se = fd->S[ch[e]];
      row[e] = hsum(ld(Se) * F0 + ld(Se + 2) * F1 + ld(Se + 4) * F2);
    }
    row[d] = dot6(fd->S[i], F) + fm->armature[i];
  }
  /* LTDL factorization, M = L^T D L with the tree's sparsity */
  for (int k = n - 1; k >= 0; k--) {
    double *rk = fd->M + fm->rowadr[k];
    const int *ch = fm->chain + fm->rowadr[k];
    const int dk = fm->depth[k];
    const double inv = 1.0 / rk[dk];
    for (int e = dk - 1; e >= 0; e--) {
      double *ri = fd->M + fm->rowadr[ch[e]];
      const double a = rk[e] * inv;
      const v2d a2 = bc(a);
      int f = 0;
      for (; f + 1 <= e; f += 2) st(ri + f, ld(ri + f) - a2 * ld(rk + f));
      if (f == e) ri[f] -= a * rk[f];
      rk[e] = a;
    }
  }
  /* solve */
  double x[FD_MAXDOF];
  for (int i = 0; i < n; i++) x[i] = qfrc[i] - fd->tau[i];
  for (int k = n - 1; k >= 0; k--) {
    const double *rk = fd->M + fm->rowadr[k];
    const int *ch = fm->chain + fm->rowadr[k];
    const double xk = x[k];
    for (int e = 0; e < fm->depth[k]; e++) x[ch[e]] -= rk[e] * xk;
  }
  for (int k = 0; k < n; k++) x[k] /= fd->M[fm->rowadr[k] + fm->depth[k]];
  for (int k = 0; k < n; k++) {
    const double *rk = fd->M + fm->rowadr[k];
    const int *ch = fm->chain + fm->rowadr[k];
    double s = x[k];
    for (int e = 0; e < fm->depth[k]; e++) s -= rk[e] * x[ch[e]];
    x[k] = s;
  }
  memcpy(qacc, x, sizeof(double) * n);
}
#endif

double fd_energy(const fd_model *fm, fd_data *fd) {
  double T = 0, V = 0;
  for (int b = 1; b < fm->nbody; b++) {
    double I[10], Iv[6];
    body_inertia(fm, fd, b, I);
    inertia_mul(Iv, I, fd->vel[b]);
    T += 0.5 * dot6(fd->vel[b], Iv);
    V -= fm->mass[b] * dot3(fm->gravity, fd->xipos[b]);
  }
  for (int j = 0; j < fm->ndof; j++) T += 0.5 * fm->armature[j] * fd->qvel[j] * fd->qvel[j];
  return T + V;
}
