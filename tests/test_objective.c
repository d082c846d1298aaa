/* The search's staged score (src/search/objective.h): a run that falls scores by distance,
 * time and steps, below every walk; the initial-condition update copies a state exactly. */
#include <stddef.h>
#include <string.h>

#include "assist.h"
#include "controller.h"
#include "model.h"
#include "search/objective.h"
#include "testutil.h"

static void test_fall_score(void **st) {
  nms_error err;
  nms_model *m = nms_model_load(TEST_MODEL, &err);
  assert_non_null(m);
  nms_params p;
  assert_int_equal(nms_params_read("params/taga.par", &p, &err), 0);
  nms_walk_options o;
  nms_walk_options_default(&o);
  nms_walk_eval ev;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &ev, &err), 0);
  /* the built-in start falls from standing within a second */
  assert_false(ev.walked);
  assert_true(ev.time_s < 1.0);
  double d = fmin(ev.distance_m, fmin(1.5 * ev.time_s, 20.0));
  double steps = fmin(ev.steps, fmin(2.0 * ev.time_s, fmax(d, 0.0) / 0.2));
  assert_close(ev.score, d + 0.5 * fmin(ev.time_s, 20.0) + 0.5 * steps, 1e-12);
  assert_true(ev.score < NMS_WALK_SCORE);
  /* the same evaluation through nms_simulate gives the same figures */
  nms_controller *c = nms_controller_load("params/taga.par", &err);
  nms_options so = o.sim;
  so.duration_s = o.max_time_s;
  nms_result r;
  assert_int_equal(nms_simulate(m, c, &so, NULL, &r, &err), 0);
  assert_true(r.sim_time_s == ev.time_s && r.distance_m == ev.distance_m && r.steps == ev.steps);
  nms_controller_free(c);
  nms_model_free(m);
}

/* the initial-condition update: the kept state becomes the parameters' initial state, which
 * a run then starts from (pelvis moved to x = 0) */
static void test_initial_state_update(void **st) {
  nms_error err;
  nms_model *m = nms_model_load(TEST_MODEL, &err);
  nms_params p;
  assert_int_equal(nms_params_read("params/taga.par", &p, &err), 0);
  double x[2 * NMS_NQ + NMS_MAX_NEURAL];
  uint64_t seed = 3;
  for (int i = 0; i < 2 * NMS_NQ + NMS_MAX_NEURAL; i++) x[i] = test_rand(&seed, -0.2, 0.2);
  nms_params_set_initial_state(m, &p, x);
  for (int i = 1; i <= NMS_NQ; i++) {
    const nms_coord *c = &m->coord[i - 1];
    double expect = i == 23 ? 0.0 : x[c->qpos] + (i > 22 ? m->mj->body_pos[3 * m->pelvis_body + i - 23] : 0.0);
    assert_close(p.init_q[i], expect, 0.0);
    assert_close(p.init_qd[i], x[NMS_NQ + c->qpos], 0.0);
  }
  for (int n = 1; n <= NMS_NOSC; n++) {
    assert_close(p.init_u[n], x[2 * NMS_NQ + n - 1], 0.0);
    assert_close(p.init_z[n], x[2 * NMS_NQ + NMS_NOSC + n - 1], 0.0);
  }
  nms_model_free(m);
}

/* Kinematic shaping: reading the reference, and its integral against hand cases.  With a huge
 * sigma every sample earns its full 10 ms, so the integral is the number of output samples
 * times 10 ms; with a tiny sigma and a reference far from any posture, nothing.  The score of
 * the fall differs from the unshaped one by exactly weight times the integral. */
/* An assisted walk's rank, by hand: without shaping 1/(1 + 10 load); with it, tracking has
 * the share W/(W + 2): one half at W = 2, four fifths at W = 8. */
static void test_assisted_rank(void **st) {
  (void)st;
  nms_track t = {0};
  assert_close(nms_assisted_walk_rank(0.3, 3.0, 6.0, &t), 0.25, 1e-15);
  t.on = 1;
  t.weight = 2.0;
  assert_close(nms_assisted_walk_rank(0.3, 3.0, 6.0, &t), 0.5 * 0.25 + 0.5 * 0.5, 1e-15);
  t.weight = 8.0;
  assert_close(nms_assisted_walk_rank(0.3, 3.0, 6.0, &t), 0.2 * 0.25 + 0.8 * 0.5, 1e-15);
  assert_close(nms_assisted_walk_rank(0.0, 9.0, 6.0, &t), 1.0, 1e-15); /* tracking capped at 1 */
}

static void test_tracking(void **st) {
  nms_error err;
  nms_model *m = nms_model_load(TEST_MODEL, &err);
  nms_params p;
  assert_int_equal(nms_params_read("params/taga.par", &p, &err), 0);
  nms_walk_options o;
  nms_walk_options_default(&o);
  assert_int_equal(nms_track_read("data/gait-reference/kinematics.csv", &o.track, &err), 0);
  /* row 0 is right heel strike: hip flexion of the right leg 18.98 deg, of the left -21.12 */
  assert_close(o.track.q[0][0], 18.9795 * M_PI / 180, 1e-12);
  assert_close(o.track.q[0][3], -21.1182 * M_PI / 180, 1e-12);
  nms_walk_eval plain, big, tiny;
  nms_walk_options o0 = o;
  o0.track.on = 0;
  assert_int_equal(nms_walk_evaluate(m, &p, &o0, &plain, &err), 0);
  o.track.sigma_rad = 1e6;
  o.track.weight = 2.0;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &big, &err), 0);
  double samples = floor(big.time_s / 0.01 + 1e-9) + 1;
  assert_close(big.tracking, samples * 0.01, 1e-9);
  assert_close(big.score - plain.score, 2.0 * big.tracking, 1e-9);
  o.track.sigma_rad = 1e-6;
  for (int r = 0; r < NMS_TRACK_N; r++)
    for (int k = 0; k < NMS_TRACK_NQ; k++) o.track.q[r][k] = 3.0; /* no posture is near */
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &tiny, &err), 0);
  assert_close(tiny.tracking, 0.0, 0.0);
  assert_close(tiny.score, plain.score, 0.0);
  /* bad input names the file and the field */
  nms_track t;
  assert_int_equal(nms_track_read("data/gait-reference/grf.csv", &t, &err), -1);
  assert_non_null(strstr(err.msg, "hip_flexion_r_deg"));
  nms_model_free(m);
}

/* The model, params/start_reference.par and the default walk options, 1 s long. */
static nms_model *reference_setup(nms_params *p, nms_walk_options *o) {
  nms_error err;
  nms_model *m = nms_model_load(TEST_MODEL, &err);
  assert_non_null(m);
  assert_int_equal(nms_params_read("params/start_reference.par", p, &err), 0);
  nms_walk_options_default(o);
  o->max_time_s = 1.0;
  return m;
}

/* reference_setup for a walk in the sagittal plane on the aid, with the plain fall criteria
 * and the walk's bar lowered to one heel strike: the set walks its 1 s (test_twin (3)) */
static nms_model *sagittal_walk_setup(nms_params *p, nms_walk_options *o) {
  nms_model *m = reference_setup(p, o);
  nms_options_default(&o->sim);
  o->sim.assist = 1.0;
  o->sim.locked = NMS_LOCK_SAGITTAL;
  o->steps = 1;
  o->min_distance_m = -100.0;
  o->min_time_s = 0.0;
  return m;
}

