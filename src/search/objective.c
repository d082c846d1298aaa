/* search/objective: one evaluation of a candidate (docs/search.md). */
#include "search/objective.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "assist.h"
#include "controller.h"
#include "model.h"
#include "passive.h"

uint64_t nms_descent_mask(const nms_walk_options *o) {
  return o->descent_of ? o->descent_of : NMS_DESCENT_HOLD;
}

int nms_descent_parse(const char *list, uint64_t *mask, nms_error *err) {
  uint64_t m = 0;
  const char *p = list ? list : "";
  if (!*p) {
    nms_error_set(err, NMS_ERR_INPUT, "an empty list (hold, or parts of the aid as --assist-off "
                  "names them)");
    return -1;
  }
  for (;;) {
    size_t n = strcspn(p, ",");
    uint64_t bit = 0;
    if (n == 4 && !strncmp(p, "hold", 4)) {
      bit = NMS_DESCENT_HOLD;
    } else if (n > 0 && !memchr(p, '=', n)) {
      /* a part of the aid, by the names assist_parse_off knows */
      char one[64];
      double cut[NMS_ASSIST_NPART];
      nms_error e2;
      if (n < sizeof one) {
        memcpy(one, p, n);
        one[n] = '\0';
        if (strcmp(one, "none") && !assist_parse_off(one, cut, &e2))
          for (int k = 0; k < NMS_ASSIST_NPART; k++)
            if (cut[k] > 0) bit = NMS_DESCENT_PART(k);
      }
    }
    if (!bit) {
      char known[160];
      nms_descent_format(NMS_DESCENT_ALL, known, sizeof known);
      if (n == 0)
        nms_error_set(err, NMS_ERR_INPUT, "an empty item in '%s' (%s)", list, known);
      else
        nms_error_set(err, NMS_ERR_INPUT, "'%.*s' is neither the hold nor a part of the aid (%s; "
                      "a part goes wholly, no NAME=F)", (int)n, p, known);
      return -1;
    }
    if (m & bit) {
      nms_error_set(err, NMS_ERR_INPUT, "'%.*s' is named twice", (int)n, p);
      return -1;
    }
    m |= bit;
    if (!p[n]) break;
    p += n + 1;
  }
  *mask = m;
  return 0;
}

double nms_descent_cut(double cut, double share) {
  return share < 1.0 ? 1.0 - share * (1.0 - cut) : cut;
}

void nms_descent_format(uint64_t mask, char *buf, size_t cap) {
  if (!cap) return;
  buf[0] = '\0';
  size_t len = 0;
  if (mask & NMS_DESCENT_HOLD) len += (size_t)snprintf(buf, cap, "hold");
  for (int k = 0; k < NMS_ASSIST_NPART && len < cap; k++)
    if (mask & NMS_DESCENT_PART(k)) {
      double cut[NMS_ASSIST_NPART] = {0};
      char one[64];
      cut[k] = 1.0;
      assist_format_off(cut, one, sizeof one);
      len += (size_t)snprintf(buf + len, cap - len, "%s%s", len ? "," : "", one);
    }
}

int nms_twin_check(const nms_walk_options *o, char *why, size_t cap) {
  const nms_twin *t = &o->twin;
  if (!(t->weight >= 0 && t->weight <= 100)) {
    snprintf(why, cap, "the twin's weight %g is not in [0, 100]", t->weight);
    return -1;
  }
  if (o->twin_every_start != 0 && o->twin_every_start != 1) {
    snprintf(why, cap, "the twin at every start is %d, neither 0 nor 1", (int)o->twin_every_start);
    return -1;
  }
  if (!(o->twin_rate_ref_per_s == 0 ||
        (o->twin_rate_ref_per_s > 0 && o->twin_rate_ref_per_s <= NMS_TWIN_RATE_REF_MAX))) {
    snprintf(why, cap, "the twin's growth reference %g /s is neither 0 nor in (0, %g]",
             o->twin_rate_ref_per_s, NMS_TWIN_RATE_REF_MAX);
    return -1;
  }
  if (!(t->weight > 0)) {
    if (o->twin_every_start || o->twin_rate_ref_per_s > 0) {
      snprintf(why, cap, "the twin %s needs the twin (its weight is %g)",
               o->twin_every_start ? "at every start" : "in the rank", t->weight);
      return -1;
    }
    return 0;
  }
  if (!(t->eps >= 0 && t->eps <= 1) || !(t->threshold_rad > 0 && t->threshold_rad <= M_PI / 2)) {
    snprintf(why, cap, "the twin's change %g is not in [0, 1] or its threshold %g rad not in "
             "(0, pi/2]", t->eps, t->threshold_rad);
    return -1;
  }
  return 0;
}

