/* Internal layout of the immutable model and of the per-simulation data block. */
#ifndef NMS_MODEL_H
#define NMS_MODEL_H

#include <mujoco/mujoco.h>

#include "fastdyn.h"
#include "nmsgait.h"

/* Constants of the paper, with units. */
#define NMS_ETA_N_PER_M2 5e5      /* A5: maximum tension per unit PCSA */
#define NMS_VMAX_M_PER_S 5.0      /* A5: maximum contraction velocity */
#define NMS_XI1_N_PER_M 9000.0    /* A4: ground spring */
#define NMS_XI2_NS_PER_M 400.0    /* A4: ground damper */
#define NMS_GRAVITY 9.81

typedef struct {
  int paper_index;        /* 1..22 angles, 23..25 = qx, qy, qz */
  int qpos;               /* index into MuJoCo qpos / qvel (all joints are 1-DOF) */
  int jnt;                /* MuJoCo joint id */
  char name[48];          /* MJCF joint name, e.g. q11_hip_flexion_r */
  char label[40];         /* the name without the qN_ prefix (column names) */
  int is_angle;           /* hinge: 1, slide: 0 */
  double passive[7];      /* A2, canonical: A1 B1 C1 A2 B2 C2 D (docs/model.md) */
  double passive_xcap[2]; /* where its terms reach the cap (passive.h) */
  double limit_tau_s;     /* the limits' tissue damping, a relaxation time (s; passive.h);
                             MJCF user[8] where nuser_jnt is 9, else 0 (A2 as written) */
} nms_coord;

typedef struct {
  char name[64];
  int group;              /* 0..4, see NMS_NGROUP */
  double pcsa_m2;         /* A_m */
  double rest_length_m;   /* L_bar: length in the standing posture (A5) */
  double mass_kg;         /* w_m = A_m L_bar rho (A12) */
  int npoint;
  int site[NMS_MAX_POINT];
  int ncross;
  int cross_qpos[NMS_MAX_CROSS];      /* DOF crossed (qpos index) */
  int cross_jnt[NMS_MAX_CROSS];       /* its joint id */
  unsigned cross_moves[NMS_MAX_CROSS]; /* bit k: the DOF moves path point k */
} nms_muscle;

typedef struct {
  int ndof;
  int qpos[NMS_MAX_GROUP_DOF];
  int nmuscle;
  int muscle[NMS_MAX_GROUP_MUSCLE];
  int dof_of_qpos[NMS_NQ];      /* row of a DOF in this group's problem, -1 if not in it */
} nms_group;

struct nms_model {
  mjModel *mj;
  fd_model *fd;                 /* the project's tree dynamics built from mj (body.c) */
  char path[512];
  double mass_kg;
  int pelvis_body;
  int thorax_body;               /* -1 if the model has none (the assist then holds the pelvis only) */
  nms_coord coord[NMS_NQ];      /* in paper order: coord[i-1] is q_i, coord[22..24] qx..qz */
  int coord_of_qpos[NMS_NQ];    /* inverse map */
  double q_stand[NMS_NQ];       /* standing posture (qpos order): all angles 0 */
  double stand_height_m;        /* pelvis height standing on deflected springs */
  int nmuscle;
  nms_muscle muscle[NMS_MAX_MUSCLE];
  nms_group group[NMS_NGROUP];
  int contact_site[NMS_NCONTACT];
  int contact_foot[NMS_NCONTACT]; /* 0 right, 1 left */
  int foot_body[2];
  int nfallcheck;
  int fallcheck_site[NMS_MAX_FALLCHECK];
  double fall_pelvis_height_m;  /* the run ends as fallen below this pelvis height */
  /* neutral angles of A8, from the standing posture: joint angles q_bar_i and absolute
   * segment angles theta_bar_i (about X, Y, Z), by paper number 1..22 */
  double qbar[23];
  double thetabar[23][3];
};

/* Per-simulation mutable state.  All arrays are sized at creation; nothing is allocated in
 * the integration loop. */
struct nms_data {
  const nms_model *m;
  mjData *mj;                         /* MuJoCo workspace, behind body.c */
  fd_data *fd_own;                    /* the project's dynamics workspace */
  fd_data *fd;                        /* = fd_own, or NULL to run MuJoCo's stages */
  /* muscle geometry and forces at the last evaluation */
  double length_m[NMS_MAX_MUSCLE];
  double lengthening_mps[NMS_MAX_MUSCLE];
  double arm_m[NMS_MAX_MUSCLE][NMS_MAX_CROSS]; /* r_im = -dL/dq for each crossed DOF */
  double stim[NMS_MAX_MUSCLE];        /* s_m */
  double force_N[NMS_MAX_MUSCLE];     /* F_m */
  double fl[NMS_MAX_MUSCLE];          /* f_L(l_m) */
  double gain_N[NMS_MAX_MUSCLE];      /* dF_m/ds_m = A eta f_L f_v */
  /* joint moments (qpos order) */
  double moment_muscle[NMS_NQ];
  double moment_passive[NMS_NQ];
  double gen_force[NMS_NQ];           /* everything that enters n of A1 */
  /* ground contact (A4) */
  int contact_active[NMS_NCONTACT];
  double contact_rest[NMS_NCONTACT][2];
  double contact_pos[NMS_NCONTACT][3];
  double contact_vel[NMS_NCONTACT][3];
  double contact_force[NMS_NCONTACT][3];
  int contact_slipping[NMS_NCONTACT];
  double grf[2][3];                   /* per foot */
  double cop[2][2];                   /* centre of pressure per foot (x, y) */
  /* neural system */
  double c_joint[23];                 /* A7: combined stimuli c_i, paper joint numbers */
  double lambda[NMS_NGROUP][NMS_MAX_GROUP_DOF]; /* A10 multipliers, warm start */
  long infeasible[NMS_NGROUP];        /* evaluations whose group command was unreachable */
  double assist_load;                 /* the search aid's load at the last evaluation (assist.h) */
  double assist_part_load[NMS_ASSIST_NPART]; /* ... by part (NMS_ASSIST_PARTS order); sums to it */
  double assist_pitch_moment; /* the aid's signed pitch moment on the pelvis, N m (assist.h) */
  int infeasible_now[NMS_NGROUP];     /* ... at the last evaluation (1/0) */
  long n_eval;
};

/* the groups' names (right_leg, left_leg, trunk, right_arm, left_arm), in group order */
extern const char *const nms_group_name[NMS_NGROUP];

nms_data *nms_data_make(const nms_model *m, nms_error *err);
void nms_data_free(nms_data *d);

#endif
