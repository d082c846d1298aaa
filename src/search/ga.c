/* search/ga: real-coded genetic algorithm (docs/search.md). */
#include "search/ga.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void nms_ga_setting_default(nms_ga_setting *s) {
  s->pop = 0;
  s->elite = -1;
  s->tour = 0;
  s->pc = -1;
  s->eta_c = 0;
  s->pm = -1;
  s->mut_sigma = 0;
}

nms_ga *nms_ga_new(void) { return calloc(1, sizeof(nms_ga)); }

int nms_ga_init(nms_ga *ga, int n, const nms_ga_setting *s, const double *x0, double sigma0,
                uint64_t seed) {
  nms_ga_setting d;
  nms_ga_setting_default(&d);
  if (!s) s = &d;
  int pop = s->pop ? s->pop : NMS_GA_DEFAULT_POP;
  if (n < 1 || n > NMS_GA_MAXN || pop < 4 || pop > NMS_GA_MAXPOP || !(sigma0 > 0) ||
      !isfinite(sigma0))
    return -1;
  int elite = s->elite < 0 ? (pop / 20 > 1 ? pop / 20 : 1) : s->elite;
  int tour = s->tour ? s->tour : 3;
  if (elite >= pop || tour < 1 || tour > pop) return -1;
  double pc = s->pc < 0 ? 0.9 : s->pc, eta = s->eta_c > 0 ? s->eta_c : 15.0;
  double pm = s->pm < 0 ? 1.0 / n : s->pm, ms = s->mut_sigma > 0 ? s->mut_sigma : 0.1;
  if (pc > 1 || pm > 1 || !isfinite(eta) || !isfinite(ms)) return -1;
  for (int i = 0; i < n; i++)
    if (!(x0[i] >= 0 && x0[i] <= 1)) return -1;
  memset(ga, 0, sizeof *ga);
  ga->n = n;
  ga->pop = pop;
  ga->elite = elite;
  ga->tour = tour;
  ga->pc = pc;
  ga->eta_c = eta;
  ga->pm = pm;
  ga->mut_sigma = ms;
  ga->sigma0 = sigma0;
  memcpy(ga->x0, x0, sizeof(double) * n);
  nms_rng_seed(&ga->rng, seed);
  ga->best_f = INFINITY;
  ga->best_gen = -1;
  return 0;
}

/* index of the tournament winner among the told generation (ranked by rank[]) */
static int tournament(nms_ga *ga, const int *rank) {
  int best = nms_rng_below(&ga->rng, ga->pop);
  for (int t = 1; t < ga->tour; t++) {
    int c = nms_rng_below(&ga->rng, ga->pop);
    if (rank[c] < rank[best]) best = c;
  }
  return best;
}

static void sbx(nms_ga *ga, const double *a, const double *b, double *c1, double *c2) {
  int n = ga->n;
  double e = 1.0 / (ga->eta_c + 1.0);
  for (int i = 0; i < n; i++) {
    double x1 = a[i], x2 = b[i];
    if (nms_rng_uniform(&ga->rng) < 0.5 && fabs(x1 - x2) > 1e-14) {
      double u = nms_rng_uniform(&ga->rng);
      double beta = u <= 0.5 ? pow(2.0 * u, e) : pow(1.0 / (2.0 * (1.0 - u)), e);
      double y1 = 0.5 * ((1.0 + beta) * x1 + (1.0 - beta) * x2);
      double y2 = 0.5 * ((1.0 - beta) * x1 + (1.0 + beta) * x2);
      c1[i] = y1;
      c2[i] = y2;
    } else {
      c1[i] = x1;
      c2[i] = x2;
    }
  }
}

static void mutate(nms_ga *ga, double *x) {
  for (int i = 0; i < ga->n; i++) {
    if (nms_rng_uniform(&ga->rng) < ga->pm) x[i] += ga->mut_sigma * nms_rng_gauss(&ga->rng);
    x[i] = nms_mirror01(x[i]);
  }
}

int nms_ga_ask(nms_ga *ga, double *X) {
  int n = ga->n, pop = ga->pop;
  if (!ga->asked) {
    if (ga->gen == 0) {
      memcpy(ga->X[0], ga->x0, sizeof(double) * n);
      for (int k = 1; k < pop; k++)
        for (int i = 0; i < n; i++)
          ga->X[k][i] = nms_mirror01(ga->x0[i] + ga->sigma0 * nms_rng_gauss(&ga->rng));
    } else {
      int idx[NMS_GA_MAXPOP], rank[NMS_GA_MAXPOP];
      nms_rank_ascending(ga->f, pop, idx);
      for (int r = 0; r < pop; r++) rank[idx[r]] = r;
      double(*next)[NMS_GA_MAXN] = malloc(sizeof(double[NMS_GA_MAXPOP][NMS_GA_MAXN]));
      if (!next) return -1;
      int k = 0;
      for (; k < ga->elite; k++) memcpy(next[k], ga->X[idx[k]], sizeof(double) * n);
      while (k < pop) {
        int a = tournament(ga, rank), b = tournament(ga, rank);
        double c1[NMS_GA_MAXN], c2[NMS_GA_MAXN];
        if (nms_rng_uniform(&ga->rng) < ga->pc) {
          sbx(ga, ga->X[a], ga->X[b], c1, c2);
        } else {
          memcpy(c1, ga->X[a], sizeof(double) * n);
          memcpy(c2, ga->X[b], sizeof(double) * n);
        }
        mutate(ga, c1);
        memcpy(next[k++], c1, sizeof(double) * n);
        if (k < pop) {
          mutate(ga, c2);
          memcpy(next[k++], c2, sizeof(double) * n);
        }
      }
      for (int j = 0; j < pop; j++) memcpy(ga->X[j], next[j], sizeof(double) * n);
      free(next);
    }
    ga->asked = 1;
    ga->told = 0;
  }
  for (int k = 0; k < pop; k++) memcpy(X + (size_t)k * n, ga->X[k], sizeof(double) * n);
  return 0;
}

