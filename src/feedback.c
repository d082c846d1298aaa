/* feedback: the sensory feedback of Hase & Yamazaki (2002), equation A8, one function per
 * line of the paper, in the paper's term order, so that each can be read against the
 * appendix.  Readings of the OCR text (READING-NOTES.md and docs/neural.md, "Readings"):
 * each is marked READING next to the term it concerns.
 *
 * Notation: alpha[j] = alpha_j; q[i], qd[i] = q_i, dq_i/dt; thx/thy/thz(i) = theta_xi,
 * theta_yi, theta_zi, and dthx/dthy/dthz their rates; px/py(i) = p_xi, p_yi; cogy, dcogy =
 * C_ogy and its rate; gr, gl the foot contacts.  Offsets (qbar, thetabar) appear only
 * where the paper writes them: elsewhere the angle is used as it comes (the leg segments
 * are close to vertical at the standing posture, and where an offset matters the paper
 * puts a searched coefficient instead, alpha_24, alpha_35, alpha_48, alpha_57).
 */
#include "feedback.h"

static inline double cube(double x) { return x * x * x; }
static inline double pos(double x) { return x > 0.0 ? x : 0.0; } /* max(x, 0) */

/* segment angles and rates about the global X, Y, Z axes, and segment origins */
static inline double thx(const nms_senses *s, int i) { return s->theta[i][0]; }
static inline double thy(const nms_senses *s, int i) { return s->theta[i][1]; }
static inline double thz(const nms_senses *s, int i) { return s->theta[i][2]; }
static inline double dthx(const nms_senses *s, int i) { return s->thetad[i][0]; }
static inline double dthy(const nms_senses *s, int i) { return s->thetad[i][1]; }
static inline double dthz(const nms_senses *s, int i) { return s->thetad[i][2]; }
static inline double thbary(const nms_senses *s, int i) { return s->thetabar[i][1]; }
static inline double px(const nms_senses *s, int i) { return s->p[i][0]; }
static inline double py(const nms_senses *s, int i) { return s->p[i][1]; }

/* --- trunk ---------------------------------------------------------------------------- */

/* feed_1, pair 1/2, q4 lumbar lateral bending: lateral lean of the spine and of the COG
 * over the pelvis. */
static double feed_1(const double *alpha, const nms_senses *s) {
  const double *q = s->q, *qd = s->qd;
  return -alpha[1] * q[4] - alpha[2] * qd[4]
         - alpha[3] * (thx(s, 6) + thx(s, 7) + thx(s, 8))
         - alpha[4] * (dthx(s, 6) + dthx(s, 7) + dthx(s, 8))
         - alpha[5] * (s->cog[1] - s->qy) - alpha[6] * s->cogd[1];
}

/* feed_3, pair 3/4, q5 lumbar axial rotation: counter-rotation of pelvis and thorax. */
static double feed_3(const double *alpha, const nms_senses *s) {
  const double *q = s->q, *qd = s->qd;
  double gr = s->gr, gl = s->gl;
  return -alpha[7] * (q[5] + 0.1 * qd[5]) + alpha[8] * (gr - gl)
         + alpha[9] * (thz(s, 3) + 0.1 * dthz(s, 3))
         - alpha[10] * (thz(s, 8) + 0.1 * dthz(s, 8));
}

/* feed_5, pair 5/6, q6 lower lumbar flexion.
 * READING: the OCR prints "feed_6"; it is feed_5 (feed_6 = -feed_5 by the last line of A8,
 * and the terms are those of segment/joint 6).  "theta-dot_6" is theta-dot_y6 and
 * "q_y6 - qbar_6" is q_6 - qbar_6, as in feed_7 and feed_9. */
static double feed_5(const double *alpha, const nms_senses *s) {
  const double *q = s->q, *qd = s->qd;
  return alpha[11] * (thy(s, 6) - thbary(s, 6)) + alpha[12] * dthy(s, 6)
         + alpha[13] * (q[6] - s->qbar[6]) + alpha[14] * qd[6];
}

