#!/bin/bash
# (a record: an experiment of session 15, begun by hand; paths of the session's runs/)
# The searched hold (--search-hold 10): acq71's first hold walker (sagittal-h-0: stable, its
# twin 12.6 s; on 73.88 N m and 50 N m s/rad, which it needs: 1/16 less and it falls at 5.4 s)
# searched with the share of its hold as a coordinate, from the whole of it, a walk on less
# of it first.  The stage's options otherwise (acquire.sh: STEP_SIGMA 0.002, the twin 20).
cd "$(dirname "$0")/../.."  # (the repository: run as runs/NAME/run.sh)
D=runs/hs/s
if [ -f $D/checkpoint ]; then
  exec runs/bin/nmsgait-s15h optimize --resume $D --generations ${GEN:-400} --threads 1
fi
exec runs/bin/nmsgait-s15h optimize --params runs/hs/start.par --algorithm cmaes --sigma 0.002 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 12 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 73.882736699484255 --assist-pitch-damping 50 \
  --rank-cycle 3 --twin 20 --search-hold 10 --starts 3 --seed 21 --generations ${GEN:-400} --threads 1 --out $D
