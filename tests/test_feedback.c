/* Tests of feedback (A8): hand-computed values of every equation for every gate case, the
 * u_nit and max(., 0) gates on and off, feed_n = -feed_(n-1), and left/right mirror
 * symmetry. */
#include "testutil.h"

#include <string.h>

#include "feedback.h"

#define TOL 1e-9

/* alpha_j = j, so that a coefficient read under the wrong index shows in the value, except
 * the four that sit inside a bracket as offsets, which get small values. */
static void base_alpha(double alpha[NMS_NALPHA + 1]) {
  alpha[0] = 0.0;
  for (int j = 1; j <= NMS_NALPHA; j++) alpha[j] = j;
  alpha[24] = 0.5;
  alpha[35] = 0.5;
  alpha[48] = 0.1;
  alpha[57] = 0.2;
}

/* the four contact cases, in this order in every table below */
static const double GR[4] = {1, 0, 1, 0}, GL[4] = {0, 1, 1, 0};
static const char *CASE[4] = {"right on, left off", "right off, left on", "both on",
                              "both off"};

static void feed_all(const double *alpha, const nms_senses *s, double feed[33], double *er,
                     double *el) {
  for (int n = 0; n < 33; n++) feed[n] = NAN; /* every entry must be written */
  feedback_compute(alpha, s, feed, er, el);
}

static void check(const char *what, int c, double got, double want) {
  if (!(fabs(got - want) <= TOL))
    fail_msg("%s, %s: got %.12g, expected %.12g", what, c >= 0 ? CASE[c] : "-", got, want);
}

/* --- trunk and arms ------------------------------------------------------------------- */