/* The joint-limit shaping (limit_ref_bw_m): the evaluation's mean joint-limit load over its
 * output samples agrees with the run's time average of it, which simulate.c computes another
 * way (from every step's passive moments less their damping); a huge reference leaves the
 * tracking integral as it was, a tiny one takes nearly all of it, and a reference equal to
 * the samples' mean load keeps at least half of it (Jensen) and less than all. */
static void test_track_limit(void **st) {
  (void)st;
  nms_error err;
  nms_params p;
  nms_walk_options o;
  nms_model *m = reference_setup(&p, &o);
  o.sim.assist = 1.0; /* held up by the aid, and no flight criterion, so that it runs longer */
  o.sim.fall_flight_s = 0.0;
  assert_int_equal(nms_track_read("data/gait-reference/kinematics.csv", &o.track, &err), 0);
  o.track.sigma_rad = 1e6; /* every sample earns its full 10 ms */
  nms_walk_eval off, huge, tiny, mid;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &off, &err), 0);
  /* the second method: simulate's own average over the same run */
  nms_controller c;
  assert_int_equal(nms_controller_make(&p, &c, &err), 0);
  nms_options so = o.sim;
  so.duration_s = o.max_time_s;
  so.stop_after_steps = 0;
  nms_result r;
  assert_int_equal(nms_simulate(m, &c, &so, NULL, &r, &err), 0);
  printf("  joint-limit load: %.5f over the output samples, %.5f over every step (%.2f s)\n",
         off.limit_load, r.limit_mean_load, r.sim_time_s);
  assert_true(off.limit_load > 0.005);
  assert_close(off.limit_load, r.limit_mean_load, 0.05 * r.limit_mean_load);
  o.limit_ref_bw_m = 1e9;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &huge, &err), 0);
  assert_close(huge.tracking, off.tracking, 1e-9 * off.tracking);
  o.limit_ref_bw_m = 1e-9;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &tiny, &err), 0);
  assert_true(tiny.tracking < 1e-6 * off.tracking);
  /* with the reference at the mean load, and sigma huge, the integral is the sum of
   * dt / (1 + L_i / L): by Jensen (1 / (1 + x) is convex) at least dt n / 2, and below dt n */
  o.limit_ref_bw_m = off.limit_load;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &mid, &err), 0);
  assert_true(mid.tracking >= 0.5 * off.tracking * (1 - 1e-12));
  assert_true(mid.tracking < off.tracking);
  assert_close(mid.limit_load, off.limit_load, 0.0); /* the shaping changes the score only */
  nms_model_free(m);
}

/* The shaping's second computation: the states of a run recorded through simulate's sample
 * hook, the coordinates found by their labels. */
typedef struct {
  const nms_model *m;
  int n;
  double t[700];
  double q[700][13]; /* the six sagittal leg angles, the four hip ones, the pelvis tilt, the
                        lumbar bending and rotation */
} track_rec;

static int coord_by_label(const nms_model *m, const char *label) {
  for (int i = 0; i < NMS_NQ; i++)
    if (!strcmp(m->coord[i].label, label)) return m->coord[i].qpos;
  fail_msg("no coordinate %s", label);
  return -1;
}

static void track_record(void *ctx, double t, const double *x, int n) {
  (void)n;
  track_rec *r = ctx;
  static const char *const lab[13] = {"hip_flexion_r", "knee_flexion_r", "ankle_dorsiflexion_r",
                                      "hip_flexion_l", "knee_flexion_l", "ankle_dorsiflexion_l",
                                      "hip_adduction_r", "hip_rotation_r", "hip_adduction_l",
                                      "hip_rotation_l", "pelvis_tilt", "lumbar_bending",
                                      "lumbar_rotation"};
  if (r->n >= 700) return;
  r->t[r->n] = t;
  for (int k = 0; k < 13; k++) r->q[r->n][k] = x[coord_by_label(r->m, lab[k])];
  r->n++;
}

/* the shaping tests' evaluation: 1 s of params/start_reference.par at full aid, the fall
 * criteria loose enough to run through the fall, the sagittal tracking on (sigma 0.3 rad) */
static void tracking_options(nms_walk_options *o) {
  nms_error err;
  nms_walk_options_default(o);
  o->max_time_s = 1.0;
  o->sim.assist = 1.0;
  o->sim.fall_flight_s = 0.0;
  o->sim.fall_height_frac = 0.3;
  o->sim.fall_tilt_deg = 0.0;
  o->sim.fall_yaw_deg = 0.0;
  o->track.cycle_s = 1.1;
  assert_int_equal(nms_track_read("data/gait-reference/kinematics.csv", &o->track, &err), 0);
  o->track.sigma_rad = 0.3;
}

/* the run nms_walk_evaluate makes for o, recorded at every output sample */
static void record_run(const nms_model *m, const nms_params *p, const nms_walk_options *o,
                       track_rec *rec, nms_result *r) {
  nms_error err;
  nms_controller c;
  assert_int_equal(nms_controller_make(p, &c, &err), 0);
  nms_options so = o->sim;
  so.duration_s = o->max_time_s;
  so.stop_after_steps = 0;
  rec->m = m;
  rec->n = 0;
  so.on_sample = track_record;
  so.on_sample_ctx = rec;
  assert_int_equal(nms_simulate(m, &c, &so, NULL, r, &err), 0);
  assert_true(rec->n > 50);
}

/* the reference of the 13 angles at the recorded samples, interpolated by hand, and the
 * integral of exp(-e^2 / sigma^2) dt, e^2 = (d_sag^2 + wh d_hip^2 + wp d_pelvis^2 +
 * wt d_trunk^2) / (6 + 4 wh + wp + 2 wt) */
static double tracking_by_hand3(const track_rec *rec, const nms_walk_options *o, double wh,
                                double wp, double wt) {
  double ref[13][NMS_TRACK_N];
  for (int row = 0; row < NMS_TRACK_N; row++) {
    for (int k = 0; k < 6; k++) ref[k][row] = o->track.q[row][k];
    for (int k = 0; k < 4; k++) ref[6 + k][row] = o->track_hips.q[row][k];
    ref[10][row] = o->track_pelvis.q[row];
    for (int k = 0; k < 2; k++) ref[11 + k][row] = o->track_trunk.q[row][k];
  }
  double sum = 0.0;
  for (int i = 0; i < rec->n; i++) {
    double ph = fmod(rec->t[i] / 1.1, 1.0) * 100.0;
    int r0 = (int)ph;
    if (r0 > 99) r0 = 99;
    double e[4] = {0, 0, 0, 0};
    for (int k = 0; k < 13; k++) {
      double want = ref[k][r0] + (ph - r0) * (ref[k][r0 + 1] - ref[k][r0]);
      e[k < 6 ? 0 : k < 10 ? 1 : k < 11 ? 2 : 3] += (rec->q[i][k] - want) * (rec->q[i][k] - want);
    }
    sum += exp(-(e[0] + wh * e[1] + wp * e[2] + wt * e[3]) / (6.0 + 4.0 * wh + wp + 2.0 * wt) /
               (0.3 * 0.3)) * 0.01;
  }
  return sum;
}
static double tracking_by_hand(const track_rec *rec, const nms_walk_options *o, double wh,
                               double wp) {
  return tracking_by_hand3(rec, o, wh, wp, 0.0);
}

/* Hip shaping (track_hips): the reader takes the four hip columns by name; weight 0 is off
 * (the sagittal integral, bit for bit); and with weight 3 the integral equals a second
 * computation here from the states of the same run (recorded through simulate's sample hook,
 * the coordinates found by their labels, the reference read as text from the CSV's first
 * and second rows and interpolated in time by hand). */
