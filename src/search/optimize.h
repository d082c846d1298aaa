/* search/optimize: the parameter search of the paper (2.6, 2.8): an optimizer (CMA-ES or the
 * GA) over the searched parameters of an nms_params, each candidate scored by
 * nms_walk_evaluate (higher is better), evaluated in parallel, with the paper's
 * initial-condition update, written to a directory after every generation and resumable
 * after a kill at any moment (docs/search.md).
 *
 * Search space: the searched parameters (nms_params.searched), in the order of the search
 * vector, normalized x = (value - lo) / (hi - lo) in [0, 1]; fixed parameters keep the start
 * values.  The optimizers minimize -score.
 *
 * Every generation, in order:
 *   1. the optimizer proposes `population` candidates;
 *   2. they are evaluated by a pool of threads (each builds its own nms_params from the base
 *      parameters and its candidate; the model is shared read-only) and, in the MPI build,
 *      by all ranks; the scores are gathered by candidate index, so the result never depends
 *      on the number of threads or ranks;
 *   3. the optimizer is told the scores; the best so far is kept (ties: the earlier);
 *   4. initial-condition update: when the generation's best candidate walked and its run kept
 *      the state at the middle of the walk, that state becomes the base parameters' initial
 *      state (nms_params_set_initial_state) for the next generation;
 *   5. out_dir/best.par, out_dir/history.csv and out_dir/checkpoint are rewritten, each
 *      through a temporary file, fsync and rename; the checkpoint last: it commits the
 *      generation.
 * A run resumed from its checkpoint ends in exactly the same files (best.par bytes, history
 * rows but wall_s) as a run that was not interrupted.
 */
#ifndef NMS_SEARCH_OPTIMIZE_H
#define NMS_SEARCH_OPTIMIZE_H

#include <stdint.h>

#include "io/params.h"
#include "nmsgait.h"
#include "search/objective.h"

typedef enum { NMS_ALG_CMAES = 0, NMS_ALG_GA = 1 } nms_algorithm;

#define NMS_OPT_DEFAULT_SIGMA 0.01    /* initial step / spread, normalized units */
#define NMS_OPT_PAPER_EVALUATIONS 10000 /* paper 2.8: 10 000 repeated calculations */
#define NMS_OPT_MAX_GENERATIONS 100000000

/* The objective: nms_walk_evaluate's signature plus a user pointer.  Tests substitute cheap
 * ones; it must be safe to call from several threads at once. */
typedef int (*nms_objective_fn)(const nms_model *m, const nms_params *p,
                                const nms_walk_options *o, nms_walk_eval *ev, nms_error *err,
                                void *user);

typedef struct {
  /* the run, stored in the checkpoint */
  nms_algorithm algorithm;
  int population;           /* 0 = default: CMA-ES 4 + floor(3 ln n), GA 40 */
  int generations;          /* generations in all; 0 = enough for the paper's 10 000 evaluations */
  uint64_t seed;
  double sigma0;            /* 0 = NMS_OPT_DEFAULT_SIGMA */
  nms_walk_options walk;
  char model_path[1024];    /* recorded for --resume (the library does not read it) */
  char params_path[1024];   /* recorded for information */
  /* this session only, not stored */
  int threads;              /* 0 = all cores (sysconf); per rank under MPI */
  int progress;             /* -1 = on when stderr is a terminal, 0 off, 1 on */
  nms_objective_fn objective; /* NULL = nms_walk_evaluate; tests only (not used by MPI ranks) */
  void *objective_user;
  int stop_after;           /* tests: return after this many generations of this session (0: no) */
} nms_optimize_options;

void nms_optimize_options_default(nms_optimize_options *o);

typedef struct {
  int generations;          /* completed in all */
  int resumed_from;         /* generations read from the checkpoint (0 for a new run) */
  long evaluations;
  int dimension;            /* searched parameters */
  int population;
  double best_score;
  nms_walk_eval best;       /* best.par's evaluation */
  double wall_s;            /* this session */
  double evals_per_s;       /* this session */
  long failed_evaluations;  /* the objective returned an error (scored -inf) */
  int twin_every_start;     /* and every start ran its own twin */
  int twin_on;              /* the run's twin is on (best.twin_s and best.twin_rate_per_s:
                               best.par's first start, NaN where not known: a best of an
                               earlier session, read from the checkpoint) */
  double hold_descent;      /* the run's hold descent (0: off); best.hold_share is best.par's */
  double hold_share;        /* and the share the next generation will run on */
  uint64_t descent_of;      /* and what it takes away (nms_descent_mask: never 0 with it) */
} nms_optimize_result;

/* A new run from start (values, bounds, searched flags, initial state) into out_dir (created
 * if missing; files there are replaced).  Returns 0, or -1 with err set: NMS_ERR_INPUT for bad
 * options or parameters, NMS_ERR_INTERNAL for failed writes. */
int nms_optimize(const nms_model *m, const nms_params *start, const nms_optimize_options *o,
                 const char *out_dir, nms_optimize_result *res, nms_error *err);

/* Continues the run of out_dir/checkpoint.  generations > 0 sets a new total (not below the
 * generations done); session (may be NULL) gives threads, progress, objective and stop_after.
 * A damaged or foreign checkpoint is NMS_ERR_INPUT with the file and the reason. */
int nms_optimize_resume(const nms_model *m, const char *out_dir, int generations,
                        const nms_optimize_options *session, nms_optimize_result *res,
                        nms_error *err);

/* Reads the run options stored in out_dir/checkpoint (to load the model it names) and the
 * number of generations done. */
int nms_optimize_peek(const char *out_dir, nms_optimize_options *o, int *generations_done,
                      nms_error *err);

/* Default population of an algorithm for dimension n. */
int nms_optimize_default_population(nms_algorithm a, int n);

#ifdef NMS_MPI
/* MPI build: rank 0 calls nms_optimize / nms_optimize_resume (which then hand out
 * candidates to all ranks of MPI_COMM_WORLD), and nms_optimize_mpi_stop when done; every
 * other rank calls nms_optimize_mpi_worker, which serves generations until the stop. */
int nms_optimize_mpi_worker(const nms_model *m, int threads, nms_error *err);
void nms_optimize_mpi_stop(void);
#endif

#endif
