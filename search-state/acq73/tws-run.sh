#!/bin/bash
# (a record: how acq71's sagittal stage was begun, by hand; paths of the session's runs/)
# experiment (session 14): acq67's first sagittal walker (sagittal-r: the full aid, thorax and
# pelvis springs and harness, no pull; twin_s 1.79 s, growth 5.9 /s) searched with the twin
# (--twin 20: a walk must keep its twin): can the search find a stable gait with the aid on?
cd /work/main
D=runs/tws/s
if [ -f $D/checkpoint ]; then
  exec runs/bin/nmsgait-s14d optimize --resume $D --generations ${GEN:-400} --threads 1
fi
exec runs/bin/nmsgait-s14d optimize --params runs/tws/start.par --algorithm cmaes --sigma 0.01 --assist 1 --stage sagittal \
  --assist-off pull --max-time 12 \
  --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight 8 --track-sigma 0.6 --track-limit 0.1 \
  --fall-stall 0.25 --rank-cycle 3 --twin 20 --starts 3 --population 17 --seed 17 --generations ${GEN:-400} --threads 1 --out $D
