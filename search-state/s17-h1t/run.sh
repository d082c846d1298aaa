#!/bin/bash
# (a record: an experiment of session 17, begun by hand; paths of the session's runs/)
# The two descents together, from one start: as h1 (acq74's best at its generation 387 on
# 0.24 of acq71's hold, 17.73 N m, 12 N m s/rad, the stage's whole hold; --starts 1 with the
# twin; --hold-descent 0.04), but the descent takes the thorax spring away with the hold
# (--descent-of hold,thorax).  The hold pushes the pelvis forward (M_0 > 0 pitches it nose
# down), while the world-frame thorax spring keeps the thorax upright: td, with half the
# spring gone, leaned the pelvis 16 deg forward, gravity on the trunk doing part of the
# hold's work.  The stage's options otherwise as h1's.
cd "$(dirname "$0")/../.."  # (the repository: run as runs/NAME/run.sh)
D=runs/h1t/s
if [ -f $D/checkpoint ]; then
  exec ${NMS:-runs/bin/nmsgait-s17b} optimize --resume $D --generations ${GEN:-300} --threads ${THREADS:-1}
fi
exec ${NMS:-runs/bin/nmsgait-s17b} optimize --params runs/h1t/start.par --algorithm cmaes --sigma 0.0005 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 12 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 17.731856807876174 --assist-pitch-damping 11.999999999999968 \
  --rank-cycle 3 --twin 20 --hold-descent 0.04 --descent-of hold,thorax --starts 1 --seed 73 --generations ${GEN:-300} \
  --threads ${THREADS:-1} --out $D
