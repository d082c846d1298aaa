/* Times one derivative evaluation's rigid-body dynamics: fastdyn against the MuJoCo stage
 * sequence the project calls (src/body.c).  One evaluation is
 *   MuJoCo:   mj_kinematics, mj_comPos, mj_comVel, mj_crb, mj_factorM, mj_rne(flg_acc=0),
 *             mj_solveM, 8 x mj_objectVelocity (contact sites), 8 x mj_applyFT
 *   fastdyn:  fd_kinematics, 8 x fd_point_velocity, 8 x fd_point_force, fd_accelerations
 * on states cycling through 64 random ones.  Prints the median over the repeats of the time
 * per evaluation (and of each fastdyn part) in microseconds, pinned to one core.
 *
 *   gcc -std=gnu11 -O2 -Isrc bench/fastdyn_bench.c src/fastdyn.c -o /tmp/fastdyn_bench \
 *       -lmujoco -lm
 *   /tmp/fastdyn_bench [model.xml] [repeats=21] [calls=100000] [cpu=0]
 */
#define _GNU_SOURCE
#include <math.h>
#include <sched.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fastdyn.h"

#define NSTATE 64
#define NCONTACT 8
#define MAXV 64

static const char *CONTACT_SITES[NCONTACT] = {
    "contact_r_heel_med", "contact_r_heel_lat", "contact_r_toe_med", "contact_r_toe_lat",
    "contact_l_heel_med", "contact_l_heel_lat", "contact_l_toe_med", "contact_l_toe_lat"};

typedef struct {
  const mjModel *m;
  mjData *d;
  const fd_model *fm;
  fd_data *fd;
  int site[NCONTACT], body[NCONTACT];
  double q[NSTATE][MAXV], qd[NSTATE][MAXV], f[NSTATE][MAXV];
  double grf[NCONTACT][3];
  double qacc_mj[MAXV], qacc_fd[MAXV]; /* the last evaluation's result */
  double sink;
} bench;

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

static uint64_t rng = 88172645463325252ULL;
static double urand(double lo, double hi) {
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return lo + (hi - lo) * ((rng >> 11) * (1.0 / 9007199254740992.0));
}

static void eval_mujoco(bench *B, int s) {
  const mjModel *m = B->m;
  mjData *d = B->d;
  const int nv = m->nv;
  double qfrc[MAXV], rhs[MAXV], *qacc = B->qacc_mj;
  const double zero[3] = {0, 0, 0};
  memcpy(d->qpos, B->q[s], sizeof(double) * nv);
  memcpy(d->qvel, B->qd[s], sizeof(double) * nv);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_comVel(m, d);
  memcpy(qfrc, B->f[s], sizeof(double) * nv);
  for (int c = 0; c < NCONTACT; c++) {
    double res[6];
    mj_objectVelocity(m, d, mjOBJ_SITE, B->site[c], res, 0);
    B->sink += res[5];
    mj_applyFT(m, d, B->grf[c], zero, d->site_xpos + 3 * B->site[c], B->body[c], qfrc);
  }
  mj_crb(m, d);
  mj_factorM(m, d);
  mj_rne(m, d, 0, d->qfrc_bias);
  for (int i = 0; i < nv; i++) rhs[i] = qfrc[i] - d->qfrc_bias[i];
  mj_solveM(m, d, qacc, rhs, 1);
  B->sink += qacc[nv - 1];
}

static void eval_fast(bench *B, int s) {
  const int nv = B->m->nv;
  double qfrc[MAXV], *qacc = B->qacc_fd;
  fd_kinematics(B->fm, B->fd, B->q[s], B->qd[s]);
  memcpy(qfrc, B->f[s], sizeof(double) * nv);
  for (int c = 0; c < NCONTACT; c++) {
    double v[3];
    const double *p = fd_site_pos(B->fd, B->site[c]);
    fd_point_velocity(B->fd, B->body[c], p, v);
    B->sink += v[2];
    fd_point_force(B->fm, B->fd, B->body[c], B->grf[c], p, qfrc);
  }
  fd_accelerations(B->fm, B->fd, qfrc, qacc);
  B->sink += qacc[nv - 1];
}