static void test_trunk_and_arms(void **state) {
  (void)state;
  double alpha[NMS_NALPHA + 1];
  base_alpha(alpha);
  static nms_senses s;
  memset(&s, 0, sizeof s);
  /* feed_1 = -1 q4 - 2 qd4 - 3 (thx6 + thx7 + thx8) - 4 (dthx6 + dthx7 + dthx8)
   *          - 5 (cogy - qy) - 6 dcogy
   *        = -1(0.1) - 2(0.5) - 3(0.6) - 4(0.5) - 5(0.2) - 6(0.5)
   *        = -0.1 - 1 - 1.8 - 2 - 1 - 3 = -8.9  (no gate) */
  s.q[4] = 0.1; s.qd[4] = 0.5;
  s.theta[6][0] = 0.1; s.theta[7][0] = 0.2; s.theta[8][0] = 0.3;
  s.thetad[6][0] = 1; s.thetad[7][0] = 0; s.thetad[8][0] = -0.5;
  s.cog[1] = 0.3; s.qy = 0.1; s.cogd[1] = 0.5;
  /* feed_3 = -7 (q5 + 0.1 qd5) + 8 (gr - gl) + 9 (thz3 + 0.1 dthz3) - 10 (thz8 + 0.1 dthz8)
   *        = -7(0.3) + 8 (gr - gl) + 9(0.2) - 10(0.1) = -1.3 + 8 (gr - gl) */
  s.q[5] = 0.2; s.qd[5] = 1;
  s.theta[3][2] = 0.1; s.thetad[3][2] = 1;
  s.theta[8][2] = -0.1; s.thetad[8][2] = 2;
  /* feed_5 = 11 (thy6 - thbar_y6) + 12 dthy6 + 13 (q6 - qbar6) + 14 qd6
   *        = 11(0.2) + 12(0.5) + 13(0.1) + 14(-0.5) = 2.2 + 6 + 1.3 - 7 = 2.5
   * (theta-dot_6 is the y rate: the x and z rates of segment 6 are set as traps) */
  s.theta[6][1] = 0.3; s.thetabar[6][1] = 0.1; s.thetad[6][1] = 0.5;
  s.thetad[6][2] = 100;  /* trap; thetad[6][0] = 1 is feed_1's */
  s.q[6] = 0.2; s.qbar[6] = 0.1; s.qd[6] = -0.5;
  s.p[6][1] = 100;       /* trap for a literal "q_y6" read as a lateral position */
  /* feed_7 = 15 (thy7 - thbar_y7) + 16 dthy7 + 17 (q7 - qbar7) + 18 qd7
   *        = 15(0.2) + 16(0.25) + 17(-0.1) + 18(0.5) = 3 + 4 - 1.7 + 9 = 14.3 */
  s.theta[7][1] = 0.2; s.thetad[7][1] = 0.25; s.q[7] = 0.1; s.qbar[7] = 0.2; s.qd[7] = 0.5;
  /* feed_9 = 19 (thy8 - thbar_y8) + 20 dthy8 + 21 (q8 - qbar8) + 22 qd8
   *        = 19(-0.1) + 20(0.1) + 21(0.2) + 0 = -1.9 + 2 + 4.2 = 4.3 */
  s.theta[8][1] = 0.1; s.thetabar[8][1] = 0.2; s.thetad[8][1] = 0.1;
  s.q[8] = 0.3; s.qbar[8] = 0.1;
  /* feed_31 = 53 (thy19^3 - thy21^3) + 54 (gr - gl) + 55 (thz8 + q1 + 0.2 dthz8 + 0.2 qd1)
   *         = 53 (0.125 + 0.125) + 54 (gr - gl) + 55 (-0.1 + 0.2 + 0.4 - 0.2)
   *         = 13.25 + 16.5 + 54 (gr - gl) = 29.75 + 54 (gr - gl) */
  s.theta[19][1] = 0.5; s.theta[21][1] = -0.5; s.q[1] = 0.2; s.qd[1] = -1;
  /* elbow R = -56 (q20 + 0.2 + 0.1 qd20) = -56 (0.3 + 0.2 + 0.1)  = -33.6
   * elbow L = -56 (q22 + 0.2 + 0.1 qd22) = -56 (0.8 + 0.2 - 0.2)  = -44.8 */
  s.q[20] = 0.3; s.qd[20] = 1; s.q[22] = 0.8; s.qd[22] = -2;

  static const double f3[4] = {6.7, -9.3, -1.3, -1.3};
  static const double f31[4] = {83.75, -24.25, 29.75, 29.75};
  for (int c = 0; c < 4; c++) {
    s.gr = GR[c];
    s.gl = GL[c];
    double feed[33], er, el;
    feed_all(alpha, &s, feed, &er, &el);
    check("feed_1", c, feed[1], -8.9);
    check("feed_3", c, feed[3], f3[c]);
    check("feed_5", c, feed[5], 2.5);
    check("feed_7", c, feed[7], 14.3);
    check("feed_9", c, feed[9], 4.3);
    check("feed_31", c, feed[31], f31[c]);
    check("elbow R", c, er, -33.6);
    check("elbow L", c, el, -44.8);
  }
}

/* --- legs, sagittal ------------------------------------------------------------------- */

static void leg_senses(nms_senses *s) {
  memset(s, 0, sizeof *s);
  s->theta[11][1] = 0.5;   /* thy11 + alpha24 = 1,  cube 1 */
  s->theta[16][1] = -0.5;  /* thy16 + alpha24 = 0,  cube 0 */
  s->theta[12][1] = 0.2;
  s->theta[17][1] = -0.2;
  s->theta[3][1] = 0.3; s->thetabar[3][1] = 0.1; /* thy3 - thbar_y3 = 0.2 */
  s->thetad[3][1] = 0.1;
  s->q[12] = 0.5;
  s->q[17] = 0.25;
  s->thetad[13][0] = 0.3; s->thetad[12][0] = 0.1;  /* dthx13 - dthx12 =  0.2 */
  s->thetad[18][0] = -0.1; s->thetad[17][0] = 0.1; /* dthx18 - dthx17 = -0.2 */
}

