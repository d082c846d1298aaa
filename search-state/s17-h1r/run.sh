#!/bin/bash
# (a record: an experiment of session 17, begun by hand; paths of the session's runs/)
# A restart of h1 (the hold's descent from one start, with the twin) from its best, on 0.66 of
# h1's hold (11.70 N m, 7.92 N m s/rad: 0.158 of acq71's; the stage's whole hold here), with
# CMA-ES anew at sigma 0.0005 and --hold-descent 0.04 of it.  h1 went 1 -> 0.66 of its hold
# in 42 generations and then nothing lower in the 27 after, as every descent before it had a
# fast stretch and then stalled: does a search begun anew on the stalled best descend fast
# again?  The stage's options otherwise as h1's.
cd "$(dirname "$0")/../.."  # (the repository: run as runs/NAME/run.sh)
D=runs/h1r/s
if [ -f $D/checkpoint ]; then
  exec ${NMS:-runs/bin/nmsgait-s17b} optimize --resume $D --generations ${GEN:-300} --threads ${THREADS:-1}
fi
exec ${NMS:-runs/bin/nmsgait-s17b} optimize --params runs/h1r/start.par --algorithm cmaes --sigma 0.0005 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 12 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 11.70302549319827 --assist-pitch-damping 7.9199999999999751 \
  --rank-cycle 3 --twin 20 --hold-descent 0.04 --starts 1 --seed 72 --generations ${GEN:-300} \
  --threads ${THREADS:-1} --out $D