/* feed_7, pair 7/8, q7 upper lumbar flexion. */
static double feed_7(const double *alpha, const nms_senses *s) {
  const double *q = s->q, *qd = s->qd;
  return alpha[15] * (thy(s, 7) - thbary(s, 7)) + alpha[16] * dthy(s, 7)
         + alpha[17] * (q[7] - s->qbar[7]) + alpha[18] * qd[7];
}

/* feed_9, pair 9/10, q8 thorax flexion.
 * READING: the OCR prints "feed_8"; it is feed_9 (terms of segment/joint 8, pair 9/10). */
static double feed_9(const double *alpha, const nms_senses *s) {
  const double *q = s->q, *qd = s->qd;
  return alpha[19] * (thy(s, 8) - thbary(s, 8)) + alpha[20] * dthy(s, 8)
         + alpha[21] * (q[8] - s->qbar[8]) + alpha[22] * qd[8];
}

/* --- right leg, sagittal -------------------------------------------------------------- */

/* feed_11, pair 11/12, q11 right hip flexion: thigh angles of both legs (cubic gain), the
 * shank in stance, and the pelvis pitch with separate stance/swing gains. */
static double feed_11(const double *alpha, const nms_senses *s) {
  double gr = s->gr;
  return alpha[23] * cube(thy(s, 11) + alpha[24]) - alpha[25] * cube(thy(s, 16) + alpha[24])
         + alpha[26] * thy(s, 12) * gr
         - alpha[27] * gr - alpha[28] * (thy(s, 3) - thbary(s, 3)) * gr
         - alpha[29] * (thy(s, 3) - thbary(s, 3)) * (1 - gr)
         - alpha[30] * dthy(s, 3) * gr - alpha[31] * dthy(s, 3) * (1 - gr);
}

/* feed_13, pair 13/14, q12 right knee.
 * READING (u_nit gates): the argument is taken literally, u_nit((1 - g_r) + g_l).  It is
 * 0 only in right single support (g_r = 1, g_l = 0) and 1 otherwise, i.e. "right foot off
 * or left foot on": a gate(g_r, g_l) in the sense of A9.
 * READING (alpha_37): literally alpha_37 (g_r - g_l) u_nit(p_x18 - p_x13): a signed
 * single-support gate times "left ankle ahead of the right ankle". */
static double feed_13(const double *alpha, const nms_senses *s) {
  const double *q = s->q;
  double gr = s->gr, gl = s->gl;
  return -alpha[32] * thy(s, 11) * nms_unit((1 - gr) + gl)
         + alpha[33] * thy(s, 17) * nms_unit((1 - gr) + gl)
         - alpha[34] * cube(thy(s, 11) + alpha[35]) * (1 - gr)
         + alpha[36] * q[12] * gr + alpha[37] * (gr - gl) * nms_unit(px(s, 18) - px(s, 13));
}

/* feed_15, pair 15/16, q13 right ankle: stance-phase thigh and shank angles and the
 * foot-to-shank roll rate; a constant push in stance and another in swing. */
static double feed_15(const double *alpha, const nms_senses *s) {
  double gr = s->gr;
  return -alpha[38] * thy(s, 11) * gr - alpha[39] * thy(s, 12) * gr
         - alpha[40] * cube(thy(s, 12)) * gr
         + alpha[41] * (dthx(s, 13) - dthx(s, 12)) * gr - alpha[42] * gr
         + alpha[43] * (1 - gr);
}

/* --- left leg, sagittal: the mirror images of feed_11, feed_13, feed_15 --------------- */

/* feed_17, pair 17/18, q16 left hip flexion (mirror of feed_11). */
static double feed_17(const double *alpha, const nms_senses *s) {
  double gl = s->gl;
  return alpha[23] * cube(thy(s, 16) + alpha[24]) - alpha[25] * cube(thy(s, 11) + alpha[24])
         + alpha[26] * thy(s, 17) * gl
         - alpha[27] * gl - alpha[28] * (thy(s, 3) - thbary(s, 3)) * gl
         - alpha[29] * (thy(s, 3) - thbary(s, 3)) * (1 - gl)
         - alpha[30] * dthy(s, 3) * gl - alpha[31] * dthy(s, 3) * (1 - gl);
}