int nms_descent_check(const nms_walk_options *o, char *why, size_t cap) {
  if (!(o->hold_descent >= 0 && o->hold_descent <= 1)) {
    snprintf(why, cap, "--hold-descent: %g is not a share in (0, 1]", o->hold_descent);
    return -1;
  }
  if (o->descent_of & ~NMS_DESCENT_ALL) {
    snprintf(why, cap, "--descent-of: bits %#llx name nothing this build knows",
             (unsigned long long)(o->descent_of & ~NMS_DESCENT_ALL));
    return -1;
  }
  if (!(o->descent_walk_frac >= 0 && o->descent_walk_frac <= 1)) {
    snprintf(why, cap, "--descent-walkers: %g is not a share in (0, 1]", o->descent_walk_frac);
    return -1;
  }
  if (!(o->hold_descent > 0)) {
    if (o->descent_of || o->descent_walk_frac > 0) {
      snprintf(why, cap, "--%s: it says %s and needs --hold-descent",
               o->descent_of ? "descent-of" : "descent-walkers",
               o->descent_of ? "what the descent takes away" : "when the descent steps down");
      return -1;
    }
    return 0;
  }
  const uint64_t dm = nms_descent_mask(o);
  if (dm & NMS_DESCENT_HOLD) {
    if (!(o->sim.assist > 0 && (o->sim.assist_pitch_moment_Nm != 0 || o->sim.assist_pitch_damping != 0))) {
      snprintf(why, cap, "--hold-descent: the hold's descent needs the aid on (--assist) and a "
               "pitch hold (--assist-pitch-moment, --assist-pitch-damping) to take away");
      return -1;
    }
    if (o->start_pitch_spread_Nm != 0) {
      snprintf(why, cap, "--hold-descent, --start-pitch-spread: the hold's descent takes the "
               "whole hold away, and the starts' pitch spread would stay: use one or the other");
      return -1;
    }
  }
  for (int k = 0; k < NMS_ASSIST_NPART; k++)
    if ((dm & NMS_DESCENT_PART(k)) && !(o->sim.assist > 0 && o->sim.assist_cut[k] < 1.0)) {
      char name[64];
      nms_descent_format(NMS_DESCENT_PART(k), name, sizeof name);
      snprintf(why, cap, "--descent-of: the descent takes the aid's part %s away, and the stage "
               "has none of it (the aid off, or --assist-off %s)", name, name);
      return -1;
    }
  return 0;
}

void nms_walk_options_default(nms_walk_options *o) {
  memset(o, 0, sizeof *o);
  o->steps = 6;
  o->max_time_s = 6.0;
  o->min_distance_m = 0.25 * o->steps; /* a quarter of a metre a step at least */
  o->min_time_s = 0.3 * o->steps;       /* and 0.3 s a step: no shuffling, no bouncing */
  nms_options_default(&o->sim);
  /* stricter than a plain simulation's (half the standing height): a deep crouch or a dive
   * ends the evaluation, so that it cannot pass for walking */
  o->sim.fall_height_frac = 0.8;
  o->sim.fall_tilt_deg = 45.0;
  o->sim.fall_yaw_deg = 45.0;   /* and no walking in circles */
  o->sim.fall_flight_s = 0.05;  /* and no hopping or running: walking has no flight phase */
  o->twin.eps = 1e-6;
  o->twin.threshold_rad = M_PI / 180.0;
  o->hold_share = 1.0;
}

/* The columns cols[0..ncol-1] of a cycle table (data/gait-reference/kinematics.csv: a header
 * line, then one row per percent of the cycle), in deg, into q (row-major, ncol a row), in
 * rad.  err names the file, line and field. */
