#!/bin/bash
# (a record: an experiment of session 16, begun by hand; paths of the session's runs/)
# The thorax spring's descent in the sagittal plane (--hold-descent 0.05 --descent-of thorax):
# acq74's sagittal-hd best at its generation 172 (on 0.41 of acq71's hold: 30.29 N m, 20.5
# N m s/rad, kept fixed here) searched with the whole population on one share of the thorax
# spring, which goes down by 0.05 after each generation in which a candidate walks (up by
# 0.025 after 10 without).  Unsearched, hd's best on 0.54 of the hold walked 13.4 s with a
# quarter of the thorax spring away and 9.8 s with half (a sixteenth of the hold away took
# acq71's h-0 walker down to 5.4 s).  The stage's options otherwise as hd's.
cd "$(dirname "$0")/../.."  # (the repository: run as runs/NAME/run.sh)
D=runs/td/s
if [ -f $D/checkpoint ]; then
  exec ${NMS:-runs/bin/nmsgait-s16b} optimize --resume $D --generations ${GEN:-300} --threads ${THREADS:-1}
fi
exec ${NMS:-runs/bin/nmsgait-s16b} optimize --params runs/td/start.par --algorithm cmaes --sigma 0.002 --assist 1 --stage sagittal \
  --assist-off pull,pelvis_pitch --max-time 12 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --track-pelvis 10 --fall-stall 0.25 --assist-pitch-moment 30.291922046788507 --assist-pitch-damping 20.499999999999975 \
  --rank-cycle 3 --twin 20 --hold-descent 0.05 --descent-of thorax --starts 3 --seed 23 --generations ${GEN:-300} \
  --threads ${THREADS:-1} --out $D
