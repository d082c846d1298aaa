#!/bin/bash
# (a record, session 18: begun with the build of 48a2578, runs/bin/nmsgait-s18c; resume with
# NMS=build/nmsgait, whose descent gives aid back after 10 generations below the share of
# walkers) (session 18) The descent by a share of walkers, with the twin's growth in the rank: from the
# shipped aided walker (params/aided/sagittal_hold.par: acq74's best of generation 339 on 0.26
# of acq71's hold, 19.21 N m, 13 N m s/rad; thorax spring and harness whole), one start, the
# twin (W 20), --twin-rank 0.3, 12 s, h1's shaping; the hold, the thorax spring and the
# harness in the descent (step 0.04), which steps down only after a generation in which a
# quarter of the 17 candidates (5) walked (--descent-walkers 0.25).  r3c is the same without
# --twin-rank (the control; same seed).
cd "$(dirname "$0")/../.."
R=${R:-r3}
D=runs/$R/s
if [ -f $D/checkpoint ]; then
  exec ${NMS:-runs/bin/nmsgait-s18c} optimize --resume $D --generations ${GEN:-300} --threads ${THREADS:-1}
fi
RANK="--twin-rank 0.3"
[ "$R" = r3c ] && RANK=
exec ${NMS:-runs/bin/nmsgait-s18c} optimize --params runs/$R/start.par --algorithm cmaes --sigma 0.0005 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 12 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 19.209511541865858 --assist-pitch-damping 13 \
  --rank-cycle 3 --twin 20 $RANK --hold-descent 0.04 --descent-of hold,thorax,harness --descent-walkers 0.25 \
  --starts 1 --seed 184 --generations ${GEN:-300} --threads ${THREADS:-1} --out $D
