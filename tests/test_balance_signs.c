/* The signs that tools/acquire.sh gives the hips' frontal and heading feedback gains
 * (BALANCE_SIGNS) restore, and those of the ankle's (ANKLE_SIGNS), the stance knee's
 * (KNEE_SIGNS) and the stance hip's pelvis-pitch terms (HIP_SIGNS) act as named: for each gain, with the sign of the rule, the chain
 *   sensed error (from a real perturbed posture, through senses_compute)
 *   -> feed_n (feedback_compute, A8, only that alpha nonzero)
 *   -> the change of the pair's command c_i (a CPG pair run with a constant feed, A6-A7)
 *   -> the body's world acceleration under that command as a joint moment
 *      (body_accelerations and MuJoCo's Jacobians)
 * moves the body against the error: the pelvis's roll and heading back, the swing foot
 * toward the centre of gravity (and its motion) and its toes back, the stance hip toward
 * abduction for the bias; the stance foot's toes down (push-off), the swing foot's up; the
 * stance knee toward straight; the trunk's segments back toward upright, their joints toward
 * neutral, damped, and the thorax's heading back (TRUNK_SIGNS); the pelvis's pitch back
 * through the stance hip, damped (HIP_SIGNS).  The rule depends on the pairs' orientation (lambda_17 <
 * lambda_18, lambda_19 > lambda_20, lambda_15 > lambda_16, lambda_13 < lambda_14, lambda_11 >
 * lambda_12 as the fit gives them); both orientations are checked.
 *
 * The accelerations are those of the free body at rest, no contact (the moment's first
 * effect; a stance foot on the ground only adds the ground's reaction to the same sign). */
#include <math.h>
#include <string.h>

#include "body.h"
#include "cpg.h"
#include "feedback.h"
#include "model.h"
#include "senses.h"
#include "testutil.h"

NMS_TEST_MODEL_FIXTURE


/* the mean command c of one oscillator pair under a constant feed f into its first
 * oscillator (the second gets -f, as feedback_compute gives it): A6-A7 with Taga's hip
 * constants (tau 0.05 s, tau' 0.6 s, beta 2.5) and the pair's mutual inhibition, the pair
 * modelled in the slot of oscillators 23/24 whatever DOF it stands for; the difference of two
 * such means gives the sign of d(mean c)/d(feed) */
static double pair_mean_command(double lambda_odd, double lambda_even, double f) {
  nms_cpg c;
  double tau[NMS_NOSC_DISTINCT], tau2[NMS_NOSC_DISTINCT], lam[NMS_NOSC_DISTINCT];
  static double delta[NMS_NOSC + 1][NMS_NOSC + 1];
  for (int k = 0; k < NMS_NOSC_DISTINCT; k++) {
    tau[k] = 0.05;
    tau2[k] = 0.6;
    lam[k] = 0.0;
  }
  lam[16] = lambda_odd; /* the slot of lambda_17, oscillator 23 */
  lam[17] = lambda_even;
  cpg_delta_pairs(delta, -2.0);
  assert_int_equal(cpg_expand(&c, tau, tau2, lam, 2.5, 1.0, delta), 0);
  double u[NMS_NOSC + 1] = {0}, z[NMS_NOSC + 1] = {0}, du[NMS_NOSC + 1], dz[NMS_NOSC + 1];
  double feed[NMS_NOSC + 1] = {0}, cj[NMS_NJOINT + 1];
  u[23] = 0.1; /* break the symmetry */
  feed[23] = f;
  feed[24] = -f;
  const double h = 1e-3;
  double sum = 0.0;
  int n = 0;
  for (int step = 0; step < 8000; step++) {
    cpg_derivative(&c, u, z, feed, du, dz);
    for (int k = 1; k <= NMS_NOSC; k++) {
      u[k] += h * du[k];
      z[k] += h * dz[k];
    }
    if (step >= 2000) { /* past the transient */
      cpg_output(&c, u, 0, 0, cj);
      sum += cj[10];
      n++;
    }
  }
  return sum / n;
}