static void test_track_hips(void **st) {
  (void)st;
  nms_error err;
  nms_model *m = nms_model_load(TEST_MODEL, &err);
  nms_params p;
  assert_int_equal(nms_params_read("params/start_reference.par", &p, &err), 0);
  nms_walk_options o;
  tracking_options(&o);
  /* the CSV's row 0 (right heel strike): adduction r -4.9719, rotation r -7.9943, adduction l
   * 3.9192, rotation l -4.8043 deg */
  assert_int_equal(nms_track_hips_read("data/gait-reference/kinematics.csv", 3.0, &o.track_hips, &err), 0);
  static const double row0_deg[4] = {-4.9719, -7.9943, 3.9192, -4.8043};
  for (int k = 0; k < 4; k++) assert_close(o.track_hips.q[0][k], row0_deg[k] * M_PI / 180, 1e-12);
  assert_close(o.track_hips.weight, 3.0, 0.0);
  nms_walk_eval off, on;
  nms_walk_options o_off = o;
  o_off.track_hips.weight = 0.0;
  assert_int_equal(nms_walk_evaluate(m, &p, &o_off, &off, &err), 0);
  nms_walk_options o_sag = o;
  memset(&o_sag.track_hips, 0, sizeof o_sag.track_hips);
  nms_walk_eval sag;
  assert_int_equal(nms_walk_evaluate(m, &p, &o_sag, &sag, &err), 0);
  assert_true(off.tracking == sag.tracking && off.score == sag.score);
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &on, &err), 0);
  /* the same run, recorded */
  static track_rec rec;
  nms_result r;
  record_run(m, &p, &o, &rec, &r);
  double sum = tracking_by_hand(&rec, &o, 3.0, 0.0), sum_sag = tracking_by_hand(&rec, &o, 0.0, 0.0);
  printf("  tracking over %.2f s: %.6f s with the hips (weight 3; recomputed %.6f), %.6f s "
         "sagittal only (recomputed %.6f)\n", r.sim_time_s, on.tracking, sum, off.tracking, sum_sag);
  assert_close(on.tracking, sum, 1e-9);
  assert_close(off.tracking, sum_sag, 1e-9);
  assert_true(on.tracking != off.tracking);
  /* bad input names the file and the missing field */
  nms_track_hips h;
  assert_int_equal(nms_track_hips_read("data/gait-reference/grf.csv", 1.0, &h, &err), -1);
  assert_non_null(strstr(err.msg, "hip_adduction_r_deg"));
  nms_model_free(m);
}

/* The pelvis and trunk shaping tests' start: the model, params/start_reference.par, the
 * tracking options of tracking_options with the aid's pitch part off and the hips at weight 2 */
static nms_model *shaping_setup(nms_params *p, nms_walk_options *o) {
  nms_error err;
  nms_model *m = nms_model_load(TEST_MODEL, &err);
  assert_non_null(m);
  assert_int_equal(nms_params_read("params/start_reference.par", p, &err), 0);
  tracking_options(o);
  o->sim.assist_cut[NMS_ASSIST_pelvis_pitch] = 1.0;
  assert_int_equal(nms_track_hips_read("data/gait-reference/kinematics.csv", 2.0, &o->track_hips,
                                       &err), 0);
  return m;
}

/* The shaping of one more term (its weight field *weight in o, the struct at term, size
 * term_size): weight 0 is off (the integral and score as with the term zeroed, bit for bit),
 * and with the term on the integral equals tracking_by_hand3 with the hips at wh, the pelvis
 * at wp and the trunk at wt; off, with the term's own weight (*_off) 0. */
static void check_shaping_term(const nms_model *m, const nms_params *p, const nms_walk_options *o,
                               size_t term_off, size_t term_size, size_t weight_off,
                               const char *what, double wh, double wp, double wt, double wp_off,
                               double wt_off) {
  nms_error err;
  nms_walk_options o_off = *o, o_none = *o;
  *(double *)((char *)&o_off + weight_off) = 0.0;
  memset((char *)&o_none + term_off, 0, term_size);
  nms_walk_eval on, off, none;
  assert_int_equal(nms_walk_evaluate(m, p, o, &on, &err), 0);
  assert_int_equal(nms_walk_evaluate(m, p, &o_off, &off, &err), 0);
  assert_int_equal(nms_walk_evaluate(m, p, &o_none, &none, &err), 0);
  assert_true(off.tracking == none.tracking && off.score == none.score);
  static track_rec rec;
  nms_result r;
  record_run(m, p, o, &rec, &r);
  double sum = tracking_by_hand3(&rec, o, wh, wp, wt);
  printf("  tracking over %.2f s: %.6f s with the %s (recomputed %.6f), %.6f s without\n",
         r.sim_time_s, on.tracking, what, sum, off.tracking);
  assert_close(on.tracking, sum, 1e-9);
  assert_close(off.tracking, tracking_by_hand3(&rec, o, wh, wp_off, wt_off), 1e-9);
  assert_true(on.tracking != off.tracking);
}

/* Pelvis shaping (track_pelvis): the reader takes pelvis_tilt_deg with its sign turned (the
 * reference's + is posterior, our q3 + anterior); weight 0 is off (the integral as without
 * it, bit for bit); with the hips at weight 2 and the pelvis at weight 5 the integral equals a
 * second computation from the recorded states of the same run (q3 found by its label, the
 * reference interpolated by hand), the pelvis free to pitch (the aid's pitch part off). */
static void test_track_pelvis(void **st) {
  (void)st;
  nms_error err;
  nms_params p;
  nms_walk_options o;
  nms_model *m = shaping_setup(&p, &o);
  /* the CSV's row 0: pelvis_tilt_deg 3.9722 (+ posterior) */
  assert_int_equal(nms_track_pelvis_read("data/gait-reference/kinematics.csv", 5.0, &o.track_pelvis, &err), 0);
  assert_close(o.track_pelvis.q[0], -3.9722 * M_PI / 180, 1e-12);
  assert_close(o.track_pelvis.weight, 5.0, 0.0);
  check_shaping_term(m, &p, &o, offsetof(nms_walk_options, track_pelvis), sizeof o.track_pelvis,
                     offsetof(nms_walk_options, track_pelvis.weight), "pelvis (weight 5)", 2.0,
                     5.0, 0.0, 0.0, 0.0);
  nms_track_pelvis tp;
  assert_int_equal(nms_track_pelvis_read("data/gait-reference/grf.csv", 1.0, &tp, &err), -1);
  assert_non_null(strstr(err.msg, "pelvis_tilt_deg"));
  nms_model_free(m);
}

/* Trunk shaping (track_trunk): the reader takes lumbar_bending_deg and lumbar_rotation_deg
 * with their signs; weight 0 is off (bit for bit); with the hips at 2, the pelvis at 5 and the
 * trunk at 4 the integral equals a second computation from the recorded states of the same run
 * (q4 and q5 found by their labels), the thorax free (the aid's thorax spring off). */
