/* nmsgait: public interface of the library.
 *
 * The split follows MuJoCo's: an immutable nms_model (body, muscles, contact, constants),
 * shared read-only by any number of threads, and one nms_data per simulation holding every
 * mutable quantity.  Nothing here uses globals.
 */
#ifndef NMSGAIT_H
#define NMSGAIT_H

#include <stddef.h>

#define NMS_NQ 25            /* q1..q22, qx, qy, qz (A.1) */
#define NMS_NANAT 19         /* anatomical DOF, q4..q22 */
#define NMS_MAX_MUSCLE 64
#define NMS_MAX_POINT 10     /* path points per muscle */
#define NMS_MAX_CROSS 8      /* DOF crossed per muscle */
#define NMS_NGROUP 5         /* right leg, left leg, trunk, right arm, left arm */
#define NMS_MAX_GROUP_DOF 8
#define NMS_MAX_GROUP_MUSCLE 32
#define NMS_NCONTACT 8       /* 4 points per foot (A.4) */
#define NMS_MAX_FALLCHECK 16
#define NMS_MAX_PUSH 16
#define NMS_ASSIST_NPART 7   /* parts of the search aid (assist.h, NMS_ASSIST_PARTS) */
#define NMS_MAX_NEURAL 64    /* neural states integrated with the body (issue: CPG) */
#define NMS_NPAIR 16         /* oscillator pairs (A.6: 32 oscillators, cpg.h) */

/* Exit codes of the command-line tool, and error codes of the library. */
enum { NMS_OK = 0, NMS_ERR_INTERNAL = 1, NMS_ERR_INPUT = 2 };

typedef struct {
  int code;        /* NMS_ERR_INPUT or NMS_ERR_INTERNAL */
  char msg[1024];  /* names the file, line and field where there is one */
} nms_error;

