#!/bin/bash
# To go on from the saved state: mkdir -p runs/r6d && cp -r search-state/s20-r6d/s runs/r6d/ && search-state/s20-r6d/run.sh
# (session 20, begun with the build of c5e4b6b) r5m's search (30 s, three starts, the
# update off, the shipped walker's fixed aid) on the model with damped joint limits
# (models/hase2002-limit-damping.xml, tau 5 ms), from r5m's best
# (params/aided/sagittal_robust.par, which falls there at 5.4, 4.6 and 2.6 s from x1, 1.1
# and 0.9 of its speeds).  Does a robust population come back without the ringing, and is
# it less chaotic and less tied to the exact hold?
cd "$(dirname "$0")/../.."
D=runs/${RUN:-r6d}/s
mkdir -p $D
if [ -f $D/checkpoint ]; then
  exec ${NMS:-build/nmsgait} optimize --resume $D --generations ${GEN:-400} --threads ${THREADS:-1}
fi
exec ${NMS:-build/nmsgait} optimize --model models/hase2002-limit-damping.xml --params search-state/s20-r6d/start.par --algorithm cmaes --sigma ${SIGMA:-0.001} --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 30 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 19.209511541865858 --assist-pitch-damping 13 \
  --rank-cycle 3 --starts 3 --ic-update off --seed ${SEED:-201} --generations ${GEN:-400} --threads ${THREADS:-1} --out $D