static void test_track_trunk(void **st) {
  (void)st;
  nms_error err;
  nms_params p;
  nms_walk_options o;
  nms_model *m = shaping_setup(&p, &o);
  o.sim.assist_cut[NMS_ASSIST_thorax] = 1.0;
  assert_int_equal(nms_track_pelvis_read("data/gait-reference/kinematics.csv", 5.0, &o.track_pelvis, &err), 0);
  /* the CSV's row 0: lumbar_bending_deg -2.9399, lumbar_rotation_deg -6.1511 */
  assert_int_equal(nms_track_trunk_read("data/gait-reference/kinematics.csv", 4.0, &o.track_trunk, &err), 0);
  assert_close(o.track_trunk.q[0][0], -2.9399 * M_PI / 180, 1e-12);
  assert_close(o.track_trunk.q[0][1], -6.1511 * M_PI / 180, 1e-12);
  assert_close(o.track_trunk.weight, 4.0, 0.0);
  check_shaping_term(m, &p, &o, offsetof(nms_walk_options, track_trunk), sizeof o.track_trunk,
                     offsetof(nms_walk_options, track_trunk.weight), "trunk (weight 4)", 2.0,
                     5.0, 4.0, 5.0, 0.0);
  nms_track_trunk tt;
  assert_int_equal(nms_track_trunk_read("data/gait-reference/grf.csv", 1.0, &tt, &err), -1);
  assert_non_null(strstr(err.msg, "lumbar_bending_deg"));
  nms_model_free(m);
}

/* The limit-cycle rank (cycle_ref_rad): an assisted walk's rank above 1000 is divided by
 * 1 + c / ref, c the run's stride-to-stride change: a reference equal to c halves it, a huge
 * one leaves it, and a fall's score does not change (an assisted walker, full aid, transverse
 * DOF held). */
static void test_cycle_rank(void **st) {
  (void)st;
  nms_error err;
  nms_model *m = nms_model_load(TEST_MODEL, &err);
  nms_params p;
  assert_int_equal(nms_params_read("tests/data/walker_frontal_assisted.par", &p, &err), 0);
  nms_walk_options o;
  nms_walk_options_default(&o);
  o.max_time_s = 4.0;
  o.sim.assist = 1.0;
  o.sim.locked = NMS_LOCK_TRANSVERSE;
  nms_walk_eval off, half, huge;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &off, &err), 0);
  assert_true(off.walked);
  assert_true(off.stride_change_rad > 0);
  o.cycle_ref_rad = off.stride_change_rad;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &half, &err), 0);
  printf("  walk rank %.6f, with the reference at its stride change (%.2f deg) %.6f\n",
         off.score - NMS_WALK_SCORE, off.stride_change_rad * 180 / M_PI, half.score - NMS_WALK_SCORE);
  assert_close(half.score - NMS_WALK_SCORE, 0.5 * (off.score - NMS_WALK_SCORE), 1e-12);
  o.cycle_ref_rad = 1e12;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &huge, &err), 0);
  assert_close(huge.score, off.score, 1e-9);
  /* a fall keeps its score: the same walker without the aid falls */
  nms_walk_options of = o;
  of.sim.assist = 0.0;
  nms_walk_eval f0, f1;
  of.cycle_ref_rad = 0.0;
  assert_int_equal(nms_walk_evaluate(m, &p, &of, &f0, &err), 0);
  of.cycle_ref_rad = 1e-3;
  assert_int_equal(nms_walk_evaluate(m, &p, &of, &f1, &err), 0);
  assert_false(f0.walked);
  assert_true(f0.score == f1.score);
  nms_model_free(m);
}

/* Several starts: the score is the mean of the single evaluations from the initial state with
 * its velocities scaled by 1, 1.1 and 0.9 (computed here one by one), and the reported
 * figures are the first start's. */
static void test_starts(void **st) {
  nms_error err;
  nms_params p;
  nms_walk_options o;
  nms_model *m = reference_setup(&p, &o);
  assert_true(p.init_qd_set != 0);
  assert_close(nms_walk_start_factor(0), 1.0, 0.0);
  assert_close(nms_walk_start_factor(1), 1.1, 1e-15);
  assert_close(nms_walk_start_factor(2), 0.9, 1e-15);
  assert_close(nms_walk_start_factor(3), 1.2, 1e-15);
  nms_walk_eval e3, e[3];
  double sum = 0;
  for (int k = 0; k < 3; k++) {
    nms_params q = p;
    for (int i = 1; i <= NMS_NQ; i++) q.init_qd[i] *= nms_walk_start_factor(k);
    assert_int_equal(nms_walk_evaluate(m, &q, &o, &e[k], &err), 0);
    sum += e[k].score;
  }
  o.starts = 3;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &e3, &err), 0);
  assert_close(e3.score, sum / 3, 1e-12);
  assert_true(e3.time_s == e[0].time_s && e3.distance_m == e[0].distance_m);
  assert_true(e[1].distance_m != e[0].distance_m); /* the starts differ */
  assert_false(e3.walked);
  nms_model_free(m);
}

/* The starts' pitch spread: start k runs on the hold shifted by 0, +s, -s (the aid on, a
 * hold of 10 N m, s = 20 N m); the score is the mean of the three single evaluations, each
 * computed here with its speeds scaled and its hold set by hand. */
static void test_start_pitch_spread(void **st) {
  nms_error err;
  nms_params p;
  nms_walk_options o;
  nms_model *m = reference_setup(&p, &o);
  o.sim.assist = 1.0;
  o.sim.assist_pitch_moment_Nm = 10.0;
  o.start_pitch_spread_Nm = 20.0;
  const double shift[5] = {0.0, 20.0, -20.0, 40.0, -40.0};
  for (int k = 0; k < 5; k++) assert_close(nms_walk_start_pitch(&o, k), shift[k], 0.0);
  nms_walk_eval e3, e[3], plain;
  double sum = 0;
  for (int k = 0; k < 3; k++) {
    nms_params q = p;
    for (int i = 1; i <= NMS_NQ; i++) q.init_qd[i] *= nms_walk_start_factor(k);
    nms_walk_options o1 = o;
    o1.start_pitch_spread_Nm = 0.0;
    o1.sim.assist_pitch_moment_Nm = 10.0 + shift[k];
    assert_int_equal(nms_walk_evaluate(m, &q, &o1, &e[k], &err), 0);
    sum += e[k].score;
    if (k == 1) {
      /* the same start on the stage's own hold scores otherwise: the shift is felt */
      o1.sim.assist_pitch_moment_Nm = 10.0;
      assert_int_equal(nms_walk_evaluate(m, &q, &o1, &plain, &err), 0);
      assert_true(plain.score != e[k].score);
    }
  }
  o.starts = 3;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &e3, &err), 0);
  assert_close(e3.score, sum / 3, 1e-12);
  assert_true(e3.time_s == e[0].time_s && e3.distance_m == e[0].distance_m);
  nms_model_free(m);
}

/* The twin (nms_twin), recomputed by hand: the same two runs made with nms_simulate, their
 * rotational coordinates compared sample by sample; twin_s is the first sample time at which
 * the RMS difference exceeds the threshold, else the last sample compared.  A fall earns
 * weight * twin_s on top of its score; a walk must keep its twin. */
#define REC_N 1200
typedef struct {
  const nms_model *m;
  double a[REC_N][NMS_TWIN_NANG], t[REC_N];
  long n;
} rec_t;

static void rec_sample(void *ctx, double t, const double *x, int n) {
  (void)n;
  rec_t *r = ctx;
  if (r->n >= REC_N) return;
  for (int i = 0; i < NMS_TWIN_NANG; i++) r->a[r->n][i] = x[r->m->coord[i].qpos];
  r->t[r->n++] = t;
}

/* the run of evaluate_once for p under o (first start), to duration_s, recorded into r */
static double run_recorded(const nms_model *m, const nms_params *p, const nms_walk_options *o,
                           double duration_s, rec_t *r) {
  nms_error err;
  nms_controller c;
  assert_int_equal(nms_controller_make(p, &c, &err), 0);
  nms_options opt = o->sim;
  opt.duration_s = duration_s;
  opt.stop_after_steps = 0;
  opt.on_sample = rec_sample;
  opt.on_sample_ctx = r;
  r->m = m;
  r->n = 0;
  nms_result res;
  assert_int_equal(nms_simulate(m, &c, &opt, NULL, &res, &err), 0);
  return res.sim_time_s;
}

