#!/bin/bash
# (session 18: begun with the build of 48a2578, runs/bin/nmsgait-s18c; resume with
# NMS=build/nmsgait: no descent, the same objective) Robustness by many starts: from the shipped aided walker on its own aid (fixed:
# 19.21 N m, 13 N m s/rad; thorax spring and harness whole), five starts (initial speeds x1,
# 1.1, 0.9, 1.2, 0.8), no twin, 12 s, h1's shaping.  Does the search raise the number of
# starts that walk?  (Around the walker at a sigma of 0.0005, 0 of 34 candidates walk from
# the three starts x1, 1.1, 0.9, and 2-3 of 17 from the first alone with the twin.)
cd "$(dirname "$0")/../.."
D=runs/r5/s
if [ -f $D/checkpoint ]; then
  exec ${NMS:-runs/bin/nmsgait-s18c} optimize --resume $D --generations ${GEN:-300} --threads ${THREADS:-1}
fi
exec ${NMS:-runs/bin/nmsgait-s18c} optimize --params runs/r5/start.par --algorithm cmaes --sigma 0.0005 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 12 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 19.209511541865858 --assist-pitch-damping 13 \
  --rank-cycle 3 --starts 5 --seed 187 --generations ${GEN:-300} --threads ${THREADS:-1} --out $D
