/* passive: visco-elastic joint moments of soft tissue (A2, A3). */
#ifndef NMS_PASSIVE_H
#define NMS_PASSIVE_H

#include "model.h"

/* A2 in the canonical form of passive_joints.csv:
 * n = A1 exp(-B1 (q - C1)) - A2 exp(-B2 (C2 - q)) - D qd,  k = {A1 B1 C1 A2 B2 C2 D}.
 * The paper's kappa_1..7 are (-A1, B1, C1, -A2, B2, C2, -D). */
double passive_moment(const double k[7], double q, double qd);

/* Each exponential term is continued linearly (same value and slope) beyond the point where
 * it reaches this moment.  Below it, A2 holds as written.  Beyond it the exponential would
 * be no human tissue's (the per-joint spine curves, B up to 92 per rad, reach 19 kN m at
 * 10 deg past their limit, with a stiffness of 1.7e6 N m/rad), and an explicit step of 0.4 ms
 * cannot follow it: the search's falling candidates ended as numerical divergences there
 * (docs/model.md, "Passive moments"). */
#define NMS_PASSIVE_CAP_NM 300.0

/* The exponents x = -B (q - C) at which the two terms reach the cap (model load caches them
 * in nms_coord.passive_xcap), and A2 with them. */
void passive_cap_points(const double k[7], double xc[2]);

/* A2 (capped) with the limits' tissue damping, a Kelvin-Voigt element in each limit:
 *   n = A2(q, qd) - tau k_el(q) qd,   k_el = -d(n at qd = 0)/dq = B1 (term 1) + B2 (term 2),
 * the local stiffness of the two exponential terms (beyond the cap, that of the tangent).  With
 * tau = 0 it is A2 as the paper writes it.  Why (docs/model.md, "Limit damping"): A2's damping is
 * one constant, 0.1 N m s/rad, so a limit's stiffness, which grows with its moment (the ankle's
 * plantarflexion limit: 360 N m/rad at 30 N m), rings on a light segment at 30-95 Hz with a
 * damping ratio near 0.03; a damping proportional to that stiffness keeps the ratio where a
 * joint's measured impedance has it (b/k of 2-20 ms in stance) and leaves the free range as A2
 * has it. */
double passive_moment_capped(const double k[7], const double xc[2], double tau_s, double q,
                             double qd);

/* The largest relaxation time a model may give (s): the top of the stance b/k measured (20 ms,
 * docs/model.md), and where the explicit integrators stay stable on the damper:
 * Heun's bound tau k h / I < 2 holds at the default step (0.4 ms) for a free foot (about
 * 0.01 kg m^2) up to a limit stiffness of 2500 N m/rad at 20 ms (10 000 at 5 ms). */
#define NMS_LIMIT_TAU_MAX_S 0.02

/* Passive moments on every DOF (qpos order); zero on the six pelvis DOFs. */
void passive_moments(const nms_model *m, const double *q, const double *qd, double *n);

/* How hard a posture leans on the joint limits: the sum over the anatomical DOF of the
 * elastic part of A2 (|n| at qd = 0), in body weights times a metre (N m / (M g 1 m)), like
 * the aid's load.  The search's shaping uses it (objective.h, limit_ref_bw_m): walkers that
 * held the ankle 30 deg past its plantarflexion limit and the knee 20 deg hyperextended
 * (0.34-0.42 on this scale; a human heel-strike posture: 0.013) bounced on those stiff, nearly
 * undamped limits at 40 Hz, and their walks were chaotic: a change of 1e-5 of a parameter's
 * range made them fall. */
double passive_limit_load(const nms_model *m, const double *q);

#endif