static int read_cycle_columns(const char *csv_path, const char *const *cols, int ncol_want,
                              double *q, nms_error *err) {
  FILE *f = fopen(csv_path, "r");
  if (!f) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: cannot open: %s", csv_path, strerror(errno));
    return -1;
  }
  char line[8192];
  int idx[NMS_TRACK_NQ > NMS_TRACK_NHIP ? NMS_TRACK_NQ : NMS_TRACK_NHIP], ncol = 0, rc = -1, row = 0;
  for (int k = 0; k < ncol_want; k++) idx[k] = -1;
  if (!fgets(line, sizeof line, f)) {
    nms_error_set(err, NMS_ERR_INPUT, "%s:1: empty file", csv_path);
    goto done;
  }
  for (char *save = NULL, *tok = strtok_r(line, ",\r\n", &save); tok;
       tok = strtok_r(NULL, ",\r\n", &save), ncol++)
    for (int k = 0; k < ncol_want; k++)
      if (!strcmp(tok, cols[k])) idx[k] = ncol;
  for (int k = 0; k < ncol_want; k++)
    if (idx[k] < 0) {
      nms_error_set(err, NMS_ERR_INPUT, "%s:1: field '%s': no such column", csv_path, cols[k]);
      goto done;
    }
  while (row < NMS_TRACK_N && fgets(line, sizeof line, f)) {
    char *p = line;
    for (int c = 0; c < ncol; c++) {
      char *end;
      double v = strtod(p, &end);
      if (end == p || !isfinite(v)) {
        nms_error_set(err, NMS_ERR_INPUT, "%s:%d: field %d: not a number", csv_path, row + 2, c + 1);
        goto done;
      }
      for (int k = 0; k < ncol_want; k++)
        if (idx[k] == c) q[row * ncol_want + k] = v * M_PI / 180.0;
      p = end;
      if (*p == ',') p++;
    }
    row++;
  }
  if (row < NMS_TRACK_N) {
    nms_error_set(err, NMS_ERR_INPUT, "%s:%d: %d rows of the cycle, %d needed (0..100 %%)", csv_path,
                  row + 2, row, NMS_TRACK_N);
    goto done;
  }
  rc = 0;
done:
  fclose(f);
  return rc;
}

int nms_track_read(const char *csv_path, nms_track *t, nms_error *err) {
  static const char *const col[NMS_TRACK_NQ] = {"hip_flexion_r_deg", "knee_flexion_r_deg",
                                                "ankle_dorsiflexion_r_deg", "hip_flexion_l_deg",
                                                "knee_flexion_l_deg", "ankle_dorsiflexion_l_deg"};
  if (read_cycle_columns(csv_path, col, NMS_TRACK_NQ, &t->q[0][0], err)) return -1;
  t->on = 1;
  if (!(t->cycle_s > 0)) t->cycle_s = 1.1;
  if (!(t->weight > 0)) t->weight = 1.0;
  if (!(t->sigma_rad > 0)) t->sigma_rad = 0.3;
  return 0;
}

int nms_track_hips_read(const char *csv_path, double weight, nms_track_hips *h, nms_error *err) {
  /* the reference's signs are ours (tools/reference_init.c): adduction and internal rotation + */
  static const char *const col[NMS_TRACK_NHIP] = {"hip_adduction_r_deg", "hip_rotation_r_deg",
                                                  "hip_adduction_l_deg", "hip_rotation_l_deg"};
  if (read_cycle_columns(csv_path, col, NMS_TRACK_NHIP, &h->q[0][0], err)) return -1;
  h->weight = weight;
  return 0;
}

int nms_track_pelvis_read(const char *csv_path, double weight, nms_track_pelvis *t,
                          nms_error *err) {
  static const char *const col[1] = {"pelvis_tilt_deg"};
  if (read_cycle_columns(csv_path, col, 1, t->q, err)) return -1;
  for (int r = 0; r < NMS_TRACK_N; r++) t->q[r] = -t->q[r]; /* + posterior there, - here */
  t->weight = weight;
  return 0;
}

