#!/bin/bash
# To go on from the saved state: mkdir -p runs/r6s && cp -r search-state/s20-r6s/s runs/r6s/ && search-state/s20-r6s/run.sh
# (session 20, begun with the build of c5e4b6b) r5n (search-state/s19-r5n) on 36 of the
# parameters instead of 80: the sagittal trunk, hip and ankle terms (alpha_11-31, alpha_38-43
# but alpha_41, lambda_5-12, lambda_15-16; the others fixed in start.par), at r5n's
# step (sigma 0.0005), with its options and seed otherwise, from the same start (r5m's best).
# Does a search in fewer directions follow the pitch hold's descent faster?
cd "$(dirname "$0")/../.."
D=runs/${RUN:-r6s}/s
mkdir -p $D
if [ -f $D/checkpoint ]; then
  exec ${NMS:-build/nmsgait} optimize --resume $D --generations ${GEN:-600} --threads ${THREADS:-1}
fi
exec ${NMS:-build/nmsgait} optimize --params search-state/s20-r6s/start.par --algorithm cmaes --sigma ${SIGMA:-0.0005} --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 30 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis ${TRACK_PELVIS:-10} --fall-stall 0.25 --assist-pitch-moment 19.209511541865858 --assist-pitch-damping 13 \
  --rank-cycle 3 --starts 3 --ic-update off --hold-descent ${STEP:-0.02} --descent-of hold,thorax,harness \
  --descent-walkers ${F:-0.3} --seed ${SEED:-193} --generations ${GEN:-600} --threads ${THREADS:-1} --out $D
