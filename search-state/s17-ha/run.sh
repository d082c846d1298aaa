#!/bin/bash
# (a record: an experiment of session 17, begun by hand; paths of the session's runs/)
# The hold's descent with a twin at every start (--twin-starts all): acq74's sagittal-hd best
# at its generation 387 (on 0.24 of acq71's hold) searched on 0.30 of acq71's hold (22.16 N m,
# 15 N m s/rad: the stage's whole hold here) with --hold-descent 0.02 of it.  That best keeps
# its twin at its first start only: from 0.9 and 1.1 of its initial speeds the twin leaves
# at 4.0 and 3.4 s on this hold (at 2.3 s from 0.9 on its own), so that it walked there by
# luck.  CMA-ES at sigma 0.001; the stage's options otherwise as hd's.
cd "$(dirname "$0")/../.."  # (the repository: run as runs/NAME/run.sh)
D=runs/ha/s
if [ -f $D/checkpoint ]; then
  exec ${NMS:-runs/bin/nmsgait-s17b} optimize --resume $D --generations ${GEN:-300} --threads ${THREADS:-1}
fi
exec ${NMS:-runs/bin/nmsgait-s17b} optimize --params runs/ha/start.par --algorithm cmaes --sigma 0.001 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 12 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 22.164821 --assist-pitch-damping 15 \
  --rank-cycle 3 --twin 20 --twin-starts all --hold-descent 0.02 --starts 3 --seed 81 --generations ${GEN:-300} \
  --threads ${THREADS:-1} --out $D