int nms_track_trunk_read(const char *csv_path, double weight, nms_track_trunk *t,
                         nms_error *err) {
  /* the reference's signs are ours (tools/reference_init.c): bending right, front turning left + */
  static const char *const col[NMS_TRACK_NTRUNK] = {"lumbar_bending_deg", "lumbar_rotation_deg"};
  if (read_cycle_columns(csv_path, col, NMS_TRACK_NTRUNK, &t->q[0][0], err)) return -1;
  t->weight = weight;
  return 0;
}

double nms_assisted_walk_rank(double load, double tracking_s, double max_time_s,
                              const nms_track *t) {
  double lean = 1.0 / (1.0 + 10.0 * load);
  if (!t->on) return lean;
  /* the tracking's share grows with its weight: W / (W + 2), one half at the recipe's W = 2 */
  double share = t->weight / (t->weight + 2.0);
  return (1.0 - share) * lean + share * fmin(1.0, tracking_s / max_time_s);
}

typedef struct {
  const nms_model *m;
  const nms_track *t;
  const nms_track_hips *h; /* weight 0: off */
  const nms_track_pelvis *pv; /* weight 0: off */
  const nms_track_trunk *tr;  /* weight 0: off */
  double limit_ref; /* nms_walk_options.limit_ref_bw_m */
  double dt, sum;
  double limit_sum; /* of passive_limit_load over the samples */
  long n;
} track_ctx;

/* at each output sample: exp(-e^2 / sigma^2) dt, e the RMS leg-angle error at this time,
 * divided by 1 + L / limit_ref when that is on (L the posture's joint-limit load): human
 * walking hardly touches its joint limits, and the walkers that lived on them were chaotic */
static void track_sample(void *ctx, double t, const double *x, int n) {
  (void)n;
  track_ctx *c = ctx;
  static const int paper_q[NMS_TRACK_NQ] = {11, 12, 13, 16, 17, 18};
  static const int paper_hip_q[NMS_TRACK_NHIP] = {10, 9, 15, 14};
  double ph = fmod(t / c->t->cycle_s, 1.0) * (NMS_TRACK_N - 1);
  int r0 = (int)ph;
  if (r0 >= NMS_TRACK_N - 1) r0 = NMS_TRACK_N - 2;
  double f = ph - r0, e2 = 0.0, e2h = 0.0, wh = c->h->weight;
  for (int k = 0; k < NMS_TRACK_NQ; k++) {
    double ref = c->t->q[r0][k] + f * (c->t->q[r0 + 1][k] - c->t->q[r0][k]);
    double d = x[c->m->coord[paper_q[k] - 1].qpos] - ref;
    e2 += d * d;
  }
  if (wh > 0)
    for (int k = 0; k < NMS_TRACK_NHIP; k++) {
      double ref = c->h->q[r0][k] + f * (c->h->q[r0 + 1][k] - c->h->q[r0][k]);
      double d = x[c->m->coord[paper_hip_q[k] - 1].qpos] - ref;
      e2h += d * d;
    }
  else
    wh = 0.0;
  double wp = c->pv->weight > 0 ? c->pv->weight : 0.0, e2p = 0.0;
  if (wp > 0) {
    double ref = c->pv->q[r0] + f * (c->pv->q[r0 + 1] - c->pv->q[r0]);
    double d = x[c->m->coord[2].qpos] - ref; /* q3, the pelvis tilt */
    e2p = d * d;
  }
  double wt = c->tr->weight > 0 ? c->tr->weight : 0.0, e2t = 0.0;
  if (wt > 0) {
    static const int paper_trunk_q[NMS_TRACK_NTRUNK] = {4, 5};
    for (int k = 0; k < NMS_TRACK_NTRUNK; k++) {
      double ref = c->tr->q[r0][k] + f * (c->tr->q[r0 + 1][k] - c->tr->q[r0][k]);
      double d = x[c->m->coord[paper_trunk_q[k] - 1].qpos] - ref;
      e2t += d * d;
    }
  }
  e2 = (e2 + wh * e2h + wp * e2p + wt * e2t) /
       (NMS_TRACK_NQ + NMS_TRACK_NHIP * wh + wp + NMS_TRACK_NTRUNK * wt);
  double credit = exp(-e2 / (c->t->sigma_rad * c->t->sigma_rad)) * c->dt;
  double L = passive_limit_load(c->m, x);
  c->limit_sum += L;
  c->n++;
  if (c->limit_ref > 0) credit /= 1.0 + L / c->limit_ref;
  c->sum += credit;
}

