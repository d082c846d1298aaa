/* report/reach: what each muscle group could do at the postures a run went through.
 *
 * At every sample of a run directory's coordinates.sto and speeds.sto (the muscles' lengths
 * and rates, so force-length and force-velocity as the controller saw them), for each group
 * of A10 and each of its DOF, both ways: the largest pure moment the group gives with the
 * stimulus bounded by 1 (peripheral_capacity; the group's other DOF at 0 N m).  And, where
 * neural.sto has the group's command, whether it was within reach and, if not, the share of
 * it along its own direction that was.  Writes DIR/reach.csv:
 *   group,dof,direction,mean_Nm,min_Nm,p10_Nm,below_10Nm_share,samples
 * (direction + or -, the DOF's sign convention of docs/model.md).  Why: a command out of a
 * group's reach is met only in part (docs/peripheral.md, "Infeasible groups"), and the
 * searched walkers of session 8 lived where the trunk and the hips have almost none
 * (docs/acquisition.md, "Session 8"). */
#ifndef NMS_REPORT_REACH_H
#define NMS_REPORT_REACH_H

#include "nmsgait.h"

typedef struct {
  long samples;                       /* the samples evaluated */
  long with_command[NMS_NGROUP];      /* of those, with the group's command in neural.sto */
  long out_of_reach[NMS_NGROUP];      /* ... and the command out of reach */
  double mean_share[NMS_NGROUP];      /* the mean share of the command within reach (1: all) */
} nms_reach_result;

/* every: evaluate every every-th sample (1: all).  0 on success; NMS_ERR_INPUT when the
 * model or the run's coordinates cannot be read, NMS_ERR_INTERNAL when reach.csv cannot be
 * written (no partial file is left). */
int nms_reach(const char *run_dir, const char *model_path, int every, nms_reach_result *res,
              nms_error *err);

#endif
