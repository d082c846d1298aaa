/* fastdyn: rigid-body dynamics of one fixed kinematic tree, a drop-in for the MuJoCo stages
 * of the simulator's hot loop (mj_kinematics, mj_comPos, mj_comVel, mj_crb, mj_factorM,
 * mj_rne, mj_solveM, mj_applyFT, mj_objectVelocity, mj_subtreeVel).
 *
 * Supported models: trees of hinge and slide joints (any number per body, any axis and
 * anchor, any body and inertial frame), no free or ball joints, no mocap bodies.  Armature
 * is added to the mass matrix as MuJoCo does; joint damping and springs are passive forces,
 * which fastdyn, like the project's body.c, leaves to the caller.  Tendons, geoms and
 * contacts are not computed.  Gravity (and mjDSBL_GRAVITY) is read from the model.
 *
 * All numbers come from the compiled mjModel at setup.  fd_model is immutable after
 * fd_model_make and may be shared by threads; fd_data belongs to one simulation.  Nothing
 * allocates after fd_data_make.  Method and timings: docs/fastdyn.md.
 */
#ifndef NMS_FASTDYN_H
#define NMS_FASTDYN_H

#include <stdint.h>

#include <mujoco/mujoco.h>

typedef struct fd_model fd_model; /* immutable */
typedef struct fd_data fd_data;   /* per simulation, fixed size */

/* NULL if the model is outside what fastdyn supports (fd_model_why(m) says why) or
 * memory ran out.  fd_model_why returns NULL for a supported model, else a static string;
 * it keeps no state (no globals), it checks m again. */
fd_model *fd_model_make(const mjModel *m);
const char *fd_model_why(const mjModel *m);
void fd_model_free(fd_model *fm);
fd_data *fd_data_make(const fd_model *fm);
void fd_data_free(fd_data *fd);

/* Positions and velocities of everything for (qpos, qvel) in MuJoCo's order. */
void fd_kinematics(const fd_model *fm, fd_data *fd, const double *qpos, const double *qvel);

/* Results of the last fd_kinematics; ids are MuJoCo's. */
const double *fd_site_pos(const fd_data *fd, int site);   /* world, like d->site_xpos */
const double *fd_body_xpos(const fd_data *fd, int body);  /* body frame origin, like d->xpos */
const double *fd_body_xmat(const fd_data *fd, int body);  /* 3x3 row-major, like d->xmat */
const double *fd_body_xipos(const fd_data *fd, int body); /* COM, like d->xipos */
const double *fd_joint_axis(const fd_data *fd, int jnt);  /* world, like d->xaxis */
const double *fd_joint_anchor(const fd_data *fd, int jnt); /* world, like d->xanchor */
/* the same three arrays whole (3 doubles per id, like MuJoCo's): for loops over many ids,
 * which then need no call per id */
const double *fd_site_pos_all(const fd_data *fd);
const double *fd_joint_axis_all(const fd_data *fd);
const double *fd_joint_anchor_all(const fd_data *fd);
void fd_body_angvel(const fd_data *fd, int body, double w[3]); /* world frame */
/* velocity of a world point p fixed to body */
void fd_point_velocity(const fd_data *fd, int body, const double p[3], double v[3]);
/* whole-body COM and its velocity (all bodies but the world) */
void fd_com(const fd_data *fd, double com[3], double vcom[3]);

/* qfrc += J(p)^T f for a world force f at world point p on body (mj_applyFT, no torque). */
void fd_point_force(const fd_model *fm, const fd_data *fd, int body, const double f[3],
                    const double p[3], double *qfrc);

/* qacc = M(q)^-1 (qfrc - h(q, qd)) at the state of the last fd_kinematics, gravity from
 * the model.  qfrc and qacc may be the same array. */
void fd_accelerations(const fd_model *fm, fd_data *fd, const double *qfrc, double *qacc);
/* Dofs to hold (bit j = dof j): fd_accelerations then welds them (qacc_j = 0, the constraint
 * moments implied); 0 = none.  The articulated-body build only (not FASTDYN_CRBA). */
void fd_set_locked(fd_data *fd, uint64_t mask);

/* Kinetic + gravitational potential energy at the last fd_kinematics (for tests). */
double fd_energy(const fd_model *fm, fd_data *fd);

#endif