/* The twin (nms_twin): the first run records its rotational coordinates at each sample; the
 * twin compares its own with them, sample by sample (both runs sample at the same times). */
typedef struct {
  const nms_model *m;
  double *rec;          /* rows of NMS_TWIN_NANG angles (rad) */
  long cap, n;          /* rows allocated, rows recorded */
  long k;               /* the twin's next row (k == n: it compared every row) */
  double threshold_rad;
  double t_left;        /* the first sample time beyond the threshold (-1: none yet) */
  double t_last;        /* the last sample time compared */
  /* the growth-rate fit (nms_walk_eval.twin_rate_per_s): the samples in its window, and the
   * sums of t, y = log(difference in deg), t^2 and t y over them */
  long nfit;
  double st, sy, stt, sty;
  int reached;          /* the difference reached the window's floor (NMS_TWIN_RATE_LO_DEG) */
} twin_ctx;

/* the fit's slope (1/s); with too few samples, NaN if the difference stayed below the window,
 * +inf if it got there (too fast to fit) */
static double twin_rate(const twin_ctx *c) {
  if (c->nfit < NMS_TWIN_RATE_MIN_SAMPLES) return c->reached ? INFINITY : NAN;
  const double n = (double)c->nfit, den = n * c->stt - c->st * c->st;
  return den > 0 ? (n * c->sty - c->st * c->sy) / den : NAN;
}

/* the twin's comparison from its first row on: none compared, not left, no fit yet */
static void twin_restart(twin_ctx *c) {
  c->k = 0;
  c->t_left = c->t_last = -1.0;
  c->nfit = 0;
  c->reached = 0;
  c->st = c->sy = c->stt = c->sty = 0.0;
}

static void twin_angles(const nms_model *m, const double *x, double *a) {
  for (int i = 0; i < NMS_TWIN_NANG; i++) a[i] = x[m->coord[i].qpos];
}

static void twin_record(twin_ctx *c, const double *x) {
  if (c->n < c->cap) twin_angles(c->m, x, c->rec + c->n++ * NMS_TWIN_NANG);
}

static void twin_compare(void *ctx, double t, const double *x, int n) {
  (void)n;
  twin_ctx *c = ctx;
  if (c->k >= c->n || c->t_left >= 0) return;
  double a[NMS_TWIN_NANG], e2 = 0.0;
  twin_angles(c->m, x, a);
  const double *r = c->rec + c->k++ * NMS_TWIN_NANG;
  for (int i = 0; i < NMS_TWIN_NANG; i++) e2 += (a[i] - r[i]) * (a[i] - r[i]);
  c->t_last = t;
  const double rms = sqrt(e2 / NMS_TWIN_NANG), deg = rms * (180.0 / M_PI);
  if (!(deg < NMS_TWIN_RATE_LO_DEG)) c->reached = 1; /* (NaN too) */
  if (deg > NMS_TWIN_RATE_LO_DEG && deg < NMS_TWIN_RATE_HI_DEG) {
    const double y = log(deg);
    c->nfit++;
    c->st += t;
    c->sy += y;
    c->stt += t * t;
    c->sty += t * y;
  }
  if (!(rms <= c->threshold_rad)) c->t_left = t; /* (NaN: left) */
}

typedef struct {
  track_ctx *track; /* NULL: no tracking */
  twin_ctx *twin;   /* NULL: no recording */
} sample_ctx;

static void eval_sample(void *ctx, double t, const double *x, int n) {
  sample_ctx *c = ctx;
  if (c->track) track_sample(c->track, t, x, n);
  if (c->twin) twin_record(c->twin, x);
}

/* The twin of the run just made from p (opt: its options, ended at t_end_s, its samples in
 * tw): the same run with every initial speed changed by o->twin.eps; returns twin_s. */