static void test_hip_flexion(void **state) {
  (void)state;
  double alpha[NMS_NALPHA + 1];
  base_alpha(alpha);
  static nms_senses s;
  leg_senses(&s);
  /* feed_11 = 23 (thy11 + 0.5)^3 - 25 (thy16 + 0.5)^3 + 26 thy12 gr - 27 gr
   *           - 28 (0.2) gr - 29 (0.2)(1 - gr) - 30 (0.1) gr - 31 (0.1)(1 - gr)
   *         = 23 - 0 + 5.2 gr - 27 gr - 5.6 gr - 5.8 (1 - gr) - 3 gr - 3.1 (1 - gr)
   *   gr = 1: 23 + 5.2 - 27 - 5.6 - 3 = -7.4;   gr = 0: 23 - 5.8 - 3.1 = 14.1
   * feed_17 = 23 (thy16 + 0.5)^3 - 25 (thy11 + 0.5)^3 + 26 thy17 gl - 27 gl
   *           - 28 (0.2) gl - 29 (0.2)(1 - gl) - 30 (0.1) gl - 31 (0.1)(1 - gl)
   *         = 0 - 25 - 5.2 gl - 27 gl - 5.6 gl - 5.8 (1 - gl) - 3 gl - 3.1 (1 - gl)
   *   gl = 1: -25 - 5.2 - 27 - 5.6 - 3 = -65.8;   gl = 0: -25 - 5.8 - 3.1 = -33.9 */
  static const double f11[4] = {-7.4, 14.1, -7.4, 14.1};
  static const double f17[4] = {-33.9, -65.8, -65.8, -33.9};
  for (int c = 0; c < 4; c++) {
    s.gr = GR[c];
    s.gl = GL[c];
    double feed[33], er, el;
    feed_all(alpha, &s, feed, &er, &el);
    check("feed_11", c, feed[11], f11[c]);
    check("feed_17", c, feed[17], f17[c]);
  }
}

static void test_knee(void **state) {
  (void)state;
  double alpha[NMS_NALPHA + 1];
  base_alpha(alpha);
  static nms_senses s;
  leg_senses(&s);
  /* feed_13 = -32 thy11 U + 33 thy17 U - 34 (thy11 + 0.5)^3 (1 - gr) + 36 q12 gr
   *           + 37 (gr - gl) V,     U = u_nit((1 - gr) + gl),  V = u_nit(px18 - px13)
   *         = -16 U - 6.6 U - 34 (1 - gr) + 18 gr + 37 (gr - gl) V
   *         = -22.6 U - 34 (1 - gr) + 18 gr + 37 (gr - gl) V
   *   U is 0 only for right on / left off.
   *   right on, left off:  U 0:             18 + 37 V  -> V 1: 55,     V 0: 18
   *   right off, left on:  U 1: -22.6 - 34      - 37 V -> V 1: -93.6,  V 0: -56.6
   *   both on:             U 1: -22.6 + 18 = -4.6 (gr - gl = 0)
   *   both off:            U 1: -22.6 - 34 = -56.6
   * feed_19 = -32 thy16 U' + 33 thy12 U' - 34 (thy16 + 0.5)^3 (1 - gl) + 36 q17 gl
   *           + 37 (gl - gr) V',    U' = u_nit((1 - gl) + gr), V' = u_nit(px13 - px18)
   *         = 16 U' + 6.6 U' - 0 + 9 gl + 37 (gl - gr) V'
   *   right on, left off:  U' 1: 22.6 - 37 V'  -> V' 1: -14.4,  V' 0: 22.6
   *   right off, left on:  U' 0: 9 + 37 V'     -> V' 1: 46,     V' 0: 9
   *   both on:             U' 1: 22.6 + 9 = 31.6
   *   both off:            U' 1: 22.6 */
  static const double f13_v1[4] = {55, -93.6, -4.6, -56.6};  /* left ankle ahead: V 1 */
  static const double f13_v0[4] = {18, -56.6, -4.6, -56.6};  /* V 0 */
  static const double f19_v1[4] = {-14.4, 46, 31.6, 22.6};   /* right ankle ahead: V' 1 */
  static const double f19_v0[4] = {22.6, 9, 31.6, 22.6};     /* V' 0 */
  for (int c = 0; c < 4; c++) {
    s.gr = GR[c];
    s.gl = GL[c];
    double feed[33], er, el;
    /* left ankle ahead: V = 1, V' = 0 */
    s.p[18][0] = 0.3; s.p[13][0] = 0.1;
    feed_all(alpha, &s, feed, &er, &el);
    check("feed_13, left ankle ahead", c, feed[13], f13_v1[c]);
    check("feed_19, left ankle ahead", c, feed[19], f19_v0[c]);
    /* right ankle ahead: V = 0, V' = 1 */
    s.p[18][0] = 0.1; s.p[13][0] = 0.3;
    feed_all(alpha, &s, feed, &er, &el);
    check("feed_13, right ankle ahead", c, feed[13], f13_v0[c]);
    check("feed_19, right ankle ahead", c, feed[19], f19_v1[c]);
    /* level ankles: u_nit(0) = 0, so both V and V' are off */
    s.p[18][0] = 0.2; s.p[13][0] = 0.2;
    feed_all(alpha, &s, feed, &er, &el);
    check("feed_13, level ankles", c, feed[13], f13_v0[c]);
    check("feed_19, level ankles", c, feed[19], f19_v0[c]);
  }
}

