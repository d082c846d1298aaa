#!/bin/bash
# To go on from the saved state: mkdir -p runs/r6p && cp -r search-state/s20-r6p/s runs/r6p/ && search-state/s20-r6p/run.sh
# (session 20, begun with the build of c5e4b6b) r5n (search-state/s19-r5n) with the pelvis
# tilt taken out of the kinematic shaping (no --track-pelvis, where r5n has 10), from the same
# start (r5m's best, params/aided/sagittal_robust.par) and with the same seed: does the
# shaping toward the measured pelvis tilt (5 deg back; the walkers tilt it 11 deg forward)
# hold the descent of the pitch hold, the thorax spring and the harness back?
cd "$(dirname "$0")/../.."
D=runs/${RUN:-r6p}/s
mkdir -p $D
if [ -f $D/checkpoint ]; then
  exec ${NMS:-build/nmsgait} optimize --resume $D --generations ${GEN:-600} --threads ${THREADS:-1}
fi
exec ${NMS:-build/nmsgait} optimize --params search-state/s20-r6p/start.par --algorithm cmaes --sigma 0.0005 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 30 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  ${TRACK_PELVIS:+--track-pelvis $TRACK_PELVIS} --fall-stall 0.25 --assist-pitch-moment 19.209511541865858 --assist-pitch-damping 13 \
  --rank-cycle 3 --starts 3 --ic-update off --hold-descent ${STEP:-0.02} --descent-of hold,thorax,harness \
  --descent-walkers ${F:-0.3} --seed ${SEED:-193} --generations ${GEN:-600} --threads ${THREADS:-1} --out $D