static int twin_run(const nms_model *m, const nms_params *p, const nms_walk_options *o,
                    const nms_options *opt, double t_end_s, twin_ctx *tw, double *twin_s,
                    nms_error *err) {
  nms_params *q = malloc(sizeof *q);
  if (!q) {
    nms_error_set(err, NMS_ERR_INTERNAL, "out of memory");
    return -1;
  }
  *q = *p;
  /* (a speed the file leaves unset starts at 0; the held DOF stay held) */
  for (int i = 1; i <= NMS_NQ; i++)
    q->init_qd[i] = (q->init_qd_set >> i & 1 ? q->init_qd[i] : 0.0) + o->twin.eps;
  q->init_qd_set |= ((1ULL << NMS_NQ) - 1) << 1;
  nms_controller c;
  if (nms_controller_make(q, &c, err)) {
    free(q);
    return -1;
  }
  free(q);
  nms_options t = *opt;
  t.duration_s = t_end_s;
  t.capture_right_strike = 0;
  t.on_sample = twin_compare;
  t.on_sample_ctx = tw;
  twin_restart(tw);
  tw->threshold_rad = o->twin.threshold_rad;
  nms_result r;
  /* (a twin that diverges numerically ends there: its last compared sample counts) */
  if (nms_simulate(m, &c, &t, NULL, &r, err)) return -1;
  *twin_s = tw->t_left >= 0 ? tw->t_left : fmax(tw->t_last, 0.0);
  return 0;
}

/* pitch_extra_Nm: added to the aid's pitch hold (a start's share of start_pitch_spread_Nm);
 * tw: with the twin on, the sample buffer of the first start (and, with twin_every_start, of
 * each start; else NULL); may_walk: 0 when the
 * twin is on and the first start did not walk with its twin (then no start walks: a lucky
 * start earns nothing a stable first start has not shown) */