static void test_ankle(void **state) {
  (void)state;
  double alpha[NMS_NALPHA + 1];
  base_alpha(alpha);
  static nms_senses s;
  leg_senses(&s);
  /* feed_15 = -38 thy11 gr - 39 thy12 gr - 40 thy12^3 gr + 41 (dthx13 - dthx12) gr
   *           - 42 gr + 43 (1 - gr)
   *   gr = 1: -19 - 7.8 - 0.32 + 8.2 - 42 = -60.92;   gr = 0: 43
   * feed_21 = -38 thy16 gl - 39 thy17 gl - 40 thy17^3 gl - 41 (dthx18 - dthx17) gl
   *           - 42 gl + 43 (1 - gl)           (mirror reading of the alpha_41 term)
   *   gl = 1: 19 + 7.8 + 0.32 + 8.2 - 42 = -6.68;     gl = 0: 43 */
  static const double f15[4] = {-60.92, 43, -60.92, 43};
  static const double f21[4] = {43, -6.68, -6.68, 43};
  for (int c = 0; c < 4; c++) {
    s.gr = GR[c];
    s.gl = GL[c];
    double feed[33], er, el;
    feed_all(alpha, &s, feed, &er, &el);
    check("feed_15", c, feed[15], f15[c]);
    check("feed_21", c, feed[21], f21[c]);
  }
}

/* --- hip ab/adduction, rotation -------------------------------------------------------- */

