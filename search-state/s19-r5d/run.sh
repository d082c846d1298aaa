#!/bin/bash
# To go on from the saved state: mkdir -p runs/r5d && cp -r search-state/s19-r5d/s runs/r5d/ && search-state/s19-r5d/run.sh
# (r5e is r5d with RUN=r5e F=0.3 SEED=191; its state is search-state/s19-r5e/s: copy it to
# runs/r5e/ and run RUN=r5e search-state/s19-r5d/run.sh; it and r5d ran with a build that
# had no --ic-update (on): resume them with this session's.  r5f is RUN=r5f F=0.3 SEED=191
# IC=off: r5e without the initial-condition update.)
# (session 19: begun with the build of fd13c35; resume with NMS=build/nmsgait) The descent
# from r5's best: r5 made five starts walk 12 s with the aid (7 of 8 copies at a sigma of
# 0.0005 walk from x1, 1.1 and 0.9).  Can the aid now come off?  Three starts (x1, 1.1, 0.9),
# no twin, 12 s, r5's shaping; the pitch hold, the thorax spring and the harness go down
# together by 0.04 of their stage level after each generation in which F (default 0.5) of
# the candidates walked.  (Session 19's first try of this run was lost with its machine at
# generation 2: 7 and 8 walkers of 17, share 1.)
cd "$(dirname "$0")/../.."
D=runs/${RUN:-r5d}/s
mkdir -p $D
if [ -f $D/checkpoint ]; then
  exec ${NMS:-build/nmsgait} optimize --resume $D --generations ${GEN:-400} --threads ${THREADS:-1}
fi
exec ${NMS:-build/nmsgait} optimize --params search-state/s19-r5d/start.par --algorithm cmaes --sigma 0.0005 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 12 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 19.209511541865858 --assist-pitch-damping 13 \
  --rank-cycle 3 --starts 3 --hold-descent 0.04 --descent-of hold,thorax,harness --descent-walkers ${F:-0.5} --ic-update ${IC:-on} \
  --seed ${SEED:-190} --generations ${GEN:-400} --threads ${THREADS:-1} --out $D