static int evaluate_once(const nms_model *m, const nms_params *p, const nms_walk_options *o,
                         double pitch_extra_Nm, twin_ctx *tw, int may_walk, nms_walk_eval *ev,
                         nms_error *err) {
  memset(ev, 0, sizeof *ev);
  nms_controller c;
  if (nms_controller_make(p, &c, err)) return -1;
  nms_options opt = o->sim;
  /* the hold's descent: the search's current share of the stage's hold (hold_descent), and
   * of the parts of the aid it takes away (descent_of) */
  const double share = o->hold_descent > 0 ? fmin(fmax(o->hold_share, 0.0), 1.0) : 1.0;
  const uint64_t dm = nms_descent_mask(o);
  if (dm & NMS_DESCENT_HOLD) {
    opt.assist_pitch_moment_Nm *= share;
    opt.assist_pitch_damping *= share;
  }
  for (int k = 0; k < NMS_ASSIST_NPART; k++)
    if (dm & NMS_DESCENT_PART(k)) opt.assist_cut[k] = nms_descent_cut(opt.assist_cut[k], share);
  opt.assist_pitch_moment_Nm += pitch_extra_Nm;
  opt.duration_s = o->max_time_s;
  /* the run goes on to max_time_s even after the steps: a walk that falls right after its
   * sixth step (a dive, as a 3-D candidate did) is not a walk */
  opt.stop_after_steps = 0;
  opt.capture_right_strike = (o->steps + 1) / 4 + 1; /* about the middle of the walk */
  /* samples come every round(output_dt / h) steps (simulate.c) */
  track_ctx tc = {m, &o->track, &o->track_hips, &o->track_pelvis, &o->track_trunk,
                  o->limit_ref_bw_m, floor(opt.output_dt_s / opt.dt_s + 0.5) * opt.dt_s, 0.0,
                  0.0, 0};
  sample_ctx sc = {o->track.on ? &tc : NULL, tw};
  if (o->track.on || tw) {
    opt.on_sample = eval_sample;
    opt.on_sample_ctx = &sc;
  }
  if (tw) { /* (this start's run, recorded anew; not stayed until twin_run says so) */
    tw->n = 0;
    twin_restart(tw);
  }
  nms_result r;
  if (nms_simulate(m, &c, &opt, NULL, &r, err)) return -1;
  /* (a run that ended at its first step has no twin to follow: twin_s 0, not stayed) */
  ev->twin_rate_per_s = NAN;
  if (tw && r.sim_time_s > 0) {
    if (twin_run(m, p, o, &opt, r.sim_time_s, tw, &ev->twin_s, err)) return -1;
    ev->twin_rate_per_s = twin_rate(tw);
  }
  /* the twin's growth in the rank (twin_rate_ref_per_s; NaN, no growth seen, leaves the rank
   * as it is; +inf, too fast to fit, takes it all) */
  const double grow = tw && o->twin_rate_ref_per_s > 0 && !isnan(ev->twin_rate_per_s)
                          ? 1.0 + fmax(ev->twin_rate_per_s, 0.0) / o->twin_rate_ref_per_s
                          : 1.0;
  ev->tracking = tc.sum;
  ev->limit_load = tc.n ? tc.limit_sum / (double)tc.n : 0.0;
  ev->steps = r.steps;
  ev->distance_m = r.distance_m;
  ev->time_s = r.sim_time_s;
  ev->specific_power = r.specific_power;
  ev->tension_rate = r.tension_rate;
  ev->criterion = r.criterion;
  ev->walked = !r.fell && r.steps >= o->steps && r.distance_m >= o->min_distance_m &&
               r.sim_time_s >= o->min_time_s && isfinite(r.criterion);
  /* with the twin on, a walk must keep its twin to its last sample (nms_twin) */
  if (tw) ev->twin_stayed = tw->t_left < 0 && tw->k == tw->n;
  ev->walked &= may_walk && (!tw || ev->twin_stayed);
  ev->assist_load = r.assist_mean_load;
  ev->hold_share = share;
  ev->stride_change_rad = r.stride_change_rad;
  if (ev->walked && o->sim.assist > 0) {
    /* an assisted stage: the walk that leans least on the aid ranks first, so that the next,
     * weaker level finds a body that carries itself; with shaping on, a share of it (half at
     * the recipe's weight) is for human-like leg motion (a sagittal walker swung its knees to
     * 140 deg and fell at once when the frontal DOF were freed) */
    double rank = nms_assisted_walk_rank(r.assist_mean_load, tc.sum, o->max_time_s, &o->track);
    /* a walk on a limit cycle before a chaotic one that happened to last the horizon */
    if (o->cycle_ref_rad > 0 && isfinite(r.stride_change_rad))
      rank /= 1.0 + r.stride_change_rad / o->cycle_ref_rad;
    /* and one whose twin grows slower first (twin_rate_ref_per_s) */
    rank /= grow;
    /* the hold's descent: the walk on less of it first */
    if (o->hold_descent > 0)
      rank = NMS_HOLD_WALK_SHARE * (1.0 - share) + (1.0 - NMS_HOLD_WALK_SHARE) * rank;
    ev->score = NMS_WALK_SCORE + rank;
  } else if (ev->walked) {
    ev->score = NMS_WALK_SCORE + r.criterion / grow;
  } else {
    /* distance counts up to a walking speed of 1.5 m/s over the time survived, so that a lunge
     * forward does not outrank staying up */
    double dist = isfinite(r.distance_m) ? fmin(r.distance_m, fmin(1.5 * r.sim_time_s, 20.0)) : -20.0;
    /* steps count at most two a second and only with 0.2 m of travel each on average, so
     * that shuffling in place earns nothing; a split stance dragged along by the aid (the
     * best of a stage that had 0.1 a step) ranks below stepping */
    double steps = fmin((double)r.steps, fmin(2.0 * r.sim_time_s, fmax(dist, 0.0) / 0.2));
    ev->score = dist + 0.5 * fmin(r.sim_time_s, 20.0) + 0.5 * steps;
    if (o->track.on) ev->score += o->track.weight * fmin(tc.sum, 20.0);
    if (tw) ev->score += o->twin.weight * fmin(ev->twin_s, 20.0);
  }
  if (r.captured) {
    ev->has_mid_state = 1;
    memcpy(ev->mid_state, r.captured_x, sizeof ev->mid_state);
  }
  return 0;
}

