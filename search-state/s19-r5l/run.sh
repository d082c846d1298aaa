#!/bin/bash
# To go on from the saved state: mkdir -p runs/r5l && cp -r search-state/s19-r5l/s runs/r5l/ && search-state/s19-r5l/run.sh
# (r5l ran with the initial-condition update on, a build without the option: resume it with
# this session's; r5m is RUN=r5m IC=off, its state in search-state/s19-r5m/s.)
# (session 19: begun with the build of fd13c35 (its library unchanged to 49eb658); resume with NMS=build/nmsgait) A longer
# horizon on r5's fixed aid: about r5's best 7 of 8 copies (sigma 0.0005) walk 12 s from
# x1, 1.1 and 0.9 of its speeds, and 3 of 8 the whole 30 s, where the best itself falls at
# 13.6-23.8 s (tools/fragility.sh with SPEEDS="1 1.1 0.9").  So: three starts, 30 s, no
# twin, no descent, r5's shaping; does the population come to walk 30 s from all three?
cd "$(dirname "$0")/../.."
D=runs/${RUN:-r5l}/s
mkdir -p $D
if [ -f $D/checkpoint ]; then
  exec ${NMS:-build/nmsgait} optimize --resume $D --generations ${GEN:-400} --threads ${THREADS:-1}
fi
exec ${NMS:-build/nmsgait} optimize --params search-state/s19-r5l/start.par --algorithm cmaes --sigma 0.0005 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 30 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 19.209511541865858 --assist-pitch-damping 13 \
  --rank-cycle 3 --starts 3 --ic-update ${IC:-on} --seed ${SEED:-192} --generations ${GEN:-400} --threads ${THREADS:-1} --out $D
