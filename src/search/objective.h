/* search/objective: the score of one parameter set for the search (paper 2.6, 2.7).
 *
 * Staging (docs/search.md): the paper's criterion C = 1/(S + omega D) ranks only walks that go
 * on.  A candidate that falls before its target number of steps scores by how far and how
 * long it walked, below every candidate that walks:
 *   fell or not a walk yet:
 *           score = d + 0.5 min(time_s, 20) + 0.5 min(steps, 2 time_s, d / 0.2 m)
 *           d = min(distance_m, 1.5 time_s, 20)
 *           (distance counts up to 1.5 m/s, so that a lunge does not outrank staying up;
 *           steps up to two a second and 0.2 m each, so that shuffling earns nothing)
 *                                                                        (< 1000)
 *   walked (steps reached, >= 0.25 m and >= 0.3 s a step, and no fall through max_time_s):
 *           score = 1000 + C                                            (>= 1000)
 *   with kinematic shaping on (track.on), a fall or not-yet-walk also earns
 *           + weight * min(20 s, integral of exp(-e(t)^2 / sigma^2) dt),
 *           e(t): RMS difference of the six sagittal leg angles from the reference's at the
 *           same time of its cycle (a dense signal toward human-like leg motion); with
 *           track_hips on, the four hip ab/adduction and rotation angles join the RMS, each
 *           with the weight track_hips.weight
 *   walked in an assisted stage (sim.assist > 0, src/assist.h: a search aid):
 *           score = 1000 + 1 / (1 + 10 load)     load: the aid's mean load, body weights
 *           (with shaping on: 1000 + (1 - f) / (1 + 10 load) + f min(1, tracking / max_time),
 *           f = weight / (weight + 2): one half at weight 2); with cycle_ref_rad on, the part
 *           above 1000 is divided by 1 + c / cycle_ref_rad, c the stride-to-stride change:
 *           the walkers of session 5 changed 7-23 deg RMS from one right heel strike to the
 *           next, chaotic rather than on a limit cycle, and fell soon after the horizon
 * With starts > 1 the candidate runs from several initial speeds and scores their mean; it
 * walks only if it walks from all of them (robustness: a lucky run does not count).
 * The evaluations use the strict fall criteria of nms_walk_options_default (pelvis below 0.8
 * of its standing height, thorax over 45 deg from the vertical, pelvis heading over 45 deg
 * from the walking direction, both feet off the ground for over 0.05 s).
 */
#ifndef NMS_SEARCH_OBJECTIVE_H
#define NMS_SEARCH_OBJECTIVE_H

#include <stddef.h>
#include <stdint.h>

#include "io/params.h"
#include "nmsgait.h"

#define NMS_WALK_SCORE 1000.0

/* Kinematic shaping (optional, search only): the sagittal leg angles of measured walking over
 * one cycle, hip flexion, knee flexion, ankle dorsiflexion of the right then the left leg
 * (rad, our signs), 101 samples from right heel strike, tracked in time from the start (the
 * initial state is at right heel strike) with a cycle of cycle_s. */
#define NMS_TRACK_N 101
#define NMS_TRACK_NQ 6
typedef struct {
  int on;
  double cycle_s;
  double weight;        /* score per second of perfect tracking */
  double sigma_rad;     /* the RMS angle error at which a sample earns 1/e */
  double q[NMS_TRACK_N][NMS_TRACK_NQ];
} nms_track;

/* Reads the reference (data/gait-reference/kinematics.csv); err names the file, line, field. */
int nms_track_read(const char *csv_path, nms_track *t, nms_error *err);

/* Hip shaping (optional, with nms_track): the hips' ab/adduction and rotation of measured
 * walking, right then left (rad, our signs: adduction and internal rotation +), sampled as
 * nms_track.q.  They join the sagittal angles in the RMS error e(t), each weighted by
 * `weight` against a sagittal angle's 1: e^2 = (sum_6 d^2 + weight sum_4 d^2) / (6 + 4 weight).
 * The 3-D walkers of session 4 held their hips 11-54 deg internally rotated against the
 * aid's hip springs (measured walking: -14 to +1 deg), and every one of them fell once the
 * springs were gone: the sagittal angles alone did not see it. */