/* the parts of eval_fast, for the breakdown */
static void part_kin(bench *B, int s) {
  fd_kinematics(B->fm, B->fd, B->q[s], B->qd[s]);
  B->sink += fd_site_pos(B->fd, B->site[0])[2];
}
static void part_contacts(bench *B, int s) {
  double qfrc[MAXV];
  memcpy(qfrc, B->f[s], sizeof(double) * B->m->nv);
  for (int c = 0; c < NCONTACT; c++) {
    double v[3];
    const double *p = fd_site_pos(B->fd, B->site[c]);
    fd_point_velocity(B->fd, B->body[c], p, v);
    B->sink += v[2];
    fd_point_force(B->fm, B->fd, B->body[c], B->grf[c], p, qfrc);
  }
  B->sink += qfrc[0];
}
static void part_acc(bench *B, int s) {
  double qacc[MAXV];
  fd_accelerations(B->fm, B->fd, B->f[s], qacc);
  B->sink += qacc[0];
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* median over repeats of us per call */
static double time_it(bench *B, void (*fn)(bench *, int), int repeats, int calls,
                      int fixed_state) {
  double t[256];
  if (repeats > 256) repeats = 256;
  for (int i = 0; i < calls / 10 + 1; i++) fn(B, i % NSTATE); /* warm up */
  for (int r = 0; r < repeats; r++) {
    double t0 = now();
    for (int i = 0; i < calls; i++) fn(B, fixed_state >= 0 ? fixed_state : i & (NSTATE - 1));
    t[r] = (now() - t0) / calls * 1e6;
  }
  qsort(t, repeats, sizeof *t, cmp);
  return t[repeats / 2];
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "models/hase2002.xml";
  int repeats = argc > 2 ? atoi(argv[2]) : 21;
  int calls = argc > 3 ? atoi(argv[3]) : 100000;
  int cpu = argc > 4 ? atoi(argv[4]) : 0;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof set, &set)) perror("sched_setaffinity (not pinned)");

  char err[512] = "";
  mjModel *m = mj_loadXML(path, NULL, err, sizeof err);
  if (!m) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  fd_model *fm = fd_model_make(m);
  if (!fm) {
    fprintf(stderr, "fastdyn: %s\n", fd_model_why(m));
    return 1;
  }
  if (m->nv > MAXV) return 1;
  static bench B;
  B.m = m;
  B.d = mj_makeData(m);
  B.fm = fm;
  B.fd = fd_data_make(fm);
  for (int c = 0; c < NCONTACT; c++) {
    B.site[c] = mj_name2id(m, mjOBJ_SITE, CONTACT_SITES[c]);
    if (B.site[c] < 0) {
      fprintf(stderr, "no site %s\n", CONTACT_SITES[c]);
      return 1;
    }
    B.body[c] = m->site_bodyid[B.site[c]];
    B.grf[c][0] = urand(-50, 50);
    B.grf[c][1] = urand(-50, 50);
    B.grf[c][2] = urand(0, 400);
  }
  for (int s = 0; s < NSTATE; s++)
    for (int i = 0; i < m->nv; i++) {
      B.q[s][i] = urand(-0.8, 0.8);
      B.qd[s][i] = urand(-3, 3);
      B.f[s][i] = urand(-50, 50);
    }

  /* both pipelines agree on the benchmark's own states */
  double worst = 0;
  for (int s = 0; s < NSTATE; s++) {
    eval_mujoco(&B, s);
    eval_fast(&B, s);
    for (int i = 0; i < m->nv; i++) {
      double e = fabs(B.qacc_fd[i] - B.qacc_mj[i]) / (1 + fabs(B.qacc_mj[i]));
      if (e > worst) worst = e;
    }
  }

  printf("model %s: nbody %d, nv %d, nsite %d; cpu %d; median of %d x %d calls\n", path,
         m->nbody, m->nv, m->nsite, cpu, repeats, calls);
  printf("check: worst relative qacc difference fastdyn vs MuJoCo %.2g\n", worst);
  double t_mj = time_it(&B, eval_mujoco, repeats, calls, -1);
  double t_fd = time_it(&B, eval_fast, repeats, calls, -1);
  double t_k = time_it(&B, part_kin, repeats, calls, -1);
  double t_c = time_it(&B, part_contacts, repeats, calls, -1);
  double t_a = time_it(&B, part_acc, repeats, calls, -1);
  printf("MuJoCo stages   %8.3f us per evaluation\n", t_mj);
  printf("fastdyn         %8.3f us per evaluation   (%.1fx faster)\n", t_fd, t_mj / t_fd);
  printf("  fd_kinematics           %8.3f us\n", t_k);
  printf("  8 velocities + 8 forces %8.3f us\n", t_c);
  printf("  fd_accelerations        %8.3f us\n", t_a);
  printf("(sink %g)\n", B.sink);
  fd_data_free(B.fd);
  fd_model_free(fm);
  mj_deleteData(B.d);
  mj_deleteModel(m);
  return 0;
}