static void test_hip_abduction(void **state) {
  (void)state;
  double alpha[NMS_NALPHA + 1];
  base_alpha(alpha);
  static nms_senses s;
  memset(&s, 0, sizeof s);
  s.theta[3][0] = 0.1; s.thetad[3][0] = 0.2;
  s.cog[1] = 0.05; s.cogd[1] = 0.1;
  s.p[13][1] = -0.1; s.p[12][1] = -0.08;
  s.p[18][1] = 0.2; s.p[17][1] = 0.1;
  s.p[10][0] = 0.1; s.p[12][0] = 0.3;  /* right knee 0.2 ahead of the right hip */
  s.p[16][0] = 0.1; s.p[17][0] = 0.5;  /* left knee 0.4 ahead of the left hip */
  s.p[18][0] = 0.05;                   /* left ankle behind the hip: the OCR's
                                          max(px18 - px16, 0) would be 0 */
  /* feed_23 = -44 thx3 gr - 45 dthx3 gr + 46 (gr - gl)
   *           + {-47 (cogy - py13 - 0.1) + 49 py12 - 50 dcogy} (1 - gr) max(px12 - px10, 0)
   *   {.} = -47 (0.05 + 0.1 - 0.1) + 49 (-0.08) - 50 (0.1) = -2.35 - 3.92 - 5 = -11.27
   *   {.} max(.) = -11.27 (0.2) = -2.254
   *         = -4.4 gr - 9 gr + 46 (gr - gl) - 2.254 (1 - gr)
   *   R on L off: -13.4 + 46 = 32.6;  R off L on: -46 - 2.254 = -48.254;
   *   both on: -13.4;  both off: -2.254
   * feed_25 (our reading, the mirror of feed_23) = 44 thx3 gl + 45 dthx3 gl + 46 (gl - gr)
   *           + {-47 (py18 - cogy - 0.1) - 49 py17 + 50 dcogy} (1 - gl) max(px17 - px16, 0)
   *   {.} = -47 (0.2 - 0.05 - 0.1) - 49 (0.1) + 50 (0.1) = -2.35 - 4.9 + 5 = -2.25
   *   {.} max(.) = -2.25 (0.4) = -0.9
   *         = 13.4 gl + 46 (gl - gr) - 0.9 (1 - gl)
   *   R on L off: -46 - 0.9 = -46.9;  R off L on: 13.4 + 46 = 59.4;
   *   both on: 13.4;  both off: -0.9
   * (The literal OCR line would give, R on L off: 0 + 0 = 0; both off: 0.) */
  static const double f23[4] = {32.6, -48.254, -13.4, -2.254};
  static const double f25[4] = {-46.9, 59.4, 13.4, -0.9};
  for (int c = 0; c < 4; c++) {
    s.gr = GR[c];
    s.gl = GL[c];
    double feed[33], er, el;
    feed_all(alpha, &s, feed, &er, &el);
    check("feed_23", c, feed[23], f23[c]);
    check("feed_25", c, feed[25], f25[c]);
  }
  /* max(., 0) off: knees behind the hips, the swing bracket drops out */
  s.p[12][0] = 0.0; s.p[17][0] = 0.0;
  static const double f23_off[4] = {32.6, -46, -13.4, 0};
  static const double f25_off[4] = {-46, 59.4, 13.4, 0};
  for (int c = 0; c < 4; c++) {
    s.gr = GR[c];
    s.gl = GL[c];
    double feed[33], er, el;
    feed_all(alpha, &s, feed, &er, &el);
    check("feed_23, knee behind", c, feed[23], f23_off[c]);
    check("feed_25, knee behind", c, feed[25], f25_off[c]);
  }
}

static void test_hip_rotation(void **state) {
  (void)state;
  double alpha[NMS_NALPHA + 1];
  base_alpha(alpha);
  static nms_senses s;
  memset(&s, 0, sizeof s);
  s.theta[13][2] = 0.1; s.thetad[13][2] = 1;     /* thz13 + 0.1 dthz13 = 0.2 */
  s.theta[18][2] = -0.2; s.thetad[18][2] = 0;    /* thz18 + 0.1 dthz18 = -0.2 */
  s.theta[3][2] = 0.05; s.thetad[3][2] = 0.5;    /* thz3 + 0.1 dthz3 = 0.1 */
  s.p[11][0] = 0.1; s.p[13][0] = 0.4;            /* right ankle 0.3 ahead of the hip */
  s.p[16][0] = 0.1; s.p[18][0] = 0.6;            /* left ankle 0.5 ahead of the hip */
  /* feed_27 = -51 (0.2)(1 - gr)(0.3) - 52 (0.1) gr = -3.06 (1 - gr) - 5.2 gr
   * feed_29 = +51 (-0.2)(1 - gl)(0.5) + 52 (0.1) gl = -5.1 (1 - gl) + 5.2 gl (mirror reading) */
  static const double f27[4] = {-5.2, -3.06, -5.2, -3.06};
  static const double f29[4] = {-5.1, 5.2, 5.2, -5.1};
  for (int c = 0; c < 4; c++) {
    s.gr = GR[c];
    s.gl = GL[c];
    double feed[33], er, el;
    feed_all(alpha, &s, feed, &er, &el);
    check("feed_27", c, feed[27], f27[c]);
    check("feed_29", c, feed[29], f29[c]);
  }
  /* max(., 0) off: ankles behind the hips */
  s.p[13][0] = 0.0; s.p[18][0] = 0.0;
  static const double f27_off[4] = {-5.2, 0, -5.2, 0};
  static const double f29_off[4] = {0, 5.2, 5.2, 0};
  for (int c = 0; c < 4; c++) {
    s.gr = GR[c];
    s.gl = GL[c];
    double feed[33], er, el;
    feed_all(alpha, &s, feed, &er, &el);
    check("feed_27, ankle behind", c, feed[27], f27_off[c]);
    check("feed_29, ankle behind", c, feed[29], f29_off[c]);
  }
}