#define NMS_TRACK_NHIP 4
typedef struct {
  double weight;        /* 0 = off */
  double q[NMS_TRACK_N][NMS_TRACK_NHIP];
} nms_track_hips;

/* Reads the hip angles of the same reference and sets h->weight = weight. */
int nms_track_hips_read(const char *csv_path, double weight, nms_track_hips *h, nms_error *err);

/* Pelvis shaping (optional, with nms_track): the pelvis tilt of measured walking (rad, our
 * sign: q3 > 0 pitches the pelvis forward; the reference's pelvis_tilt_deg is + posterior),
 * sampled as nms_track.q, joins the RMS error e(t) with the weight `weight`:
 * e^2 = (sum_6 d^2 + w_h sum_4 d_h^2 + weight d_p^2) / (6 + 4 w_h + weight).  Without the aid's
 * pelvis pitch spring the walkers of session 7 tilted their pelvis 40 deg back (measured
 * walking: 4-7 deg) with the lumbar spine flexed to keep the thorax up, a posture the leg
 * angles (relative to the pelvis) do not see. */
typedef struct {
  double weight;        /* 0 = off */
  double q[NMS_TRACK_N];
} nms_track_pelvis;

/* Reads the pelvis tilt of the same reference and sets t->weight = weight. */
int nms_track_pelvis_read(const char *csv_path, double weight, nms_track_pelvis *t,
                          nms_error *err);

/* Trunk shaping (optional, with nms_track): the lumbar bending and rotation of measured
 * walking (rad, q4 and q5; the reference's signs are ours), sampled as nms_track.q, join the
 * RMS error e(t), each with the weight `weight`: e^2 = (sum_6 d^2 + w_h sum_4 d_h^2 +
 * w_p d_p^2 + weight sum_2 d_t^2) / (6 + 4 w_h + w_p + 2 weight).  The trunk muscles lose
 * their reach as the lumbar spine twists: at 20 deg of lumbar rotation the trunk group
 * (stimulus <= 1) can produce no pure moment in bending or lumbar flexion, and at 10 deg only
 * 23 N m of the 135 N m of bending it has upright; acq56's trunk walker swung the rotation
 * +-20-24 deg (measured walking: -8.5 to +4.6) and its thorax toppled (docs/acquisition.md,
 * "Session 8"). */
#define NMS_TRACK_NTRUNK 2
typedef struct {
  double weight;        /* 0 = off */
  double q[NMS_TRACK_N][NMS_TRACK_NTRUNK];
} nms_track_trunk;

/* Reads lumbar_bending_deg and lumbar_rotation_deg of the same reference and sets
 * t->weight = weight. */
int nms_track_trunk_read(const char *csv_path, double weight, nms_track_trunk *t,
                         nms_error *err);

/* An assisted walk's score above NMS_WALK_SCORE, in [0, 1]: 1 / (1 + 10 load) without
 * shaping; with it, (1 - f) / (1 + 10 load) + f min(1, tracking_s / max_time_s), f =
 * weight / (weight + 2). */
double nms_assisted_walk_rank(double load, double tracking_s, double max_time_s,
                              const nms_track *t);

