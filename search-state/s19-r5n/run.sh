#!/bin/bash
# To go on from the saved state: mkdir -p runs/r5n && cp -r search-state/s19-r5n/s runs/r5n/ && search-state/s19-r5n/run.sh
# (session 19, begun with the build of 3a26638; resume with NMS=build/nmsgait) The descent
# from r5m's best (params/aided/sagittal_robust.par: 120 s on the aid, 7 of 8 copies walk
# 30 s from three starts): r5m's options (three starts, 30 s, the update off), the pitch
# hold, the thorax spring and the harness down together by 0.02 of their stage level after
# each generation in which 6 of 17 walked (F 0.3), up by 0.01 after 10 with fewer.
cd "$(dirname "$0")/../.."
D=runs/${RUN:-r5n}/s
mkdir -p $D
if [ -f $D/checkpoint ]; then
  exec ${NMS:-build/nmsgait} optimize --resume $D --generations ${GEN:-600} --threads ${THREADS:-1}
fi
exec ${NMS:-build/nmsgait} optimize --params search-state/s19-r5n/start.par --algorithm cmaes --sigma 0.0005 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 30 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 19.209511541865858 --assist-pitch-damping 13 \
  --rank-cycle 3 --starts 3 --ic-update off --hold-descent ${STEP:-0.02} --descent-of hold,thorax,harness \
  --descent-walkers ${F:-0.3} --seed ${SEED:-193} --generations ${GEN:-600} --threads ${THREADS:-1} --out $D