static double twin_by_hand(const nms_model *m, const nms_params *p, const nms_walk_options *o,
                           rec_t *r0, rec_t *r1) {
  double t_end = run_recorded(m, p, o, o->max_time_s, r0);
  nms_params q = *p;
  for (int i = 1; i <= NMS_NQ; i++) {
    q.init_qd[i] = ((q.init_qd_set >> i & 1) ? q.init_qd[i] : 0.0) + o->twin.eps;
    q.init_qd_set |= 1ULL << i;
  }
  run_recorded(m, &q, o, t_end, r1);
  long n = r0->n < r1->n ? r0->n : r1->n;
  for (long k = 0; k < n; k++) {
    double e2 = 0;
    for (int i = 0; i < NMS_TWIN_NANG; i++)
      e2 += (r1->a[k][i] - r0->a[k][i]) * (r1->a[k][i] - r0->a[k][i]);
    if (sqrt(e2 / NMS_TWIN_NANG) > o->twin.threshold_rad) return r0->t[k];
  }
  return r0->t[n - 1];
}

/* the largest RMS difference of the twin from its run (after twin_by_hand's two runs) */
static double twin_max_diff(const rec_t *r0, const rec_t *r1) {
  long n = r0->n < r1->n ? r0->n : r1->n;
  double mx = 0.0;
  for (long k = 0; k < n; k++) {
    double e2 = 0;
    for (int i = 0; i < NMS_TWIN_NANG; i++)
      e2 += (r1->a[k][i] - r0->a[k][i]) * (r1->a[k][i] - r0->a[k][i]);
    mx = fmax(mx, sqrt(e2 / NMS_TWIN_NANG));
  }
  return mx;
}

static void test_twin(void **st) {
  (void)st;
  nms_error err;
  nms_params p;
  nms_walk_options o;
  nms_model *m = reference_setup(&p, &o);
  assert_close(o.twin.eps, 1e-6, 0.0);
  assert_close(o.twin.threshold_rad, M_PI / 180, 0.0);
  nms_options_default(&o.sim); /* (the plain fall criteria: this set hops at 0.17 s) */
  o.sim.assist = 1.0;
  o.sim.locked = NMS_LOCK_SAGITTAL;
  rec_t *r0 = malloc(sizeof *r0), *r1 = malloc(sizeof *r1);
  nms_walk_eval off, on;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &off, &err), 0);
  assert_false(off.walked);
  assert_close(off.twin_s, 0.0, 0.0);
  /* (1) a change large enough to leave within the run */
  o.twin.weight = 8.0;
  o.twin.eps = 1e-3;
  o.twin.threshold_rad = 0.05 * M_PI / 180;
  double t_hand = twin_by_hand(m, &p, &o, r0, r1);
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &on, &err), 0);
  printf("  eps 1e-3, 0.05 deg: twin_s %.4f s (by hand %.4f) of a %.4f s run\n", on.twin_s,
         t_hand, on.time_s);
  assert_close(on.twin_s, t_hand, 1e-12);
  assert_true(on.twin_s > 0.05 && on.twin_s < on.time_s - 0.05);
  assert_close(on.score, off.score + 8.0 * t_hand, 1e-9);
  assert_true(on.time_s == off.time_s && on.distance_m == off.distance_m);
  /* (2) no change: the twin is the run itself, to its last sample */
  o.twin.eps = 0.0;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &on, &err), 0);
  assert_close(on.twin_s, r0->t[r0->n - 1], 1e-12);
  assert_true(on.twin_s > off.time_s - 0.011);
  assert_close(on.score, off.score + 8.0 * on.twin_s, 1e-9);
  /* (3) walks (the walk's bar lowered to one heel strike, three starts): a candidate whose
   * twin leaves walks from no start, and each start scores as a fall (the same runs with an
   * unreachable bar: 100 steps), the first with weight * twin_s more; one whose twin stays
   * (no change) walks, with the rank it has without the twin */
  o.steps = 1;
  o.min_distance_m = -100.0;
  o.min_time_s = 0.0;
  o.starts = 3;
  o.twin.weight = 0.0;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &off, &err), 0);
  assert_true(off.walked);
  nms_walk_options bar = o;
  bar.steps = 100;
  nms_walk_eval falls;
  assert_int_equal(nms_walk_evaluate(m, &p, &bar, &falls, &err), 0);
  assert_false(falls.walked);
  o.twin.weight = 8.0;
  o.twin.eps = 1e-3;
  t_hand = twin_by_hand(m, &p, &o, r0, r1);
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &on, &err), 0);
  printf("  walks from 3 starts (mean %.4f); with a twin that leaves at %.4f s: %.4f (as falls "
         "%.4f + 8 x %.4f / 3)\n", off.score, t_hand, on.score, falls.score, t_hand);
  assert_false(on.walked);
  assert_false(on.twin_stayed);
  assert_close(on.score, falls.score + 8.0 * t_hand / 3.0, 1e-9);
  o.twin.eps = 0.0;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &on, &err), 0);
  assert_true(on.walked && on.twin_stayed);
  assert_close(on.score, off.score, 1e-12);
  /* (4) a first start that falls, its twin with it, while the third start does not: without
   * the twin the third walks, with it none does (default.par, sagittal DOF only, no aid, the
   * strict criteria: the starts fall at 0.637, 0.627 and 0.787 s) */
  nms_params pd;
  assert_int_equal(nms_params_read("params/default.par", &pd, &err), 0);
  nms_walk_options o4;
  nms_walk_options_default(&o4);
  o4.max_time_s = 0.7;
  o4.sim.locked = NMS_LOCK_SAGITTAL;
  o4.steps = 1;
  o4.min_distance_m = -100.0;
  o4.min_time_s = 0.0;
  o4.starts = 3;
  assert_int_equal(nms_walk_evaluate(m, &pd, &o4, &off, &err), 0);
  assert_true(!off.walked && off.time_s < 0.7 && off.score > NMS_WALK_SCORE / 3); /* (the third walks) */
  bar = o4;
  bar.steps = 100;
  assert_int_equal(nms_walk_evaluate(m, &pd, &bar, &falls, &err), 0);
  o4.twin.weight = 8.0;
  o4.twin.eps = 0.0;
  assert_int_equal(nms_walk_evaluate(m, &pd, &o4, &on, &err), 0);
  printf("  the first start falls at %.4f s: %.4f without the twin, %.4f with (falls %.4f + 8 x "
         "%.4f / 3)\n", off.time_s, off.score, on.score, falls.score, on.twin_s);
  assert_true(!on.walked && on.twin_stayed);
  assert_close(on.score, falls.score + 8.0 * on.twin_s / 3.0, 1e-9);
  free(r0);
  free(r1);
  nms_model_free(m);
}

/* The twin at every start (twin_every_start): each start runs its own twin, recomputed by
 * hand from that start's initial speeds; a candidate walks only if every twin stays, and each
 * start's fall earns weight * its own twin_s (the first start's alone without it, as in
 * test_twin (3)); the figures reported stay the first start's. */
