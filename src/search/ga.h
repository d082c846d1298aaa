/* search/ga: a real-coded genetic algorithm on [0, 1]^n, the optimizer the paper names (2.6,
 * 2.8) without its operators; ours (docs/search.md):
 *   generation 0   the start point x0 and pop - 1 mutants of it, x0 + sigma0 N(0, I) mirrored
 *                  into [0, 1]
 *   elitism        the `elite` best of the last generation pass unchanged (re-evaluated: the
 *                  walking score changes with the initial state between generations)
 *   selection      tournaments of `tour` individuals drawn with replacement; the best wins
 *   crossover      SBX (Deb & Agrawal 1995), distribution index eta_c, with probability pc
 *                  per pair, each gene exchanged with probability 1/2
 *   mutation       each gene with probability pm (default 1/n): + N(0, mut_sigma^2)
 *   bounds         every child is mirrored into [0, 1] (nms_mirror01)
 * Minimizes f; ask/tell like nms_cmaes; the state is a fixed-size struct without pointers,
 * and nms_ga_save / nms_ga_load round-trip it bit for bit.
 */
#ifndef NMS_SEARCH_GA_H
#define NMS_SEARCH_GA_H

#include "search/cmaes.h"

#define NMS_GA_MAXN NMS_CMA_MAXN
#define NMS_GA_MAXPOP 512
#define NMS_GA_DEFAULT_POP 40

typedef struct {
  int pop;          /* 0 = NMS_GA_DEFAULT_POP, else 4..NMS_GA_MAXPOP */
  int elite;        /* -1 = default max(1, pop / 20) */
  int tour;         /* 0 = default 3 */
  double pc;        /* < 0 = default 0.9 */
  double eta_c;     /* <= 0 = default 15 */
  double pm;        /* < 0 = default 1/n */
  double mut_sigma; /* <= 0 = default 0.1 */
} nms_ga_setting;

void nms_ga_setting_default(nms_ga_setting *s); /* all "default" markers */

typedef struct {
  int n, pop, elite, tour;
  double pc, eta_c, pm, mut_sigma, sigma0;
  double x0[NMS_GA_MAXN];
  int64_t gen;
  nms_rng rng;
  int asked, told;                    /* X asked (awaiting f), f known for X */
  double X[NMS_GA_MAXPOP][NMS_GA_MAXN]; /* the current generation */
  double f[NMS_GA_MAXPOP];              /* its values, when told */
  double best_f;
  double best_x[NMS_GA_MAXN];
  int64_t best_gen;
} nms_ga;

nms_ga *nms_ga_new(void); /* zeroed, or NULL; free() it */

/* n 1..NMS_GA_MAXN, x0 in [0, 1]^n, sigma0 > 0 the spread of generation 0; s NULL = all
 * defaults.  Returns 0, -1 on bad arguments. */
int nms_ga_init(nms_ga *ga, int n, const nms_ga_setting *s, const double *x0, double sigma0,
                uint64_t seed);

/* Writes the pop candidates of the next generation (row-major pop x n).  Asking again before
 * telling returns the same candidates. */
int nms_ga_ask(nms_ga *ga, double *X);
/* Values of the last candidates, lower is better, NaN = worst.  Returns 0, -1 if none asked. */
int nms_ga_tell(nms_ga *ga, const double *f);

/* Spread of the current generation: the mean over genes of the standard deviation. */
double nms_ga_spread(const nms_ga *ga);

void nms_ga_save(const nms_ga *ga, nms_wbuf *b);
int nms_ga_load(nms_ga *ga, nms_rbuf *b, char *why, size_t cap);

#endif