void nms_params_set_initial_state(const nms_model *m, nms_params *p, const double *x) {
  p->has_init = 1;
  for (int i = 1; i <= NMS_NQ; i++) {
    const nms_coord *c = &m->coord[i - 1];
    double q = x[c->qpos];
    if (i > 22) q += m->mj->body_pos[3 * m->pelvis_body + (i - 23)];
    if (i == 23) q = 0.0; /* start at x = 0 */
    p->init_q[i] = q;
    p->init_qd[i] = x[NMS_NQ + c->qpos];
  }
  for (int n = 1; n <= NMS_NOSC; n++) {
    p->init_u[n] = x[2 * NMS_NQ + n - 1];
    p->init_z[n] = x[2 * NMS_NQ + NMS_NOSC + n - 1];
  }
  p->init_q_set = p->init_qd_set = ((1ULL << NMS_NQ) - 1) << 1;
  p->init_u_set = p->init_z_set = ((1ULL << NMS_NOSC) - 1) << 1;
  p->state_file[0] = '\0';
}

/* The initial speed factor of start k: 1, then 1.1, 0.9, 1.2, 0.8, ... */
double nms_walk_start_factor(int k) {
  int j = (k + 1) / 2;
  return 1.0 + (k % 2 ? 0.1 : -0.1) * j;
}

/* The pitch moment start k adds to the hold: 0, +s, -s, +2s, -2s, ... */
double nms_walk_start_pitch(const nms_walk_options *o, int k) {
  int j = (k + 1) / 2;
  return (k % 2 ? 1.0 : -1.0) * j * o->start_pitch_spread_Nm;
}

int nms_walk_evaluate(const nms_model *m, const nms_params *p, const nms_walk_options *o,
                      nms_walk_eval *ev, nms_error *err) {
  twin_ctx tw = {.m = m, .t_left = -1.0, .t_last = -1.0};
  if (o->twin.weight > 0) {
    if (!(o->max_time_s > 0 && o->max_time_s <= NMS_TWIN_MAX_TIME_S)) {
      nms_error_set(err, NMS_ERR_INPUT, "the twin records a start's run: max_time_s "
                    "%g s is not in (0, %g] s", o->max_time_s, NMS_TWIN_MAX_TIME_S);
      return -1;
    }
    /* every sample of the first run: one at t = 0, then one each sample step to max_time_s */
    double h = o->sim.dt_s, every = fmax(floor(o->sim.output_dt_s / h + 0.5), 1.0) * h;
    tw.cap = (long)(o->max_time_s / every) + 2;
    tw.rec = malloc((size_t)tw.cap * NMS_TWIN_NANG * sizeof *tw.rec);
    if (!tw.rec) {
      nms_error_set(err, NMS_ERR_INTERNAL, "out of memory");
      return -1;
    }
  }
  int rc0 = evaluate_once(m, p, o, 0.0, tw.rec ? &tw : NULL, 1, ev, err);
  int K = o->starts > 1 ? o->starts : 1;
  if (rc0 || K == 1) {
    free(tw.rec);
    return rc0 ? -1 : 0;
  }
  /* the other starts' twins, with twin_every_start (in the first's buffer) */
  twin_ctx *twk = tw.rec && o->twin_every_start ? &tw : NULL;
  /* more starts: the same parameters from the initial state with its velocities scaled (and
   * with start_pitch_spread_Nm, the pitch hold shifted, the faster starts' up); the score is
   * the mean (a walk from only some starts ranks between walks and falls), and a
   * walk must walk from every start; the figures reported are the first start's */
  double sum = ev->score;
  int all = ev->walked;
  nms_params *q = malloc(sizeof *q);
  if (!q) {
    free(tw.rec);
    nms_error_set(err, NMS_ERR_INTERNAL, "out of memory");
    return -1;
  }
  int rc = 0;
  for (int k = 1; k < K && !rc; k++) {
    *q = *p;
    double f = nms_walk_start_factor(k);
    for (int i = 1; i <= NMS_NQ; i++) q->init_qd[i] *= f;
    nms_walk_eval e;
    /* (with twk, evaluate_once records this start's run anew and twin_run compares its twin) */
    rc = evaluate_once(m, q, o, nms_walk_start_pitch(o, k), twk,
                       !(o->twin.weight > 0) || ev->walked, &e, err);
    sum += e.score;
    all &= e.walked;
  }
  free(q);
  free(tw.rec);
  if (rc) return -1;
  ev->score = sum / K;
  ev->walked = all;
  return 0;
}
