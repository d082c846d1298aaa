/* feedback: the sensory feedback system of Hase & Yamazaki (2002), Appendix A.7,
 * equation A8: algebraic functions of the body's senses that feed the oscillators of A6
 * (cpg.h) and, for the elbows, give the combined stimulus directly.
 *
 * Numbers are the paper's: joints and segments i = 1..22 (READING-NOTES.md), oscillators
 * n = 1..32, coefficients alpha_1..alpha_57; index 0 of every array is unused.  Where the
 * OCR text of A8 is ambiguous, the reading taken is stated next to the line in feedback.c
 * and in docs/neural.md.
 */
#ifndef NMS_FEEDBACK_H
#define NMS_FEEDBACK_H

#define NMS_NALPHA 57 /* alpha_1..alpha_57 (A.9) */

/* The somatic senses that A8 reads.  Frames: global X forward, Y to the left, Z up
 * (READING-NOTES.md); angles in rad, positive by the right-hand rule about the global
 * axis; lengths in m. */
typedef struct {
  double q[23], qd[23];        /* joint angles q_i (rad) and rates, paper joint number 1..22 */
  double qy;                   /* pelvis origin, lateral (m): the generalized coordinate q_y */
  double theta[23][3], thetad[23][3]; /* absolute angles of segment i about global X, Y, Z
                                         and their rates: [i][0] = theta_xi, [i][1] =
                                         theta_yi, [i][2] = theta_zi */
  double p[23][3];             /* origin of segment i (m), [i][0..2] = p_xi, p_yi, p_zi:
                                  p_10 (= p_11) right hip centre, p_12 right knee, p_13
                                  right ankle, p_16 left hip centre, p_17 left knee, p_18
                                  left ankle */
  double cog[3], cogd[3];      /* centre of gravity C_og (m) and its velocity */
  double gr, gl;               /* 1 while the right / left foot touches the ground, else 0 */
  double qbar[23], thetabar[23][3]; /* neutral angles at the static standing posture */
} nms_senses;

/* A8: feed[n] for n = 1..32 (feed[0] = 0) and the elbow signals feed_elbow,R/L, from the
 * coefficients alpha[1..57] (alpha[0] unused) and the senses.  Even n: feed_n = -feed_(n-1).
 * No allocation, no state: safe to call from the derivative at every stage. */
void feedback_compute(const double alpha[NMS_NALPHA + 1], const nms_senses *s,
                      double feed[33], double *feed_elbow_r, double *feed_elbow_l);

/* u_nit(x) of A8: 1 if x > 0, else 0. */
static inline double nms_unit(double x) { return x > 0.0 ? 1.0 : 0.0; }

#endif
