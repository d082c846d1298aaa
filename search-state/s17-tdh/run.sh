#!/bin/bash
# (a record: an experiment of session 17, begun by hand; paths of the session's runs/)
# The hold's descent from td's best (session 16): td took half of the thorax spring away in
# the sagittal plane from acq74's best on 0.41 of acq71's hold (30.29 N m, 20.5 N m s/rad),
# and its walker leans the pelvis 16 deg forward.  Here the thorax spring stays at half and the
# hold goes by --hold-descent 0.02 of those 30.29 N m (acq74's best on 0.24 of acq71's hold,
# 17.73 N m, is a share of 0.585 of it): does the forward lean let the hold go further than
# acq74, stalled at 0.24 since its generation 345?  CMA-ES at sigma 0.001 (a walker this
# fragile keeps about half of its runs up at 0.002, tools/fragility.sh).  The stage's options
# otherwise as hd's.
cd "$(dirname "$0")/../.."  # (the repository: run as runs/NAME/run.sh)
D=runs/tdh/s
if [ -f $D/checkpoint ]; then
  exec ${NMS:-runs/bin/nmsgait-s17} optimize --resume $D --generations ${GEN:-300} --threads ${THREADS:-1}
fi
exec ${NMS:-runs/bin/nmsgait-s17} optimize --params runs/tdh/start.par --algorithm cmaes --sigma 0.001 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch,thorax=0.50000000000000044 --max-time 12 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 30.291922046788507 --assist-pitch-damping 20.499999999999975 \
  --rank-cycle 3 --twin 20 --hold-descent 0.02 --starts 3 --seed 41 --generations ${GEN:-300} \
  --threads ${THREADS:-1} --out $D
