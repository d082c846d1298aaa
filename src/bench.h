/* bench: speed of the full model (issue: 50x real time per core) against MuJoCo's own
 * pipeline on the same model, and the search throughput on all cores. */
#ifndef NMS_BENCH_H
#define NMS_BENCH_H

#include "nmsgait.h"

typedef struct {
  double sim_seconds;   /* simulated time to time the pipeline over (>= 10 s) */
  int threads;          /* 0: all cores */
  double eval_seconds;  /* simulated length of one search evaluation */
  int evaluations;      /* search evaluations per thread count */
} nms_bench_options;

typedef struct {
  double realtime_factor;       /* simulated s per CPU s, one core, the project's pipeline */
  double us_per_eval;           /* CPU us per derivative evaluation */
  long n_eval;
  double sim_seconds;
  int episodes;                 /* runs from the initial state (a fall starts a new one) */
  double mujoco_us_per_eval;    /* mj_forward with spatial tendons, same model */
  double mujoco_realtime_factor;/* at the same step and integrator (evaluations per step) */
  double ratio;                 /* realtime_factor / mujoco_realtime_factor */
  int threads;
  double evals_per_s_1;         /* search evaluations per wall second, 1 thread */
  double evals_per_s_all;       /* on all threads */
  double speedup;
} nms_bench_result;

int nms_bench(const nms_model *m, const nms_controller *ctrl, const nms_options *opt,
              const nms_bench_options *bo, nms_bench_result *r, nms_error *err);

#endif

/* Accuracy of an integrator choice: RMS and max deviation of the joint angles (deg) from a
 * fine reference run (Heun at dt_ref), over the reference's duration, sampled every 10 ms. */
typedef struct {
  nms_integrator integrator;
  double dt_s;
  double rms_deg, max_deg;
  double realtime_factor;
  double compared_s;
} nms_accuracy;

int nms_bench_accuracy(const nms_model *m, const nms_controller *ctrl, const nms_options *opt,
                       double dt_ref, int nchoice, nms_accuracy *choice, nms_error *err);
