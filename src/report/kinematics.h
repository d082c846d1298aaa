/* report/kinematics: stick-figure points of each recorded posture, from the model's own
 * kinematics (body_set_state), for Fig. 4 and the 3-D playback. */
#ifndef NMS_REPORT_KINEMATICS_H
#define NMS_REPORT_KINEMATICS_H

#include "nmsgait.h"
#include "report/table.h"

enum {
  RPT_P_PELVIS, RPT_P_HIP_R, RPT_P_HIP_L, RPT_P_LUMBAR_LOWER, RPT_P_LUMBAR_UPPER, RPT_P_THORAX,
  RPT_P_NECK, RPT_P_HEAD, RPT_P_SHOULDER_R, RPT_P_ELBOW_R, RPT_P_HAND_R, RPT_P_SHOULDER_L,
  RPT_P_ELBOW_L, RPT_P_HAND_L, RPT_P_KNEE_R, RPT_P_ANKLE_R, RPT_P_HEEL_R, RPT_P_TOE_R,
  RPT_P_KNEE_L, RPT_P_ANKLE_L, RPT_P_HEEL_L, RPT_P_TOE_L, RPT_NPOINT
};
enum { RPT_SIDE_TRUNK, RPT_SIDE_RIGHT, RPT_SIDE_LEFT };

typedef struct {
  int a, b, side;
} rpt_segment;

extern const char *const rpt_point_names[RPT_NPOINT];
extern const rpt_segment rpt_segments[];
extern const int rpt_nsegment;

/* Sets the model's generalized coordinates (MuJoCo qpos order, rad and m) from one row of
 * coordinates.sto (paper order, deg and m, pelvis_t* absolute).  Missing columns keep the
 * standing posture. */
void rpt_row_to_qpos(const nms_model *m, const rpt_table *coord, long row, double *qpos);

/* The points of every row of coordinates.sto (world frame, m): out holds
 * coord->nrows * RPT_NPOINT * 3 values. */
int rpt_stick_points(const nms_model *m, const rpt_table *coord, double *out, nms_error *err);

#endif