/* --- structure: even feeds, mirror ---------------------------------------------------- */

static void random_senses(uint64_t *rng, nms_senses *s) {
  memset(s, 0, sizeof *s);
  for (int i = 1; i <= 22; i++) {
    s->q[i] = test_rand(rng, -0.5, 0.5);
    s->qd[i] = test_rand(rng, -2, 2);
    s->qbar[i] = test_rand(rng, -0.2, 0.2);
    for (int a = 0; a < 3; a++) {
      s->theta[i][a] = test_rand(rng, -0.5, 0.5);
      s->thetad[i][a] = test_rand(rng, -2, 2);
      s->thetabar[i][a] = test_rand(rng, -0.2, 0.2);
      s->p[i][a] = test_rand(rng, -0.5, 0.5); /* the x's decide the u_nit and max gates */
    }
  }
  /* the hip's three DOF are chained through zero-length imaginary segments (A.1), so the
   * origins of segments 9, 10, 11 (and 14, 15, 16) are one point, the hip centre */
  for (int a = 0; a < 3; a++) {
    s->p[9][a] = s->p[10][a] = s->p[11][a];
    s->p[14][a] = s->p[15][a] = s->p[16][a];
  }
  s->qy = test_rand(rng, -0.2, 0.2);
  for (int a = 0; a < 3; a++) {
    s->cog[a] = test_rand(rng, -0.2, 0.2);
    s->cogd[a] = test_rand(rng, -1, 1);
  }
}

static void random_alpha(uint64_t *rng, double alpha[NMS_NALPHA + 1]) {
  alpha[0] = 0;
  for (int j = 1; j <= NMS_NALPHA; j++) alpha[j] = test_rand(rng, -2, 2);
}

static void test_even_is_minus_odd(void **state) {
  (void)state;
  uint64_t rng = 12345;
  double alpha[NMS_NALPHA + 1];
  static nms_senses s;
  for (int trial = 0; trial < 200; trial++) {
    random_alpha(&rng, alpha);
    random_senses(&rng, &s);
    s.gr = GR[trial % 4];
    s.gl = GL[trial % 4];
    double feed[33], er, el;
    feed_all(alpha, &s, feed, &er, &el);
    assert_true(feed[0] == 0.0);
    for (int n = 2; n <= 32; n += 2) {
      assert_true(isfinite(feed[n - 1]));
      assert_true(feed[n] == -feed[n - 1]);
    }
  }
}

/* The mirror M through the sagittal plane (Y -> -Y), as tested:
 *  - segments and joints swap right <-> left: 9-13 <-> 14-18, 19 <-> 21, 20 <-> 22;
 *    the trunk 1-8 stays;
 *  - limb joint angles keep their sign when they swap (the model defines the left hip
 *    rotation and ab/adduction axes mirrored, hase2002.xml q14 = -Z, q15 = -X); the
 *    pelvis and trunk DOF about X and Z (q1, q2, q4, q5) change sign, those about Y
 *    (q3, q6, q7, q8) do not; the same for the rates and qbar;
 *  - absolute angles about X and Z change sign, about Y not (rates, thetabar alike);
 *  - lateral positions change sign: p_y, C_ogy and its rate, q_y;
 *  - g_r <-> g_l.
 * Expected: a pair whose DOF mirrors into itself with the sign of its motion flipped
 * (1/2 lateral bending, 3/4 axial rotation, 31/32 the shoulders, which swap) gets
 * feed'(1, 3, 31) = -feed(1, 3, 31); the sagittal trunk pairs keep theirs; each leg pair
 * takes the other leg's value; the elbows swap.  feed_21 and feed_29 hold this only with the
 * mirror readings of their alpha_41 and alpha_51/52 signs (docs/neural.md). */
