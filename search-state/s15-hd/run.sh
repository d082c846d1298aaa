#!/bin/bash
# (a record: an experiment of session 15, begun by hand; paths of the session's runs/)
# (begun on the build nmsgait-s15d, resumed from session 15's review on, with the kept best's rule of the final build, nmsgait-s15e)
# The hold's descent (--hold-descent 0.02): acq71's first hold walker (sagittal-h-0: stable,
# its twin 12.6 s; on 73.88 N m and 50 N m s/rad, which it needs: 1/16 less and it falls at
# 5.4 s) searched with the whole population on one share of its hold, which goes down by 0.02
# after each generation in which a candidate walks (up by 0.01 after 10 without).  The stage's
# options otherwise (acquire.sh: STEP_SIGMA 0.002, the twin 20).  Compare acq73 (the same
# walker, hold steps of 0.125) and hs (the share a searched coordinate; stopped).
cd "$(dirname "$0")/../.."  # (the repository: run as runs/NAME/run.sh)
D=runs/hd/s
if [ -f $D/checkpoint ]; then
  exec ${NMS:-runs/bin/nmsgait-s15e} optimize --resume $D --generations ${GEN:-400} --threads 1
fi
exec ${NMS:-runs/bin/nmsgait-s15e} optimize --params runs/hd/start.par --algorithm cmaes --sigma 0.002 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 12 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 73.882736699484255 --assist-pitch-damping 50 \
  --rank-cycle 3 --twin 20 --hold-descent 0.02 --starts 3 --seed 21 --generations ${GEN:-400} --threads 1 --out $D