/* Stability shaping (optional, search only): the twin.  The first start runs a second time
 * with every initial speed changed by eps (rad/s, m/s), and twin_s is the time at which the
 * two runs' rotational coordinates (paper q1..q22) first differ by more than threshold_rad
 * RMS (or the end of the shorter run).  On a stable gait (a limit cycle) such a change dies
 * out and twin_s is the whole run; every walker of sessions 12 and 13 lost its twin within
 * 0.7-4.5 s, the difference growing in single support, led by the swing ankle
 * (docs/acquisition.md, "Session 14"): walks that lasted the horizon by luck, which the
 * survival score cannot tell from a stable gait.  (With nms_walk_options.twin_every_start
 * every start runs its own twin, below.)  With weight > 0 the first start walks only
 * if its twin stays to that run's last sample, the other starts only if the first walked (a
 * lucky start earns no walk's score), and a fall or not-yet-walk also earns weight *
 * min(twin_s, 20 s) (in the first start's score: weight / K a second in the mean of K
 * starts).  A first search with the twin only in the scores of falls and in half the walks'
 * rank (session 14, tw20) still found a lucky 20 s walk from one start, its twin gone at
 * 1.3 s. */
#define NMS_TWIN_NANG 22
/* the window of the twin's growth-rate fit (nms_walk_eval.twin_rate_per_s, tools/twin.sh):
 * above the first samples' difference after a change of 1e-6 (about 1e-6 deg at 0.01 s),
 * below where the difference stops growing exponentially */
#define NMS_TWIN_RATE_LO_DEG 1e-5
#define NMS_TWIN_RATE_HI_DEG 1e-1
#define NMS_TWIN_RATE_MIN_SAMPLES 10
#define NMS_TWIN_RATE_REF_MAX 100.0 /* the largest twin_rate_ref_per_s (1/s) */
#define NMS_TWIN_MAX_TIME_S 3600.0 /* the longest evaluation the twin records (63 MB) */
typedef struct {
  double weight;        /* score per second of twin_s (falls, not-yet-walks); 0 = off */
  double eps;           /* the change of each initial speed (default 1e-6) */
  double threshold_rad; /* the RMS difference at which the twin has left (default 1 deg) */
} nms_twin;

