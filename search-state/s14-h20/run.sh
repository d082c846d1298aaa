#!/bin/bash
# experiment (session 14): acq67's sagittal-h-1-r best (no pitch aid; 2 of 3 starts walk 12 s,
# they fall at 13.8 and 14.9 s on a 60 s run) searched on a 20 s horizon
# (a record: the paths are those of the session's runs/ and frozen binaries)
cd /work/main
D=runs/h20/s
if [ -f $D/checkpoint ]; then
  exec runs/bin/nmsgait-s14 optimize --resume $D --generations ${GEN:-400} --threads 1
fi
exec runs/bin/nmsgait-s14 optimize --params runs/h20/start.par --algorithm cmaes --sigma 0.002 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 20 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --rank-cycle 3 --starts 3 --population 17 --seed 16 --generations ${GEN:-400} --threads 1 --out $D