/* the world accelerations measured: angular about X (roll), Z (yaw) or Y (pitch: > 0 turns a
 * segment's top forward and its lower end back), or a foot origin's lateral (y) one */
typedef enum {
  PELVIS_ROLL, PELVIS_YAW, FOOT_R_Y, FOOT_L_Y, FOOT_R_YAW, FOOT_R_PITCH, FOOT_L_PITCH,
  SHANK_R_PITCH, SHANK_L_PITCH, LUMBAR_LOWER_ROLL, LUMBAR_LOWER_YAW, LUMBAR_LOWER_PITCH,
  LUMBAR_UPPER_PITCH, THORAX_PITCH, PELVIS_PITCH, THORAX_YAW
} response;

/* the acceleration measured, per unit moment (1 N m) on paper joint 'joint', at rest in q */
static double response_per_moment(nms_data *d, const double *q, int joint, response r) {
  double qd[NMS_NQ] = {0}, f0[NMS_NQ] = {0}, f1[NMS_NQ] = {0}, a0[NMS_NQ], a1[NMS_NQ];
  body_set_state(M, d, q, qd);
  f1[M->coord[joint - 1].qpos] = 1.0;
  body_accelerations(M, d, f0, a0);
  body_accelerations(M, d, f1, a1);
  double dq[NMS_NQ];
  for (int i = 0; i < NMS_NQ; i++) dq[i] = a1[i] - a0[i];
  /* world accelerations at rest: J qdd (no velocity terms) */
  memcpy(d->mj->qpos, q, sizeof(double) * NMS_NQ);
  mj_kinematics(M->mj, d->mj);
  mj_comPos(M->mj, d->mj);
  static double jacp[3 * NMS_NQ], jacr[3 * NMS_NQ];
  int body = r == PELVIS_ROLL || r == PELVIS_YAW || r == PELVIS_PITCH ? M->pelvis_body
             : r == FOOT_L_Y || r == FOOT_L_PITCH ? M->foot_body[1]
             : r == FOOT_R_Y || r == FOOT_R_YAW || r == FOOT_R_PITCH ? M->foot_body[0]
             : mj_name2id(M->mj, mjOBJ_BODY,
                          r == SHANK_R_PITCH        ? "shank_r"
                          : r == SHANK_L_PITCH      ? "shank_l"
                          : r == LUMBAR_UPPER_PITCH ? "lumbar_upper"
                          : r == THORAX_PITCH || r == THORAX_YAW ? "thorax"
                                                    : "lumbar_lower");
  assert_true(body > 0);
  mj_jacBody(M->mj, d->mj, jacp, jacr, body);
  const double *J = r == FOOT_R_Y || r == FOOT_L_Y ? jacp : jacr;
  int row = r == PELVIS_ROLL || r == LUMBAR_LOWER_ROLL ? 0
            : r == PELVIS_YAW || r == FOOT_R_YAW || r == LUMBAR_LOWER_YAW || r == THORAX_YAW
                ? 2
                : 1;
  double a = 0.0;
  for (int i = 0; i < NMS_NQ; i++) a += J[row * NMS_NQ + i] * dq[i];
  return a;
}

typedef struct {
  int alpha;       /* the gain */
  int sign_fit;    /* its sign by the rule, for the fit's orientation of the pairs */
  int pair;        /* 1: the ab/adduction pair (lambda_17, 18), 0: rotation (19, 20), 2: the
                      ankle (15, 16), 3: the knee (13, 14), 4: a trunk pair (1/2 .. 9/10),
                      5: the hip flexion pair (11, 12) */
  int feed_n;      /* the oscillator it feeds */
  int joint;       /* the DOF that pair drives */
  double gr, gl;
  /* the posture: coordinate changes (paper q number, rad) from standing */
  int pq[3];
  double pv[3];
  int vel;         /* the sensed error is a rate: the posture's change as a velocity */
  int cog_rate;    /* the sensed error is the centre of gravity's lateral rate (set to +0.3) */
  response r;
  int want;        /* the sign the measured acceleration must have, given the error sensed */
  const char *what;
} balance_case;

