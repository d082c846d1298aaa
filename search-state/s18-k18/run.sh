#!/bin/bash
# (a record: session 18, scratch build runs/bin/nmsgait-knee, built from this session's
# commit with knee-criterion.patch applied (git apply); not the project's code: a fall when a knee hyperextends past
# NMS_FALL_KNEE_DEG, an environment variable of that build only) the knee criterion at K deg
# from START (default the shipped aided walker) on its aid, one start, the twin, 12 s.
cd "$(dirname "$0")/../.."
K=${K:-18}; START=${START:-params/aided/sagittal_hold.par}; D=runs/k$K/s
export NMS_FALL_KNEE_DEG=$K
if [ -f $D/checkpoint ]; then
  exec runs/bin/nmsgait-knee optimize --resume $D --generations ${GEN:-300} --threads 1
fi
exec runs/bin/nmsgait-knee optimize --params $START --algorithm cmaes --sigma ${SIGMA:-0.002} --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 12 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 19.209511541865858 --assist-pitch-damping 13 \
  --rank-cycle 3 --twin 20 --starts 1 --seed 185 --generations ${GEN:-300} --threads 1 --out $D