typedef struct {
  int steps;            /* heel strikes an evaluation asks for (the paper: six) */
  double max_time_s;    /* an evaluation ends here even without them */
  double min_distance_m;/* a walk must travel this far to count (no shuffling in place) */
  double min_time_s;    /* and take this long (steps come from alternating heel strikes after
                           a swing, simulate.c) */
  nms_options sim;      /* integrator, step, friction, pushes */
  nms_track track;      /* kinematic shaping of the falls' score; off by default */
  int starts;           /* evaluations per candidate from initial velocities scaled by
                           nms_walk_start_factor(k), k = 0..starts-1; the score is their mean
                           (0 or 1: one, the file's initial state) */
  double limit_ref_bw_m;/* shaping against leaning on the joint limits (with track on): each
                           sample's tracking credit is divided by 1 + L / limit_ref_bw_m, L =
                           passive_limit_load (passive.h); 0 = off.  A checkpoint of a build
                           without it reads with it off */
  nms_track_hips track_hips; /* hip shaping (with track on); weight 0 = off.  A checkpoint
                           of a build without it reads with it off */
  double cycle_ref_rad; /* an assisted walk's rank is divided by 1 + c / cycle_ref_rad, c its
                           stride-to-stride change (nms_result.stride_change_rad): walks on a
                           limit cycle first; 0 = off.  A checkpoint of a build without it
                           reads with it off */
  nms_track_pelvis track_pelvis; /* pelvis shaping (with track on); weight 0 = off.  A
                           checkpoint of a build without it reads with it off */
  nms_track_trunk track_trunk; /* trunk shaping (with track on); weight 0 = off.  A
                           checkpoint of a build without it reads with it off */
  double start_pitch_spread_Nm; /* with starts > 1 and the aid on: start k adds
                           nms_walk_start_pitch(o, k) N m to the pitch hold
                           (sim.assist_pitch_moment_Nm): a walk must walk on a hold a little
                           stronger and a little weaker than the stage's too (the hold walkers
                           fell within 12 s when their moment changed by 3.7 N m either way,
                           docs/acquisition.md, "Session 13"); 0 = off.  Last in
                           the struct: a checkpoint of a build without it reads with it off */
  nms_twin twin;        /* stability shaping (nms_twin); weight 0 = off.  A checkpoint of a
                           build without it reads with it off */
  /* The hold's descent (optional, with the aid, and a pitch hold in sim where it takes the
   * hold away): the candidates walk on a share hold_share in [0, 1] of sim's hold (moment
   * and damper both scaled), or of what descent_of names (below), the same
   * for a whole generation, which the search (search/optimize) lowers by hold_descent after
   * every generation in which a candidate walked, and raises by half of that after
   * NMS_HOLD_WAIT_GENS generations in a row on one share without a walk; a walk scores
   *   1000 + NMS_HOLD_WALK_SHARE (1 - hold_share) + (1 - NMS_HOLD_WALK_SHARE) rank,
   * rank the assisted walk's (above), so that a walk on less of the hold ranks first (within
   * a generation the term is one constant; search/optimize keeps as the best the walk on the
   * least share, whatever the ranks).  It takes the hold away in small steps, each
   * taken as soon as something walks, where the recipe's hold steps take fixed shares in
   * stages, each of which waits 30 generations after its first walk and starts the search
   * anew (docs/acquisition.md, "Session 15").  (A first form, the share a searched
   * coordinate of each candidate, went slower: the falls, which the hold does not score,
   * still last longer on more of it and pulled the share up.)  Falls score as without it.
   * A checkpoint of a build without the two fields reads with it off */
  double hold_descent;  /* the share taken away after a generation that walked (0 = off; a
                           run option, stored) */
  double hold_share;    /* the share the evaluation walks on (the search's current share, 1
                           at its start and outside it; stored with the run) */
  /* What the descent takes away (session 16): a set of NMS_DESCENT_* bits, the pitch hold
   * (NMS_DESCENT_HOLD: moment and damper scaled by hold_share) and parts of the aid (bit k,
   * the part k of NMS_ASSIST_PARTS: its level scaled by hold_share, an --assist-off share
   * of 1 - hold_share (1 - cut) where the stage's is cut).  0 is the hold alone: the
   * descents of session 15, whose checkpoints end before this field and read it as 0.
   * In the sagittal plane the thorax spring is less of a crutch than the hold: with half of
   * it away (unsearched) the stable hold walker hd's best on 0.54 of the hold walks 9.8 s, with
   * a sixteenth of the hold away acq71's h-0 walker 5.4 s (docs/acquisition.md, "Session
   * 16").  A checkpoint of a build without it reads it as 0 */
  uint64_t descent_of;
  /* The twin at every start (session 17; with twin.weight > 0 and starts > 1): 0, the twin
   * follows the first start alone (sessions 14-16); 1, every start runs its own twin, and a
   * walk must keep the twin at each start (each start's fall earns its own twin's score).
   * The other starts' runs were not checked: acq74's best on 0.24 of the hold keeps its twin
   * at the first start (the difference growing at 0.57 /s) but its start from 0.9 of the
   * initial speeds loses it within 2.3 s (4 /s) and, re-evaluated from its best.par, falls
   * at 8.9 s there (as does a candidate within 1e-12 of it): it had walked from that start
   * by luck.  1 of 24 candidates within a CMA-ES sigma of 0.0002 of it walks from all three
   * starts (docs/acquisition.md, "Session 17").  A checkpoint of a build without it reads
   * it as 0.  (The explicit padding after it keeps the struct's size its end: a field
   * appended later goes after it, so that sizes tell the layouts apart.) */
  int32_t twin_every_start;
  int32_t pad_after_twin_every_start;
  /* The twin's growth in the rank (session 18; with twin.weight > 0; 0 = off): a walk's rank
   * (the assisted walk's, or the criterion C without the aid) is divided by
   * 1 + max(r, 0) / twin_rate_ref_per_s at each start that runs a twin (every start with
   * twin_every_start, else the first alone), r that twin's growth rate
   * (nms_walk_eval.twin_rate_per_s: NaN, a difference that stayed below the fit's window,
   * leaves the rank as it is; +inf, one too fast to fit, takes all of it).  The twin as a
   * bar passes every walk whose difference stays under the threshold for the run, and
   * every walker so far passed it growing at 0.36-0.90 /s: none a limit cycle, which would
   * keep the difference from growing, and each fell within 13-21 s of 30 and from 0.9 or
   * 1.1 of its initial speeds within 4.7 s (docs/acquisition.md, "Session 17").  In the
   * rank, the search can climb toward walks whose twin grows slower.  A checkpoint of a
   * build without it reads it as 0 */
  double twin_rate_ref_per_s;
  /* When the hold's descent steps (session 18; with hold_descent): down after a generation
   * in which at least need = max(1, ceil(descent_walk_frac * L)) of its L candidates
   * walked, up after NMS_HOLD_WAIT_GENS generations in a row on one share in which fewer
   * walked (0: need is one, the rule of sessions 15-17).  On one walker the descent goes as
   * soon as a lucky point walks and then waits at the edge of what walks: h1a's generations
   * on 0.36-0.52 of its aid had a walker in 14 of 301 (never more than 2 of its 17
   * candidates; docs/acquisition.md, "Session 18").  With a share of the population it
   * steps down only where that much of the search's neighbourhood walks, and gives aid
   * back where it does not.  A checkpoint of a build without it reads it as 0 */
  double descent_walk_frac;
  /* The paper's initial-condition update off (session 19; 0 = on, the paper's 2.6): 1 keeps
   * every generation's start at the start parameters' initial state, where the update puts
   * the state from the middle of the last generation's best walk.  On a chaotic walker that
   * state is wherever the walk happened to be, and the neighbourhood's walking goes with it:
   * about r5d's best (generation 5 of a run from r5's best, on r5's aid), 1 of 8 copies walk
   * 12 s from three starts from its own initial state and 6 of 8 from r5's (r5's parameters:
   * 7 of 8 from theirs, 4 of 8 from r5d's; docs/acquisition.md, "Session 19").  A descent
   * that steps on the population's walking then measures the start as much as the
   * parameters.  A checkpoint of a build without it reads it as 0.  (Padded, as
   * twin_every_start, so that the struct's size is its end.) */
  int32_t ic_update_off;
  int32_t pad_after_ic_update_off;
} nms_walk_options;