static void test_twin_every_start(void **st) {
  (void)st;
  nms_error err;
  nms_params p;
  nms_walk_options o;
  nms_model *m = sagittal_walk_setup(&p, &o);
  o.starts = 3;
  rec_t *r0 = malloc(sizeof *r0), *r1 = malloc(sizeof *r1);
  nms_walk_eval off, first, every, falls;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &off, &err), 0);
  assert_true(off.walked);
  nms_walk_options bar = o;
  bar.steps = 100;
  assert_int_equal(nms_walk_evaluate(m, &p, &bar, &falls, &err), 0);
  assert_false(falls.walked);
  o.twin.weight = 8.0;
  o.twin.eps = 1e-3;
  o.twin.threshold_rad = 0.05 * M_PI / 180;
  double t[3], tsum = 0.0;
  for (int k = 0; k < 3; k++) {
    nms_params q = p;
    double f = nms_walk_start_factor(k);
    for (int i = 1; i <= NMS_NQ; i++) q.init_qd[i] *= f;
    t[k] = twin_by_hand(m, &q, &o, r0, r1);
    tsum += t[k];
  }
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &first, &err), 0);
  o.twin_every_start = 1;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &every, &err), 0);
  printf("  twins leave at %.4f, %.4f, %.4f s: the first's alone %.4f, every start's %.4f (falls "
         "%.4f)\n", t[0], t[1], t[2], first.score, every.score, falls.score);
  assert_true(t[1] != t[0] && t[2] != t[0]); /* (the starts' twins are their own) */
  assert_false(every.walked);
  assert_close(first.score, falls.score + 8.0 * t[0] / 3.0, 1e-9);
  assert_close(every.score, falls.score + 8.0 * tsum / 3.0, 1e-9);
  assert_close(every.twin_s, t[0], 1e-12);
  assert_true(every.time_s == off.time_s && every.distance_m == off.distance_m);
  /* every twin stays (no change): it walks, with the rank it has without the twin */
  o.twin.eps = 0.0;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &every, &err), 0);
  assert_true(every.walked && every.twin_stayed);
  assert_close(every.score, off.score, 1e-12);
  /* the first start's twin stays while another's leaves: a threshold between the first's
   * largest difference and the other's (by hand): it walks with the first start's twin
   * alone, and not with every start's */
  o.twin.eps = 1e-3;
  o.twin.threshold_rad = M_PI; /* (none leaves: the largest differences, whole runs) */
  double mx[3];
  for (int k = 0; k < 3; k++) {
    nms_params q = p;
    double f = nms_walk_start_factor(k);
    for (int i = 1; i <= NMS_NQ; i++) q.init_qd[i] *= f;
    twin_by_hand(m, &q, &o, r0, r1);
    mx[k] = twin_max_diff(r0, r1);
  }
  int kx = mx[1] > mx[2] ? 1 : 2;
  printf("  largest differences after 1e-3: %.3g, %.3g, %.3g deg\n", mx[0] * 180 / M_PI,
         mx[1] * 180 / M_PI, mx[2] * 180 / M_PI);
  assert_true(mx[kx] > 1.2 * mx[0]);
  o.twin.threshold_rad = sqrt(mx[0] * mx[kx]);
  o.twin_every_start = 0;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &first, &err), 0);
  o.twin_every_start = 1;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &every, &err), 0);
  assert_true(first.walked && first.twin_stayed);
  assert_false(every.walked);
  assert_true(every.twin_stayed); /* (the first start's, as reported) */
  free(r0);
  free(r1);
  nms_model_free(m);
}

/* the twin's growth rate by hand (after twin_by_hand's two runs): the least-squares slope of
 * log(RMS difference in deg) over the samples, up to the first beyond the threshold, whose
 * difference is within (1e-5, 0.1) deg (tools/twin.sh's window); n_fit: how many (with
 * fewer than 10, +inf if the difference reached 1e-5 deg, else NaN) */
static double twin_rate_by_hand(const rec_t *r0, const rec_t *r1, double threshold_rad,
                                long *n_fit) {
  long n = r0->n < r1->n ? r0->n : r1->n, k = 0;
  double st = 0, sy = 0, stt = 0, sty = 0;
  int reached = 0;
  for (long j = 0; j < n; j++) {
    double e2 = 0;
    for (int i = 0; i < NMS_TWIN_NANG; i++)
      e2 += (r1->a[j][i] - r0->a[j][i]) * (r1->a[j][i] - r0->a[j][i]);
    double rms = sqrt(e2 / NMS_TWIN_NANG), deg = rms * 180 / M_PI, t = r0->t[j];
    if (deg >= 1e-5) reached = 1;
    if (deg > 1e-5 && deg < 0.1) {
      k++;
      st += t, sy += log(deg), stt += t * t, sty += t * log(deg);
    }
    if (rms > threshold_rad) break;
  }
  *n_fit = k;
  if (k < 10) return reached ? INFINITY : NAN; /* (too fast to fit; or no growth seen) */
  return (k * sty - st * sy) / (k * stt - st * st);
}

/* The twin's growth in the rank (twin_rate_ref_per_s): the evaluation's growth rate is the
 * fit by hand over the same two runs; with the reference R on, a walk's rank is its rank
 * without it over 1 + max(r, 0) / R, at each start with its own twin (twin_every_start), else
 * at the first start alone; a twin the fit cannot follow (a change of 0) leaves the rank as it
 * is; and the check refuses a reference without the twin or out of (0, 100]. */
