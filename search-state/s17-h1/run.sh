#!/bin/bash
# (a record: an experiment of session 17, begun by hand; paths of the session's runs/)
# The hold's descent from one start: acq74's sagittal-hd best at its generation 387 (on 0.24
# of acq71's hold: 17.73 N m, 12 N m s/rad, the stage's whole hold here) with --starts 1.  From
# the initial state in its best.par (the middle of its walk, the paper's initial-condition
# update) acq74's best walks 12 s from its initial speeds and from 1.1 of them, but falls at
# 7.9 s from 0.9 of them; around it, 1 of 24 candidates walks by all three starts and the twin
# at a CMA-ES sigma of 0.0002 (and of 0.0005), while 12 of 12 stay up from the first start at
# 0.0002 (tools/fragility.sh).  acq74 has been stalled at 0.24 since its generation 345.
# The twin stays (it checks the gait's stability to a small change); the spread of starts
# (a finite one) goes.  --hold-descent 0.04 of the 17.73 N m (0.7 N m a step; acq74: 1.5).
cd "$(dirname "$0")/../.."  # (the repository: run as runs/NAME/run.sh)
D=runs/h1/s
if [ -f $D/checkpoint ]; then
  exec ${NMS:-runs/bin/nmsgait-s17} optimize --resume $D --generations ${GEN:-300} --threads ${THREADS:-1}
fi
exec ${NMS:-runs/bin/nmsgait-s17} optimize --params runs/h1/start.par --algorithm cmaes --sigma 0.0005 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 12 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 17.731856807876174 --assist-pitch-damping 11.999999999999968 \
  --rank-cycle 3 --twin 20 --hold-descent 0.04 --starts 1 --seed 71 --generations ${GEN:-300} \
  --threads ${THREADS:-1} --out $D
