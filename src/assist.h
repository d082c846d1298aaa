/* assist: a search aid outside the paper's model (docs/acquisition.md, "Assisted stages").
 *
 * A world-frame rotational spring-damper on the pelvis and on the thorax pulls each segment's
 * long axis toward the vertical, as a therapist's hands hold a patient's pelvis and trunk in
 * gait training.  For a segment whose long axis (body z, vertical at the standing posture) is
 * b_z in the world and whose angular velocity is w:
 *   tau = level (K (b_z x e_z) - C (w_x, w_y, 0))      (N m, world frame)
 * |b_z x e_z| is the sine of the tilt.  The pelvis also gets a heading spring about the
 * vertical, tau_z = -level (K_yaw psi + C_yaw w_z), psi = atan2(b_x,y, b_x,x) its heading,
 * so that the search does not find walks in circles.  The torque acts on the segment with
 * no reaction on the body (the "hands" are fixed to the world).  With level 1 the pelvis
 * spring (K 1000 N m/rad) exceeds the toppling stiffness of the whole body on stiff legs,
 * m g h = 68 kg x 9.81 x 0.96 m = 640 N m/rad, so a body cannot topple; level 0 is the
 * paper's model.  The acquisition lowers the level stage by stage to 0, and only an
 * unassisted walk counts.
 *
 * With it, a harness catches the pelvis once it sinks below 0.85 of its standing height h_s:
 *   F_z = level max(0, K_h (0.85 h_s - z) - C_h dz/dt)   (N, up; only below that height)
 * K_h = 6670 N/m: at the search's fall line (0.8 h_s) it gives 320 N, half the body's
 * weight, so that the legs must carry the other half to walk at all.  (At 0.95 h_s the first
 * harness walks hung in it: a mean load of 0.9 body weights.)
 *
 * And a pull along the walking direction, as a treadmill belt and a therapist's hands move
 * the patient on: the pelvis is drawn toward a forward speed v_a = 1.3 m/s,
 *   F_x = level C_x (v_a - v_x), clipped to +-F_max (C_x 150 N s/m, F_max 300 N at level 1),
 * so that at a high level standing still is not the easy way to stay up (at 100 N the
 * search's best stood with locked knees in a split stance for 6 s).
 *
 * And hands on the thighs: joint springs on the hip ab/adduction and rotation DOF (q9, q10,
 * q14, q15) toward 0, n_i = -level (K_j q_i + C_j dq_i/dt) (K_j 100 N m/rad, C_j 10 N m s/rad):
 * freed in the frontal stage, a sagittal walker's legs splayed (one hip adducted to 46 deg,
 * the other abducted to 43) and in 3-D its hips rotated to 79 deg, within a second.
 *
 * Its load, a measure of how much the walk leans on the aid, in body weights:
 *   load = (|tau_pelvis| + |tau_thorax| + sum |n_hip|) / (M g 1 m) + (F_z + |F_x|) / (M g)
 * is kept in nms_data.assist_load at every evaluation, and by part in assist_part_load (the
 * pelvis moment's term shared between the tilt and heading parts in proportion to the
 * magnitudes of its tilt and heading components, and the tilt part's share between its roll
 * (part pelvis) and pitch (part pelvis_pitch) components in proportion to their magnitudes);
 * a run reports their time averages, and the assisted stages of the search rank walks by
 * the total (the less help, the better).
 *
 * The tilt spring's pitch part can go on its own (part pelvis_pitch): the tilt moment's
 * component about the pelvis heading's lateral axis, e_lat = (-sin psi, cos psi, 0), is
 * scaled by (1 - cut[pelvis_pitch]) on top of the part pelvis's level; its roll component,
 * about e_fwd = (cos psi, sin psi, 0), is not.  Session 7 measured that acq53's sagittal
 * walker walks 12 s in the sagittal plane with no pelvis spring at all, while its frontal
 * walker, searched with the whole tilt spring on, falls in 1.9 s once the pitch part goes: the
 * 3-D stages learnt to lean on the pitch part.
 *
 * The pitch hold (nms_options.assist_pitch_moment_Nm, assist_pitch_damping) adds to that
 * pitch component a constant moment M_0 and a damper on the pelvis's pitch rate,
 *   tau_lat += M_0 - C_p (w . e_lat)                  (N m, not scaled by the level)
 * so that the acquisition can give a walker the static support it draws from the pitch part
 * as a moment that leaning further back does not increase: the sagittal walkers of the pitch
 * steps leaned back from 3 to 14 deg as the spring went from 1 to a quarter, and drew 57-85
 * N m from it at every step; acq67's with a quarter left walks 12 s from its three starts on
 * M_0 = 59 N m and C_p = 50 N m s/rad with no spring, and its time to fall grows with M_0
 * (docs/acquisition.md, "Session 12").  It counts in the pitch part's load, and the moment
 * about e_lat, spring and hold together, is kept signed in nms_data.assist_pitch_moment. */
