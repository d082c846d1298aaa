#!/bin/bash
# (a record: an experiment of session 17, begun by hand; paths of the session's runs/)
# The stance knee's shaping: acq74's sagittal-hd best at its generation 387 (on 0.24 of
# acq71's hold: 17.73 N m, 12 N m s/rad, kept fixed here, no descent) searched with the
# tracking's sigma halved (0.3 rad, acq74: 0.6).  acq74's walkers keep the stance knee at
# -8..-13 deg (measured walking: +1..+24 deg) and snap it straight at 75 % of the cycle; with
# both knees 25 deg off and the other angles on the reference, a sample keeps 84 % of its
# tracking credit at sigma 0.6 and 49 % at 0.3.
# CMA-ES starts at sigma 0.0008 (a first try at 0.002, as td, walked in none of 14 generations:
# tools/fragility.sh on the start at 0.002 kept 6 of 12 runs up for 12 s from one start, at
# 0.0005 11 of 12).  The stage's options otherwise as hd's.
cd "$(dirname "$0")/../.."  # (the repository: run as runs/NAME/run.sh)
D=runs/ks/s
if [ -f $D/checkpoint ]; then
  exec ${NMS:-runs/bin/nmsgait-s17} optimize --resume $D --generations ${GEN:-300} --threads ${THREADS:-1}
fi
exec ${NMS:-runs/bin/nmsgait-s17} optimize --params runs/ks/start.par --algorithm cmaes --sigma 0.0008 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 12 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.3 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 17.731856807876174 --assist-pitch-damping 11.999999999999968 \
  --rank-cycle 3 --twin 20 --starts 3 --seed 31 --generations ${GEN:-300} \
  --threads ${THREADS:-1} --out $D