/* feed_19, pair 19/20, q17 left knee (mirror of feed_13; same READINGs:
 * u_nit((1 - g_l) + g_r) and alpha_37 (g_l - g_r) u_nit(p_x13 - p_x18), literally). */
static double feed_19(const double *alpha, const nms_senses *s) {
  const double *q = s->q;
  double gr = s->gr, gl = s->gl;
  return -alpha[32] * thy(s, 16) * nms_unit((1 - gl) + gr)
         + alpha[33] * thy(s, 12) * nms_unit((1 - gl) + gr)
         - alpha[34] * cube(thy(s, 16) + alpha[35]) * (1 - gl)
         + alpha[36] * q[17] * gl + alpha[37] * (gl - gr) * nms_unit(px(s, 13) - px(s, 18));
}

/* feed_21, pair 21/22, q18 left ankle (mirror of feed_15).
 * READING: the OCR prints +alpha_41 (theta-dot_x18 - theta-dot_x17), the same sign as
 * feed_15.  theta_x changes sign under the left/right mirror, so read literally the left
 * ankle would respond to foot roll the other way from the right.  The paper shares alpha_41
 * between the legs on the assumption of symmetry (A.9), and its other frontal-plane left
 * equations (feed_25) flip their signs; we take it as the mirror: -alpha_41 (...). */
static double feed_21(const double *alpha, const nms_senses *s) {
  double gl = s->gl;
  return -alpha[38] * thy(s, 16) * gl - alpha[39] * thy(s, 17) * gl
         - alpha[40] * cube(thy(s, 17)) * gl
         - alpha[41] * (dthx(s, 18) - dthx(s, 17)) * gl - alpha[42] * gl
         + alpha[43] * (1 - gl);
}

/* --- hip ab/adduction ----------------------------------------------------------------- */

/* feed_23, pair 23/24, q10 right hip ab/adduction: pelvis roll in stance, a stance/swing
 * bias, and in swing (while the right knee is ahead of the hip) foot placement from the
 * lateral COG-to-ankle distance, the knee's lateral position and the COG's lateral rate. */
static double feed_23(const double *alpha, const nms_senses *s) {
  double gr = s->gr, gl = s->gl, cogy = s->cog[1], dcogy = s->cogd[1];
  return -alpha[44] * thx(s, 3) * gr - alpha[45] * dthx(s, 3) * gr + alpha[46] * (gr - gl)
         + (-alpha[47] * (cogy - py(s, 13) - alpha[48]) + alpha[49] * py(s, 12)
            - alpha[50] * dcogy)
               * (1 - gr) * pos(px(s, 12) - px(s, 10));
}

/* feed_25, pair 25/26, q15 left hip ab/adduction: the mirror of feed_23 (the lateral
 * quantities change sign, which the paper's signs of alpha_44, 45, 47, 49, 50 already do).
 * READING (three departures from the OCR text, all making it the mirror of feed_23):
 *  - alpha_46 (g_l - g_r), without the OCR's extra factor g_l: feed_23 has none, and the
 *    paper shares every alpha between the legs by assuming symmetry (A.9);
 *  - alpha_49 p_y17 (left knee) for the OCR's p_y18: with p_y18 the alpha_49 term would
 *    multiply the same variable as alpha_47 (p_y18) and the two gains would be redundant;
 *    feed_23 uses the knee, p_y12;
 *  - max(p_x17 - p_x16, 0) (left knee ahead of the hip) for the OCR's p_x18: the same 17/18
 *    slip as in the line above; feed_23 gates on the knee, p_x12 - p_x10.
 * The literal line would read:
 *   alpha44 thx3 gl + alpha45 dthx3 gl + alpha46 (gl - gr) gl
 *   + {-alpha47 (py18 - cogy - alpha48) - alpha49 py18 + alpha50 dcogy}
 *     (1 - gl) max(px18 - px16, 0) */