int nms_ga_tell(nms_ga *ga, const double *f) {
  if (!ga->asked) return -1;
  int best = -1;
  for (int k = 0; k < ga->pop; k++) {
    ga->f[k] = f[k];
    if (!isnan(f[k]) && (best < 0 || f[k] < f[best])) best = k;
  }
  if (best >= 0 && f[best] < ga->best_f) {
    ga->best_f = f[best];
    memcpy(ga->best_x, ga->X[best], sizeof(double) * ga->n);
    ga->best_gen = ga->gen;
  }
  ga->gen++;
  ga->asked = 0;
  ga->told = 1;
  return 0;
}

double nms_ga_spread(const nms_ga *ga) {
  double s = 0;
  for (int i = 0; i < ga->n; i++) {
    double m = 0, v = 0;
    for (int k = 0; k < ga->pop; k++) m += ga->X[k][i];
    m /= ga->pop;
    for (int k = 0; k < ga->pop; k++) v += (ga->X[k][i] - m) * (ga->X[k][i] - m);
    s += sqrt(v / ga->pop);
  }
  return s / ga->n;
}

#define GA_TAG 0x31414747u /* "GGA1" */

void nms_ga_save(const nms_ga *ga, nms_wbuf *b) {
  int n = ga->n;
  nms_wbuf_u32(b, GA_TAG);
  nms_wbuf_u32(b, (uint32_t)n);
  nms_wbuf_u32(b, (uint32_t)ga->pop);
  nms_wbuf_u32(b, (uint32_t)ga->elite);
  nms_wbuf_u32(b, (uint32_t)ga->tour);
  double k[] = {ga->pc, ga->eta_c, ga->pm, ga->mut_sigma, ga->sigma0};
  nms_wbuf_f64s(b, k, 5);
  nms_wbuf_f64s(b, ga->x0, (size_t)n);
  nms_wbuf_i64(b, ga->gen);
  for (int i = 0; i < 4; i++) nms_wbuf_u64(b, ga->rng.s[i]);
  nms_wbuf_u32(b, (uint32_t)ga->rng.has_spare);
  nms_wbuf_f64(b, ga->rng.spare);
  nms_wbuf_u32(b, (uint32_t)ga->asked);
  nms_wbuf_u32(b, (uint32_t)ga->told);
  for (int j = 0; j < ga->pop; j++) nms_wbuf_f64s(b, ga->X[j], (size_t)n);
  nms_wbuf_f64s(b, ga->f, (size_t)ga->pop);
  nms_wbuf_f64(b, ga->best_f);
  nms_wbuf_f64s(b, ga->best_x, (size_t)n);
  nms_wbuf_i64(b, ga->best_gen);
}

int nms_ga_load(nms_ga *ga, nms_rbuf *b, char *why, size_t cap) {
  if (nms_rbuf_u32(b) != GA_TAG) {
    snprintf(why, cap, "GA state: bad tag");
    return -1;
  }
  int n = (int)nms_rbuf_u32(b), pop = (int)nms_rbuf_u32(b);
  int elite = (int)nms_rbuf_u32(b), tour = (int)nms_rbuf_u32(b);
  if (b->err || n < 1 || n > NMS_GA_MAXN || pop < 4 || pop > NMS_GA_MAXPOP || elite >= pop ||
      tour < 1 || tour > pop) {
    snprintf(why, cap, "GA state: bad sizes (n %d, population %d)", n, pop);
    return -1;
  }
  memset(ga, 0, sizeof *ga);
  ga->n = n;
  ga->pop = pop;
  ga->elite = elite;
  ga->tour = tour;
  double k[5];
  nms_rbuf_f64s(b, k, 5);
  ga->pc = k[0], ga->eta_c = k[1], ga->pm = k[2], ga->mut_sigma = k[3], ga->sigma0 = k[4];
  nms_rbuf_f64s(b, ga->x0, (size_t)n);
  ga->gen = nms_rbuf_i64(b);
  for (int i = 0; i < 4; i++) ga->rng.s[i] = nms_rbuf_u64(b);
  ga->rng.has_spare = (int)nms_rbuf_u32(b);
  ga->rng.spare = nms_rbuf_f64(b);
  ga->asked = (int)nms_rbuf_u32(b);
  ga->told = (int)nms_rbuf_u32(b);
  for (int j = 0; j < pop; j++) nms_rbuf_f64s(b, ga->X[j], (size_t)n);
  nms_rbuf_f64s(b, ga->f, (size_t)pop);
  ga->best_f = nms_rbuf_f64(b);
  nms_rbuf_f64s(b, ga->best_x, (size_t)n);
  ga->best_gen = nms_rbuf_i64(b);
  if (b->err) {
    snprintf(why, cap, "GA state: truncated");
    return -1;
  }
  if (ga->gen < 0 || ga->asked > 1 || ga->told > 1 || ga->rng.has_spare > 1 ||
      (ga->gen > 0 && !ga->told && !ga->asked)) {
    snprintf(why, cap, "GA state: inconsistent values (generation %lld)", (long long)ga->gen);
    return -1;
  }
  return 0;
}