static void test_twin_rate(void **st) {
  (void)st;
  nms_error err;
  nms_params p;
  nms_walk_options o;
  nms_model *m = sagittal_walk_setup(&p, &o);
  o.twin.weight = 8.0; /* (the default change 1e-6 and threshold 1 deg: the twin stays) */
  rec_t *r0 = malloc(sizeof *r0), *r1 = malloc(sizeof *r1);
  nms_walk_eval off, on;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &off, &err), 0);
  assert_true(off.walked && off.twin_stayed);
  twin_by_hand(m, &p, &o, r0, r1);
  long nfit;
  double rate = twin_rate_by_hand(r0, r1, o.twin.threshold_rad, &nfit);
  printf("  the twin grows at %.6f /s (by hand %.6f /s, %ld samples in the fit)\n",
         off.twin_rate_per_s, rate, nfit);
  assert_true(nfit >= 10 && rate > 0.1); /* (a growth the rank then divides by) */
  assert_close(off.twin_rate_per_s, rate, 1e-9 * fabs(rate));
  o.twin_rate_ref_per_s = 0.5;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &on, &err), 0);
  assert_true(on.walked);
  assert_close(on.score - NMS_WALK_SCORE, (off.score - NMS_WALK_SCORE) / (1.0 + rate / 0.5),
               1e-12);
  /* a change of 0: the twin is the run itself, nothing to fit, the rank as without R */
  nms_walk_options z = o;
  z.twin.eps = 0.0;
  nms_walk_eval ez, ez_off;
  assert_int_equal(nms_walk_evaluate(m, &p, &z, &ez, &err), 0);
  z.twin_rate_ref_per_s = 0.0;
  assert_int_equal(nms_walk_evaluate(m, &p, &z, &ez_off, &err), 0);
  assert_true(ez.walked && isnan(ez.twin_rate_per_s));
  assert_close(ez.score, ez_off.score, 0.0);
  /* a change so large that the difference crosses the window within a few samples (a
   * 0.3 s walk, the twin kept within a threshold of 20 deg): too fast to fit, +inf, and the
   * walk's rank is 0 */
  nms_walk_options big = o;
  big.max_time_s = 0.3;
  big.twin.eps = 0.03;
  big.twin.threshold_rad = 20 * M_PI / 180;
  nms_walk_eval eb;
  assert_int_equal(nms_walk_evaluate(m, &p, &big, &eb, &err), 0);
  twin_by_hand(m, &p, &big, r0, r1);
  double rb = twin_rate_by_hand(r0, r1, big.twin.threshold_rad, &nfit);
  printf("  a change of 0.03: %ld samples in the window, rate %g (by hand %g); score %.6f\n",
         nfit, eb.twin_rate_per_s, rb, eb.score);
  assert_true(isinf(rb) && rb > 0 && isinf(eb.twin_rate_per_s) && eb.twin_rate_per_s > 0);
  assert_true(eb.walked);
  assert_close(eb.score, NMS_WALK_SCORE, 0.0);
  /* a twin that leaves (0.01 deg): the fit ends at its leaving, by hand the same; a fall */
  nms_walk_options lv = o;
  lv.twin.threshold_rad = 0.01 * M_PI / 180;
  nms_walk_eval el;
  assert_int_equal(nms_walk_evaluate(m, &p, &lv, &el, &err), 0);
  double tl = twin_by_hand(m, &p, &lv, r0, r1);
  double rl = twin_rate_by_hand(r0, r1, lv.twin.threshold_rad, &nfit);
  printf("  a threshold of 0.01 deg: the twin leaves at %.2f s of %.2f, rate %.6f /s (by hand "
         "%.6f, %ld samples)\n", el.twin_s, el.time_s, el.twin_rate_per_s, rl, nfit);
  assert_true(!el.walked && el.twin_s < el.time_s - 0.1 && nfit >= 10);
  assert_close(el.twin_s, tl, 1e-12);
  assert_close(el.twin_rate_per_s, rl, 1e-9 * fabs(rl));
  /* with the hold's descent (on half the hold, a hold of 0: the same run): the rank is
   * divided before the share's 0.9 (1 - s) is added */
  nms_walk_options hd = o;
  hd.hold_descent = 0.1;
  hd.hold_share = 0.5;
  nms_walk_eval eh;
  assert_int_equal(nms_walk_evaluate(m, &p, &hd, &eh, &err), 0);
  assert_true(eh.walked);
  assert_close(eh.score - NMS_WALK_SCORE,
               0.9 * 0.5 + 0.1 * (off.score - NMS_WALK_SCORE) / (1.0 + rate / 0.5), 1e-12);
  /* without the aid (a walk of 0.25 s asking for no step: the criterion's branch): C over the
   * same divisor */
  nms_walk_options ua = o;
  ua.sim.assist = 0.0;
  ua.max_time_s = 0.25;
  ua.steps = 0;
  nms_walk_eval eu, eu_off;
  assert_int_equal(nms_walk_evaluate(m, &p, &ua, &eu, &err), 0);
  ua.twin_rate_ref_per_s = 0.0;
  assert_int_equal(nms_walk_evaluate(m, &p, &ua, &eu_off, &err), 0);
  printf("  without the aid: %s, C %.6g, rate %.4f /s, score %.9f (without the rank %.9f)\n",
         eu.walked ? "walks" : "falls", eu.criterion, eu.twin_rate_per_s, eu.score, eu_off.score);
  assert_true(eu.walked && eu_off.walked && isfinite(eu.twin_rate_per_s) && eu.twin_rate_per_s > 0);
  assert_close(eu.score - NMS_WALK_SCORE,
               eu_off.criterion / (1.0 + eu.twin_rate_per_s / 0.5), 1e-12);
  /* three starts: each start's rank over its own twin's growth (twin_every_start), or the
   * first start's alone (the others run no twin) */
  o.starts = 3;
  /* (the twin stays at every start, growing at its own rate) */
  double want_every = 0.0, want_first = 0.0, rk[3];
  for (int k = 0; k < 3; k++) {
    nms_params q = p;
    double f = nms_walk_start_factor(k);
    for (int i = 1; i <= NMS_NQ; i++) q.init_qd[i] *= f;
    nms_walk_options one = o;
    one.starts = 1;
    one.twin_rate_ref_per_s = 0.0;
    nms_walk_eval e;
    assert_int_equal(nms_walk_evaluate(m, &q, &one, &e, &err), 0);
    assert_true(e.walked);
    twin_by_hand(m, &q, &o, r0, r1);
    rk[k] = twin_rate_by_hand(r0, r1, o.twin.threshold_rad, &nfit);
    assert_true(nfit >= 10 && rk[k] > 0.1);
    want_every += (e.score - NMS_WALK_SCORE) / (1.0 + rk[k] / 0.5) / 3.0;
    want_first += (e.score - NMS_WALK_SCORE) / (k ? 1.0 : 1.0 + rk[0] / 0.5) / 3.0;
  }
  printf("  three starts: the twins grow at %.4f, %.4f, %.4f /s\n", rk[0], rk[1], rk[2]);
  assert_true(rk[1] != rk[0] && rk[2] != rk[0]);
  nms_walk_eval first, every;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &first, &err), 0);
  o.twin_every_start = 1;
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &every, &err), 0);
  assert_true(first.walked && every.walked);
  assert_close(first.score - NMS_WALK_SCORE, want_first, 1e-12);
  assert_close(every.score - NMS_WALK_SCORE, want_every, 1e-12);
  /* the check (nms_twin_check), for a new run and a resumed checkpoint alike */
  char why[256];
  assert_int_equal(nms_twin_check(&o, why, sizeof why), 0);
  nms_walk_options bad = o;
  bad.twin_rate_ref_per_s = -0.5;
  assert_int_equal(nms_twin_check(&bad, why, sizeof why), -1);
  bad.twin_rate_ref_per_s = 101.0;
  assert_int_equal(nms_twin_check(&bad, why, sizeof why), -1);
  bad.twin_rate_ref_per_s = NAN;
  assert_int_equal(nms_twin_check(&bad, why, sizeof why), -1);
  bad = o;
  bad.twin_every_start = 0;
  bad.twin.weight = 0.0;
  assert_int_equal(nms_twin_check(&bad, why, sizeof why), -1);
  assert_non_null(strstr(why, "rank"));
  free(r0);
  free(r1);
  nms_model_free(m);
}

/* The hold's descent (hold_descent): an evaluation on a share s of the stage's hold is the
 * evaluation with the hold's moment and damper scaled by s by hand (the same run), its fall
 * scores are the plain ones, and a walk's rank is 0.9 (1 - s) + 0.1 times the walk's own;
 * without hold_descent the share is ignored. */