static double feed_25(const double *alpha, const nms_senses *s) {
  double gr = s->gr, gl = s->gl, cogy = s->cog[1], dcogy = s->cogd[1];
  return alpha[44] * thx(s, 3) * gl + alpha[45] * dthx(s, 3) * gl + alpha[46] * (gl - gr)
         + (-alpha[47] * (py(s, 18) - cogy - alpha[48]) - alpha[49] * py(s, 17)
            + alpha[50] * dcogy)
               * (1 - gl) * pos(px(s, 17) - px(s, 16));
}

/* --- hip rotation --------------------------------------------------------------------- */

/* feed_27, pair 27/28, q9 right hip rotation: foot yaw in swing while the ankle is ahead of
 * the hip, pelvis yaw in stance. */
static double feed_27(const double *alpha, const nms_senses *s) {
  double gr = s->gr;
  return -alpha[51] * (thz(s, 13) + 0.1 * dthz(s, 13)) * (1 - gr) * pos(px(s, 13) - px(s, 11))
         - alpha[52] * (thz(s, 3) + 0.1 * dthz(s, 3)) * gr;
}

/* feed_29, pair 29/30, q14 left hip rotation.
 * READING: the OCR keeps feed_27's signs.  theta_z changes sign under the mirror, so the
 * literal line fits a left hip rotation measured about +Z like the right's.  Our model
 * measures both hips' internal rotation as positive (the left axis is -Z, docs/model.md), so
 * the equation is written with both signs flipped: it is then the mirror of feed_27. */
static double feed_29(const double *alpha, const nms_senses *s) {
  double gl = s->gl;
  return alpha[51] * (thz(s, 18) + 0.1 * dthz(s, 18)) * (1 - gl) * pos(px(s, 18) - px(s, 16))
         + alpha[52] * (thz(s, 3) + 0.1 * dthz(s, 3)) * gl;
}

/* --- arms ----------------------------------------------------------------------------- */

/* feed_31, pair 31/32, both shoulders in antiphase: the difference of the upper-arm angles
 * (cubic gain), the stance side, and thorax plus pelvis yaw. */
static double feed_31(const double *alpha, const nms_senses *s) {
  const double *q = s->q, *qd = s->qd;
  double gr = s->gr, gl = s->gl;
  return alpha[53] * (cube(thy(s, 19)) - cube(thy(s, 21))) + alpha[54] * (gr - gl)
         + alpha[55] * (thz(s, 8) + q[1] + 0.2 * dthz(s, 8) + 0.2 * qd[1]);
}

/* feed_elbow,R and feed_elbow,L: the elbows have no oscillator; these are their c_i. */
static double feed_elbow_right(const double *alpha, const nms_senses *s) {
  return -alpha[56] * (s->q[20] + alpha[57] + 0.1 * s->qd[20]);
}
static double feed_elbow_left(const double *alpha, const nms_senses *s) {
  return -alpha[56] * (s->q[22] + alpha[57] + 0.1 * s->qd[22]);
}

void feedback_compute(const double alpha[NMS_NALPHA + 1], const nms_senses *s,
                      double feed[33], double *feed_elbow_r, double *feed_elbow_l) {
  feed[0] = 0.0;
  feed[1] = feed_1(alpha, s);
  feed[3] = feed_3(alpha, s);
  feed[5] = feed_5(alpha, s);
  feed[7] = feed_7(alpha, s);
  feed[9] = feed_9(alpha, s);
  feed[11] = feed_11(alpha, s);
  feed[13] = feed_13(alpha, s);
  feed[15] = feed_15(alpha, s);
  feed[17] = feed_17(alpha, s);
  feed[19] = feed_19(alpha, s);
  feed[21] = feed_21(alpha, s);
  feed[23] = feed_23(alpha, s);
  feed[25] = feed_25(alpha, s);
  feed[27] = feed_27(alpha, s);
  feed[29] = feed_29(alpha, s);
  feed[31] = feed_31(alpha, s);
  /* A8: feed_n = -feed_(n-1), n = 2, 4, ..., 32: each pair's feedback pushes the flexor
   * and the extensor of the pair in opposite directions. */
  for (int n = 2; n <= 32; n += 2) feed[n] = -feed[n - 1];
  *feed_elbow_r = feed_elbow_right(alpha, s);
  *feed_elbow_l = feed_elbow_left(alpha, s);
}