/* theta_x3 > 0 turns the pelvis about +X (its left side up), theta_z3 > 0 about +Z (to the
 * left); their restoring accelerations are negative.  The swing foot must move toward the
 * centre of gravity: the right one (to its right) left, +y; the left one right, -y. */
static const balance_case cases[] = {
    {44, +1, 1, 23, 10, 1, 0, {2, 0, 0}, {0.05, 0, 0}, 0, 0, PELVIS_ROLL, -1,
     "alpha_44: pelvis roll, right stance"},
    {44, +1, 1, 25, 15, 0, 1, {2, 0, 0}, {0.05, 0, 0}, 0, 0, PELVIS_ROLL, -1,
     "alpha_44: pelvis roll, left stance"},
    {44, +1, 1, 25, 15, 0, 1, {2, 0, 0}, {-0.05, 0, 0}, 0, 0, PELVIS_ROLL, +1,
     "alpha_44: the other roll, left stance"},
    {45, +1, 1, 23, 10, 1, 0, {2, 0, 0}, {0.3, 0, 0}, 1, 0, PELVIS_ROLL, -1,
     "alpha_45: pelvis roll rate, right stance"},
    {46, +1, 1, 23, 10, 1, 0, {0, 0, 0}, {0, 0, 0}, 0, 0, PELVIS_ROLL, +1,
     "alpha_46: right stance bias, abduction (the free side up)"},
    {46, +1, 1, 25, 15, 0, 1, {0, 0, 0}, {0, 0, 0}, 0, 0, PELVIS_ROLL, -1,
     "alpha_46: left stance bias, abduction (the free side up)"},
    {47, +1, 1, 23, 10, 0, 1, {11, 0, 0}, {0.4, 0, 0}, 0, 0, FOOT_R_Y, +1,
     "alpha_47: right swing foot toward the centre of gravity"},
    {47, +1, 1, 25, 15, 1, 0, {16, 0, 0}, {0.4, 0, 0}, 0, 0, FOOT_L_Y, -1,
     "alpha_47: left swing foot toward the centre of gravity"},
    {50, +1, 1, 23, 10, 0, 1, {11, 0, 0}, {0.4, 0, 0}, 0, 1, FOOT_R_Y, +1,
     "alpha_50: right swing foot with the centre of gravity's motion (to the left)"},
    {50, +1, 1, 25, 15, 1, 0, {16, 0, 0}, {0.4, 0, 0}, 0, 1, FOOT_L_Y, +1,
     "alpha_50: left swing foot with the centre of gravity's motion (to the left)"},
    {51, +1, 0, 27, 9, 0, 1, {11, 9, 0}, {0.5, 0.1, 0}, 0, 0, FOOT_R_YAW, -1,
     "alpha_51: right swing foot's toes turned in (left) come back"},
    {52, -1, 0, 27, 9, 1, 0, {1, 0, 0}, {0.05, 0, 0}, 0, 0, PELVIS_YAW, -1,
     "alpha_52: pelvis heading, right stance"},
    {52, -1, 0, 29, 14, 0, 1, {1, 0, 0}, {0.05, 0, 0}, 0, 0, PELVIS_YAW, -1,
     "alpha_52: pelvis heading, left stance"},
    /* the ankle: push-off (plantarflexion: the toes go down, a foot pitch > 0) as the leg
     * tilts forward over the stance foot (hip extended: thigh and shank tops forward,
     * theta_y11, theta_y12 > 0), a stance plantarflexion bias, a swing dorsiflexion one */
    {38, +1, 2, 15, 13, 1, 0, {11, 0, 0}, {-0.3, 0, 0}, 0, 0, FOOT_R_PITCH, +1,
     "alpha_38: stance thigh forward, plantarflexion"},
    {39, +1, 2, 15, 13, 1, 0, {11, 0, 0}, {-0.3, 0, 0}, 0, 0, FOOT_R_PITCH, +1,
     "alpha_39: stance shank forward, plantarflexion"},
    {40, +1, 2, 15, 13, 1, 0, {11, 0, 0}, {-0.3, 0, 0}, 0, 0, FOOT_R_PITCH, +1,
     "alpha_40: stance shank forward (cubic), plantarflexion"},
    {42, +1, 2, 15, 13, 1, 0, {0, 0, 0}, {0, 0, 0}, 0, 0, FOOT_R_PITCH, +1,
     "alpha_42: stance bias, plantarflexion"},
    {43, +1, 2, 15, 13, 0, 1, {0, 0, 0}, {0, 0, 0}, 0, 0, FOOT_R_PITCH, -1,
     "alpha_43: swing bias, dorsiflexion"},
    {42, +1, 2, 21, 18, 0, 1, {0, 0, 0}, {0, 0, 0}, 0, 0, FOOT_L_PITCH, +1,
     "alpha_42: left stance bias, plantarflexion"},
    /* the stance knee: a stretch reflex toward straight (extension turns the shank's lower
     * end forward: a shank pitch < 0) */
    {36, +1, 3, 13, 12, 1, 0, {12, 0, 0}, {0.3, 0, 0}, 0, 0, SHANK_R_PITCH, -1,
     "alpha_36: a flexed stance knee extends"},
    {36, +1, 3, 13, 12, 1, 0, {12, 0, 0}, {-0.2, 0, 0}, 0, 0, SHANK_R_PITCH, +1,
     "alpha_36: a hyperextended stance knee flexes"},
    {36, +1, 3, 19, 17, 0, 1, {17, 0, 0}, {0.3, 0, 0}, 0, 0, SHANK_L_PITCH, -1,
     "alpha_36: a flexed left stance knee extends"},
    /* the trunk: its segments back toward upright and its joints toward neutral, damped
     * (q4 rolls the lumbar segments about +X, q5 turns them about +Z, q6..q8 pitch them
     * forward); the fit gives every trunk pair lambda_odd 2 > lambda_even -2 */
    {1, +1, 4, 1, 4, 1, 1, {4, 0, 0}, {0.1, 0, 0}, 0, 0, LUMBAR_LOWER_ROLL, -1,
     "alpha_1: lumbar bending back"},
    {2, +1, 4, 1, 4, 1, 1, {4, 0, 0}, {0.3, 0, 0}, 1, 0, LUMBAR_LOWER_ROLL, -1,
     "alpha_2: lumbar bending rate damped"},
    {3, +1, 4, 1, 4, 1, 1, {4, 0, 0}, {0.1, 0, 0}, 0, 0, LUMBAR_LOWER_ROLL, -1,
     "alpha_3: the spine's lateral lean back"},
    {4, +1, 4, 1, 4, 1, 1, {4, 0, 0}, {0.3, 0, 0}, 1, 0, LUMBAR_LOWER_ROLL, -1,
     "alpha_4: the spine's lateral lean rate damped"},
    {7, +1, 4, 3, 5, 1, 1, {5, 0, 0}, {0.1, 0, 0}, 0, 0, LUMBAR_LOWER_YAW, -1,
     "alpha_7: lumbar rotation back"},
    {11, -1, 4, 5, 6, 1, 1, {6, 0, 0}, {0.1, 0, 0}, 0, 0, LUMBAR_LOWER_PITCH, -1,
     "alpha_11: lower lumbar segment leaning forward, back"},
    {12, -1, 4, 5, 6, 1, 1, {6, 0, 0}, {0.3, 0, 0}, 1, 0, LUMBAR_LOWER_PITCH, -1,
     "alpha_12: its pitch rate damped"},
    {13, -1, 4, 5, 6, 1, 1, {6, 0, 0}, {0.1, 0, 0}, 0, 0, LUMBAR_LOWER_PITCH, -1,
     "alpha_13: lower lumbar flexion back"},
    {14, -1, 4, 5, 6, 1, 1, {6, 0, 0}, {0.3, 0, 0}, 1, 0, LUMBAR_LOWER_PITCH, -1,
     "alpha_14: its rate damped"},
    {15, -1, 4, 7, 7, 1, 1, {7, 0, 0}, {0.1, 0, 0}, 0, 0, LUMBAR_UPPER_PITCH, -1,
     "alpha_15: upper lumbar segment leaning forward, back"},
    {16, -1, 4, 7, 7, 1, 1, {7, 0, 0}, {0.3, 0, 0}, 1, 0, LUMBAR_UPPER_PITCH, -1,
     "alpha_16: its pitch rate damped"},
    {17, -1, 4, 7, 7, 1, 1, {7, 0, 0}, {0.1, 0, 0}, 0, 0, LUMBAR_UPPER_PITCH, -1,
     "alpha_17: upper lumbar flexion back"},
    {18, -1, 4, 7, 7, 1, 1, {7, 0, 0}, {0.3, 0, 0}, 1, 0, LUMBAR_UPPER_PITCH, -1,
     "alpha_18: its rate damped"},
    {19, -1, 4, 9, 8, 1, 1, {8, 0, 0}, {0.1, 0, 0}, 0, 0, THORAX_PITCH, -1,
     "alpha_19: thorax leaning forward, back"},
    {20, -1, 4, 9, 8, 1, 1, {8, 0, 0}, {0.3, 0, 0}, 1, 0, THORAX_PITCH, -1,
     "alpha_20: its pitch rate damped"},
    {21, -1, 4, 9, 8, 1, 1, {8, 0, 0}, {0.1, 0, 0}, 0, 0, THORAX_PITCH, -1,
     "alpha_21: thorax flexion back"},
    {22, -1, 4, 9, 8, 1, 1, {8, 0, 0}, {0.3, 0, 0}, 1, 0, THORAX_PITCH, -1,
     "alpha_22: its rate damped"},
    /* the thorax's heading back through the lumbar rotation (the whole body turned left by
     * q1: theta_z8 > 0) */
    {10, +1, 4, 3, 5, 1, 1, {1, 0, 0}, {0.05, 0, 0}, 0, 0, THORAX_YAW, -1,
     "alpha_10: the thorax's heading back"},
    /* the stance hip holds the pelvis upright in the sagittal plane (q3 > 0 pitches the
     * pelvis forward: theta_y3 > 0): the work of the aid's pelvis spring */
    {28, +1, 5, 11, 11, 1, 0, {3, 0, 0}, {0.05, 0, 0}, 0, 0, PELVIS_PITCH, -1,
     "alpha_28: pelvis pitched forward, right stance hip brings it back"},
    {28, +1, 5, 17, 16, 0, 1, {3, 0, 0}, {-0.05, 0, 0}, 0, 0, PELVIS_PITCH, +1,
     "alpha_28: pelvis pitched back, left stance hip brings it forward"},
    {30, +1, 5, 11, 11, 1, 0, {3, 0, 0}, {0.3, 0, 0}, 1, 0, PELVIS_PITCH, -1,
     "alpha_30: pelvis pitch rate damped through the right stance hip"},
};