static void test_hold_descent(void **st) {
  (void)st;
  nms_error err;
  nms_params p;
  nms_walk_options o;
  nms_model *m = sagittal_walk_setup(&p, &o);
  assert_close(o.hold_share, 1.0, 0.0);
  o.sim.assist_pitch_moment_Nm = 60.0;
  o.sim.assist_pitch_damping = 30.0;
  const double shares[] = {1.0, 0.35, 0.0};
  for (int i = 0; i < 3; i++) {
    nms_walk_options hand = o, srch = o;
    hand.sim.assist_pitch_moment_Nm *= shares[i];
    hand.sim.assist_pitch_damping *= shares[i];
    srch.hold_descent = 0.1;
    srch.hold_share = shares[i];
    nms_walk_eval eh, es;
    assert_int_equal(nms_walk_evaluate(m, &p, &hand, &eh, &err), 0);
    assert_int_equal(nms_walk_evaluate(m, &p, &srch, &es, &err), 0);
    printf("  share %.2f: %s %.4f m in %.4f s, score %.6f (by hand %.6f)\n", shares[i],
           es.walked ? "walks" : "falls", es.distance_m, es.time_s, es.score, eh.score);
    assert_true(eh.walked && es.walked);
    assert_true(es.distance_m == eh.distance_m && es.time_s == eh.time_s);
    assert_close(es.hold_share, shares[i], 0.0);
    assert_close(es.score, NMS_WALK_SCORE + 0.9 * (1.0 - shares[i]) + 0.1 * (eh.score - NMS_WALK_SCORE),
                 1e-12);
    /* falls: the bar out of reach (100 steps), the same score as by hand */
    hand.steps = srch.steps = 100;
    assert_int_equal(nms_walk_evaluate(m, &p, &hand, &eh, &err), 0);
    assert_int_equal(nms_walk_evaluate(m, &p, &srch, &es, &err), 0);
    assert_true(!eh.walked && !es.walked);
    assert_close(es.score, eh.score, 0.0);
  }
  /* the hold changes the run (else the above would not test the scaling) and, without
   * hold_descent, a share is ignored */
  nms_walk_options none = o, ign = o;
  none.sim.assist_pitch_moment_Nm = none.sim.assist_pitch_damping = 0.0;
  ign.hold_share = 0.35;
  nms_walk_eval en, ei, ef;
  assert_int_equal(nms_walk_evaluate(m, &p, &none, &en, &err), 0);
  assert_int_equal(nms_walk_evaluate(m, &p, &ign, &ei, &err), 0);
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &ef, &err), 0);
  assert_true(en.distance_m != ef.distance_m);
  assert_true(ei.distance_m == ef.distance_m && ei.score == ef.score);
  assert_close(ei.hold_share, 1.0, 0.0);
  nms_model_free(m);
}

/* What the descent takes away (descent_of): the thorax spring at a share of its stage level
 * is the run with that part's --assist-off share set by hand (1 - s (1 - c)), the hold
 * untouched; with the hold too, both scaled; and the list's reader and writer. */
static void test_descent_of(void **st) {
  (void)st;
  nms_error err;
  nms_params p;
  nms_walk_options o;
  nms_model *m = sagittal_walk_setup(&p, &o);
  o.sim.assist_pitch_moment_Nm = 60.0;
  o.sim.assist_pitch_damping = 30.0;
  o.sim.assist_cut[NMS_ASSIST_thorax] = 0.2; /* the stage has 0.8 of the thorax spring */
  const uint64_t masks[] = {NMS_DESCENT_PART(NMS_ASSIST_thorax),
                            NMS_DESCENT_HOLD | NMS_DESCENT_PART(NMS_ASSIST_thorax)};
  const double s = 0.35;
  for (int i = 0; i < 2; i++) {
    nms_walk_options hand = o, srch = o;
    hand.sim.assist_cut[NMS_ASSIST_thorax] = 1.0 - 0.35 * 0.8; /* 0.72 of it away */
    if (masks[i] & NMS_DESCENT_HOLD) {
      hand.sim.assist_pitch_moment_Nm *= s;
      hand.sim.assist_pitch_damping *= s;
    }
    srch.hold_descent = 0.1;
    srch.hold_share = s;
    srch.descent_of = masks[i];
    nms_walk_eval eh, es;
    assert_int_equal(nms_walk_evaluate(m, &p, &hand, &eh, &err), 0);
    assert_int_equal(nms_walk_evaluate(m, &p, &srch, &es, &err), 0);
    printf("  mask %#llx: %s %.4f m in %.4f s, load %.6f (by hand %.6f)\n",
           (unsigned long long)masks[i], es.walked ? "walks" : "falls", es.distance_m, es.time_s,
           es.assist_load, eh.assist_load);
    assert_true(eh.walked && es.walked);
    assert_true(es.distance_m == eh.distance_m && es.time_s == eh.time_s &&
                es.assist_load == eh.assist_load);
    assert_close(es.score, NMS_WALK_SCORE + 0.9 * (1.0 - s) + 0.1 * (eh.score - NMS_WALK_SCORE),
                 1e-12);
  }
  /* the thorax spring's share changes the run (else the above would not test it), and the
   * hold alone (descent_of 0) leaves the thorax spring as the stage has it */
  nms_walk_options thor = o, hold0 = o, hand0 = o;
  thor.sim.assist_cut[NMS_ASSIST_thorax] = 0.72;
  hold0.hold_descent = 0.1;
  hold0.hold_share = s;
  hand0.sim.assist_pitch_moment_Nm *= s;
  hand0.sim.assist_pitch_damping *= s;
  nms_walk_eval et, ef, e0, eh0;
  assert_int_equal(nms_walk_evaluate(m, &p, &thor, &et, &err), 0);
  assert_int_equal(nms_walk_evaluate(m, &p, &o, &ef, &err), 0);
  assert_int_equal(nms_walk_evaluate(m, &p, &hold0, &e0, &err), 0);
  assert_int_equal(nms_walk_evaluate(m, &p, &hand0, &eh0, &err), 0);
  assert_true(et.assist_load != ef.assist_load);
  assert_true(e0.assist_load == eh0.assist_load && e0.distance_m == eh0.distance_m);
  assert_true(nms_descent_mask(&hold0) == NMS_DESCENT_HOLD);
  /* on the whole share, the stage's aid */
  nms_walk_options whole = o;
  whole.hold_descent = 0.1;
  whole.hold_share = 1.0;
  whole.descent_of = NMS_DESCENT_PART(NMS_ASSIST_thorax);
  nms_walk_eval ew;
  assert_int_equal(nms_walk_evaluate(m, &p, &whole, &ew, &err), 0);
  assert_true(ew.assist_load == ef.assist_load && ew.distance_m == ef.distance_m);
  nms_model_free(m);

  /* the list */
  uint64_t mk = 0;
  char buf[128];
  assert_int_equal(nms_descent_parse("hold,thorax", &mk, &err), 0);
  assert_true(mk == (NMS_DESCENT_HOLD | NMS_DESCENT_PART(NMS_ASSIST_thorax)));
  nms_descent_format(mk, buf, sizeof buf);
  assert_string_equal(buf, "hold,thorax");
  assert_int_equal(nms_descent_parse("pelvis_pitch,harness", &mk, &err), 0);
  assert_true(mk == (NMS_DESCENT_PART(NMS_ASSIST_pelvis_pitch) | NMS_DESCENT_PART(NMS_ASSIST_harness)));
  nms_descent_format(mk, buf, sizeof buf);
  assert_string_equal(buf, "harness,pelvis_pitch");
  const char *bad[] = {"", "holdx", "thorax,thorax", "thorax=0.5", "none", "hold,", ",hold", "pelvis_pitc"};
  for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
    uint64_t keep = 42;
    assert_int_equal(nms_descent_parse(bad[k], &keep, &err), -1);
    assert_true(keep == 42);
    printf("  '%s': %s\n", bad[k], err.msg);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fall_score),
      cmocka_unit_test(test_tracking),
      cmocka_unit_test(test_assisted_rank),
      cmocka_unit_test(test_starts),
      cmocka_unit_test(test_start_pitch_spread),
      cmocka_unit_test(test_twin),
      cmocka_unit_test(test_twin_every_start),
      cmocka_unit_test(test_twin_rate),
      cmocka_unit_test(test_hold_descent),
      cmocka_unit_test(test_descent_of),
      cmocka_unit_test(test_track_limit),
      cmocka_unit_test(test_track_hips),
      cmocka_unit_test(test_track_pelvis),
      cmocka_unit_test(test_track_trunk),
      cmocka_unit_test(test_cycle_rank),
      cmocka_unit_test(test_initial_state_update),
  };
  return cmocka_run_group_tests_name("objective", tests, NULL, NULL);
}
