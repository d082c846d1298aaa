/* search/optimize: the search driver (docs/search.md). */
#include "search/optimize.h"

#include <errno.h>
#include <stddef.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "search/cmaes.h"
#include "search/ga.h"

#ifdef NMS_MPI
#include <mpi.h>
#endif

#define CKPT_MAGIC "NMSOPTCK"
/* 5 since session 10 (fall_stall_mps), 4 since session 9 (fall_twist_deg), 3 since session 8
 * (fall_pelvis_deg), 2 since session 7 (the aid's part pelvis_pitch); 1: one part fewer; all
 * read still */
#define CKPT_VERSION 6u
#define MSG_CAP 256

void nms_optimize_options_default(nms_optimize_options *o) {
  memset(o, 0, sizeof *o);
  o->algorithm = NMS_ALG_CMAES;
  o->seed = 1;
  nms_walk_options_default(&o->walk);
  o->progress = -1;
}

int nms_optimize_default_population(nms_algorithm a, int n) {
  return a == NMS_ALG_GA ? NMS_GA_DEFAULT_POP : nms_cmaes_default_lambda(n);
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The state of a run ---------------------------------------------------------------------- */

typedef struct {
  int64_t generation, evaluations, walked_count;
  double best_score, mean_score, gen_best_score;
  double best_distance_m, best_time_s, best_S, best_D, best_C, spread, wall_s;
  double hold_share; /* with the hold's descent only: the share the generation ran on */
} hist_row;

typedef struct {
  nms_optimize_options opt; /* stored part valid; population and generations resolved */
  int n, lambda;
  int idx[NMS_NSEARCH];
  nms_params base;
  int64_t gen, evals, failed;
  double total_wall_s;
  int has_best;
  double best_score;
  nms_walk_eval best_ev;
  nms_params best_params; /* (with the hold's descent, best_ev.hold_share is its share) */
  hist_row *hist;
  size_t nhist, caphist;
  nms_cmaes *es;
  nms_ga *ga;
} run_t;

static void run_free(run_t *r) {
  free(r->hist);
  free(r->es);
  free(r->ga);
  free(r);
}

/* candidate x (normalized, searched parameters only) -> full parameter set */
static void candidate_params(const run_t *r, const nms_params *base, const double *x,
                             nms_params *p) {
  *p = *base;
  double v[NMS_NSEARCH];
  nms_params_to_vector(base, v);
  for (int j = 0; j < r->n; j++) {
    int k = r->idx[j];
    double lo = base->lo[k], hi = base->hi[k];
    double val = lo + x[j] * (hi - lo);
    v[k] = val < lo ? lo : val > hi ? hi : val;
  }
  nms_params_from_vector(p, v);
}

/* Serialization ------------------------------------------------------------------------------- */

static void put_params(nms_wbuf *b, const nms_params *p) {
  double v[NMS_NSEARCH];
  nms_params_to_vector(p, v);
  nms_wbuf_f64s(b, v, NMS_NSEARCH);
  nms_wbuf_f64s(b, p->lo, NMS_NSEARCH);
  nms_wbuf_f64s(b, p->hi, NMS_NSEARCH);
  nms_wbuf_bytes(b, p->searched, NMS_NSEARCH);
  for (int i = 0; i <= NMS_NOSC; i++) nms_wbuf_f64s(b, p->delta[i], NMS_NOSC + 1);
  nms_wbuf_f64(b, p->omega);
  nms_wbuf_u32(b, (uint32_t)p->has_init);
#define X(blk, count, ...)                                  \
  nms_wbuf_f64s(b, p->init_##blk, (size_t)(count) + 1); \
  nms_wbuf_u64(b, p->init_##blk##_set);
  NMS_INIT_BLOCKS(X)
#undef X
  nms_wbuf_str(b, p->state_file);
}

static void get_params(nms_rbuf *b, nms_params *p) {
  nms_params_default(p);
  double v[NMS_NSEARCH];
  nms_rbuf_f64s(b, v, NMS_NSEARCH);
  nms_params_from_vector(p, v);
  nms_rbuf_f64s(b, p->lo, NMS_NSEARCH);
  nms_rbuf_f64s(b, p->hi, NMS_NSEARCH);
  nms_rbuf_bytes(b, p->searched, NMS_NSEARCH);
  for (int i = 0; i <= NMS_NOSC; i++) nms_rbuf_f64s(b, p->delta[i], NMS_NOSC + 1);
  p->omega = nms_rbuf_f64(b);
  p->has_init = (int)nms_rbuf_u32(b);
#define X(blk, count, ...)                                  \
  nms_rbuf_f64s(b, p->init_##blk, (size_t)(count) + 1); \
  p->init_##blk##_set = nms_rbuf_u64(b);
  NMS_INIT_BLOCKS(X)
#undef X
  nms_rbuf_str(b, p->state_file, sizeof p->state_file);
}

static void put_walk(nms_wbuf *b, const nms_walk_options *w) {
  nms_wbuf_u32(b, (uint32_t)w->steps);
  nms_wbuf_f64(b, w->max_time_s);
  nms_wbuf_f64(b, w->min_distance_m);
  const nms_options *s = &w->sim;
  nms_wbuf_f64(b, s->duration_s);
  nms_wbuf_f64(b, s->dt_s);
  nms_wbuf_u32(b, (uint32_t)s->integrator);
  nms_wbuf_f64(b, s->friction_mu);
  nms_wbuf_u32(b, (uint32_t)s->npush);
  for (int i = 0; i < s->npush; i++) {
    nms_wbuf_f64(b, s->push[i].t_s);
    nms_wbuf_f64(b, s->push[i].dur_s);
    nms_wbuf_f64s(b, s->push[i].f_N, 3);
    nms_wbuf_u32(b, (uint32_t)s->push[i].body);
  }
  nms_wbuf_f64(b, s->output_dt_s);
  nms_wbuf_u32(b, (uint32_t)s->stop_after_steps);
  nms_wbuf_u32(b, (uint32_t)s->capture_right_strike);
  nms_wbuf_f64(b, w->min_time_s);
  /* and the struct itself: a field added later travels too (used when the size matches) */
  nms_wbuf_u32(b, (uint32_t)sizeof *w);
  nms_wbuf_bytes(b, w, sizeof *w);
}

/* ver: the checkpoint's version (1 to 4: older layouts of nms_walk_options, below) */
static void get_walk(nms_rbuf *b, nms_walk_options *w, unsigned ver) {
  nms_walk_options_default(w);
  w->steps = (int)nms_rbuf_u32(b);
  w->max_time_s = nms_rbuf_f64(b);
  w->min_distance_m = nms_rbuf_f64(b);
  nms_options *s = &w->sim;
  s->duration_s = nms_rbuf_f64(b);
  s->dt_s = nms_rbuf_f64(b);
  s->integrator = (nms_integrator)nms_rbuf_u32(b);
  s->friction_mu = nms_rbuf_f64(b);
  uint32_t np = nms_rbuf_u32(b);
  if (np > NMS_MAX_PUSH) {
    b->err = 1;
    return;
  }
  s->npush = (int)np;
  for (int i = 0; i < s->npush; i++) {
    s->push[i].t_s = nms_rbuf_f64(b);
    s->push[i].dur_s = nms_rbuf_f64(b);
    nms_rbuf_f64s(b, s->push[i].f_N, 3);
    s->push[i].body = (int)nms_rbuf_u32(b);
  }
  s->output_dt_s = nms_rbuf_f64(b);
  s->stop_after_steps = (int)nms_rbuf_u32(b);
  s->capture_right_strike = (int)nms_rbuf_u32(b);
  w->min_time_s = nms_rbuf_f64(b);
  uint32_t size = nms_rbuf_u32(b);
  if (b->err || size > b->len - b->pos) {
    b->err = 1;
    return;
  }
  /* the layouts of earlier builds end before a field appended since (each off at 0): the
   * joint-limit shaping (session 4), the hip shaping and the limit-cycle rank (session 5),
   * the pelvis shaping (session 7), the trunk shaping (session 8), the starts' pitch spread
   * (session 13), the twin (session 14), the hold's descent (session 15), what the descent
   * takes away (session 16: read as 0, the hold alone), the twin at every start (session 17:
   * read as 0, the first start's alone), the twin's growth in the rank (session 18, commit
   * 62f6791: read as 0, off), the descent's share of walkers (session 18, later: read as
   * 0, one walker) and the initial-condition update's switch (session 19: read as 0, on);
   * and they lack fields inserted inside nms_options since, all of them just before
   * fall_height_frac: in version 5 (sessions 10 to 12) the pitch hold (two doubles,
   * assist_pitch_moment_Nm and assist_pitch_damping), in version 4 (sessions 9 and 10) also
   * fall_stall_mps, in version 3 (sessions 8 and 9) also fall_twist_deg, in version 2
   * (sessions 7 and 8) also
   * fall_pelvis_deg, and in version 1 (before session 7) also the aid's last part
   * (pelvis_pitch, the last double of assist_cut): a gap of that size there, read as 0 (the
   * new part not cut, the new criteria off).  The size alone cannot tell the
   * versions apart (a version-1 layout with every field is as long as a version-2 one without
   * the last) */
  const size_t known[] = {sizeof *w, offsetof(nms_walk_options, ic_update_off),
                          offsetof(nms_walk_options, descent_walk_frac),
                          offsetof(nms_walk_options, twin_rate_ref_per_s),
                          offsetof(nms_walk_options, twin_every_start),
                          offsetof(nms_walk_options, descent_of),
                          offsetof(nms_walk_options, hold_descent),
                          offsetof(nms_walk_options, twin),
                          offsetof(nms_walk_options, start_pitch_spread_Nm),
                          offsetof(nms_walk_options, track_trunk),
                          offsetof(nms_walk_options, track_pelvis),
                          offsetof(nms_walk_options, cycle_ref_rad),
                          offsetof(nms_walk_options, track_hips),
                          offsetof(nms_walk_options, limit_ref_bw_m)};
  _Static_assert(sizeof(nms_walk_options) ==
                     offsetof(nms_walk_options, pad_after_ic_update_off) + sizeof(int32_t) &&
                     offsetof(nms_walk_options, ic_update_off) ==
                         offsetof(nms_walk_options, descent_walk_frac) + sizeof(double),
                 "the walk options end at their last field (no tail padding): a field appended "
                 "later makes the struct longer, so that its size tells the layouts apart");
  const size_t gap_end = offsetof(nms_walk_options, sim) + offsetof(nms_options, fall_height_frac);
  _Static_assert(offsetof(nms_options, assist_cut) + sizeof(double) * NMS_ASSIST_NPART ==
                         offsetof(nms_options, fall_pelvis_deg) &&
                     offsetof(nms_options, fall_pelvis_deg) + sizeof(double) ==
                         offsetof(nms_options, fall_twist_deg) &&
                     offsetof(nms_options, fall_twist_deg) + sizeof(double) ==
                         offsetof(nms_options, fall_stall_mps) &&
                     offsetof(nms_options, fall_stall_mps) + sizeof(double) ==
                         offsetof(nms_options, assist_pitch_moment_Nm) &&
                     offsetof(nms_options, assist_pitch_moment_Nm) + sizeof(double) ==
                         offsetof(nms_options, assist_pitch_damping) &&
                     offsetof(nms_options, assist_pitch_damping) + sizeof(double) ==
                         offsetof(nms_options, fall_height_frac),
                 "the fields older checkpoints lack are contiguous, before fall_height_frac");
  size_t gap = 0;
  if (ver <= 5) gap += sizeof w->sim.assist_pitch_moment_Nm + sizeof w->sim.assist_pitch_damping;
  if (ver <= 4) gap += sizeof w->sim.fall_stall_mps;
  if (ver <= 3) gap += sizeof w->sim.fall_twist_deg;
  if (ver <= 2) gap += sizeof w->sim.fall_pelvis_deg;
  if (ver <= 1) gap += sizeof w->sim.assist_cut[0];
  const size_t gap_at = gap_end - gap;
  int ok = 0;
  for (size_t k = 0; k < sizeof known / sizeof *known; k++) ok |= size + gap == known[k];
  if (ok && size >= gap_at) {
    char *dst = (char *)w;
    nms_rbuf_bytes(b, dst, gap_at);
    memset(dst + gap_at, 0, gap);
    nms_rbuf_bytes(b, dst + gap_at + gap, size - gap_at);
    memset(dst + size + gap, 0, sizeof *w - size - gap);
  } else {
    /* another build's layout: the aid, the fall criteria, the shaping and the starts would
     * silently take this build's defaults and change the run's objective; refuse instead */
    b->pos += size;
    b->layout = 1;
  }
}

#define NMS_STATE_LEN (2 * NMS_NQ + NMS_MAX_NEURAL)

static void put_eval(nms_wbuf *b, const nms_walk_eval *e) {
  nms_wbuf_f64(b, e->score);
  nms_wbuf_u32(b, (uint32_t)e->walked);
  nms_wbuf_u32(b, (uint32_t)e->steps);
  double d[] = {e->distance_m, e->time_s, e->specific_power, e->tension_rate, e->criterion};
  nms_wbuf_f64s(b, d, 5);
  nms_wbuf_u32(b, (uint32_t)e->has_mid_state);
  nms_wbuf_f64s(b, e->mid_state, NMS_STATE_LEN);
}

static void get_eval(nms_rbuf *b, nms_walk_eval *e) {
  memset(e, 0, sizeof *e);
  e->score = nms_rbuf_f64(b);
  e->walked = (int)nms_rbuf_u32(b);
  e->steps = (int)nms_rbuf_u32(b);
  double d[5];
  nms_rbuf_f64s(b, d, 5);
  e->distance_m = d[0], e->time_s = d[1], e->specific_power = d[2], e->tension_rate = d[3];
  e->criterion = d[4];
  e->has_mid_state = (int)nms_rbuf_u32(b);
  nms_rbuf_f64s(b, e->mid_state, NMS_STATE_LEN);
  /* (the twin's figures are not stored: not known until a new best) */
  e->twin_s = e->twin_rate_per_s = NAN;
}

static void put_row(nms_wbuf *b, const hist_row *h, int hold) {
  nms_wbuf_i64(b, h->generation);
  nms_wbuf_i64(b, h->evaluations);
  nms_wbuf_i64(b, h->walked_count);
  double d[] = {h->best_score,  h->mean_score, h->gen_best_score, h->best_distance_m,
                h->best_time_s, h->best_S,     h->best_D,         h->best_C,
                h->spread,      h->wall_s};
  nms_wbuf_f64s(b, d, 10);
  if (hold) nms_wbuf_f64(b, h->hold_share);
}

static void get_row(nms_rbuf *b, hist_row *h, int hold) {
  h->generation = nms_rbuf_i64(b);
  h->evaluations = nms_rbuf_i64(b);
  h->walked_count = nms_rbuf_i64(b);
  double d[10];
  nms_rbuf_f64s(b, d, 10);
  h->best_score = d[0], h->mean_score = d[1], h->gen_best_score = d[2];
  h->best_distance_m = d[3], h->best_time_s = d[4], h->best_S = d[5], h->best_D = d[6];
  h->best_C = d[7], h->spread = d[8], h->wall_s = d[9];
  h->hold_share = hold ? nms_rbuf_f64(b) : 1.0;
}

static void put_run(nms_wbuf *b, const run_t *r) {
  const nms_optimize_options *o = &r->opt;
  nms_wbuf_u32(b, (uint32_t)o->algorithm);
  nms_wbuf_u32(b, (uint32_t)o->population);
  nms_wbuf_u32(b, (uint32_t)o->generations);
  nms_wbuf_u64(b, o->seed);
  nms_wbuf_f64(b, o->sigma0);
  put_walk(b, &o->walk);
  nms_wbuf_str(b, o->model_path);
  nms_wbuf_str(b, o->params_path);
  nms_wbuf_u32(b, (uint32_t)r->n);
  for (int j = 0; j < r->n; j++) nms_wbuf_u32(b, (uint32_t)r->idx[j]);
  nms_wbuf_i64(b, r->gen);
  nms_wbuf_i64(b, r->evals);
  nms_wbuf_i64(b, r->failed);
  nms_wbuf_f64(b, r->total_wall_s);
  put_params(b, &r->base);
  nms_wbuf_u32(b, (uint32_t)r->has_best);
  nms_wbuf_f64(b, r->best_score);
  put_eval(b, &r->best_ev);
  put_params(b, &r->best_params);
  /* (only a run with the hold's descent, which no earlier build wrote, has these) */
  const int hold = o->walk.hold_descent > 0;
  if (hold) nms_wbuf_f64(b, r->best_ev.hold_share);
  nms_wbuf_u64(b, (uint64_t)r->nhist);
  for (size_t i = 0; i < r->nhist; i++) put_row(b, &r->hist[i], hold);
  if (o->algorithm == NMS_ALG_GA) nms_ga_save(r->ga, b);
  else nms_cmaes_save(r->es, b);
}

/* returns 0, or -1 with the reason in why */
static int get_run(nms_rbuf *b, run_t *r, unsigned ver, char *why, size_t cap) {
  nms_optimize_options *o = &r->opt;
  nms_optimize_options_default(o);
  o->algorithm = (nms_algorithm)nms_rbuf_u32(b);
  o->population = (int)nms_rbuf_u32(b);
  o->generations = (int)nms_rbuf_u32(b);
  o->seed = nms_rbuf_u64(b);
  o->sigma0 = nms_rbuf_f64(b);
  get_walk(b, &o->walk, ver);
  o->walk.pad_after_twin_every_start = o->walk.pad_after_ic_update_off = 0;
  nms_rbuf_str(b, o->model_path, sizeof o->model_path);
  nms_rbuf_str(b, o->params_path, sizeof o->params_path);
  if (b->layout) {
    snprintf(why, cap, "written by a build with another layout of the evaluation options "
                       "(aid, fall criteria, shaping, starts); resume it with the build that "
                       "wrote it (tools/acquire.sh: NMS=that binary)");
    return -1;
  }
  if (b->err) {
    snprintf(why, cap, "truncated or bad options section");
    return -1;
  }
  if (o->algorithm != NMS_ALG_CMAES && o->algorithm != NMS_ALG_GA) {
    snprintf(why, cap, "unknown algorithm %d", (int)o->algorithm);
    return -1;
  }
  r->n = (int)nms_rbuf_u32(b);
  if (r->n < 1 || r->n > NMS_NSEARCH) {
    snprintf(why, cap, "bad number of searched parameters %d", r->n);
    return -1;
  }
  for (int j = 0; j < r->n; j++) {
    r->idx[j] = (int)nms_rbuf_u32(b);
    if (r->idx[j] < 0 || r->idx[j] >= NMS_NSEARCH || (j && r->idx[j] <= r->idx[j - 1])) {
      snprintf(why, cap, "bad parameter index list");
      return -1;
    }
  }
  r->gen = nms_rbuf_i64(b);
  r->evals = nms_rbuf_i64(b);
  r->failed = nms_rbuf_i64(b);
  r->total_wall_s = nms_rbuf_f64(b);
  get_params(b, &r->base);
  r->has_best = (int)nms_rbuf_u32(b);
  r->best_score = nms_rbuf_f64(b);
  get_eval(b, &r->best_ev);
  get_params(b, &r->best_params);
  const int hold = o->walk.hold_descent > 0;
  if (!(o->walk.hold_descent >= 0 && o->walk.hold_descent <= 1) ||
      (hold && !(o->walk.hold_share >= 0 && o->walk.hold_share <= 1))) {
    snprintf(why, cap, "bad hold descent %g or share %g (written by another build? resume it "
             "with the build that wrote it)", o->walk.hold_descent, o->walk.hold_share);
    return -1;
  }
  /* what the descent takes away, and that there is something of it to take: as a new run
   * checks it (nms_descent_check) */
  char dwhy[256];
  if (nms_descent_check(&o->walk, dwhy, sizeof dwhy)) {
    snprintf(why, cap, "the run's descent: %s (written by another build? resume it with the "
             "build that wrote it)", dwhy);
    return -1;
  }
  /* the twin: as a new run checks it (nms_twin_check) */
  if (nms_twin_check(&o->walk, dwhy, sizeof dwhy)) {
    snprintf(why, cap, "the run's twin: %s (written by another build? resume it with the "
             "build that wrote it)", dwhy);
    return -1;
  }
  if (o->walk.ic_update_off != 0 && o->walk.ic_update_off != 1) {
    snprintf(why, cap, "the initial-condition update's switch is %d, neither 0 nor 1 (written "
             "by another build? resume it with the build that wrote it)", (int)o->walk.ic_update_off);
    return -1;
  }
  /* (a layout before the descent reads its share as 0: it means the whole hold, unused) */
  if (!hold) o->walk.hold_share = 1.0;
  r->best_ev.hold_share = hold ? nms_rbuf_f64(b) : 1.0;
  if (!(r->best_ev.hold_share >= 0 && r->best_ev.hold_share <= 1)) {
    snprintf(why, cap, "bad share of the hold %g", r->best_ev.hold_share);
    return -1;
  }
  uint64_t nh = nms_rbuf_u64(b);
  if (b->err || nh > (uint64_t)NMS_OPT_MAX_GENERATIONS ||
      nh > (b->len - b->pos) / (hold ? 112 : 104)) {
    snprintf(why, cap, "truncated or bad state section");
    return -1;
  }
  r->hist = malloc((nh ? nh : 1) * sizeof *r->hist);
  if (!r->hist) {
    snprintf(why, cap, "out of memory");
    return -1;
  }
  r->nhist = r->caphist = (size_t)nh;
  if (!r->caphist) r->caphist = 1;
  for (size_t i = 0; i < r->nhist; i++) get_row(b, &r->hist[i], hold);
  if (o->algorithm == NMS_ALG_GA) {
    if (!(r->ga = nms_ga_new())) return snprintf(why, cap, "out of memory"), -1;
    if (nms_ga_load(r->ga, b, why, cap)) return -1;
    r->lambda = r->ga->pop;
    if (r->ga->n != r->n || r->ga->gen != r->gen) {
      snprintf(why, cap, "GA state does not match the run (dimension or generation)");
      return -1;
    }
  } else {
    if (!(r->es = nms_cmaes_new())) return snprintf(why, cap, "out of memory"), -1;
    if (nms_cmaes_load(r->es, b, why, cap)) return -1;
    r->lambda = r->es->lambda;
    if (r->es->n != r->n || r->es->gen != r->gen) {
      snprintf(why, cap, "CMA-ES state does not match the run (dimension or generation)");
      return -1;
    }
  }
  if (b->err) {
    snprintf(why, cap, "truncated");
    return -1;
  }
  if (b->pos != b->len) {
    snprintf(why, cap, "%zu bytes of trailing data", b->len - b->pos);
    return -1;
  }
  if (r->lambda != o->population || (int64_t)r->nhist != r->gen || r->gen < 0 ||
      r->gen > o->generations || r->evals != r->gen * r->lambda || (r->gen > 0 && !r->has_best)) {
    snprintf(why, cap, "inconsistent counts (generation %lld, history %zu, population %d)",
             (long long)r->gen, r->nhist, o->population);
    return -1;
  }
  nms_error e = {0};
  if (nms_params_check(&r->base, &e)) {
    snprintf(why, cap, "base parameters: %.400s", e.msg);
    return -1;
  }
  return 0;
}

/* Files ----------------------------------------------------------------------------------- */

static void path_in(char *buf, size_t cap, const char *dir, const char *name) {
  snprintf(buf, cap, "%s/%s", dir, name);
}

static void fsync_dir(const char *dir) {
  int fd = open(dir, O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    fsync(fd);
    close(fd);
  }
}

/* data -> path through path.tmp, fsync and rename */
static int write_atomic(const char *dir, const char *name, const void *data, size_t len,
                        nms_error *err) {
  char path[2100], tmp[2110];
  path_in(path, sizeof path, dir, name);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    nms_error_set(err, NMS_ERR_INTERNAL, "%s: cannot create: %s", tmp, strerror(errno));
    return -1;
  }
  const unsigned char *p = data;
  size_t done = 0;
  while (done < len) {
    ssize_t w = write(fd, p + done, len - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      nms_error_set(err, NMS_ERR_INTERNAL, "%s: write failed: %s", tmp, strerror(errno));
      close(fd);
      unlink(tmp);
      return -1;
    }
    done += (size_t)w;
  }
  if (fsync(fd) || close(fd)) {
    nms_error_set(err, NMS_ERR_INTERNAL, "%s: fsync/close failed: %s", tmp, strerror(errno));
    unlink(tmp);
    return -1;
  }
  if (rename(tmp, path)) {
    nms_error_set(err, NMS_ERR_INTERNAL, "%s: rename failed: %s", path, strerror(errno));
    unlink(tmp);
    return -1;
  }
  fsync_dir(dir);
  return 0;
}

static void csv_num(nms_wbuf *b, double v, int last) {
  char s[64];
  int k = snprintf(s, sizeof s, "%.12g%s", v, last ? "\n" : ",");
  nms_wbuf_bytes(b, s, (size_t)k);
}

static int write_history(const run_t *r, const char *dir, nms_error *err) {
  nms_wbuf b = {0};
  const char *h = "generation,evaluations,best_score,mean_score,gen_best_score,walked_count,"
                  "best_distance_m,best_time_s,best_S,best_D,best_C,";
  nms_wbuf_bytes(&b, h, strlen(h));
  const int hold = r->opt.walk.hold_descent > 0;
  const char *s = r->opt.algorithm == NMS_ALG_GA ? "spread,wall_s" : "sigma,wall_s";
  nms_wbuf_bytes(&b, s, strlen(s));
  /* (a run with the hold's descent: the share each generation ran on, last) */
  s = hold ? ",hold_share\n" : "\n";
  nms_wbuf_bytes(&b, s, strlen(s));
  for (size_t i = 0; i < r->nhist; i++) {
    const hist_row *x = &r->hist[i];
    char t[64];
    int k = snprintf(t, sizeof t, "%lld,%lld,", (long long)x->generation,
                     (long long)x->evaluations);
    nms_wbuf_bytes(&b, t, (size_t)k);
    csv_num(&b, x->best_score, 0);
    csv_num(&b, x->mean_score, 0);
    csv_num(&b, x->gen_best_score, 0);
    k = snprintf(t, sizeof t, "%lld,", (long long)x->walked_count);
    nms_wbuf_bytes(&b, t, (size_t)k);
    csv_num(&b, x->best_distance_m, 0);
    csv_num(&b, x->best_time_s, 0);
    csv_num(&b, x->best_S, 0);
    csv_num(&b, x->best_D, 0);
    csv_num(&b, x->best_C, 0);
    csv_num(&b, x->spread, 0);
    csv_num(&b, x->wall_s, !hold);
    if (hold) csv_num(&b, x->hold_share, 1);
  }
  int rc = -1;
  if (b.err) nms_error_set(err, NMS_ERR_INTERNAL, "history.csv: out of memory");
  else rc = write_atomic(dir, "history.csv", b.p, b.len, err);
  nms_wbuf_free(&b);
  return rc;
}

static int write_checkpoint(const run_t *r, const char *dir, nms_error *err) {
  nms_wbuf pay = {0}, all = {0};
  put_run(&pay, r);
  nms_wbuf_bytes(&all, CKPT_MAGIC, 8);
  nms_wbuf_u32(&all, CKPT_VERSION);
  nms_wbuf_u64(&all, (uint64_t)pay.len);
  nms_wbuf_bytes(&all, pay.p, pay.len);
  nms_wbuf_u64(&all, nms_fnv1a64(pay.p, pay.len));
  int rc = -1;
  if (pay.err || all.err) nms_error_set(err, NMS_ERR_INTERNAL, "checkpoint: out of memory");
  else rc = write_atomic(dir, "checkpoint", all.p, all.len, err);
  nms_wbuf_free(&pay);
  nms_wbuf_free(&all);
  return rc;
}

static int write_outputs(const run_t *r, const char *dir, nms_error *err) {
  if (r->has_best) {
    char path[2100];
    path_in(path, sizeof path, dir, "best.par");
    if (nms_params_write(path, &r->best_params, err)) return -1;
    /* with the hold's descent, the aid best.par walked on: the share, the hold it comes to
     * and, for each part of the aid the descent takes away, the share of it taken away (as
     * --assist-off writes it: cut_thorax 0.25 is thorax=0.25) */
    if (r->opt.walk.hold_descent > 0) {
      const nms_options *o = &r->opt.walk.sim;
      const double sh = r->best_ev.hold_share;
      const uint64_t dm = nms_descent_mask(&r->opt.walk);
      char t[1024];
      size_t k = (size_t)snprintf(t, sizeof t, "share %.17g\n", sh);
      if (dm & NMS_DESCENT_HOLD)
        k += (size_t)snprintf(t + k, sizeof t - k, "moment_Nm %.17g\ndamping_Nm_s_per_rad %.17g\n",
                              o->assist_pitch_moment_Nm * sh, o->assist_pitch_damping * sh);
      for (int p = 0; p < NMS_ASSIST_NPART; p++)
        if (dm & NMS_DESCENT_PART(p)) {
          char name[64];
          nms_descent_format(NMS_DESCENT_PART(p), name, sizeof name);
          k += (size_t)snprintf(t + k, sizeof t - k, "cut_%s %.17g\n", name,
                                nms_descent_cut(o->assist_cut[p], sh));
        }
      if (write_atomic(dir, "best.hold", t, k, err)) return -1;
    }
  }
  if (write_history(r, dir, err)) return -1;
  return write_checkpoint(r, dir, err);
}

static run_t *read_checkpoint(const char *dir, nms_error *err) {
  char path[2100];
  path_in(path, sizeof path, dir, "checkpoint");
  FILE *f = fopen(path, "rb");
  if (!f) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: cannot open: %s", path, strerror(errno));
    return NULL;
  }
  unsigned char *data = NULL;
  size_t len = 0, cap = 0;
  for (;;) {
    if (len == cap) {
      cap = cap ? 2 * cap : 1 << 20;
      unsigned char *p = realloc(data, cap);
      if (!p) {
        free(data);
        fclose(f);
        nms_error_set(err, NMS_ERR_INTERNAL, "%s: out of memory", path);
        return NULL;
      }
      data = p;
    }
    size_t k = fread(data + len, 1, cap - len, f);
    len += k;
    if (k == 0) break;
  }
  int rerr = ferror(f);
  fclose(f);
  run_t *r = NULL;
  char why[512] = "";
  if (rerr) snprintf(why, sizeof why, "read error");
  else if (len < 28 || memcmp(data, CKPT_MAGIC, 8))
    snprintf(why, sizeof why, "not an nmsgait optimize checkpoint (bad magic or too short, %zu bytes)", len);
  else {
    nms_rbuf h = {data, len, 8, 0, 0};
    uint32_t ver = nms_rbuf_u32(&h);
    uint64_t plen = nms_rbuf_u64(&h);
    if (ver < 1u || ver > CKPT_VERSION)
      snprintf(why, sizeof why, "checkpoint version %u, this build reads versions 1 to %u", ver,
               CKPT_VERSION);
    else if (plen != len - 28)
      snprintf(why, sizeof why, "truncated or padded: %zu bytes, the header says %llu",
               len, (unsigned long long)(plen + 28));
    else {
      nms_rbuf t = {data, len, 20 + (size_t)plen, 0, 0};
      uint64_t sum = nms_rbuf_u64(&t);
      if (sum != nms_fnv1a64(data + 20, (size_t)plen))
        snprintf(why, sizeof why, "checksum mismatch (the file is damaged)");
      else {
        r = calloc(1, sizeof *r);
        if (!r) snprintf(why, sizeof why, "out of memory");
        else {
          nms_rbuf pb = {data + 20, (size_t)plen, 0, 0, 0};
          if (get_run(&pb, r, ver, why, sizeof why)) {
            run_free(r);
            r = NULL;
          }
        }
      }
    }
  }
  free(data);
  if (!r) nms_error_set(err, NMS_ERR_INPUT, "%s: %s", path, why);
  return r;
}

/* Evaluation --------------------------------------------------------------------------------- */

static int default_objective(const nms_model *m, const nms_params *p, const nms_walk_options *o,
                             nms_walk_eval *ev, nms_error *err, void *user) {
  (void)user;
  return nms_walk_evaluate(m, p, o, ev, err);
}

typedef struct {
  const nms_model *m;
  const run_t *r;
  const nms_params *base;
  const nms_walk_options *walk;
  nms_objective_fn fn;
  void *user;
  const double *X; /* candidates k0..k1-1, row k at X + k n */
  int k0, k1;
  nms_walk_eval *ev; /* indexed k - k0 */
  int *rc;
  char (*msg)[MSG_CAP];
  int next;
} pool_t;

static void *pool_work(void *arg) {
  pool_t *p = arg;
  nms_params *par = malloc(sizeof *par);
  for (;;) {
    int k = __atomic_fetch_add(&p->next, 1, __ATOMIC_RELAXED);
    if (k >= p->k1) break;
    int i = k - p->k0;
    nms_error e = {0};
    if (!par) {
      p->rc[i] = -1;
      snprintf(p->msg[i], MSG_CAP, "out of memory");
      continue;
    }
    candidate_params(p->r, p->base, p->X + (size_t)k * p->r->n, par);
    p->rc[i] = p->fn(p->m, par, p->walk, &p->ev[i], &e, p->user) ? -1 : 0;
    if (p->rc[i]) snprintf(p->msg[i], MSG_CAP, "%.240s", e.msg);
  }
  free(par);
  return NULL;
}

/* evaluates candidates k0..k1-1 with up to `threads` threads */
static void eval_range(pool_t *p, int threads) {
  p->next = p->k0;
  int count = p->k1 - p->k0;
  if (threads > count) threads = count;
  if (threads <= 1) {
    pool_work(p);
    return;
  }
  pthread_t tid[256];
  int started = 0;
  for (int t = 0; t < threads && t < 256; t++) {
    if (pthread_create(&tid[t], NULL, pool_work, p)) break;
    started++;
  }
  if (!started) pool_work(p);
  for (int t = 0; t < started; t++) pthread_join(tid[t], NULL);
}

static int resolve_threads(int threads) {
  if (threads > 0) return threads > 256 ? 256 : threads;
  long nc = sysconf(_SC_NPROCESSORS_ONLN);
  int t = nc > 0 ? (int)nc : 1;
#ifdef NMS_MPI
  int init = 0;
  MPI_Initialized(&init);
  if (init) {
    MPI_Comm local;
    int ln = 1;
    if (MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local) ==
        MPI_SUCCESS) {
      MPI_Comm_size(local, &ln);
      MPI_Comm_free(&local);
    }
    t = t / (ln > 0 ? ln : 1);
    if (t < 1) t = 1;
  }
#endif
  return t > 256 ? 256 : t;
}

#ifdef NMS_MPI
enum { MPI_CMD_STOP = 0, MPI_CMD_EVAL = 1 };

static int mpi_size(void) {
  int init = 0, fin = 0, size = 1;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  if (init && !fin) MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

/* one generation on all ranks; called by rank 0 and, with the broadcast data, by the workers */
static void mpi_generation(pool_t *p, int lambda, int threads, nms_walk_eval *ev_all,
                           int *rc_all, char (*msg_all)[MSG_CAP]) {
  int size, rank;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int k0 = (int)((long)lambda * rank / size), k1 = (int)((long)lambda * (rank + 1) / size);
  int cnt = k1 - k0;
  nms_walk_eval *ev = malloc((cnt ? cnt : 1) * sizeof *ev);
  int *rc = calloc(cnt ? cnt : 1, sizeof *rc);
  char(*msg)[MSG_CAP] = calloc(cnt ? cnt : 1, MSG_CAP);
  p->k0 = k0;
  p->k1 = k1;
  p->ev = ev;
  p->rc = rc;
  p->msg = msg;
  if (cnt) eval_range(p, threads);
  int *counts = NULL, *displs = NULL, *bc = NULL, *bd = NULL, *mc = NULL, *md = NULL;
  if (rank == 0) {
    counts = malloc(size * sizeof *counts);
    displs = malloc(size * sizeof *displs);
    bc = malloc(size * sizeof *bc);
    bd = malloc(size * sizeof *bd);
    mc = malloc(size * sizeof *mc);
    md = malloc(size * sizeof *md);
    for (int q = 0; q < size; q++) {
      int a = (int)((long)lambda * q / size), z = (int)((long)lambda * (q + 1) / size);
      counts[q] = z - a;
      displs[q] = a;
      bc[q] = (z - a) * (int)sizeof(nms_walk_eval);
      bd[q] = a * (int)sizeof(nms_walk_eval);
      mc[q] = (z - a) * MSG_CAP;
      md[q] = a * MSG_CAP;
    }
  }
  MPI_Gatherv(ev, cnt * (int)sizeof(nms_walk_eval), MPI_BYTE, ev_all, bc, bd, MPI_BYTE, 0,
              MPI_COMM_WORLD);
  MPI_Gatherv(rc, cnt, MPI_INT, rc_all, counts, displs, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Gatherv(msg, cnt * MSG_CAP, MPI_CHAR, msg_all, mc, md, MPI_CHAR, 0, MPI_COMM_WORLD);
  free(counts), free(displs), free(bc), free(bd), free(mc), free(md);
  free(ev), free(rc), free(msg);
}

void nms_optimize_mpi_stop(void) {
  if (mpi_size() <= 1) return;
  int hdr[3] = {MPI_CMD_STOP, 0, 0};
  MPI_Bcast(hdr, 3, MPI_INT, 0, MPI_COMM_WORLD);
}

int nms_optimize_mpi_worker(const nms_model *m, int threads, nms_error *err) {
  threads = resolve_threads(threads);
  run_t *r = calloc(1, sizeof *r);
  nms_params *base = malloc(sizeof *base);
  nms_walk_options walk;
  if (!r || !base) {
    free(r);
    free(base);
    nms_error_set(err, NMS_ERR_INTERNAL, "MPI worker: out of memory");
    return -1;
  }
  for (;;) {
    int hdr[3];
    MPI_Bcast(hdr, 3, MPI_INT, 0, MPI_COMM_WORLD);
    if (hdr[0] != MPI_CMD_EVAL) break;
    int lambda = hdr[1];
    r->n = hdr[2];
    MPI_Bcast(r->idx, r->n, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Bcast(&walk, (int)sizeof walk, MPI_BYTE, 0, MPI_COMM_WORLD);
    MPI_Bcast(base, (int)sizeof *base, MPI_BYTE, 0, MPI_COMM_WORLD);
    double *X = malloc((size_t)lambda * r->n * sizeof *X);
    MPI_Bcast(X, lambda * r->n, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    pool_t p = {m, r, base, &walk, default_objective, NULL, X, 0, 0, NULL, NULL, NULL, 0};
    mpi_generation(&p, lambda, threads, NULL, NULL, NULL);
    free(X);
  }
  free(r);
  free(base);
  return 0;
}
#endif

/* all candidates of a generation: threads here, and every rank under MPI */
static void eval_generation(const nms_model *m, const run_t *r, const nms_optimize_options *ses,
                            const double *X, int threads, nms_walk_eval *ev, int *rc,
                            char (*msg)[MSG_CAP]) {
  nms_objective_fn fn = ses->objective ? ses->objective : default_objective;
  pool_t p = {m, r, &r->base, &r->opt.walk, fn, ses->objective_user, X, 0, r->lambda, ev, rc,
              msg, 0};
#ifdef NMS_MPI
  if (mpi_size() > 1) {
    int hdr[3] = {MPI_CMD_EVAL, r->lambda, r->n};
    MPI_Bcast(hdr, 3, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Bcast((void *)r->idx, r->n, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Bcast((void *)&r->opt.walk, (int)sizeof r->opt.walk, MPI_BYTE, 0, MPI_COMM_WORLD);
    MPI_Bcast((void *)&r->base, (int)sizeof r->base, MPI_BYTE, 0, MPI_COMM_WORLD);
    MPI_Bcast((void *)X, r->lambda * r->n, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    mpi_generation(&p, r->lambda, threads, ev, rc, msg);
    return;
  }
#endif
  eval_range(&p, threads);
}

/* The generation loop ------------------------------------------------------------------------ */

static void progress_line(const run_t *r, double rate, int final) {
  long left = (long)(r->opt.generations - r->gen) * r->lambda;
  double eta = rate > 0 ? left / rate : 0;
  int h = (int)(eta / 3600), mi = (int)(fmod(eta, 3600) / 60), s = (int)fmod(eta, 60);
  const hist_row *x = &r->hist[r->nhist - 1];
  fprintf(stderr,
          "\rgeneration %lld/%d  best %.6g%s  mean %.4g  %.2f eval/s  ETA %d:%02d:%02d   %s",
          (long long)r->gen, r->opt.generations, x->best_score, r->best_ev.walked ? " (walks)" : "",
          x->mean_score, rate, h, mi, s, final ? "\n" : "");
  fflush(stderr);
}

static int run_loop(const nms_model *m, run_t *r, const char *dir, const nms_optimize_options *ses,
                    nms_optimize_result *res, nms_error *err) {
  int threads = resolve_threads(ses->threads);
  int progress = ses->progress < 0 ? isatty(STDERR_FILENO) : ses->progress;
  int n = r->n, L = r->lambda;
  double *X = malloc((size_t)L * n * sizeof *X), *f = malloc(L * sizeof *f);
  double *score = malloc(L * sizeof *score);
  nms_walk_eval *ev = malloc(L * sizeof *ev);
  int *rc = malloc(L * sizeof *rc);
  char(*msg)[MSG_CAP] = malloc((size_t)L * MSG_CAP);
  nms_params *cand = malloc(sizeof *cand);
  int status = -1;
  int64_t gen0 = r->gen;
  double t_start = now_s();
  if (!X || !f || !score || !ev || !rc || !msg || !cand) {
    nms_error_set(err, NMS_ERR_INTERNAL, "optimize: out of memory");
    goto done;
  }
  int session_gens = 0;
  while (r->gen < r->opt.generations) {
    if (ses->stop_after > 0 && session_gens >= ses->stop_after) break;
    double t0 = now_s();
    int arc = r->opt.algorithm == NMS_ALG_GA ? nms_ga_ask(r->ga, X) : nms_cmaes_ask(r->es, X);
    if (arc) {
      nms_error_set(err, NMS_ERR_INTERNAL, "optimize: the optimizer failed to propose candidates");
      goto done;
    }
    memset(rc, 0, L * sizeof *rc);
    eval_generation(m, r, ses, X, threads, ev, rc, msg);
    int gbest = -1, walked = 0, nfin = 0, nfail = 0;
    double sum = 0;
    for (int k = 0; k < L; k++) {
      score[k] = rc[k] || isnan(ev[k].score) ? -INFINITY : ev[k].score;
      if (rc[k]) {
        if (!nfail) fprintf(stderr, "%soptimize: generation %lld, candidate %d: %s\n",
                            progress ? "\n" : "", (long long)r->gen, k, msg[k]);
        nfail++;
      }
      f[k] = -score[k];
      if (isfinite(score[k])) {
        sum += score[k];
        nfin++;
      }
      if (!rc[k] && ev[k].walked) walked++;
      if (gbest < 0 || score[k] > score[gbest]) gbest = k;
    }
    if (r->opt.algorithm == NMS_ALG_GA) nms_ga_tell(r->ga, f);
    else nms_cmaes_tell(r->es, f);
    int better = !r->has_best || score[gbest] > r->best_score;
    /* with the hold's descent, a walk on less of the hold replaces a walk on more whatever
     * their ranks (the score's 0.9 (1 - share) alone would let a better rank one step up
     * win: 0.1 rank can outweigh 0.9 D), and never the other way round */
    if (r->opt.walk.hold_descent > 0 && r->has_best && r->best_ev.walked && !rc[gbest] &&
        ev[gbest].walked) {
      const double s = r->opt.walk.hold_share;
      better = s < r->best_ev.hold_share ||
               (s == r->best_ev.hold_share && score[gbest] > r->best_score);
    }
    if (better) {
      candidate_params(r, &r->base, X + (size_t)gbest * n, cand);
      r->best_params = *cand;
      r->best_score = score[gbest];
      r->best_ev = ev[gbest];
      if (rc[gbest]) {
        memset(&r->best_ev, 0, sizeof r->best_ev);
        r->best_ev.score = -INFINITY;
        r->best_ev.twin_s = r->best_ev.twin_rate_per_s = NAN; /* (none ran) */
      }
      r->best_ev.hold_share = r->opt.walk.hold_share;
      r->has_best = 1;
    }
    /* the paper's initial-condition update (unless the run keeps its start: ic_update_off) */
    if (!r->opt.walk.ic_update_off && !rc[gbest] && ev[gbest].walked && ev[gbest].has_mid_state)
      nms_params_set_initial_state(m, &r->base, ev[gbest].mid_state);
    r->gen++;
    r->evals += L;
    r->failed += nfail;
    if (r->nhist == r->caphist) {
      size_t cap = r->caphist ? 2 * r->caphist : 64;
      hist_row *h = realloc(r->hist, cap * sizeof *h);
      if (!h) {
        nms_error_set(err, NMS_ERR_INTERNAL, "optimize: out of memory");
        goto done;
      }
      r->hist = h;
      r->caphist = cap;
    }
    double wall = now_s() - t0;
    r->total_wall_s += wall;
    hist_row *hr = &r->hist[r->nhist++];
    hr->generation = r->gen;
    hr->evaluations = r->evals;
    hr->walked_count = walked;
    hr->best_score = r->best_score;
    hr->mean_score = nfin ? sum / nfin : NAN;
    hr->gen_best_score = score[gbest];
    hr->best_distance_m = r->best_ev.distance_m;
    hr->best_time_s = r->best_ev.time_s;
    hr->best_S = r->best_ev.specific_power;
    hr->best_D = r->best_ev.tension_rate;
    hr->best_C = r->best_ev.criterion;
    hr->spread = r->opt.algorithm == NMS_ALG_GA ? nms_ga_spread(r->ga) : r->es->sigma;
    hr->wall_s = wall;
    hr->hold_share = r->opt.walk.hold_share;
    /* the hold's descent: down after a generation that walked (with descent_walk_frac, in
     * which at least that share of the candidates walked: need of them, else one), up by half
     * a step after NMS_HOLD_WAIT_GENS generations in a row on this share with fewer (without
     * a walk, for one) */
    if (r->opt.walk.hold_descent > 0) {
      nms_walk_options *w = &r->opt.walk;
      const long need = (long)fmax(1.0, ceil(w->descent_walk_frac * (double)L - 1e-9));
      size_t k = 0;
      while (k < NMS_HOLD_WAIT_GENS && k < r->nhist &&
             r->hist[r->nhist - 1 - k].hold_share == w->hold_share &&
             r->hist[r->nhist - 1 - k].walked_count < need)
        k++;
      if (walked >= need) w->hold_share = fmax(0.0, w->hold_share - w->hold_descent);
      else if (k >= NMS_HOLD_WAIT_GENS) w->hold_share = fmin(1.0, w->hold_share + 0.5 * w->hold_descent);
      /* (repeated steps of D leave a residue where they should reach 0: 1 - 10 x 0.1 is
       * 1.4e-16; none of the hold is 0) */
      if (w->hold_share < 1e-9) w->hold_share = 0.0;
    }
    if (write_outputs(r, dir, err)) goto done;
    session_gens++;
    if (progress) {
      double el = now_s() - t_start;
      progress_line(r, el > 0 ? (r->gen - gen0) * L / el : 0, r->gen == r->opt.generations);
    }
  }
  status = 0;
done:
  if (res) {
    memset(res, 0, sizeof *res);
    res->generations = (int)r->gen;
    res->resumed_from = (int)gen0;
    res->evaluations = (long)r->evals;
    res->dimension = r->n;
    res->population = r->lambda;
    res->best_score = r->has_best ? r->best_score : NAN;
    res->best = r->best_ev;
    res->wall_s = now_s() - t_start;
    res->evals_per_s = res->wall_s > 0 ? (r->gen - gen0) * L / res->wall_s : 0;
    res->failed_evaluations = (long)r->failed;
    res->twin_on = r->opt.walk.twin.weight > 0;
    res->twin_every_start = r->opt.walk.twin_every_start;
    res->hold_descent = r->opt.walk.hold_descent;
    res->hold_share = r->opt.walk.hold_share;
    res->descent_of = nms_descent_mask(&r->opt.walk);
  }
  free(X), free(f), free(score), free(ev), free(rc), free(msg), free(cand);
  return status;
}

static int make_dir(const char *dir, nms_error *err) {
  struct stat sb;
  if (stat(dir, &sb) == 0) {
    if (S_ISDIR(sb.st_mode)) return 0;
    nms_error_set(err, NMS_ERR_INPUT, "%s: exists and is not a directory", dir);
    return -1;
  }
  if (mkdir(dir, 0755) && errno != EEXIST) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: cannot create the directory: %s", dir, strerror(errno));
    return -1;
  }
  return 0;
}

/* DIR/lock, held (flock) while a run writes DIR: a second run on the same directory is
 * refused; the kernel releases it when the process ends, however it ends.  Returns the
 * descriptor, or -1 with err set. */
static int lock_dir(const char *dir, nms_error *err) {
  char path[2100];
  path_in(path, sizeof path, dir, "lock");
  int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: cannot create: %s", path, strerror(errno));
    return -1;
  }
  if (flock(fd, LOCK_EX | LOCK_NB)) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: another nmsgait optimize is running in %s", path, dir);
    close(fd);
    return -1;
  }
  return fd;
}

int nms_optimize(const nms_model *m, const nms_params *start, const nms_optimize_options *o,
                 const char *out_dir, nms_optimize_result *res, nms_error *err) {
  if (nms_params_check(start, err)) return -1;
  if (o->algorithm != NMS_ALG_CMAES && o->algorithm != NMS_ALG_GA) {
    nms_error_set(err, NMS_ERR_INPUT, "optimize: unknown algorithm %d", (int)o->algorithm);
    return -1;
  }
  if (o->walk.steps < 1 || !(o->walk.max_time_s > 0)) {
    nms_error_set(err, NMS_ERR_INPUT, "optimize: steps must be >= 1 and the time limit > 0");
    return -1;
  }
  double sigma0 = o->sigma0 ? o->sigma0 : NMS_OPT_DEFAULT_SIGMA;
  if (!(sigma0 > 0 && sigma0 <= 10)) {
    nms_error_set(err, NMS_ERR_INPUT, "optimize: initial step %g is not in (0, 10]", sigma0);
    return -1;
  }
  run_t *r = calloc(1, sizeof *r);
  if (!r) {
    nms_error_set(err, NMS_ERR_INTERNAL, "optimize: out of memory");
    return -1;
  }
  r->opt = *o;
  /* (the padding travels in the checkpoint's copy of the struct: always 0 there) */
  r->opt.walk.pad_after_twin_every_start = r->opt.walk.pad_after_ic_update_off = 0;
  r->opt.sigma0 = sigma0;
  r->opt.objective = NULL;
  r->opt.objective_user = NULL;
  for (int k = 0; k < NMS_NSEARCH; k++)
    if (start->searched[k]) r->idx[r->n++] = k;
  if (r->n == 0) {
    nms_error_set(err, NMS_ERR_INPUT, "optimize: no parameter is searched (all are fixed)");
    run_free(r);
    return -1;
  }
  char dwhy[256];
  if (nms_descent_check(&o->walk, dwhy, sizeof dwhy)) {
    nms_error_set(err, NMS_ERR_INPUT, "optimize: %s", dwhy);
    run_free(r);
    return -1;
  }
  if (nms_twin_check(&o->walk, dwhy, sizeof dwhy)) {
    nms_error_set(err, NMS_ERR_INPUT, "optimize: %s", dwhy);
    run_free(r);
    return -1;
  }
  if (o->walk.ic_update_off != 0 && o->walk.ic_update_off != 1) {
    nms_error_set(err, NMS_ERR_INPUT, "optimize: the initial-condition update's switch is %d, "
                  "neither 0 nor 1", (int)o->walk.ic_update_off);
    run_free(r);
    return -1;
  }
  /* the starts scale the initial speeds: kept at a start file's without any, they stay one */
  if (o->walk.ic_update_off && o->walk.starts > 1 && !start->has_init) {
    nms_error_set(err, NMS_ERR_INPUT, "optimize: --ic-update off with %d starts needs a start "
                  "file with an initial state (init_* lines): without one every start is the "
                  "same, at rest", o->walk.starts);
    run_free(r);
    return -1;
  }
  /* (the descent starts from the whole of the stage's hold) */
  r->opt.walk.hold_share = r->best_ev.hold_share = 1.0;
  r->best_ev.twin_s = r->best_ev.twin_rate_per_s = NAN; /* (no best yet) */
  int maxpop = o->algorithm == NMS_ALG_GA ? NMS_GA_MAXPOP : NMS_CMA_MAXLAMBDA;
  int minpop = o->algorithm == NMS_ALG_GA ? 4 : 2;
  int L = o->population ? o->population : nms_optimize_default_population(o->algorithm, r->n);
  if (L < minpop || L > maxpop) {
    nms_error_set(err, NMS_ERR_INPUT, "optimize: population %d is not in %d..%d", L, minpop, maxpop);
    run_free(r);
    return -1;
  }
  r->lambda = r->opt.population = L;
  if (o->generations < 0 || o->generations > NMS_OPT_MAX_GENERATIONS) {
    nms_error_set(err, NMS_ERR_INPUT, "optimize: generations %d out of range", o->generations);
    run_free(r);
    return -1;
  }
  if (!o->generations) r->opt.generations = (NMS_OPT_PAPER_EVALUATIONS + L - 1) / L;
  r->base = *start;
  double v[NMS_NSEARCH], x0[NMS_NSEARCH];
  nms_params_to_vector(start, v);
  for (int j = 0; j < r->n; j++) {
    int k = r->idx[j];
    double x = (v[k] - start->lo[k]) / (start->hi[k] - start->lo[k]);
    x0[j] = x < 0 ? 0 : x > 1 ? 1 : x;
  }
  int irc;
  if (o->algorithm == NMS_ALG_GA) {
    nms_ga_setting s;
    nms_ga_setting_default(&s);
    s.pop = L;
    s.mut_sigma = sigma0; /* mutation on the scale of the initial spread */
    irc = !(r->ga = nms_ga_new()) || nms_ga_init(r->ga, r->n, &s, x0, sigma0, o->seed);
  } else {
    irc = !(r->es = nms_cmaes_new()) || nms_cmaes_init(r->es, r->n, L, x0, sigma0, 1, o->seed);
  }
  if (irc) {
    nms_error_set(err, NMS_ERR_INTERNAL, "optimize: cannot set up the optimizer");
    run_free(r);
    return -1;
  }
  r->caphist = 64;
  r->hist = malloc(r->caphist * sizeof *r->hist);
  if (!r->hist) {
    nms_error_set(err, NMS_ERR_INTERNAL, "optimize: out of memory");
    run_free(r);
    return -1;
  }
  int lock = -1;
  if (make_dir(out_dir, err) || (lock = lock_dir(out_dir, err)) < 0 ||
      write_outputs(r, out_dir, err)) {
    if (lock >= 0) close(lock);
    run_free(r);
    return -1;
  }
  int rc = run_loop(m, r, out_dir, o, res, err);
  close(lock);
  run_free(r);
  return rc;
}

int nms_optimize_resume(const nms_model *m, const char *out_dir, int generations,
                        const nms_optimize_options *session, nms_optimize_result *res,
                        nms_error *err) {
  /* read (errors name the checkpoint), lock, and read again under the lock */
  run_t *r = read_checkpoint(out_dir, err);
  if (!r) return -1;
  run_free(r);
  int lock = lock_dir(out_dir, err);
  if (lock < 0) return -1;
  r = read_checkpoint(out_dir, err);
  if (!r) {
    close(lock);
    return -1;
  }
  if (generations > 0) {
    if (generations < r->gen || generations > NMS_OPT_MAX_GENERATIONS) {
      nms_error_set(err, NMS_ERR_INPUT,
                    "optimize: --generations %d is below the %lld generations already done",
                    generations, (long long)r->gen);
      close(lock);
      run_free(r);
      return -1;
    }
    r->opt.generations = generations;
  }
  nms_optimize_options ses;
  nms_optimize_options_default(&ses);
  if (session) ses = *session;
  /* the files may be one generation ahead of the checkpoint: bring them back to it */
  int rc = write_outputs(r, out_dir, err);
  if (!rc) rc = run_loop(m, r, out_dir, &ses, res, err);
  close(lock);
  run_free(r);
  return rc;
}

int nms_optimize_peek(const char *out_dir, nms_optimize_options *o, int *generations_done,
                      nms_error *err) {
  run_t *r = read_checkpoint(out_dir, err);
  if (!r) return -1;
  *o = r->opt;
  if (generations_done) *generations_done = (int)r->gen;
  run_free(r);
  return 0;
}