static void check_orientation(int flip) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  assert_non_null(d);
  /* the fit's orientation (lambda_17 -12 < lambda_18 2.4; lambda_19 0.5 > lambda_20 -2.2),
   * or both pairs turned round; the pair's sign of d(mean c)/d(feed), measured */
  double l17 = flip ? 12 : -12, l18 = flip ? -2.4 : 2.4, l19 = flip ? -0.5 : 0.5,
         l20 = flip ? 2.2 : -2.2, l15 = flip ? -1 : 1, l16 = flip ? 31 : -31,
         l13 = flip ? 0.1 : -0.1, l14 = flip ? -12.5 : 12.5, lt1 = flip ? -2 : 2, lt2 = -lt1,
         l11 = flip ? -6.4 : 6.4, l12 = flip ? 11.6 : -11.6;
  double g_ab = pair_mean_command(l17, l18, 0.2) - pair_mean_command(l17, l18, -0.2);
  double g_rot = pair_mean_command(l19, l20, 0.2) - pair_mean_command(l19, l20, -0.2);
  double g_ank = pair_mean_command(l15, l16, 0.2) - pair_mean_command(l15, l16, -0.2);
  double g_knee = pair_mean_command(l13, l14, 0.2) - pair_mean_command(l13, l14, -0.2);
  double g_trunk = pair_mean_command(lt1, lt2, 0.2) - pair_mean_command(lt1, lt2, -0.2);
  double g_hip = pair_mean_command(l11, l12, 0.2) - pair_mean_command(l11, l12, -0.2);
  assert_true(fabs(g_ab) > 0.1 && fabs(g_rot) > 0.01 && fabs(g_ank) > 0.1 && fabs(g_knee) > 0.1 &&
              fabs(g_trunk) > 0.01 && fabs(g_hip) > 0.1);
  /* the rules of acquire.sh: alpha_44-47, 50 take the sign of (lambda_17 < lambda_18), alpha_51
   * that of (lambda_19 > lambda_20), alpha_52 the other; alpha_38-40, 42, 43 that of
   * (lambda_15 > lambda_16); alpha_36 that of (lambda_13 < lambda_14); alpha_1-4, 7 that of
   * (lambda_odd > lambda_even) of their pair (alpha_10 too), alpha_11-22 the other; alpha_28,
   * 30 that of (lambda_11 > lambda_12) */
  int ab = l17 < l18 ? 1 : -1, rot = l19 > l20 ? 1 : -1, ank = l15 > l16 ? 1 : -1,
      knee = l13 < l14 ? 1 : -1, trunk = lt1 > lt2 ? 1 : -1, hip = l11 > l12 ? 1 : -1;
  /* by balance_case.pair */
  const int orient[6] = {rot, ab, ank, knee, trunk, hip};
  const double g[6] = {g_rot, g_ab, g_ank, g_knee, g_trunk, g_hip};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    const balance_case *cs = &cases[k];
    int sign = cs->sign_fit * orient[cs->pair];
    double q[NMS_NQ], qd[NMS_NQ] = {0};
    memcpy(q, M->q_stand, sizeof q);
    for (int j = 0; j < 3; j++)
      if (cs->pq[j]) (cs->vel ? qd : q)[M->coord[cs->pq[j] - 1].qpos] += cs->pv[j];
    body_set_state(M, d, q, qd);
    nms_senses s;
    senses_compute(M, d, q, qd, &s);
    s.gr = cs->gr;
    s.gl = cs->gl;
    if (cs->cog_rate) s.cogd[1] = 0.3;
    double alpha[NMS_NALPHA + 1] = {0}, feed[33], er, el;
    alpha[cs->alpha] = sign;
    feedback_compute(alpha, &s, feed, &er, &el);
    double dc = feed[cs->feed_n] * g[cs->pair]; /* the command's change, up to a positive factor */
    double a = dc * response_per_moment(d, q, cs->joint, cs->r);
    if (!(fabs(a) > 0.0)) fail_msg("%s: no response (feed %g)", cs->what, feed[cs->feed_n]);
    if ((a > 0 ? 1 : -1) != cs->want)
      fail_msg("%s (pairs %s): the rule's sign moves the body the wrong way", cs->what,
               flip ? "turned round" : "as fitted");
  }
  nms_data_free(d);
}