void nms_error_set(nms_error *err, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

typedef struct nms_model nms_model;
typedef struct nms_data nms_data;
typedef struct nms_controller nms_controller; /* the neural system with its parameters */

typedef enum { NMS_HEUN = 0, NMS_RK4 = 1 } nms_integrator;

/* External force on a segment over a time window (paper 3.2). */
typedef struct {
  double t_s, dur_s;
  double f_N[3];   /* global frame */
  int body;        /* MuJoCo body id */
} nms_push;

/* q1, q2 (pelvis yaw, roll), q4, q5 (lumbar bending, rotation), q9, q10, q14, q15 (hip
 * rotation, ab/adduction), qy (paper index 24): held in the sagittal stage */
#define NMS_LOCK_SAGITTAL                                                                     \
  ((1UL << 1) | (1UL << 2) | (1UL << 4) | (1UL << 5) | (1UL << 9) | (1UL << 10) | (1UL << 14) | \
   (1UL << 15) | (1UL << 24))
/* q1 (pelvis yaw), q5 (lumbar rotation), q9, q14 (hip rotation): held in the frontal stage,
 * which frees the frontal DOF after the sagittal stage and before the full model */
#define NMS_LOCK_TRANSVERSE ((1UL << 1) | (1UL << 5) | (1UL << 9) | (1UL << 14))

/* Options of one simulation: everything a run needs besides the model. */
typedef struct {
  double duration_s;
  double dt_s;                /* 0.4 ms (paper 2.8) */
  nms_integrator integrator;
  double friction_mu;         /* Coulomb limit on the ground springs; 0 = off (paper) */
  int npush;
  nms_push push[NMS_MAX_PUSH];
  double output_dt_s;         /* sampling of the .sto outputs */
  int stop_after_steps;       /* end the run after this many heel strikes (0: never) */
  int capture_right_strike;   /* keep the state at this right heel strike (0: none) */
  /* DOF held at their standing value (bit i = paper coordinate q_i, 1..25): the sagittal
   * stage of the search holds the frontal and transverse DOF (NMS_LOCK_SAGITTAL); 0: none,
   * the paper's model */
  unsigned long locked;
  /* 1: the static optimization once per integration step (the paper's "at each time interval",
   * 2.4; the later evaluations of a step keep its stimuli); 0: at every derivative evaluation */
  int so_per_step;
  /* ground slope in degrees, uphill positive (walking toward +X climbs): the ground stays
   * level and gravity tilts by the slope, which is the same mechanics */
  double slope_deg;
  /* search aid, not the paper's model (docs/acquisition.md): a world-frame spring-damper that
   * holds the pelvis and the thorax upright, like a therapist's hands in gait training, scaled
   * by this level (0 = off, the paper's model; 1 = full: it can hold up a stiff-legged body);
   * the acquisition lowers it to 0 stage by stage */
  double assist;
  /* the share of each part of the aid taken away (index NMS_ASSIST_<part>, assist.h): 0, the
   * part at the level (the default); 1, off.  The acquisition takes the parts away one after
   * another, e.g. the thorax spring first, so that the trunk holds itself up on the held
   * pelvis */
  double assist_cut[NMS_ASSIST_NPART];
  /* a fall is also the pelvis tilted more than fall_pelvis_deg from upright (its standing
   * orientation; 0 = not checked): without the aid's pitch spring the search's walkers let the
   * pelvis tip 40 deg back, onto the hip ligaments (docs/acquisition.md, "Session 8").  Right
   * after assist_cut: checkpoints of version 2 are one double shorter here (search/optimize.c) */
  double fall_pelvis_deg;
  /* and the lumbar spine twisted more than fall_twist_deg (|q5|, the lumbar rotation, the
   * trunk's only axial joint; 0 = not checked): the 3-D walkers of session 8 swung it +-35 deg
   * (measured walking: -8.5 to +4.6); at 20 deg the trunk muscles can give it only 5 N m more
   * (docs/acquisition.md, "Session 9").  Right after fall_pelvis_deg: checkpoints of version 3
   * and before are one double shorter here */
  double fall_twist_deg;
  /* and the pelvis gone forward less than fall_stall_mps x NMS_STALL_WINDOW_S in a window of
   * NMS_STALL_WINDOW_S (windows from t = 0 on; 0 = not checked): without the aid's pull the
   * search's best stood 12 s on the spot, which outscored walking a few steps (docs/
   * acquisition.md, "Session 10").  Right after fall_twist_deg: checkpoints of version 4 and
   * before are one double shorter here */
  double fall_stall_mps;
  /* the pitch hold, a search aid (with assist > 0; assist.h): a constant moment of
   * assist_pitch_moment_Nm about the pelvis heading's lateral axis (+ tips the pelvis
   * forward) and a damper of assist_pitch_damping N m s/rad on the pelvis's pitch rate, at
   * these values whatever the level, on top of the tilt spring's pitch part (which the
   * acquisition cuts wholly where it uses them; 0, 0: off).  A constant moment, unlike the
   * spring, gives a walker no more support for leaning further back: the sagittal walkers
   * that the pitch steps took down to a quarter of the spring leaned back from 3 to 14 deg
   * and kept drawing 57-85 N m from it (docs/acquisition.md, "Session 12").  Right after
   * fall_stall_mps: checkpoints of version 5 and before are two doubles shorter here */
  double assist_pitch_moment_Nm;
  double assist_pitch_damping;
  /* fall criteria: the pelvis below fall_height_frac of its standing height (0 = the model's
   * default, one half), or the thorax tilted more than fall_tilt_deg from the vertical (0 =
   * not checked); the search uses stricter ones than a plain simulation, so that a crouch or
   * a dive does not pass for walking */
  double fall_height_frac;
  double fall_tilt_deg;
  /* and the pelvis heading more than fall_yaw_deg from +X (0 = not checked): the search's
   * walks go straight on */
  double fall_yaw_deg;
  /* and both feet off the ground (no vertical ground force) for longer than fall_flight_s
   * (0 = not checked): walking has no flight phase; the search's candidates hopped */
  double fall_flight_s;
  /* optional: called at every output sample (output_dt_s) with the state vector x (q, qd in
   * MuJoCo order, then the neural states) */
  void (*on_sample)(void *ctx, double t, const double *x, int n);
  void *on_sample_ctx;
} nms_options;

/* the window of the stall criterion (fall_stall_mps) */
#define NMS_STALL_WINDOW_S 2.0

void nms_options_default(nms_options *opt);

/* Model ---------------------------------------------------------------------------------- */
nms_model *nms_model_load(const char *mjcf_path, nms_error *err);
void nms_model_free(nms_model *m);
int nms_model_body_id(const nms_model *m, const char *name); /* -1 if unknown */
int nms_model_nmuscle(const nms_model *m);
double nms_model_mass(const nms_model *m);

/* Push specs ("t=10,dur=0.2,fy=80,body=pelvis"). 'where' names the source for messages. */
int nms_push_parse(const nms_model *m, const char *spec, const char *where, nms_push *out,
                   nms_error *err);

/* Neural controller from a parameter file (params/NAME.par, docs/parameters.md). */
nms_controller *nms_controller_load(const char *par_path, nms_error *err);
void nms_controller_free(nms_controller *c);

/* Simulation ----------------------------------------------------------------------------- */
typedef struct {
  int fell;                 /* 1 fell, 0 not */
  int diverged;             /* a state stopped being finite or ran away */
  double fall_time_s;       /* valid when fell or diverged */
  char fall_cause[160];
  double sim_time_s;
  int steps;                /* heel strikes of both feet */
  double distance_m;        /* forward travel of the pelvis */
  double speed_mps;
  double stride_length_m;   /* NaN when not known */
  double step_width_m;      /* NaN when not known */
  double cycle_time_s;      /* NaN when not known */
  double specific_power;    /* eq. 2, NaN when not known */
  double tension_rate;      /* eq. 3 */
  double criterion;         /* eq. 1 */
  double cost_of_transport; /* J/(kg m) */
  double wall_time_s;
  double realtime_factor;
  long n_eval;              /* derivative evaluations */
  double assist_mean_load;  /* time average of the search aid's load (assist.h); 0 when off */
  double assist_mean_part_load[NMS_ASSIST_NPART]; /* ... by part (NMS_ASSIST_PARTS order) */
  /* time average of the aid's signed moment on the pelvis about its heading's lateral axis
   * (the tilt spring's pitch part and the pitch hold; + tips the pelvis forward), N m: the
   * static support a walk draws from it, which the load's magnitudes do not tell from
   * damping that averages out */
  double assist_mean_pitch_moment_Nm;
  double limit_mean_load;   /* time average of the joint-limit load (passive.h), body weights m */
  double stride_change_rad; /* how far the walk is from a limit cycle: the RMS over the 19
                               anatomical angles (q4..q22) of their change from one right
                               heel strike (a step, simulate.c) to the next, averaged over
                               the pairs of successive ones; NaN with fewer than two */
  long infeasible[NMS_NGROUP]; /* evaluations whose group command no stimulus could meet */
  /* each oscillator pair (2j+1, 2j+2): the fraction of the time each of its two oscillators
   * is active (u > 0: it drives its DOF, A7), and how often per second the pair changes
   * which of the two leads (u_odd > u_even or not); a pair that never changes drives its
   * DOF one way only (the lead is the raw comparison, with no dead band).  0 without a
   * neural system (summary.json then has no oscillator_pairs). */
  double pair_active[NMS_NPAIR][2];
  double pair_switch_hz[NMS_NPAIR];
  int captured;             /* the state at the right heel strike asked for was kept */
  double captured_t_s;
  double captured_x[2 * NMS_NQ + NMS_MAX_NEURAL]; /* q, qd (MuJoCo order), u_1..32, z_1..32 */
} nms_result;

/* Runs one simulation from the parameter file's initial state, or the standing posture.
 * ctrl NULL: no neural system (silent muscles).  out_dir may be NULL (no files), else the
 * .sto files and summary.json are written there, each through a temporary file and a rename. */
int nms_simulate(const nms_model *m, const nms_controller *ctrl, const nms_options *opt,
                 const char *out_dir, nms_result *res, nms_error *err);

#endif