/* the bits of nms_walk_options.descent_of: bit k (k < NMS_ASSIST_NPART) the aid's part k,
 * bit 63 the hold (fixed, so that a part added to the aid later does not take its place in
 * the stored checkpoints) */
#define NMS_DESCENT_PART(k) (UINT64_C(1) << (k))
#define NMS_DESCENT_HOLD (UINT64_C(1) << 63)
#define NMS_DESCENT_ALL (NMS_DESCENT_HOLD | (NMS_DESCENT_PART(NMS_ASSIST_NPART) - 1))
/* Whether o's descent is one the search can run: off (then descent_of 0), or hold_descent in
 * (0, 1] with the aid on and, for each thing descent_of names, something of it to take away
 * (the hold: a moment or a damper, and no starts' pitch spread, which would stay; a part:
 * not wholly cut).  0, or -1 with the reason, naming the option, in why. */
int nms_descent_check(const nms_walk_options *o, char *why, size_t cap);

/* Whether o's twin is one the search can run: off (weight 0; then twin_every_start 0 and
 * twin_rate_ref_per_s 0), or weight in (0, 100], eps in [0, 1] (0: the twin is the run
 * itself), threshold_rad in (0, pi/2], twin_every_start 0 or 1, twin_rate_ref_per_s 0 or in
 * (0, NMS_TWIN_RATE_REF_MAX].  0, or -1 with the reason in why.  Checked for a new
 * run and for a resumed checkpoint alike. */