static void test_fit_orientation(void **st) { check_orientation(0); }
static void test_turned_round(void **st) { check_orientation(1); }

/* the postures sense what the cases say: theta_x3, theta_z3 > 0, the right foot right of the
 * centre of gravity, the swing knee (ankle) ahead of the hip, the right foot turned in */
static void test_postures(void **st) {
  nms_error err;
  nms_data *d = nms_data_make(M, &err);
  double q[NMS_NQ], qd[NMS_NQ] = {0};
  nms_senses s;
  memcpy(q, M->q_stand, sizeof q);
  q[M->coord[1].qpos] += 0.05; /* q2 */
  body_set_state(M, d, q, qd);
  senses_compute(M, d, q, qd, &s);
  assert_close(s.theta[3][0], 0.05, 1e-9);
  memcpy(q, M->q_stand, sizeof q);
  q[M->coord[0].qpos] += 0.05; /* q1 */
  body_set_state(M, d, q, qd);
  senses_compute(M, d, q, qd, &s);
  assert_close(s.theta[3][2], 0.05, 1e-9);
  assert_true(s.theta[8][2] > 0.04); /* the whole body turns: the thorax too */
  memcpy(q, M->q_stand, sizeof q);
  q[M->coord[2].qpos] += 0.05; /* q3: the pelvis pitched forward */
  body_set_state(M, d, q, qd);
  senses_compute(M, d, q, qd, &s);
  assert_true(s.theta[3][1] - s.thetabar[3][1] > 0.04);
  memcpy(q, M->q_stand, sizeof q);
  q[M->coord[10].qpos] += 0.5; /* q11 */
  q[M->coord[8].qpos] += 0.1;  /* q9 */
  body_set_state(M, d, q, qd);
  senses_compute(M, d, q, qd, &s);
  assert_true(s.cog[1] - s.p[13][1] > 0.02);
  assert_true(s.p[12][0] > s.p[10][0] + 0.05 && s.p[13][0] > s.p[11][0] + 0.05);
  assert_true(s.theta[13][2] > 0.05);
  memcpy(q, M->q_stand, sizeof q);
  q[M->coord[15].qpos] += 0.4; /* q16 */
  body_set_state(M, d, q, qd);
  senses_compute(M, d, q, qd, &s);
  assert_true(s.p[18][1] - s.cog[1] > 0.02 && s.p[17][0] > s.p[16][0] + 0.05);
  memcpy(q, M->q_stand, sizeof q);
  q[M->coord[10].qpos] -= 0.3; /* q11: hip extended */
  body_set_state(M, d, q, qd);
  senses_compute(M, d, q, qd, &s);
  assert_true(s.theta[11][1] > 0.2 && s.theta[12][1] > 0.2);
  /* the trunk's postures: q4 > 0 rolls segment 6 about +X, q5 > 0 turns it about +Z, q6 > 0
   * pitches it forward (and q7, q8 the segments above) */
  const int tq[5] = {4, 5, 6, 7, 8}, seg[5] = {6, 6, 6, 7, 8}, ax[5] = {0, 2, 1, 1, 1};
  for (int k = 0; k < 5; k++) {
    memcpy(q, M->q_stand, sizeof q);
    q[M->coord[tq[k] - 1].qpos] += 0.1;
    body_set_state(M, d, q, qd);
    senses_compute(M, d, q, qd, &s);
    assert_true(s.theta[seg[k]][ax[k]] - (ax[k] == 1 ? s.thetabar[seg[k]][1] : 0.0) > 0.05);
  }
  nms_data_free(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_postures),
      cmocka_unit_test(test_fit_orientation),
      cmocka_unit_test(test_turned_round),
  };
  return cmocka_run_group_tests_name("balance_signs", tests, setup, teardown);
}
