/* bench: timings reported by `nmsgait bench`.  Never used by the tests. */
#include "bench.h"

#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "model.h"

static double clock_s(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* MuJoCo's own pipeline on random states near standing: mj_forward, tendons included. */
static double mujoco_us_per_forward(const nms_model *m) {
  mjData *d = mj_makeData(m->mj);
  uint64_t s = 1;
  const int n = 20000;
  double t0 = clock_s(CLOCK_THREAD_CPUTIME_ID);
  for (int k = 0; k < n; k++) {
    for (int i = 0; i < m->mj->nq; i++) {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      d->qpos[i] = m->q_stand[i] + 0.2 * ((double)(s >> 11) / 9007199254740992.0 - 0.5);
      d->qvel[i] = (double)(s >> 20) / 8796093022208.0 - 0.5;
    }
    mj_forward(m->mj, d);
  }
  double t = clock_s(CLOCK_THREAD_CPUTIME_ID) - t0;
  mj_deleteData(d);
  return 1e6 * t / n;
}

typedef struct {
  const nms_model *m;
  const nms_controller *ctrl;
  nms_options opt;
  int n;
  int rc;
} worker;

static void *work(void *arg) {
  worker *w = arg;
  for (int k = 0; k < w->n; k++) {
    nms_result r;
    nms_error err;
    if (nms_simulate(w->m, w->ctrl, &w->opt, NULL, &r, &err)) w->rc = -1;
  }
  return NULL;
}

/* wall seconds for 'total' evaluations spread over 'threads' threads */
static double run_threads(const nms_model *m, const nms_controller *ctrl, const nms_options *opt,
                          int threads, int total, int *rc) {
  pthread_t tid[256];
  worker w[256];
  double t0 = clock_s(CLOCK_MONOTONIC);
  for (int i = 0; i < threads; i++) {
    w[i] = (worker){m, ctrl, *opt, total / threads + (i < total % threads), 0};
    pthread_create(&tid[i], NULL, work, &w[i]);
  }
  for (int i = 0; i < threads; i++) {
    pthread_join(tid[i], NULL);
    if (w[i].rc) *rc = -1;
  }
  return clock_s(CLOCK_MONOTONIC) - t0;
}

int nms_bench(const nms_model *m, const nms_controller *ctrl, const nms_options *opt,
              const nms_bench_options *bo, nms_bench_result *r, nms_error *err) {
  memset(r, 0, sizeof *r);
  /* 1. the project's pipeline on one core: episodes until the simulated time is reached */
  nms_options o = *opt;
  double cpu = 0;
  while (r->sim_seconds < bo->sim_seconds) {
    o.duration_s = fmin(opt->duration_s, bo->sim_seconds - r->sim_seconds + o.dt_s);
    nms_result res;
    double t0 = clock_s(CLOCK_THREAD_CPUTIME_ID);
    if (nms_simulate(m, ctrl, &o, NULL, &res, err)) return -1;
    cpu += clock_s(CLOCK_THREAD_CPUTIME_ID) - t0;
    r->sim_seconds += fmax(res.sim_time_s, o.dt_s);
    r->n_eval += res.n_eval;
    r->episodes++;
  }
  r->realtime_factor = r->sim_seconds / cpu;
  r->us_per_eval = 1e6 * cpu / r->n_eval;
  /* 2. MuJoCo's pipeline, at the same number of evaluations per simulated second */
  r->mujoco_us_per_eval = mujoco_us_per_forward(m);
  double evals_per_sim_s = r->n_eval / r->sim_seconds;
  r->mujoco_realtime_factor = 1e6 / (r->mujoco_us_per_eval * evals_per_sim_s);
  r->ratio = r->realtime_factor / r->mujoco_realtime_factor;
  /* 3. search throughput: fixed-length evaluations, 1 thread and all threads */
  long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  r->threads = bo->threads > 0 ? bo->threads : (int)(ncpu > 0 ? ncpu : 1);
  if (r->threads > 256) r->threads = 256;
  o = *opt;
  o.duration_s = bo->eval_seconds;
  int total = bo->evaluations * r->threads, rc = 0;
  double t1 = run_threads(m, ctrl, &o, 1, total, &rc);
  double tn = run_threads(m, ctrl, &o, r->threads, total, &rc);
  if (rc) {
    nms_error_set(err, NMS_ERR_INTERNAL, "bench: a search evaluation failed");
    return -1;
  }
  r->evals_per_s_1 = total / t1;
  r->evals_per_s_all = total / tn;
  r->speedup = t1 / tn;
  return 0;
}

/* ---------------------------------------------------------------- integrator accuracy */
#define ACC_MAX_SAMPLES 4096
typedef struct {
  int n;
  double t[ACC_MAX_SAMPLES];
  double q[ACC_MAX_SAMPLES][NMS_NQ];
} trajectory;

static void keep_sample(void *ctx, double t, const double *x, int n) {
  trajectory *tr = ctx;
  if (tr->n == ACC_MAX_SAMPLES) return;
  tr->t[tr->n] = t;
  memcpy(tr->q[tr->n], x, sizeof(double) * NMS_NQ);
  tr->n++;
}

int nms_bench_accuracy(const nms_model *m, const nms_controller *ctrl, const nms_options *opt,
                       double dt_ref, int nchoice, nms_accuracy *choice, nms_error *err) {
  trajectory *ref = calloc(1, sizeof *ref), *run = calloc(1, sizeof *run);
  if (!ref || !run) {
    free(ref);
    free(run);
    nms_error_set(err, NMS_ERR_INTERNAL, "out of memory");
    return -1;
  }
  nms_options o = *opt;
  o.integrator = NMS_HEUN;
  o.dt_s = dt_ref;
  o.output_dt_s = 0.01;
  o.on_sample = keep_sample;
  o.on_sample_ctx = ref;
  nms_result r;
  int rc = nms_simulate(m, ctrl, &o, NULL, &r, err);
  for (int c = 0; c < nchoice && !rc; c++) {
    run->n = 0;
    o = *opt;
    o.integrator = choice[c].integrator;
    o.dt_s = choice[c].dt_s;
    o.output_dt_s = 0.01;
    o.duration_s = fmin(opt->duration_s, ref->t[ref->n - 1]);
    o.on_sample = keep_sample;
    o.on_sample_ctx = run;
    double t0 = clock_s(CLOCK_THREAD_CPUTIME_ID);
    rc = nms_simulate(m, ctrl, &o, NULL, &r, err);
    double cpu = clock_s(CLOCK_THREAD_CPUTIME_ID) - t0;
    int n = run->n < ref->n ? run->n : ref->n, cnt = 0;
    double sum = 0, mx = 0;
    for (int k = 0; k < n; k++)
      for (int i = 0; i < NMS_NQ; i++) {
        if (!m->coord[m->coord_of_qpos[i]].is_angle) continue;
        double e = (run->q[k][i] - ref->q[k][i]) * 180.0 / M_PI;
        sum += e * e;
        cnt++;
        if (fabs(e) > mx) mx = fabs(e);
      }
    choice[c].rms_deg = cnt ? sqrt(sum / cnt) : NAN;
    choice[c].max_deg = mx;
    choice[c].compared_s = n ? run->t[n - 1] : 0;
    choice[c].realtime_factor = r.sim_time_s / cpu;
  }
  free(ref);
  free(run);
  return rc;
}