static int mirror_index(int i) {
  if (i >= 9 && i <= 13) return i + 5;
  if (i >= 14 && i <= 18) return i - 5;
  if (i == 19 || i == 21) return 40 - i;
  if (i == 20 || i == 22) return 42 - i;
  return i;
}

static void mirror_senses(const nms_senses *s, nms_senses *m) {
  memset(m, 0, sizeof *m);
  for (int i = 1; i <= 22; i++) {
    int j = mirror_index(i);
    double qsign = (i == 1 || i == 2 || i == 4 || i == 5) ? -1.0 : 1.0;
    m->q[j] = qsign * s->q[i];
    m->qd[j] = qsign * s->qd[i];
    m->qbar[j] = qsign * s->qbar[i];
    const double asign[3] = {-1.0, 1.0, -1.0}, psign[3] = {1.0, -1.0, 1.0};
    for (int a = 0; a < 3; a++) {
      m->theta[j][a] = asign[a] * s->theta[i][a];
      m->thetad[j][a] = asign[a] * s->thetad[i][a];
      m->thetabar[j][a] = asign[a] * s->thetabar[i][a];
      m->p[j][a] = psign[a] * s->p[i][a];
    }
  }
  m->qy = -s->qy;
  for (int a = 0; a < 3; a++) {
    double sg = a == 1 ? -1.0 : 1.0;
    m->cog[a] = sg * s->cog[a];
    m->cogd[a] = sg * s->cogd[a];
  }
  m->gr = s->gl;
  m->gl = s->gr;
}

static void test_mirror(void **state) {
  (void)state;
  uint64_t rng = 987654321;
  double alpha[NMS_NALPHA + 1];
  static nms_senses s, m;
  for (int trial = 0; trial < 400; trial++) {
    random_alpha(&rng, alpha);
    random_senses(&rng, &s);
    s.gr = GR[trial % 4];
    s.gl = GL[trial % 4];
    mirror_senses(&s, &m);
    double f[33], g[33], er, el, mer, mel;
    feed_all(alpha, &s, f, &er, &el);
    feed_all(alpha, &m, g, &mer, &mel);
    int c = trial % 4;
    /* trunk */
    check("mirror feed_1", c, g[1], -f[1]);
    check("mirror feed_3", c, g[3], -f[3]);
    check("mirror feed_5", c, g[5], f[5]);
    check("mirror feed_7", c, g[7], f[7]);
    check("mirror feed_9", c, g[9], f[9]);
    check("mirror feed_31", c, g[31], -f[31]);
    /* legs: each leg's pair takes the other's value */
    check("mirror feed_11 -> 17", c, g[17], f[11]);
    check("mirror feed_17 -> 11", c, g[11], f[17]);
    check("mirror feed_13 -> 19", c, g[19], f[13]);
    check("mirror feed_19 -> 13", c, g[13], f[19]);
    check("mirror feed_23 -> 25", c, g[25], f[23]);
    check("mirror feed_25 -> 23", c, g[23], f[25]);
    /* the ankle and hip-rotation pairs, read as mirrors (docs/neural.md) */
    check("mirror feed_15 -> 21", c, g[21], f[15]);
    check("mirror feed_21 -> 15", c, g[15], f[21]);
    check("mirror feed_27 -> 29", c, g[29], f[27]);
    check("mirror feed_29 -> 27", c, g[27], f[29]);
    /* arms */
    check("mirror elbow R -> L", c, mel, er);
    check("mirror elbow L -> R", c, mer, el);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_trunk_and_arms),
      cmocka_unit_test(test_hip_flexion),
      cmocka_unit_test(test_knee),
      cmocka_unit_test(test_ankle),
      cmocka_unit_test(test_hip_abduction),
      cmocka_unit_test(test_hip_rotation),
      cmocka_unit_test(test_even_is_minus_odd),
      cmocka_unit_test(test_mirror),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