int nms_twin_check(const nms_walk_options *o, char *why, size_t cap);
/* what a descent takes away: o->descent_of, or the hold when that is 0 */
uint64_t nms_descent_mask(const nms_walk_options *o);
/* Parses a comma-separated list of what the descent takes away, "hold" (the pitch hold) and
 * parts of the aid by their --assist-off names (assist.h), e.g. "hold,thorax", into *mask;
 * on an unknown or repeated name or an empty item, returns -1 with a message that names it,
 * leaving *mask unchanged. */
int nms_descent_parse(const char *list, uint64_t *mask, nms_error *err);
/* The --assist-off share of a part of the aid that a descent on share s leaves, the stage
 * having cut c of it: 1 - s (1 - c), and c itself on the whole share. */
double nms_descent_cut(double cut, double share);
/* The list form of a mask ("hold,thorax"), into buf. */
void nms_descent_format(uint64_t mask, char *buf, size_t cap);

#define NMS_HOLD_WAIT_GENS 10 /* generations on one share without a walk before it rises */
/* With hold_descent, the share of a walk's score above 1000 that goes to the hold taken away. */
#define NMS_HOLD_WALK_SHARE 0.9

/* 1, 1.1, 0.9, 1.2, 0.8, ... for k = 0, 1, 2, ... */
double nms_walk_start_factor(int k);

/* The pitch moment start k adds to the hold (N m): 0, +s, -s, +2s, -2s, ... for k = 0, 1, 2,
 * 3, 4, ..., s = o->start_pitch_spread_Nm: the faster starts get the stronger hold. */
double nms_walk_start_pitch(const nms_walk_options *o, int k);

void nms_walk_options_default(nms_walk_options *o);

typedef struct {
  double score;
  int walked;
  int steps;
  double distance_m, time_s;
  double specific_power, tension_rate, criterion;
  double assist_load;   /* the search aid's mean load (0 when off) */
  double tracking;      /* the shaping integral (s; 0 when off) */
  double limit_load;    /* the mean of passive_limit_load over the tracking samples (0 when
                           tracking is off) */
  double stride_change_rad; /* nms_result.stride_change_rad of the run (NaN if not known) */
  double twin_s;        /* with twin.weight > 0: the time the twin stayed with the first
                           start's run (s; 0 when off; search/optimize's best read from a
                           checkpoint, which does not keep it: NaN) */
  int twin_stayed;      /* and whether it stayed to that run's last sample */
  double twin_rate_per_s; /* with twin.weight > 0: the difference's growth rate (1/s), the
                           least-squares slope of log(RMS difference) over the samples, up to
                           the twin's leaving, where the difference is strictly between
                           NMS_TWIN_RATE_LO_DEG and NMS_TWIN_RATE_HI_DEG (as tools/twin.sh
                           fits it); with fewer than NMS_TWIN_RATE_MIN_SAMPLES such samples,
                           NaN if the difference never reached NMS_TWIN_RATE_LO_DEG (no growth
                           seen) and +inf if it did (it crossed the window too fast to fit, or
                           started above it: a large eps); NaN with the twin off */
  double hold_share;    /* with hold_descent: the share of the hold it walked on (else 1) */
  int has_mid_state;    /* the state at the middle right heel strike, for the paper's
                           initial-condition update */
  double mid_state[2 * NMS_NQ + NMS_MAX_NEURAL];
} nms_walk_eval;

/* Evaluates the parameter set p (with its initial state) on model m. */
int nms_walk_evaluate(const nms_model *m, const nms_params *p, const nms_walk_options *o,
                      nms_walk_eval *ev, nms_error *err);

/* The paper's initial-condition update: p's initial state becomes the state x (as kept by a
 * run: q, qd in MuJoCo order, u, z), shifted so that the pelvis starts at x = 0. */
void nms_params_set_initial_state(const nms_model *m, nms_params *p, const double *x);

#endif
