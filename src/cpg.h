/* cpg: the rhythm generation system of Hase & Yamazaki (2002), Appendix A.6:
 * 32 Matsuoka oscillators in 16 flexor/extensor pairs (equation A6) and the combined
 * stimuli c_i for each degree of freedom (equation A7).
 *
 * Index conventions (paper numbers everywhere, so the code reads like the appendix):
 *   oscillators n = 1..32, arrays of NMS_NOSC + 1 doubles, index 0 unused;
 *   joints (DOF) i = 1..22, arrays of NMS_NJOINT + 1 doubles, index 0 unused;
 *   distinct oscillators k = 1..22 (left/right symmetry, A.9), arrays of 22 doubles,
 *   0-based: value of k at [k - 1] (they are search parameters, packed by the caller).
 * The hot functions (cpg_derivative, cpg_output) allocate nothing and touch no globals.
 */
#ifndef NMS_CPG_H
#define NMS_CPG_H

#define NMS_NOSC 32          /* oscillators, 16 pairs (A.6) */
#define NMS_NOSC_DISTINCT 22 /* distinct by left/right symmetry (A.9) */
#define NMS_NJOINT 22        /* paper joint numbers 1..22 (A.1) */
/* Capacity of the compact connection list: every ordered pair may be connected. */
#define NMS_CPG_MAX_CONN (NMS_NOSC * NMS_NOSC)

/* The oscillator map: the single documented place.
 *
 *  pair   DOF driven (paper joint)            distinct k (odd, even)
 *  1/2    q4  lumbar lateral bending          1, 2
 *  3/4    q5  lumbar axial rotation           3, 4
 *  5/6    q6  lower lumbar flexion            5, 6
 *  7/8    q7  upper lumbar flexion            7, 8
 *  9/10   q8  thorax flexion                  9, 10
 *  11/12  q11 right hip flexion               11, 12
 *  13/14  q12 right knee                      13, 14
 *  15/16  q13 right ankle                     15, 16
 *  17/18  q16 left hip flexion                11, 12   (mirror of 11/12)
 *  19/20  q17 left knee                       13, 14   (mirror of 13/14)
 *  21/22  q18 left ankle                      15, 16   (mirror of 15/16)
 *  23/24  q10 right hip ab/adduction          17, 18
 *  25/26  q15 left hip ab/adduction           17, 18   (mirror of 23/24)
 *  27/28  q9  right hip rotation              19, 20
 *  29/30  q14 left hip rotation               19, 20   (mirror of 27/28)
 *  31/32  q19 right shoulder, q21 left        21, 22   (one pair, antiphase: c21 = -c19)
 *
 * 10 trunk + 10 per leg (shared by both legs) + 2 shoulder = 22 distinct oscillators; each
 * distinct k carries tau_k, tau'_k and lambda_k (3 x 22 = 66 of the 125 search parameters).
 * The elbows q20, q22 have no oscillator: their c_i is the elbow feedback itself (A8).
 * The pelvis q1..q3 is not actuated: c_1 = c_2 = c_3 = 0.
 */

/* Distinct oscillator k (1..22) of oscillator n (1..32); 0 for n out of range. */
static inline int nms_osc_distinct(int n) {
  static const int k_of_n[NMS_NOSC + 1] = {
      0,                              /* unused */
      1,  2,  3,  4,  5,  6,  7,  8,  /* 1-8   trunk */
      9,  10,                         /* 9-10  thorax */
      11, 12, 13, 14, 15, 16,         /* 11-16 right hip, knee, ankle */
      11, 12, 13, 14, 15, 16,         /* 17-22 left hip, knee, ankle (same k) */
      17, 18, 17, 18,                 /* 23-26 hip ab/adduction R, L */
      19, 20, 19, 20,                 /* 27-30 hip rotation R, L */
      21, 22};                        /* 31-32 shoulders */
  return (n >= 1 && n <= NMS_NOSC) ? k_of_n[n] : 0;
}

/* Paper joint number (DOF) that oscillator n drives; the pair 31/32 reports 19 (it drives
 * q21 too, with the opposite sign).  0 for n out of range. */
static inline int nms_osc_joint(int n) {
  static const int joint_of_pair[NMS_NOSC / 2 + 1] = {
      0, 4, 5, 6, 7, 8, 11, 12, 13, 16, 17, 18, 10, 15, 9, 14, 19};
  return (n >= 1 && n <= NMS_NOSC) ? joint_of_pair[(n + 1) / 2] : 0;
}

/* Parameters per oscillator, 1-based, expanded from the 22 distinct values. */
typedef struct {
  double tau[NMS_NOSC + 1];   /* tau_n (s), rise time constant of u_n */
  double tau2[NMS_NOSC + 1];  /* tau'_n (s), time constant of the fatigue z_n */
  double lambda[NMS_NOSC + 1];/* lambda_in of A7 for the one DOF that n drives (signed) */
  double beta;                /* fatigue constant */
  double u0;                  /* nonspecific stimulus from the higher centre (MLR) */
  double delta[NMS_NOSC + 1][NMS_NOSC + 1]; /* delta_nm, weight from m to n, as given */
  /* delta as a compact list (rows n = 1..32): the connections into n are
   * conn_from[conn_start[n] .. conn_start[n + 1] - 1] with weights conn_w[...].
   * A6 sums over all m, but delta has a few nonzeros per row: the list makes the sum
   * cost the number of connections instead of 32. */
  int conn_start[NMS_NOSC + 2];
  int conn_from[NMS_CPG_MAX_CONN];
  double conn_w[NMS_CPG_MAX_CONN];
  int nconn;
  /* 1 / tau_n and 1 / tau'_n, so the derivative multiplies instead of dividing. */
  double inv_tau[NMS_NOSC + 1], inv_tau2[NMS_NOSC + 1];
} nms_cpg;

/* Fills c from the 22 distinct values (tau22[k - 1] for k = 1..22, see the map above),
 * beta, u0 and delta[n][m] (1-based, row n receives from column m; row and column 0 are
 * ignored).  Returns 0, or -1 when a time constant is not a positive finite number (c is
 * then filled anyway, with those 1/tau set to 0). */
int cpg_expand(nms_cpg *c, const double tau22[NMS_NOSC_DISTINCT],
               const double tau2_22[NMS_NOSC_DISTINCT],
               const double lambda22[NMS_NOSC_DISTINCT], double beta, double u0,
               const double delta[NMS_NOSC + 1][NMS_NOSC + 1]);

/* Sets delta to the mutual inhibition inside every pair, delta[n][n +- 1] = w (w < 0 for
 * inhibition; Taga 1991 used -2), and every other weight to 0.  A starting point only:
 * the paper does not give its delta (A.9). */
void cpg_delta_pairs(double delta[NMS_NOSC + 1][NMS_NOSC + 1], double w);

/* A6: du[n] = du_n/dt and dz[n] = dz_n/dt for n = 1..32, from u, z and feed (all 1-based,
 * NMS_NOSC + 1 doubles).  feed may be NULL for no sensory feedback.  du[0], dz[0] are set
 * to 0. */
void cpg_derivative(const nms_cpg *c, const double *u, const double *z, const double *feed,
                    double *du, double *dz);

/* A7: combined stimuli c_joint[i], i = 1..22 (c_joint[0] = 0), from the oscillator states
 * u (1-based) and the elbow feedback signals of A8. */
void cpg_output(const nms_cpg *c, const double *u, double feed_elbow_r, double feed_elbow_l,
                double c_joint[NMS_NJOINT + 1]);

#endif