#ifndef NMS_ASSIST_H
#define NMS_ASSIST_H

#include "model.h"

#define NMS_ASSIST_PELVIS_K 1000.0 /* N m/rad at level 1 */
#define NMS_ASSIST_PELVIS_C 100.0  /* N m s/rad */
#define NMS_ASSIST_YAW_K 200.0    /* N m/rad, pelvis heading */
#define NMS_ASSIST_YAW_C 20.0
#define NMS_ASSIST_THORAX_K 300.0
#define NMS_ASSIST_THORAX_C 30.0
#define NMS_ASSIST_HEIGHT_K 6670.0 /* N/m */
#define NMS_ASSIST_HEIGHT_C 300.0  /* N s/m */
#define NMS_ASSIST_HEIGHT_FRAC 0.85
#define NMS_ASSIST_SPEED_MPS 1.3
#define NMS_ASSIST_SPEED_C 150.0   /* N s/m */
#define NMS_ASSIST_SPEED_FMAX 300.0 /* N at level 1 */
#define NMS_ASSIST_HIP_K 100.0     /* N m/rad */
#define NMS_ASSIST_HIP_C 10.0      /* N m s/rad */

/* The aid's parts, which can be taken away one by one, wholly or in part
 * (nms_options.assist_cut, option --assist-off): X(name, index, what) */
#define NMS_ASSIST_PARTS(X)                                          \
  X(thorax, 0, "the thorax spring")                                  \
  X(pelvis, 1, "the pelvis tilt spring")                             \
  X(heading, 2, "the pelvis heading spring")                         \
  X(harness, 3, "the harness")                                       \
  X(pull, 4, "the forward pull")                                     \
  X(hips, 5, "the hip ab/adduction and rotation springs")                 \
  X(pelvis_pitch, 6, "the pelvis tilt spring's pitch part")
enum {
#define X(name, index, what) NMS_ASSIST_##name = index,
  NMS_ASSIST_PARTS(X)
#undef X
};

/* Parses a comma-separated list of parts to take away, each "name" (wholly) or "name=F"
 * (the share F in [0, 1]), e.g. "thorax,hips=0.5"; "none" or "" for none.  Fills
 * cut[NMS_ASSIST_NPART] (parts not named: 0); on an unknown name, a bad share, an empty item
 * or a part named twice, returns -1 with a message that names it, leaving cut unchanged. */
int assist_parse_off(const char *list, double cut[NMS_ASSIST_NPART], nms_error *err);
/* The list form of cut ("none" when nothing is cut; each share in the shortest form that
 * reads back exactly; "..." ends a list that did not fit), into buf. */
void assist_format_off(const double cut[NMS_ASSIST_NPART], char *buf, size_t cap);

/* The assist torque (world) on 'body' with spring K and damper C at level 1. */
void assist_torque(const nms_model *m, nms_data *d, int body, double K, double C, double tau[3]);

/* qfrc += the generalized forces of the assist at 'level' (the pelvis and thorax springs, the
 * harness, the pull and the hip springs; part k at level (1 - cut[k]); cut may be NULL, none
 * cut), and of the pitch hold (pitch_moment_Nm, pitch_damping; 0, 0: off; above), at the
 * kinematics of the last body_set_state; q, qd are the state (qpos, qvel order).  Sets
 * d->assist_load, d->assist_part_load and d->assist_pitch_moment. */
void assist_forces(const nms_model *m, nms_data *d, double level, const double *cut,
                   double pitch_moment_Nm, double pitch_damping, const double *q,
                   const double *qd, double *qfrc);

#endif
