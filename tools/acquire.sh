#!/bin/sh
# The acquisition of walking from scratch (docs/acquisition.md, docs/search.md): `make acquire`.
#   1. Start: params/taga.par (Taga-like oscillator constants) with an initial state from
#      measured walking and the legs' rhythm fitted to it (tools/reference_init.c --fit: the
#      reference's joint angles and rates at right heel strike, the pelvis moving forward at
#      1.2 m/s; every leg pair with the hip pair's time constants, and its gains and phase
#      fitted to the measured inverse-dynamics moments), and omega = 4e-22 (omega D = S for
#      the first walker of session 1, docs/acquisition.md).
#   2. Assisted stages, as in body-weight-supported gait training: CMA-ES over all 125
#      parameters, first in the sagittal plane (the frontal and transverse DOF held exactly)
#      with the full aid, then (since session 7) there without the pelvis spring's pitch part,
#      which stays off from then on, then with the frontal DOF free too (the transverse ones
#      held), then in full 3-D.  The search aid of src/assist.h is a harness that catches the pelvis,
#      world-frame springs holding the pelvis and thorax upright and the heading, a pull
#      toward 1.3 m/s and springs on the hips' ab/adduction and rotation.  In 3-D its parts
#      go one after another, each stage searching the parameters of what must now hold
#      itself: first the rotation pairs (full aid), then the upper body (thorax spring off),
#      then all with the hip and heading springs lowered step by step (and the harness
#      off; with PULL_WITH_HIPS the pull goes along; without it, it goes in one stage
#      after them), and last the pelvis spring, lowered level by level
#      (LEVELS) to 0.  Each stage starts from the previous stage's best.  A
#      walk is six alternating heel strikes and no fall in the MAX_TIME (12 s) evaluation
#      (with 6 s, the 3-D walkers of session 4 fell at 6.3-6.7 s: they had been selected to
#      last exactly as long as they were evaluated), with the search's strict fall criteria
#      (pelvis below 0.8 of its standing height or thorax over 45 deg, pelvis heading over
#      45 deg, both feet off the ground for over 0.05 s); in an assisted stage walks rank by
#      how little they lean on the aid and by their tracking.  Falls and not-yet-walks also
#      earn for the time their sagittal leg angles follow measured walking (--track, a 1.1 s
#      cycle, TRACK_WEIGHT points per second of perfect tracking, less for postures that
#      lean on the joint limits, TRACK_LIMIT).  Every candidate runs from
#      three initial speeds (x1, 1.1, 0.9; --starts 3) and scores their mean: the landscape is
#      chaotic, and a candidate that survived by luck from one start misled the search.  A stage
#      ends when its best walk's mean aid load is below LOAD_OK body weights, or EXTRA
#      generations after its first walk, or after GEN_STAGE generations if it has walked (if
#      not, the script stops: run it again with a larger GEN_STAGE to go on).
#   3. The last stage, level 0, is the paper's model; it runs GEN_FINAL generations (the
#      criterion stage once it walks), with omega reset so that omega D = S for the walk
#      handed on.  Only its walkers count.
# Heun at the paper's 0.4 ms.  Resumable: run it again and each stage continues from its
# checkpoint; a finished stage has a file 'done'.
# Environment: LEVELS (the pelvis spring's after the pull stage, which has it at 1:
# "0.7 0.5 0.35 0.25 0.15 0.08 0.04"), GEN_STAGE (400), EXTRA (30),
# GEN_TRANSVERSE (80: the transverse stage hands on its best after this many generations,
# walking or not; the trunk stage that follows searches the rotation pairs too),
# LOAD_OK (0.05), WALK_FRAC (0.33; empty for off: a stage that has walked also ends once
# one generation has this share of its population walking; session 6's stages handed on lone
# walkers, of which 1-2 of 12 perturbed copies walked),
# GEN_FINAL (3000), SEED (1), THREADS (0 = all cores), OUT (runs/acquire), CHUNK (10), STALL
# (60: generations without a better best before a stage restarts with twice the population),
# HIPS_STEP (0.1) and HIPS_MIN_STEP (0.02): the largest and smallest steps by which the hip
# and heading springs are taken away after the first half, TRACK_HIPS (2; empty for off: the
# --track-hips weight of the 3-D stages; a run whose stages so far had none, as acq41, first
# re-searches its last walked hips level with it, the stage hips-LEVEL-h, before its next
# step), SIGN_BOUNDS (1: the gains of each oscillator pair keep opposite signs; see below;
# runs started before session 5 had none), BALANCE_SIGNS (1: the hips' frontal and heading
# feedback gains keep the signs that restore, below; runs started before session 6 had
# none; it acts where start_frontal.par is written), ANKLE_SIGNS (1: the same for the ankle's
# feedback, below; it acts where start_sagittal.par is written), KNEE_SIGNS (1: the same for
# the stance knee's, alpha_36, below), HIP_SIGNS (1: the same for the stance hip's pelvis
# pitch terms, alpha_28 and 30, below; runs begun before session 7 had none), TRUNK_SIGNS
# (1: the same for the trunk's, below; it acts where start_sagittal.par and start_trunk.par
# are written), SIGMA (0.01: CMA-ES's initial step, normalized,
# of the stages up to the trunk one, and hips-HIPS_FIRST) and STEP_SIGMA (0.002: that of the
# hips steps and the stages after them, each of
# which starts from a walker of the level before; session 5 measured that at 0.01 none of 12
# copies of acq41's hips-0.675 walker stay up, at 0.003 two, at 0.001 ten; acq41 itself ran
# with 0.01 and no TRACK_HIPS: resume it with TRACK_HIPS= STEP_SIGMA=0.01 PULL_WITH_HIPS=0
# CYCLE_REF= HIPS_FIRST=0.5 to go on as it did), HIPS_FIRST (0: the hips steps start from
# the trunk stage's best; 0.5: a first stage takes half of the hip and heading springs away at
# once, as before session 5), PULL_WITH_HIPS (1: the pull goes step by step with the hip
# springs, below; 0: in one stage after them, as before session 5), PELVIS_WITH_HIPS (0: the
# share of the pelvis spring cut along with the hips steps, below), OFFSET_BOUNDS (1: the
# offsets of A8 bounded to their variables' range, below; it acts where start_sagittal.par
# is written), PELVIS_PITCH_OFF (1: the pelvis spring's pitch part goes after the
# sagittal stage, in a sagittal-p stage, below; 0 for the runs begun before session 7,
# whose later stages had it), TRANSVERSE_ALL (1: the transverse stage searches every
# parameter and must walk; 0: the 19 of the transverse DOF for GEN_TRANSVERSE generations,
# as before session 7; 0 for the runs begun before it), TRACK_PELVIS (10; empty for off: the --track-pelvis weight of
# the stages with the pitch part off: without it, acq56's and acq57's frontal walkers tilted
# their pelvis 42-43 deg back, measured walking 4-7 deg), TRUNK_ALL (1: the trunk stage searches every parameter; 0: the
# upper body's and the rotation pairs' only, as before session 7; it acts where
# start_trunk.par is written), CYCLE_REF (3 deg; empty
# for off: the --rank-cycle of the stages begun from here on: walks on a limit cycle rank
# first; the walkers of session 5 changed 7-23 deg RMS from one right heel strike to the next
# and fell soon after the 12 s they were evaluated), TRACK_WEIGHT (8),
# TRACK_SIGMA (0.6)
# and TRACK_LIMIT (0.1; empty for off): the shaping's --track-weight, --track-sigma and
# --track-limit (docs/search.md; session 4's acq41, whose frontal stage walked at generation
# 118 where the session-3 shaping, 2, 0.3 and off, had not at 130), MAX_TIME (12: the
# simulated seconds of each evaluation; a walk must not fall in them), THORAX_STEP (0.25;
# empty for off: the thorax spring goes in steps of at most this share, below) and
# THORAX_MIN_STEP (0.0625), FALL_PELVIS (30 deg; empty for off: from the frontal stage on, a
# pelvis tilted more than this from upright is a fall, in the runs whose frontal stage begins
# with it, below), TRACK_TRUNK (5; empty for off: the --track-trunk weight of the 3-D stages
# begun from here on), FALL_TWIST (15 deg; empty for off: from the transverse stage on, a
# lumbar rotation over this either way is a fall, in the runs whose transverse stage begins
# with it, below), ROTATION_START (1: the lumbar rotation pair's start at the transverse
# stage, below; 0 for the runs begun before session 9), PULL_SAGITTAL (0; 1: the pull goes
# in steps in the sagittal plane, after sagittal-p, below), PULL_STEP (0.25) and
# PULL_MIN_STEP (0.0625), FALL_STALL (0.25 m/s; empty for off: from the pull steps on, a
# pelvis that goes forward less than twice this in a 2 s window is a fall, in the runs whose
# pull steps begin with it, below), NO_PULL (1, since session 11: no pull in any stage, and
# FALL_STALL from the first stage on, in the runs begun with it, below; 0: the pull, as
# before), PITCH_STEP (0.25; empty for one stage: the pelvis spring's pitch part goes in
# steps of this in the sagittal plane, in the runs whose sagittal-p stage has not begun,
# below) and PITCH_MIN_STEP (0.0625), PITCH_HOLD (1, since session 12: the pitch steps go
# only to PITCH_HOLD_AT (0.75) of the pitch part, the rest goes at once and a pitch hold of
# the walker's own mean pitch moment and a damper takes its place, then goes in steps, in the
# runs begun with it, below; 0: the pitch steps all the way), HOLD_STEP (0.25),
# HOLD_MIN_STEP (0.0625), HOLD_DAMPING (50 N m s/rad, the hold's damper at its start),
# HOLD_SPREAD (empty: off; a share, since session 13: each hold step's starts on holds spread
# by that share of the moment the step takes away, --start-pitch-spread, below), TWIN (a
# weight, since session 14: the stages begun from then on search with the stability shaping
# --twin TWIN; 20 for the runs begun from now on, none for those begun before, unless given;
# set but empty: off; below), HOLD_DESCENT (empty: off; a share, since session 15: the hold
# goes in one stage, sagittal-hd, by optimize --hold-descent, in the runs whose hold steps
# have not begun, below), THORAX_DESCENT (empty: off; a share, since session 16: the thorax
# spring goes next, still in the sagittal plane, in one stage of descent, sagittal-td, and
# stays off from then on, in the runs whose frontal stage has not begun, below), NMS (the
# binary, build/nmsgait).
set -e
cd "$(dirname "$0")/.."
LEVELS=${LEVELS:-"0.7 0.5 0.35 0.25 0.15 0.08 0.04"}
GEN_STAGE=${GEN_STAGE:-400}
GEN_TRANSVERSE=${GEN_TRANSVERSE:-80}
EXTRA=${EXTRA:-30}
WALK_FRAC=${WALK_FRAC-0.33}  # set but empty: off
LOAD_OK=${LOAD_OK:-0.05}
GEN_FINAL=${GEN_FINAL:-3000}
SEED=${SEED:-1}
THREADS=${THREADS:-0}
OUT=${OUT:-runs/acquire}
CHUNK=${CHUNK:-10}
STALL=${STALL:-60}
HIPS_STEP=${HIPS_STEP:-0.1}
HIPS_MIN_STEP=${HIPS_MIN_STEP:-0.02}
TRACK_WEIGHT=${TRACK_WEIGHT:-8}
TRACK_SIGMA=${TRACK_SIGMA:-0.6}
TRACK_LIMIT=${TRACK_LIMIT-0.1}  # set but empty: off
TRACK_HIPS=${TRACK_HIPS-2}  # set but empty: off
TRACK_PELVIS=${TRACK_PELVIS-10}  # set but empty: off
SIGN_BOUNDS=${SIGN_BOUNDS:-1}
BALANCE_SIGNS=${BALANCE_SIGNS:-1}
ANKLE_SIGNS=${ANKLE_SIGNS:-1}
KNEE_SIGNS=${KNEE_SIGNS:-1}
HIP_SIGNS=${HIP_SIGNS:-1}
TRUNK_SIGNS=${TRUNK_SIGNS:-1}
PULL_WITH_HIPS=${PULL_WITH_HIPS:-1}
PELVIS_WITH_HIPS=${PELVIS_WITH_HIPS:-0}
OFFSET_BOUNDS=${OFFSET_BOUNDS:-1}
PELVIS_PITCH_OFF=${PELVIS_PITCH_OFF:-1}
TRUNK_ALL=${TRUNK_ALL:-1}
TRANSVERSE_ALL=${TRANSVERSE_ALL:-1}
HIPS_FIRST=${HIPS_FIRST:-0}
CYCLE_REF=${CYCLE_REF-3}  # set but empty: off
SIGMA=${SIGMA:-0.01}
STEP_SIGMA=${STEP_SIGMA:-0.002}
stage_sigma=$SIGMA  # the initial step of the stages started from here on
stage_hold=        # the pitch hold of the stages started from here on ("MOMENT DAMPING")
stage_spread=      # and the starts' spread about it (N m, --start-pitch-spread; empty: none)
MAX_TIME=${MAX_TIME:-12}
THORAX_STEP=${THORAX_STEP-0.25}  # set but empty: off
FALL_PELVIS=${FALL_PELVIS-30}  # set but empty: off
TRACK_TRUNK=${TRACK_TRUNK-5}  # set but empty: off
FALL_TWIST=${FALL_TWIST-15}  # set but empty: off
ROTATION_START=${ROTATION_START:-1}
PULL_SAGITTAL=${PULL_SAGITTAL:-0}
PULL_STEP=${PULL_STEP:-0.25}
PULL_MIN_STEP=${PULL_MIN_STEP:-0.0625}
FALL_STALL=${FALL_STALL-0.25}  # set but empty: off
NO_PULL=${NO_PULL:-1}
PITCH_STEP=${PITCH_STEP-0.25}  # set but empty: the pitch part in one stage, sagittal-p
PITCH_MIN_STEP=${PITCH_MIN_STEP:-0.0625}
PITCH_HOLD=${PITCH_HOLD:-1}
PITCH_HOLD_AT=${PITCH_HOLD_AT:-0.75}
HOLD_STEP=${HOLD_STEP:-0.25}
HOLD_MIN_STEP=${HOLD_MIN_STEP:-0.0625}
HOLD_DAMPING=${HOLD_DAMPING:-50}
HOLD_SPREAD=${HOLD_SPREAD-}  # set: the hold steps' starts on a spread of holds (below); empty: off
HOLD_DESCENT=${HOLD_DESCENT-}  # set: the hold in one stage of descent (below); empty: off
stage_descent=     # the hold's descent of the stages started from here on (empty: none)
stage_descent_of=  # and what it takes away (--descent-of; empty: the hold)
THORAX_DESCENT=${THORAX_DESCENT-}  # set: the thorax spring in a sagittal descent (below); empty: off
thorax_off=  # 1 once the thorax spring is gone in the sagittal plane (THORAX_DESCENT, below)
pull_off=  # 1 once the pull steps of the sagittal plane are behind, or with NO_PULL (below)
THORAX_MIN_STEP=${THORAX_MIN_STEP:-0.0625}
NMS=${NMS:-./build/nmsgait}  # a frozen copy keeps a long run on one binary
# the sign rules of the feedback gains follow each pair's orientation, which only the sign
# bounds on the lambdas keep for the rest of the run
if [ "$SIGN_BOUNDS" != 1 ] && { [ "$BALANCE_SIGNS" = 1 ] || [ "$ANKLE_SIGNS" = 1 ] ||
   [ "$KNEE_SIGNS" = 1 ] || [ "$HIP_SIGNS" = 1 ] || [ "$TRUNK_SIGNS" = 1 ]; }; then
  echo "acquire: BALANCE_SIGNS, ANKLE_SIGNS, KNEE_SIGNS, HIP_SIGNS and TRUNK_SIGNS need SIGN_BOUNDS=1 (set them to 0 too)" >&2
  exit 2
fi
mkdir -p "$OUT"
start=$(date +%s)
# With TWIN (a weight) every stage begun from then on searches with the stability shaping
# --twin TWIN (docs/search.md): the first start's twin, its initial speeds changed by 1e-6,
# earns TWIN points a second while it stays within 1 deg of the run, and no start walks
# unless the first walks with its twin to the end.  Every walker of the chains before
# session 14 was chaotic, the twin gone within 0.7-4.5 s (docs/acquisition.md, "Session 14"):
# walks that lasted the horizon by luck, whose robustness no step of a continuation could
# build on; searched with the twin, acq67's first sagittal walker became a stable gait in 18
# generations, and the pitch steps after it handed on stable walkers too.  Not given, it is 20 in a run begun now
# (no sagittal stage yet) and off in one begun before; the file twin keeps it for the run,
# so that a resume without TWIN goes on with it (once marked, a run keeps its weight: TWIN
# then changes nothing; a stage's own weight is in its checkpoint).
if [ -z "${TWIN+set}" ]; then
  TWIN=
  [ -d "$OUT/sagittal" ] || TWIN=20
fi
# num_in VALUE HI: VALUE is a plain number in (0, HI]
num_in() { awk -v v="$1" -v h="$2" 'BEGIN { exit !(v ~ /^[0-9]*[.]?[0-9]+$/ && v > 0 && v <= h) }'; }
if [ -n "$TWIN" ] && ! num_in "$TWIN" 100; then
  echo "acquire: TWIN '$TWIN' is not a weight in (0, 100] (empty: off)" >&2
  exit 2
fi
if [ -n "$TWIN" ] && [ ! -f "$OUT/twin" ]; then echo "$TWIN" > "$OUT/twin"; fi
twin=
[ -f "$OUT/twin" ] && twin=$(cat "$OUT/twin")
if [ -n "$HOLD_DESCENT" ] && ! num_in "$HOLD_DESCENT" 1; then
  echo "acquire: HOLD_DESCENT '$HOLD_DESCENT' is not a share in (0, 1] (empty: off)" >&2
  exit 2
fi
if [ -n "$THORAX_DESCENT" ] && ! num_in "$THORAX_DESCENT" 1; then
  echo "acquire: THORAX_DESCENT '$THORAX_DESCENT' is not a share in (0, 1] (empty: off)" >&2
  exit 2
fi

# the generation of a run's first walk (best score >= 1000), or nothing
first_walk() { awk -F, 'NR > 1 && $3 >= 1000 { print $1; exit }' "$1/history.csv"; }
done_gens() { tail -n 1 "$1/history.csv" | cut -d, -f1; }
# the share of the hold a descent's best walked on (DIR/best.hold; 1 before it is written)
hold_left() { awk '$1 == "share" { s = $2 + 0 } END { printf "%g", s == "" ? 1 : s }' "$1/best.hold" 2>/dev/null || echo 1; }
# and whether it is none (below 1e-9)
hold_none() { awk -v s="$(hold_left "$1")" 'BEGIN { exit !(s < 1e-9) }'; }
# a number field of a summary.json, or nothing
json_field() { sed -n "s/.*\"$2\":[[:space:]]*\([-0-9.eE+]*\).*/\1/p" "$1" 2>/dev/null || true; }
# search_run PAR LEVEL HOLD PARTS_OFF OUT [OPTION...]: a run of PAR as the search evaluates
# it (MAX_TIME and the search's fall criteria; OPTIONs: a stage's own criteria), into OUT
search_run() {
  sr_par=$1 sr_level=$2 sr_hold=$3 sr_parts=$4 sr_out=$5
  shift 5
  $NMS simulate --params "$sr_par" --assist "$sr_level" --assist-off "$sr_parts" --hold "$sr_hold" \
    --duration "$MAX_TIME" --fall-height 0.8 "$@" \
    --fall-tilt 45 --fall-yaw 45 --fall-flight 0.05 --out "$sr_out" > /dev/null 2>&1
}
# the mean aid load of a run's best (a re-run of best.par, as evaluated, into DIR/best-run)
best_load() { # DIR LEVEL sagittal|frontal|3d [PARTS_OFF]
  hold=none
  [ "$3" = sagittal ] && hold=sagittal
  [ "$3" = frontal ] && hold=transverse
  search_run "$1/best.par" "$2" "$hold" "${4:-none}" "$1/best-run" $(fall_opts "$1") || return 0
  json_field "$1/best-run/summary.json" assist_mean_load
}
# set_param PAR NAME VALUE: PAR with the parameter NAME set to VALUE
set_param() { awk -v n="$2" -v v="$3" '$1 == n { $2 = v } { print }' "$1"; }

# the pelvis, twist and stall criteria of a stage (the files fall_pelvis, fall_twist and
# fall_stall record that it has them), as options
fall_opts() {
  [ -f "$1/fall_pelvis" ] && echo "--fall-pelvis $(cat "$1/fall_pelvis")"
  [ -f "$1/fall_twist" ] && echo "--fall-twist $(cat "$1/fall_twist")"
  [ -f "$1/fall_stall" ] && echo "--fall-stall $(cat "$1/fall_stall")"
  # and its pitch hold (the file pitch_hold: the moment and the damper)
  [ -f "$1/pitch_hold" ] &&
    echo "--assist-pitch-moment $(cut -d' ' -f1 "$1/pitch_hold") --assist-pitch-damping $(cut -d' ' -f2 "$1/pitch_hold")"
  return 0
}

# a run's best score so far, and: STAGE_DIR becomes DIR if DIR's best beats STAGE_DIR's (a
# restart samples around the old best and may never score as well as it did)
best_score() { tail -n 1 "$1/history.csv" | cut -d, -f3; }
keep_better() {
  if awk -v a="$(best_score "$1")" -v b="$(best_score "$STAGE_DIR")" 'BEGIN { exit !(a > b) }'; then
    STAGE_DIR=$1
  fi
}
# the most candidates of one generation that walked, as a share of the population
walk_share() { awk -F, 'NR == 2 { p = $2 } NR > 1 && $6 > m { m = $6 } END { if (p > 0) printf "%g", m / p; else print 0 }' "$1/history.csv"; }
# twice a run's population (its evaluations after generation 1)
double_pop() { awk -F, 'NR == 2 { print 2 * $2 }' "$1/history.csv"; }
# the generation at which a run's best score last changed
last_gain() { awk -F, 'NR > 1 { if ($3 != b) { b = $3; g = $1 } } END { print g }' "$1/history.csv"; }

# stage NAME START.par LEVEL MAX_GENERATIONS STOP_AFTER_WALK [sagittal|frontal|3d] [POPULATION]
#       [PARTS_OFF: the parts of the aid switched off, --assist-off; default none]
# STOP_AFTER_WALK: 1, the stage ends once it walks (see below) and the script stops if it has
# not walked by MAX_GENERATIONS; 2, the same, but at MAX_GENERATIONS its best goes on
# whether or not it walked (and it does not restart); 3, the same as 1, but a stage whose
# restart stalls too (below), or that has not walked by MAX_GENERATIONS, gives up: it is
# marked 'gave_up' and returns 1, and the caller takes a smaller step; 4, the hold's descent
# (stage_descent): the stage ends once its best walked on none of the hold (DIR/best.hold),
# does not restart, and the script stops at MAX_GENERATIONS; 0, it runs MAX_GENERATIONS.
# Sets STAGE_DIR to the directory whose best.par is the stage's result.  A stage whose best has
# not improved for STALL generations without a walk restarts from its best with twice the
# population (as IPOP-CMA-ES does), in NAME-r: a larger population copes better with a rugged,
# noisy landscape.
stage() {
  local dir w g l next pop rc hips pelv trk first dn
  dir=$OUT/$1
  if [ -f "$dir/restarted_to" ]; then
    rc=0
    stage "$(cat "$dir/restarted_to")" "$dir/best.par" "$3" "$4" "$5" "$6" \
      "$(double_pop "$dir")" "$8" || rc=1
    keep_better "$dir"
    return $rc
  fi
  STAGE_DIR=$dir
  [ -f "$dir/gave_up" ] && return 1
  [ -f "$dir/done" ] && return 0
  if [ ! -f "$dir/checkpoint" ]; then
    # the hip shaping is for the 3-D stages (the others hold the hip rotation); the file
    # track_hips records that a stage has it
    hips=
    [ "${6:-3d}" = 3d ] && hips=$TRACK_HIPS
    # the pelvis shaping goes with the pelvis spring's pitch part off, or a share of it (the
    # pitch steps, PITCH_STEP)
    pelv=
    case ",${8:-none}," in *,pelvis_pitch,* | *,pelvis_pitch=*) pelv=$TRACK_PELVIS ;; esac
    # the trunk shaping for the 3-D stages (the lumbar rotation is held before them)
    trk=
    [ "${6:-3d}" = 3d ] && trk=$TRACK_TRUNK
    # the pelvis criterion from the frontal stage on, in a run whose frontal stage began with it
    if [ -n "$fall_pelvis" ]; then mkdir -p "$dir"; echo "$fall_pelvis" > "$dir/fall_pelvis"; fi
    # and the twist criterion from the transverse stage on, in a run whose transverse stage
    # began with it
    if [ -n "$fall_twist" ]; then mkdir -p "$dir"; echo "$fall_twist" > "$dir/fall_twist"; fi
    # and the stall criterion from the pull steps on, in a run whose pull steps began with it
    if [ -n "$fall_stall" ]; then mkdir -p "$dir"; echo "$fall_stall" > "$dir/fall_stall"; fi
    # and the pitch hold of the hold steps (stage_hold: "MOMENT DAMPING")
    if [ -n "$stage_hold" ]; then mkdir -p "$dir"; echo "$stage_hold" > "$dir/pitch_hold"; fi
    # and the starts' spread about it (HOLD_SPREAD)
    if [ -n "$stage_spread" ]; then mkdir -p "$dir"; echo "$stage_spread" > "$dir/start_pitch_spread"; fi
    first=$CHUNK
    [ "$first" -gt "$4" ] && first=$4
    $NMS optimize --params "$2" --algorithm cmaes --sigma "$stage_sigma" --assist "$3" --stage "${6:-3d}" \
      --assist-off "${8:-none}" --max-time "$MAX_TIME" \
      --track data/gait-reference/kinematics.csv --track-cycle 1.1 --track-weight "$TRACK_WEIGHT" \
      --track-sigma "$TRACK_SIGMA" ${TRACK_LIMIT:+--track-limit "$TRACK_LIMIT"} \
      ${hips:+--track-hips "$hips"} ${pelv:+--track-pelvis "$pelv"} ${trk:+--track-trunk "$trk"} \
      ${fall_pelvis:+--fall-pelvis "$fall_pelvis"} ${fall_twist:+--fall-twist "$fall_twist"} \
      ${fall_stall:+--fall-stall "$fall_stall"} \
      ${stage_hold:+--assist-pitch-moment "${stage_hold% *}" --assist-pitch-damping "${stage_hold#* }"} \
      ${stage_spread:+--start-pitch-spread "$stage_spread"} \
      ${CYCLE_REF:+--rank-cycle "$CYCLE_REF"} ${twin:+--twin "$twin"} \
      ${stage_descent:+--hold-descent "$stage_descent"} ${stage_descent_of:+--descent-of "$stage_descent_of"} --starts 3 \
      ${7:+--population "$7"} --seed "$SEED" --generations "$first" --threads "$THREADS" \
      --out "$dir" || { echo "acquire: stage $1 failed to start"; exit 1; }
    if [ -n "$hips" ]; then echo "$hips" > "$dir/track_hips"; fi
  fi
  while :; do
    g=$(done_gens "$dir")
    w=$(first_walk "$dir")
    if [ "$5" != 2 ] && [ "$5" != 4 ] && [ -z "$w" ] && [ $((g - $(last_gain "$dir"))) -ge "$STALL" ]; then
      if [ "$5" = 3 ] && [ "${1%-r}" != "$1" ]; then
        echo "acquire: stage $1 stalled at generation $g without a walk; giving up on this step"
        touch "$dir/gave_up"
        return 1
      fi
      pop=$(double_pop "$dir")
      if [ "$pop" -le 512 ]; then
        echo "acquire: stage $1 stalled at generation $g; restarting from its best with population $pop"
        echo "$1-r" > "$dir/restarted_to"
        touch "$dir/done"
        rc=0
        stage "$1-r" "$dir/best.par" "$3" "$4" "$5" "$6" "$pop" "$8" || rc=1
        keep_better "$dir"
        return $rc
      fi
    fi
    # the hold's descent: done once its best walked on none of the hold
    if [ "$5" = 4 ] && [ -n "$w" ] && hold_none "$dir"; then break; fi
    if [ "$5" != 0 ] && [ "$5" != 4 ] && [ -n "$w" ]; then
      [ "$g" -ge $((w + EXTRA)) ] && break
      # the population walks, not one lone candidate: hand on
      [ -n "$WALK_FRAC" ] && awk -v s="$(walk_share "$dir")" -v f="$WALK_FRAC" 'BEGIN { exit !(s >= f) }' && break
      l=$(best_load "$dir" "$3" "${6:-3d}" "${8:-none}")
      [ -n "$l" ] && awk -v l="$l" -v ok="$LOAD_OK" 'BEGIN { exit !(l < ok) }' && break
    fi
    # a stage that has not walked does not hand its best to a weaker level
    if [ "$g" -ge "$4" ]; then
      if [ "$5" = 3 ] && [ -z "$w" ]; then
        echo "acquire: stage $1 found no walk in $g generations; giving up on this step"
        touch "$dir/gave_up"
        return 1
      fi
      if [ "$5" = 4 ]; then
        dn="the hold"
        [ -n "$stage_descent_of" ] && dn="the $stage_descent_of spring"
        echo "acquire: stage $1 ($dn's descent) had its best on a share $(hold_left "$dir") of $dn after $g generations; stopping (raise GEN_STAGE and run again to continue it)"
        exit 1
      fi
      [ "$5" = 1 ] && [ -z "$w" ] && { echo "acquire: stage $1 (assist $3) found no walk in $g generations; stopping (raise GEN_STAGE and run again to continue it)"; exit 1; }
      break
    fi
    next=$((g + CHUNK))
    [ "$next" -gt "$4" ] && next=$4
    $NMS optimize --resume "$dir" --generations "$next" --threads "$THREADS" ||
      { echo "acquire: stage $1 failed at generation $g"; exit 1; }
  done
  echo "acquire: stage $1 (assist $3): $(done_gens "$dir") generations, first walk at generation ${w:-none}, best's aid load ${l:-?}"
  touch "$dir/done"
}

# cut_steps NAME MAX_STEP MIN_STEP PARTS_FN WHAT [BEFORE_FN]: takes a share of the aid away in
# steps, from the share `reached` to 1 (or to `cut_until`, if set), each step a stage NAME-CUT
# (mode 3, held DOF as
# `cut_mode`: 3d unless set) from `prev` with
# the parts `PARTS_FN CUT` off (BEFORE_FN runs before each, with `cut` set); after a step that
# walked, `prev` is its best, `reached` its cut and the step doubles (up to MAX_STEP); after
# one that gave up, the step halves, and below MIN_STEP the script stops, naming WHAT.
cut_steps() {
  step=$2
  if ! awk -v s="$step" 'BEGIN { exit !(s > 0) }'; then
    echo "acquire: $5: the step '$step' is not a share > 0"
    exit 1
  fi
  cs_until=${cut_until:-1}
  cs_seen=
  while awk -v r="$reached" -v u="$cs_until" 'BEGIN { exit !(r < u) }'; do
    cut=$(awk -v r="$reached" -v s="$step" -v u="$cs_until" \
      'BEGIN { c = r + s; if (c > u - 0.001) c = u; printf "%g", c }')
    [ -n "${6:-}" ] && "$6"
    # a share the steps come to again from further on (a step halves after a give-up, so only
    # the last share, cs_until, comes again) is tried again under another name: it would
    # otherwise stay given up, and a run that had once failed the whole last step could never
    # reach it.  From the same share as before (a capped step halved) it is the same stage,
    # given up.  A rerun replays the same shares in the same order (cs_seen: SHARE@REACHED).
    cs_name=$1-$cut
    case " $cs_seen " in
      *" $1-$cut@$reached "*) ;;
      *" $1-$cut@"*) cs_name=$1-$cut-from-$reached ;;
    esac
    cs_seen="$cs_seen $1-$cut@$reached"
    if stage "$cs_name" "$prev" 1 "$GEN_STAGE" 3 "${cut_mode:-3d}" "" "$("$4" "$cut")"; then
      prev=$STAGE_DIR/best.par
      reached=$cut
      step=$(awk -v s="$step" -v m="$2" 'BEGIN { s *= 2; if (s > m) s = m; printf "%g", s }')
    else
      step=$(awk -v s="$step" 'BEGIN { printf "%g", s / 2 }')
      if awk -v s="$step" -v m="$3" 'BEGIN { exit !(s < m) }'; then
        echo "acquire: $5 could not go below a share of $reached cut (the step fell below $3); stopping"
        exit 1
      fi
    fi
  done
}

if [ ! -f "$OUT/start.par" ]; then
  ./build/reference_init --phase 0 --speed 1.2 --params params/taga.par --fit data/gait-reference \
    --write "$OUT/fit.par"
  { grep -v '^omega ' "$OUT/fit.par"; echo "omega 4e-22"; } > "$OUT/start.par"
fi
# With PELVIS_PITCH_OFF (1), the pitch part of the aid's pelvis tilt spring (src/assist.h) is
# off after the sagittal stage (from the stage sagittal-p on, below): acq53's sagittal walker
# walks 12 s in the sagittal plane with no pelvis spring at all, but its frontal walker,
# searched with the whole spring, fell in 1.9 s once the pitch part went, its trunk walker in
# 0.4 s and its hips-0.2 one in 0.3 s (the thorax toppling; the pitch part carried 0.10 body
# weights, 67 N m, of its 0.32): every 3-D stage learnt to lean on it, and it was the cliff
# at the end of every chain.  Without it the frontal stage walked at generation 94 (acq57,
# from acq53's sagittal walker) and 58 (acq56); acq53's, with it, at 141.  The roll part stays
# to the pelvis levels.  pp PARTS: PARTS with the pitch part off when asked, unless named (a
# share of it: the pitch steps, PITCH_STEP).
pp() {
  pp_parts=${1:-none}
  if [ "$PELVIS_PITCH_OFF" = 1 ]; then
    case ",$pp_parts," in
      *,pelvis_pitch,* | *,pelvis_pitch=*) ;;
      ,none,) pp_parts=pelvis_pitch ;;
      *) pp_parts="$pp_parts,pelvis_pitch" ;;
    esac
  fi
  # and the thorax spring, once it is gone in the sagittal plane (THORAX_DESCENT), wholly
  if [ "$thorax_off" = 1 ]; then
    case ",$pp_parts," in
      *,thorax,*) ;;
      *,thorax=*) pp_parts=$(echo ",$pp_parts," | sed 's/,thorax=[^,]*,/,thorax,/; s/^,//; s/,$//') ;;
      ,none,) pp_parts=thorax ;;
      *) pp_parts="thorax,$pp_parts" ;;
    esac
  fi
  # and the pull, once the sagittal pull steps are behind (PULL_SAGITTAL), unless named
  if [ "$pull_off" = 1 ]; then
    case ",$pp_parts," in
      *,pull,* | *,pull=*) ;;
      ,none,) pp_parts=pull ;;
      *) pp_parts="$pp_parts,pull" ;;
    esac
  fi
  echo "$pp_parts"
}
# first the sagittal plane (frontal and transverse DOF held exactly), with the full aid; the 45
# parameters that act only on the held DOF (the lumbar bending and rotation pairs, the hip
# ab/adduction and rotation pairs, their feedback terms, the foot-roll and yaw terms) are
# fixed there, so that the search does not spend its steps on dimensions without effect
# With OFFSET_BOUNDS (1), the four offsets of A8, which share the gains' default bounds
# [-50, 50] though they are angles and a distance, are bounded to the range their variable
# spans: alpha_24 and alpha_35 (thigh angle, inside the cubic terms of the hip and knee) to
# +-0.5 rad, alpha_48 (lateral foot placement) to +-0.15 m, alpha_57 (the elbow's set angle,
# -q20) to [-2.2, 0] rad.  Left at [-50, 50], a step of 0.01 of the range is 1 rad or 1 m, and
# acq53's sagittal search took alpha_24 from 0 to 2.32 rad (the cubic then a constant drive
# and a gain) and its frontal one alpha_48 to 3.4 m (the alpha_47 term a constant); runs begun
# before session 7 had none.
# With SIGN_BOUNDS (1), each oscillator pair stays a half-centre that can drive its DOF both
# ways: the two gains lambda of a pair (A7, distinct k = 2j-1, 2j) are bounded to opposite
# signs, those of the start (the fit's; where the odd one is 0, the even one's opposite):
# [0, 200] or [-200, 0].  Without the bounds, acq41's search had turned 7 of the 11 pairs into
# one-way drives by hips-0.5 (both gains of one sign: knees, ankles, hip rotation, shoulders,
# lumbar flexion), held against the joint limits and the aid's springs (docs/acquisition.md,
# "Session 5").
# With ANKLE_SIGNS (1), the gains of the ankle's feedback (A8, feed_15/21) keep the signs
# that give its stance and swing their measured actions (docs/acquisition.md, "Session 6";
# tests/test_balance_signs.c): with the ankle pair oriented as the fit gives it (lambda_15 >
# lambda_16: a feed_15 > 0 drives dorsiflexion), a positive alpha_38, 39, 40 plantarflexes
# the stance ankle as the thigh and shank tilt forward over it (push-off), a positive
# alpha_42 is a stance plantarflexion bias and a positive alpha_43 a swing dorsiflexion one
# (toe clearance): A8's printed signs with positive gains.  Left free, acq51's sagittal
# search took alpha_38 -3.0 and alpha_42 -3.3 (then -6.2 and -8.3 by hips-0.1): its ankle
# pair never alternated (the dorsiflexion neuron on 100 % of a 30 s walk, the plantarflexion
# one never), so its walkers had no push-off and were propelled by the aid's pull.  A start
# value of the wrong sign or 0 becomes 0.5 of the right sign.
# With KNEE_SIGNS (1), alpha_36 (the stance knee's angle, feed_13) is bounded to the sign of a
# stretch reflex: with the fit's knee orientation (lambda_13 < lambda_14: a feed_13 > 0
# extends), a positive alpha_36 extends a flexed stance knee and flexes a hyperextended one.
# Left free, the three chains' sagittal walkers all took it negative (acq41 -3.1, acq50 -9.3,
# acq51 -4.0): a positive feedback that locks the stance knee on its hyperextension limit
# (-20 deg, the limits carrying 75 N m on average in acq51's frontal walker).
# With HIP_SIGNS (1), alpha_28 and alpha_30 (the pelvis's pitch and its rate, through the
# stance hip, feed_11/17) are bounded to the signs that bring the pelvis back upright: with
# the fit's hip orientation (lambda_11 > lambda_12: a feed_11 > 0 flexes), positive, A8's
# printed signs.  Left free, every chain took one of the two of the other sign (acq53's
# sagittal walker alpha_28 -5.9, acq51's hips-0.1 one alpha_30 -3.8, acq54's frontal one
# alpha_30 -0.3), as the aid's pelvis spring did their work.
# gain_signs PAR SPEC...: PAR with each gain of SPEC bounded to one sign ([0, 50] or [-50, 0])
# and a start of the wrong sign or 0 set to 0.5 of the right one.  A SPEC item "alpha_N:A<B"
# takes the positive sign when lambda_A < lambda_B (the pair's orientation in PAR), else the
# negative; bounds lines PAR had for these gains are replaced.  PAR is read twice (its
# lambdas first); a lambda missing from it is an error.
gain_signs() {
  gs_file=$1; shift
  awk -v spec="$*" -v file="$gs_file" '
    BEGIN { n = split(spec, it, " ")
      for (k = 1; k <= n; k++) { split(it[k], a, ":"); split(a[2], ab, "<")
        name[k] = a[1]; la[k] = "lambda_" ab[1]; lb[k] = "lambda_" ab[2] } }
    FNR == NR { if ($1 ~ /^lambda_[0-9]+$/) l[$1] = $2; next }
    FNR == 1 { for (k = 1; k <= n; k++) {
        if (!(la[k] in l) || !(lb[k] in l)) {
          printf "acquire: %s: no %s or %s line, which the sign of %s follows\n", file, la[k], lb[k], name[k] > "/dev/stderr"
          bad = 1; exit 1 }
        sgn[name[k]] = l[la[k]] < l[lb[k]] ? 1 : -1 } }
    $1 == "bounds" && ($2 in sgn) { next }
    ($1 in sgn) { if ($2 * sgn[$1] <= 0) $2 = 0.5 * sgn[$1] }
    { print }
    END { if (bad) exit 1
      for (k = 1; k <= n; k++) print "bounds " name[k] (sgn[name[k]] > 0 ? " 0 50" : " -50 0") }' \
    "$gs_file" "$gs_file"
}
# With TRUNK_SIGNS (1), the trunk's feedback gains (A8, feed_1 to feed_9) keep the signs that
# bring its segments back upright and its joints back to neutral, damped (tests/
# test_balance_signs.c): with a trunk pair oriented as the fit sets it (lambda_odd 2 >
# lambda_even -2: a feed > 0 drives the DOF positive), alpha_1-4 (lateral bending, the
# spine's lateral lean), alpha_7 (lumbar rotation) and alpha_10 (the thorax's heading,
# through the lumbar rotation; since session 7) positive, alpha_11-22 (the lumbar and
# thorax flexion: segment pitch, joint angle and their rates, printed with + in A8)
# negative.  Until the trunk stage the aid's thorax spring holds the trunk, and acq51's
# sagittal walker had 6 of these 12 flexion gains of the other sign; without the spring,
# acq53's frontal walker falls in 0.31 s (the thorax past 45 deg).  It acts where
# start_sagittal.par and start_trunk.par are written.
trunk_bounds() { # PAR: it, with the trunk's gains bounded as asked
  if [ "$TRUNK_SIGNS" = 1 ]; then
    gain_signs "$1" alpha_1:2\<1 alpha_2:2\<1 alpha_3:2\<1 alpha_4:2\<1 alpha_7:4\<3 alpha_10:4\<3 \
      alpha_11:5\<6 alpha_12:5\<6 alpha_13:5\<6 alpha_14:5\<6 alpha_15:7\<8 alpha_16:7\<8 \
      alpha_17:7\<8 alpha_18:7\<8 alpha_19:9\<10 alpha_20:9\<10 alpha_21:9\<10 alpha_22:9\<10
  else cat "$1"; fi
}
ankle_bounds() { # PAR: it, with the ankle's, the knee's and the hip's gains bounded as asked
  set --  "$1" $([ "$ANKLE_SIGNS" = 1 ] && echo alpha_38:16\<15 alpha_39:16\<15 alpha_40:16\<15 \
    alpha_42:16\<15 alpha_43:16\<15) $([ "$KNEE_SIGNS" = 1 ] && echo alpha_36:13\<14) \
    $([ "$HIP_SIGNS" = 1 ] && echo alpha_28:12\<11 alpha_30:12\<11)
  if [ $# -gt 1 ]; then gain_signs "$@"; else cat "$1"; fi
}
if [ ! -f "$OUT/start_sagittal.par" ]; then
  { ankle_bounds "$OUT/start.par" > "$OUT/start_sagittal.par.signs"
    trunk_bounds "$OUT/start_sagittal.par.signs"
    rm -f "$OUT/start_sagittal.par.signs"
    for n in 1 2 3 4 17 18 19 20; do echo "fixed tau_$n"; echo "fixed tau2_$n"; echo "fixed lambda_$n"; done
    for n in 1 2 3 4 5 6 7 8 9 10 41 44 45 46 47 48 49 50 51 52 55; do echo "fixed alpha_$n"; done
    if [ "$OFFSET_BOUNDS" = 1 ]; then
      echo "bounds alpha_24 -0.5 0.5"; echo "bounds alpha_35 -0.5 0.5"
      echo "bounds alpha_48 -0.15 0.15"; echo "bounds alpha_57 -2.2 0"
    fi
    if [ "$SIGN_BOUNDS" = 1 ]; then
      awk '$1 ~ /^lambda_[0-9]+$/ { v[substr($1, 8) + 0] = $2 }
        END { for (j = 1; j <= 11; j++) {
                o = v[2 * j - 1]; e = v[2 * j]; s = (o > 0 || (o == 0 && e <= 0)) ? 1 : -1
                if (s > 0) { print "bounds lambda_" 2 * j - 1 " 0 200"; print "bounds lambda_" 2 * j " -200 0" }
                else { print "bounds lambda_" 2 * j - 1 " -200 0"; print "bounds lambda_" 2 * j " 0 200" } } }' \
        "$OUT/start.par"
    fi
  } > "$OUT/start_sagittal.par.tmp"
  mv "$OUT/start_sagittal.par.tmp" "$OUT/start_sagittal.par"
fi
# With NO_PULL (1, the default since session 11; 0, the pull as before) the aid has no pull
# at all, from the sagittal stage on, and the stall criterion (FALL_STALL, below) holds from
# that stage on too: every walker of the chains with the pull leaned on it (acq64's
# sagittal-pull-0.75 walker, at 0.50 m/s, has a mean horizontal ground force of -30 N
# against the pull's +30 N, its ankles at -72 to +37 deg and its knees locked at -16 deg; it
# falls backward in 1.3 s without the rest of the pull), and the sagittal stage, searched
# with the pull, built its gait around it.  Without it, the sagittal stages of acq66 and
# acq67 (seeds 11, 12) walked from all three starts after 4 488 and 6 052 candidates
# (docs/acquisition.md, "Session 11").  Only in a run whose sagittal stage begins with it
# (the file no_pull); with it PULL_SAGITTAL has nothing to do.
if [ "$NO_PULL" = 1 ] && [ ! -d "$OUT/sagittal" ]; then touch "$OUT/no_pull"; fi
if [ -f "$OUT/no_pull" ]; then
  pull_off=1
  if [ -n "$FALL_STALL" ] && [ ! -f "$OUT/fall_stall" ]; then echo "$FALL_STALL" > "$OUT/fall_stall"; fi
fi
fall_stall=
[ -f "$OUT/fall_stall" ] && fall_stall=$(cat "$OUT/fall_stall")
stage sagittal "$OUT/start_sagittal.par" 1 "$GEN_STAGE" 1 sagittal "" \
  "$([ "$pull_off" = 1 ] && echo pull || echo none)"
# With PELVIS_PITCH_OFF the pitch part goes first in the sagittal plane, a step from the
# sagittal walker (STEP_SIGMA), in the stage sagittal-p (acq56's sagittal walker, searched with
# it, fell in 0.47 s without it; acq53's walked on); a run whose frontal stage began without
# this stage goes on without it.
# With PITCH_STEP (0.25, since session 11; empty: one stage) it goes in steps, as the thorax
# spring does (stages sagittal-p-CUT, the step halving down to PITCH_MIN_STEP after a step
# that gives up), in the runs whose sagittal-p stage has not begun (the file pitch_steps):
# acq66's sagittal walker without the pull leans on the pitch part more than on the rest of
# the aid (0.079 of 0.11 body weights); of its three starts two walk the 12 s with a quarter
# of it cut, one with half, none with three quarters (4.0 s at most), and without it all fall
# within 0.7 s, and its sagittal-p stage found no walk in 156 generations (docs/
# acquisition.md, "Session 11").
# With PITCH_HOLD (1, since session 12) the pitch steps go only to PITCH_HOLD_AT of the
# pitch part; then the rest of it goes at once, and in its place a pitch hold
# (--assist-pitch-moment, --assist-pitch-damping): a constant moment, the walker's own mean
# pitch moment from the pitch part (measured once, the file pitch_hold_moment), and a damper
# of HOLD_DAMPING, in the stage sagittal-h-0; then the hold goes in steps (stages
# sagittal-h-CUT, the moment and the damper at 1 - CUT, the step halving down to
# HOLD_MIN_STEP after a step that gives up).  The spring's stiffness let the walkers lean
# back onto it as it went: acq66's and acq67's sagittal walkers leaned back from 3 to 14 deg
# over the pitch steps and drew 57-85 N m from it at each (a static moment: its mean is its
# mean magnitude), and without its last quarter they tip back within 1.5 s.  acq67's with a
# quarter left walks 12 s from its three starts on a hold of 59 N m and 50 N m s/rad and no
# spring, and the time its starts last grows with the moment; its sagittal walker, with the
# whole spring, lasts 4-9 s on its hold, acq66's 1-2 s (docs/acquisition.md, "Session 12").
# The file pitch_hold holds the share of the pitch part the steps go to, in the runs begun
# with it (PITCH_HOLD_AT); a run of the pitch steps switches to the hold from a step by
# writing that step's share there.
if [ "$PELVIS_PITCH_OFF" = 1 ] && [ "$PITCH_HOLD" = 1 ] && [ -n "$PITCH_STEP" ] &&
   [ ! -d "$OUT/sagittal-p" ] && [ ! -f "$OUT/pitch_steps" ] && [ ! -f "$OUT/start_frontal.par" ] &&
   [ ! -f "$OUT/pitch_hold" ]; then
  echo "$PITCH_HOLD_AT" > "$OUT/pitch_hold"
fi
if [ "$PELVIS_PITCH_OFF" = 1 ] && [ -n "$PITCH_STEP" ] && [ ! -d "$OUT/sagittal-p" ] &&
   [ ! -f "$OUT/start_frontal.par" ]; then
  touch "$OUT/pitch_steps"
fi
pitch_parts() { pp "pelvis_pitch=$1"; }
hold_parts() { pp pelvis_pitch; }
# the hold at the share cut of the step about to start (cut_steps' cut): none at 1; and, in a
# run with the spread (the file hold_spread), the starts' spread about it: that share of the
# moment this step takes away (cut - reached)
hold_at() {
  stage_hold=$(awk -v m="$hold_moment" -v c="$HOLD_DAMPING" -v s="$cut" \
    'BEGIN { if (s < 1) printf "%.6g %.6g", m * (1 - s), c * (1 - s) }')
  stage_spread=
  [ -n "$hold_spread" ] && stage_spread=$(awk -v f="$hold_spread" -v m="$hold_moment" -v s="$cut" \
    -v r="$reached" 'BEGIN { d = f * m * (s - r); if (d > 0) printf "%.6g", d }')
  return 0
}
# the share the pitch steps go to: that of pitch_hold in a run with the hold, else all of it
hold_from=
[ "$PELVIS_PITCH_OFF" = 1 ] && [ -f "$OUT/pitch_hold" ] && hold_from=$(cat "$OUT/pitch_hold")
# With HOLD_SPREAD (a share; off by default) the hold steps begun from then on evaluate their
# starts on a spread of holds (--start-pitch-spread): 0, +D and -D N m about the step's
# moment, D = HOLD_SPREAD times the moment the step takes away, so that a step's walker walks
# on a hold a little weaker and stronger too.  The hold walkers of session 12 were tuned to
# their aid: acq69's 0.875 walker (7.3 N m) walks 12 s from its three starts, but on 3.7 N m
# for 2.1-7.3 s and on 11 N m one start falls at 5.8 s (docs/acquisition.md, "Session 13").
# The file hold_spread keeps it for the run.
if [ -n "$hold_from" ] && [ -n "$HOLD_SPREAD" ] && [ ! -f "$OUT/hold_spread" ]; then
  echo "$HOLD_SPREAD" > "$OUT/hold_spread"
fi
hold_spread=
[ -f "$OUT/hold_spread" ] && hold_spread=$(cat "$OUT/hold_spread")
if [ "$PELVIS_PITCH_OFF" = 1 ] && { [ -f "$OUT/pitch_steps" ] || [ -n "$hold_from" ]; }; then
  if [ "${hold_from:-1}" != 0 ]; then
    # (done already in a run switched to the hold; PITCH_STEP empty there: one step)
    prev=$STAGE_DIR/best.par
    reached=0
    stage_sigma=$STEP_SIGMA
    cut_mode=sagittal
    cut_until=$hold_from
    cut_steps sagittal-p "${PITCH_STEP:-$hold_from}" "$PITCH_MIN_STEP" pitch_parts \
      "the pelvis spring's pitch part"
    cut_until=
    cut_mode=
    stage_sigma=$SIGMA
  fi
  if [ -n "$hold_from" ]; then
    if [ ! -f "$OUT/pitch_hold_moment" ]; then
      search_run "$STAGE_DIR/best.par" 1 sagittal "$(pitch_parts "$hold_from")" "$OUT/pitch_hold_run" \
        $(fall_opts "$STAGE_DIR") || true
      hold_moment=$(json_field "$OUT/pitch_hold_run/summary.json" assist_mean_pitch_moment_Nm)
      if [ -z "$hold_moment" ]; then
        echo "acquire: could not measure the pitch moment of $STAGE_DIR/best.par"
        exit 1
      fi
      echo "$hold_moment" > "$OUT/pitch_hold_moment"
    fi
    hold_moment=$(cat "$OUT/pitch_hold_moment")
    echo "acquire: the pitch hold: $hold_moment N m and $HOLD_DAMPING N m s/rad from $STAGE_DIR"
    stage_sigma=$STEP_SIGMA
    cut=0
    reached=0  # (the whole hold: nothing taken away yet, so no spread)
    hold_at
    stage sagittal-h-0 "$STAGE_DIR/best.par" 1 "$GEN_STAGE" 1 sagittal "" "$(hold_parts)"
    prev=$STAGE_DIR/best.par
    # With HOLD_DESCENT (a share; off by default) the hold goes in one stage, sagittal-hd, on
    # the whole hold at its start: optimize --hold-descent takes HOLD_DESCENT of it away after
    # every generation in which a candidate walked (and gives half of that back after 10 in a
    # row without), and the stage ends once its best walked on none of it.  The hold steps
    # start the search anew at each step and wait 30 generations after its first walk (EXTRA);
    # from acq71's h-0 walker, acq73's steps of 0.125 walked with 0.25 of the hold away at
    # generation 50 and then stalled, the descent hd (0.02) had 0.44 away at generation 140
    # (docs/acquisition.md, "Session 15").  Only in a run whose hold steps have
    # not begun (the file hold_descent keeps it for the run).
    hd_begun=
    for d in "$OUT"/sagittal-h-*; do
      # (sagittal-h-0 and its restarts are before the steps)
      case ${d##*/} in sagittal-h-0 | sagittal-h-0-r*) ;; *) [ -d "$d" ] && hd_begun=1 ;; esac
    done
    if [ -n "$HOLD_DESCENT" ] && [ ! -f "$OUT/hold_descent" ] && [ -z "$hd_begun" ]; then
      echo "$HOLD_DESCENT" > "$OUT/hold_descent"
    fi
    if [ -f "$OUT/hold_descent" ]; then
      cut=0
      hold_at
      stage_descent=$(cat "$OUT/hold_descent")
      stage sagittal-hd "$prev" 1 "$GEN_STAGE" 4 sagittal "" "$(hold_parts)"
      stage_descent=
    else
      cut_mode=sagittal
      cut_steps sagittal-h "$HOLD_STEP" "$HOLD_MIN_STEP" hold_parts "the pitch hold" hold_at
    fi
    cut_mode=
    stage_hold=
    stage_spread=
    stage_sigma=$SIGMA
  fi
elif [ "$PELVIS_PITCH_OFF" = 1 ] && { [ -d "$OUT/sagittal-p" ] || [ ! -f "$OUT/start_frontal.par" ]; }; then
  stage_sigma=$STEP_SIGMA
  stage sagittal-p "$STAGE_DIR/best.par" 1 "$GEN_STAGE" 1 sagittal "" "$(pp none)"
  stage_sigma=$SIGMA
fi
# With THORAX_DESCENT (a share; off by default) the thorax spring goes next, still in the
# sagittal plane, in one stage of descent, sagittal-td (optimize --hold-descent
# THORAX_DESCENT --descent-of thorax: THORAX_DESCENT of it away after every generation in
# which a candidate walked, half of that back after 10 in a row without), which ends once its
# best walked on none of it; from then on every stage has the thorax spring off (its parts
# off name it), and the trunk stage takes no steps of it.  In the sagittal plane the spring
# is less of a crutch than the hold: hd's best on 0.54 of the hold, unsearched, walked 13.4 s
# with a quarter of it away and 9.8 s with half (with a sixteenth of the hold away acq71's
# h-0 walker fell at 5.4 s); from acq74's best on 0.41 of the hold, td took half of the
# spring away in 55 generations and then stalled (docs/acquisition.md, "Session 16"), where
# the 3-D trunk steps of the chains before stalled at its last quarter (the trunk pitching
# forward).  Only in a run whose frontal stage has not
# begun nor its sagittal pull steps (the file thorax_descent keeps it for the run).
if [ -n "$THORAX_DESCENT" ] && [ ! -f "$OUT/thorax_descent" ] && [ ! -f "$OUT/start_frontal.par" ] &&
   [ ! -f "$OUT/pull_sagittal" ]; then
  echo "$THORAX_DESCENT" > "$OUT/thorax_descent"
fi
if [ -f "$OUT/thorax_descent" ]; then
  stage_sigma=$STEP_SIGMA
  stage_descent=$(cat "$OUT/thorax_descent")
  stage_descent_of=thorax
  stage sagittal-td "$STAGE_DIR/best.par" 1 "$GEN_STAGE" 4 sagittal "" "$(pp none)"
  stage_descent=
  stage_descent_of=
  stage_sigma=$SIGMA
  thorax_off=1
fi
# With PULL_SAGITTAL (1; 0, the default, until a chain has gone through it) the pull toward
# 1.3 m/s goes next, in steps in the sagittal plane (stages sagittal-pull-CUT, as the thorax
# steps: PULL_STEP, halving to PULL_MIN_STEP after a step that gives up), and stays off from
# then on: every walker so far was propelled by it.  acq56's sagittal-p walker walks 12 s with
# it, 1.5 s with half of it and 0.79 s without it (going backward); acq63's trunk-0.75 walker
# (3-D) 12 s, 2.5 s and 0.95 s; the search had taken the ankle's plantarflexion gain lambda_16
# from the fit's -31 N m to -5.8 and the hip's lambda_11 from 6.4 to 34 (docs/acquisition.md,
# "Session 9").  Only in a run whose frontal stage has not begun (the file pull_sagittal
# records that a run has the steps).
# With FALL_STALL (0.25 m/s, since session 10) a candidate whose pelvis goes forward less
# than 0.5 m in a window of 2 s falls (--fall-stall), from the pull steps on: without the pull,
# acq64's sagittal-pull-1 search ranked first a candidate that stood the 12 s on the spot
# (0.38 m, one step), which the score of falls (distance, time, steps and tracking) put above
# walking a few steps and falling; the population then closed in on standing (CMA-ES's step
# 0.002 of each range by generation 300).  Its sagittal-pull-0.75 walker goes 0.50 m/s.  In a
# run whose frontal stage has not begun, the stages begun from here on get it (the file
# fall_stall keeps it for the later stages; each stage records it, as the other criteria, in
# its own file, so a stage begun before goes on without it).
if [ "$PULL_SAGITTAL" = 1 ] && [ ! -f "$OUT/start_frontal.par" ] && [ ! -f "$OUT/no_pull" ]; then
  touch "$OUT/pull_sagittal"
  if [ -n "$FALL_STALL" ] && [ ! -f "$OUT/fall_stall" ]; then echo "$FALL_STALL" > "$OUT/fall_stall"; fi
fi
[ -f "$OUT/fall_stall" ] && fall_stall=$(cat "$OUT/fall_stall")
if [ -f "$OUT/pull_sagittal" ]; then
  prev=$STAGE_DIR/best.par
  reached=0
  stage_sigma=$STEP_SIGMA
  cut_mode=sagittal
  pull_parts() { pp "pull=$1"; }
  cut_steps sagittal-pull "$PULL_STEP" "$PULL_MIN_STEP" pull_parts "the pull"
  cut_mode=
  stage_sigma=$SIGMA
  pull_off=1
fi
# then the frontal plane too (the transverse DOF held: pelvis yaw, lumbar and hip rotation),
# with the full aid; the parameters that act only on the transverse DOF stay fixed
# With BALANCE_SIGNS (1), the gains of the hips' frontal and heading feedback (A8, feed_23 to
# feed_29) are bounded to the signs that restore (docs/acquisition.md, "Session 6";
# tests/test_balance_signs.c): a feed_23 > 0 drives the right hip toward abduction when its
# pair has lambda_17 < lambda_18 (the fit's: -12, 2.4), and toward internal rotation when
# lambda_19 > lambda_20; with those, a positive alpha_44, 45 levels the pelvis through the
# stance hip, a positive alpha_46 is a stance abduction (a swing adduction) bias, a positive
# alpha_47, 50 places the swing foot toward the centre of gravity and its motion, a positive
# alpha_51 turns the swing foot's toes back and a negative alpha_52 turns the pelvis back
# through the stance hip (the other orientation of a pair flips its gains' signs).  The
# paper gives no signs; left free, every run so far took the other sign for all but
# alpha_51 while the aid's pelvis and hip springs held the body (acq51's trunk walker:
# alpha_44 -2.9, 45 -2.6, 46 -1.1, 47 -0.2, 50 -1.9, 52 +9.6).  A start value of the wrong
# sign or 0 becomes 0.5 of the right sign.
balance_bounds() { # PAR: it, with the hips' frontal and heading gains bounded as asked
  if [ "$BALANCE_SIGNS" = 1 ]; then
    gain_signs "$1" alpha_44:17\<18 alpha_45:17\<18 alpha_46:17\<18 alpha_47:17\<18 \
      alpha_50:17\<18 alpha_51:20\<19 alpha_52:19\<20
  else cat "$1"; fi
}
if [ ! -f "$OUT/start_frontal.par" ]; then
  { grep -v '^fixed ' "$STAGE_DIR/best.par" > "$OUT/start_frontal.par.nofix"
    balance_bounds "$OUT/start_frontal.par.nofix"
    rm -f "$OUT/start_frontal.par.nofix"
    for n in 3 4 19 20; do echo "fixed tau_$n"; echo "fixed tau2_$n"; echo "fixed lambda_$n"; done
    for n in 7 8 9 10 51 52 55; do echo "fixed alpha_$n"; done
  } > "$OUT/start_frontal.par.tmp"
  if [ -n "$FALL_PELVIS" ]; then echo "$FALL_PELVIS" > "$OUT/fall_pelvis"; fi
  mv "$OUT/start_frontal.par.tmp" "$OUT/start_frontal.par"
fi
# With FALL_PELVIS (30 deg, since session 8) a candidate whose pelvis tilts more than that from
# upright falls (--fall-pelvis), from the frontal stage on: without the aid's pitch spring,
# acq56's and acq57's frontal stages let the pelvis tip 40-43 deg back (acq56's sagittal-p
# walker held it 15 deg forward), onto the hip ligaments (the hips at -50 deg, past the -40 deg
# of their passive limit, where the hip muscles can give no extension moment at all), and the
# pelvis shaping did not bring it back.  Only in a run whose frontal stage begins with it (the
# file fall_pelvis): the walkers of the runs begun before would all fall at once.
fall_pelvis=
[ -f "$OUT/fall_pelvis" ] && fall_pelvis=$(cat "$OUT/fall_pelvis")
fall_twist=
stage frontal "$OUT/start_frontal.par" 1 "$GEN_STAGE" 1 frontal "" "$(pp none)"
# then full 3-D with the full aid, searching first only the 19 parameters that act on the
# transverse DOF alone (held until now, so never searched): the lumbar and hip rotation pairs
# and their feedback terms.  Those pairs start with the hip flexion pair's time constants, as
# the fit gave every leg pair (the sagittal stage has changed the hip pair's since, and a
# rotation pair left at the old ones would beat at its own rhythm): pelvis and hip rotation
# follow the stride.  Every other parameter is fixed at the frontal stage's best.
# With ROTATION_START (1, since session 9) the lumbar rotation pair (3/4), held and never
# searched until now, starts with the bending pair's gains (lambda_3, 4 from lambda_1, 2: the
# trunk's other pair outside the sagittal plane, searched in the frontal stage) and with the
# restoring gain of its feedback on the twist, alpha_7, the smallest of ROTATION_GAINS (1 2 5
# 10 20 50) whose re-run of the start, with the stage's aid and fall criteria, walks the
# MAX_TIME (if none does, the one that lasted longest): at their placeholder gains (+-2 N m,
# tools/reference_init.c) the pair's command stayed within 5 N m, and the arms' swing twisted
# the spine +-35 deg against it.  From acq60's frontal walker, with the bending pair's gains,
# alpha_7 0.5 (the placeholder) swung the twist -37 deg, 2 -29 to +21, 5 -15 to +8 (it fell
# at 7.0 s, the twist past 15 deg), and 10 -5.9 to +3.0 deg (measured walking: -8.5 to
# +4.6), walking the 12 s (docs/acquisition.md, "Session 9").
ROTATION_GAINS=${ROTATION_GAINS:-"1 2 5 10 20 50"}
# the alpha_7 of the scan above: rotation_scan PAR (written with its lambdas) prints it
rotation_scan() {
  rs_best=; rs_best_t=-1
  for a7 in $ROTATION_GAINS; do
    set_param "$1" alpha_7 "$a7" > "$1.scan.par"
    search_run "$1.scan.par" 1 none "$(pp none)" "$1.scan" \
      ${fall_pelvis:+--fall-pelvis "$fall_pelvis"} ${FALL_TWIST:+--fall-twist "$FALL_TWIST"} \
      ${fall_stall:+--fall-stall "$fall_stall"} || continue
    rs_t=$(json_field "$1.scan/summary.json" sim_time_s)
    echo "acquire: transverse start, alpha_7 $a7: ${rs_t:-?} s" >&2
    [ -n "$rs_t" ] || continue
    if awk -v t="$rs_t" -v m="$MAX_TIME" 'BEGIN { exit !(t >= m - 1e-9) }'; then rs_best=$a7; break; fi
    if awk -v t="$rs_t" -v b="$rs_best_t" 'BEGIN { exit !(t > b) }'; then rs_best=$a7; rs_best_t=$rs_t; fi
  done
  rm -rf "$1.scan.par" "$1.scan"
  echo "$rs_best"
}
if [ ! -f "$OUT/start_transverse.par" ]; then
  awk -v all="$TRANSVERSE_ALL" -v rot="$ROTATION_START" 'FNR == NR { if ($1 ~ /^tau2?_1[12]$/ || $1 ~ /^lambda_[12]$/) v[$1] = $2; next }
    $1 == "fixed" { next }
    { src = ""
      if ($1 == "tau_3" || $1 == "tau_19") src = "tau_11"
      if ($1 == "tau_4" || $1 == "tau_20") src = "tau_12"
      if ($1 == "tau2_3" || $1 == "tau2_19") src = "tau2_11"
      if ($1 == "tau2_4" || $1 == "tau2_20") src = "tau2_12"
      if (rot == 1 && $1 == "lambda_3") src = "lambda_1"
      if (rot == 1 && $1 == "lambda_4") src = "lambda_2"
      if (src != "") $2 = v[src]
      print
      if (all != 1 && $1 ~ /^(tau|tau2|lambda|alpha)_[0-9]+$|^beta$|^u0$/ &&
          $1 !~ /^(tau|tau2|lambda)_(3|4|19|20)$/ && $1 !~ /^alpha_(7|8|9|10|51|52|55)$/)
        fixed[++nf] = $1 }
    END { for (k = 1; k <= nf; k++) print "fixed " fixed[k] }' \
    "$STAGE_DIR/best.par" "$STAGE_DIR/best.par" > "$OUT/start_transverse.par.tmp"
  if [ "$ROTATION_START" = 1 ]; then
    a7=$(rotation_scan "$OUT/start_transverse.par.tmp")
    if [ -n "$a7" ]; then
      set_param "$OUT/start_transverse.par.tmp" alpha_7 "$a7" > "$OUT/start_transverse.par.a7"
      mv "$OUT/start_transverse.par.a7" "$OUT/start_transverse.par.tmp"
      echo "acquire: the transverse stage starts with alpha_7 $a7"
    fi
  fi
  if [ -n "$FALL_TWIST" ]; then echo "$FALL_TWIST" > "$OUT/fall_twist"; fi
  mv "$OUT/start_transverse.par.tmp" "$OUT/start_transverse.par"
fi
# With FALL_TWIST (15 deg, since session 9) a candidate whose lumbar rotation goes past that
# either way falls (--fall-twist), from the transverse stage on (the lumbar rotation is held
# before it): acq59's and acq60's transverse walkers, searched without it, swung it +-35 deg
# (measured walking: -8.5 to +4.6) with the arms flung from -55 to +90 deg, and at that twist
# the trunk muscles can give 5 N m of further rotation at most; their commands were out of
# reach 58-64 % of the samples, and the trunk shaping (TRACK_TRUNK) did not bring the twist
# back.  Only in a run whose transverse stage begins with it (the file fall_twist), as
# FALL_PELVIS.
[ -f "$OUT/fall_twist" ] && fall_twist=$(cat "$OUT/fall_twist")
# With TRANSVERSE_ALL (1, since session 7) the transverse stage searches every parameter
# and must walk (as the stages before it): with the pitch part off, acq57's transverse stage
# over the 19 alone found no walk in 80 generations (best 7.2 s), and its trunk stage, begun
# from that, none in 100.
if [ "$TRANSVERSE_ALL" = 1 ]; then
  stage transverse "$OUT/start_transverse.par" 1 "$GEN_STAGE" 1 3d "" "$(pp none)"
else
  stage transverse "$OUT/start_transverse.par" 1 "$GEN_TRANSVERSE" 2 3d 16 "$(pp none)"
fi
# then the trunk holds itself up: the aid's thorax spring goes (the pelvis stays held), and
# only the upper body's parameters are searched (the spine's and the arms' oscillator pairs
# and feedback, alpha_1..22 and 53..57, and the rotation pairs, whose hips turn the trunk);
# the legs' are fixed.  Without its spring the transverse stage's best fell within 0.5 s,
# its thorax tilted 45 deg, and with the whole aid at levels 0.35 and 0.2 it fell the same
# way: the trunk, whose gains no stage had needed, held the body back.  From here on the
# thorax spring stays off.
# With TRUNK_ALL (1, since session 7) the trunk stage searches every parameter: without the
# pelvis spring's pitch part the stance hips must hold the trunk as well (acq57's trunk
# stage, the legs fixed, had its best at 2.1 s after 37 generations, the thorax toppling).
# With TRUNK_SIGNS the trunk's gains are bounded here too (for the runs begun before the rule;
# for the others it is the same bounds again).
if [ ! -f "$OUT/start_trunk.par" ]; then
  grep -v '^fixed ' "$STAGE_DIR/best.par" > "$OUT/start_trunk.par.nofix"
  trunk_bounds "$OUT/start_trunk.par.nofix" > "$OUT/start_trunk.par.signs"
  awk -v all="$TRUNK_ALL" '
    { print
      if (all != 1 && $1 ~ /^(tau|tau2|lambda)_(1[1-8])$|^alpha_(2[3-9]|3[0-9]|4[0-9]|50)$|^beta$|^u0$/)
        fixed[++nf] = $1 }
    END { for (k = 1; k <= nf; k++) print "fixed " fixed[k] }' "$OUT/start_trunk.par.signs" \
    > "$OUT/start_trunk.par.tmp"
  rm -f "$OUT/start_trunk.par.nofix" "$OUT/start_trunk.par.signs"
  mv "$OUT/start_trunk.par.tmp" "$OUT/start_trunk.par"
fi
# With THORAX_STEP (0.25, since session 8) the thorax spring goes in steps, as the hip springs
# below (stages trunk-CUT, each from the step before's best, with STEP_SIGMA; a stage that
# stalls restarts once and then gives up, the step halves, down to THORAX_MIN_STEP, 0.0625,
# and after a step that walked it doubles again, up to THORAX_STEP): acq56's transverse walker
# walked 12 s with the spring, 9.9 s with a quarter of it cut, 6.3 s with half, 0.8 s with
# three quarters and 0.37 s without it, and its trunk stage, the spring gone at once, found no
# walk in 110 generations (nor did acq57's in three tries).  Empty for off (one trunk stage),
# and a run whose trunk stage began before the steps goes on without them.  In a run whose
# thorax spring went in the sagittal plane (THORAX_DESCENT) it is off already: the trunk stage
# is one stage that searches the trunk's parameters in 3-D with nothing new taken away.
thorax_parts() { pp "thorax=$1"; }
if [ -n "$THORAX_STEP" ] && [ ! -d "$OUT/trunk" ] && [ "$thorax_off" != 1 ]; then
  prev=$OUT/start_trunk.par
  reached=0
  stage_sigma=$STEP_SIGMA
  cut_steps trunk "$THORAX_STEP" "$THORAX_MIN_STEP" thorax_parts "the thorax spring"
  stage_sigma=$SIGMA
else
  stage trunk "$OUT/start_trunk.par" 1 "$GEN_STAGE" 1 3d "" "$(pp thorax)"
fi
# then the hips and the heading hold themselves too: the hip springs and the heading spring
# go step by step (first half of each, then in steps of at most HIPS_STEP; the harness goes
# at once), with every parameter searched.  Measured on acq24's trunk stage's best (full aid
# less the thorax spring, 12 steps in 6 s): without the hip springs it fell at 0.8 s, without the heading spring at
# 1.9 s, without the harness not earlier (the walk did not lean on it), without the pull at
# 1.2 s, and without the pelvis spring at 0.22 s; with the hip, heading and harness parts off
# together, its pelvis turned 45 deg in 0.28 s while its left knee flexed to 155 deg and its
# hip abducted to 59 deg: the swing leg, flung up by the legs' sagittal pairs, twists the
# body once the hips are free.  Taking the three away at once, 80 generations over all 125
# parameters stayed at 1.4 s, and 100 over the 84 other than the legs' sagittal pairs got
# from 1.2 s to 2.3 s; hence the steps, and all 125, since the swing must change too.
# The first step, to half, is taken as one stage (with restarts); after it the share cut grows
# by HIPS_STEP per stage, and a stage that stalls without a walk restarts once with twice the
# population and, if that stalls too, gives up: the step halves (down to HIPS_MIN_STEP; below
# it the script stops), and after a step that walked it doubles again, up to HIPS_STEP.  Measured in session 4 on acq24's hips-0.5 best (12 steps in 6 s with
# half cut): with 0.6 cut it fell after 7 steps, with 0.8 after 4; one stage straight to 0.8
# ran 300 generations over three restarts (populations 18, 36, 72) and walked from only one of
# its three starts.  acq41 (12 s) walked at 0.5 and 0.6; at 0.7, 0.65 and 0.625 it stalled
# with one or two starts walking, before stalls restarted once.
[ -f "$OUT/trunk_3d.par" ] || grep -v '^fixed ' "$STAGE_DIR/best.par" > "$OUT/trunk_3d.par"
# the parts of the aid off at a share CUT of the hip and heading springs; with PULL_WITH_HIPS
# the pull goes along, from none at 0.5 to all of it at 1 (a share 2 (CUT - 0.5) cut): the
# walkers of session 5 fell within 1-2 s once the pull was gone at once (acq41's at
# hips-0.775 after 65 steps with it, acq51's frontal one as well), so that a single pull
# stage at the end would be a cliff
# With PELVIS_WITH_HIPS P > 0 the pelvis tilt spring goes along too, a share P CUT of it cut
# (P 0.5: half of it by the last hips step), and the pelvis levels after the steps are those of
# LEVELS below 1 - P: the pelvis spring was the cliff of every chain (acq53's hips-0.2 walker
# walked 12 s with it at 0.65, 8.6 s at 0.5 and 0.3 s without it, the thorax toppling)
hips_parts() {
  pp "$(hips_parts_ "$1")"
}
hips_parts_() {
  awk -v c="$1" -v p="$PULL_WITH_HIPS" -v pv="$PELVIS_WITH_HIPS" -v off="$pull_off" 'BEGIN {
    s = sprintf("thorax,harness,hips=%g,heading=%g", c, c)
    if (p == 1 && c > 0.5 && off != 1) s = s sprintf(",pull=%g", 2 * (c - 0.5))
    if (pv > 0) s = s sprintf(",pelvis=%g", pv * c)
    print s }'
}
# With HIPS_FIRST 0 (the default since session 5) there is no first half: the steps start
# from the trunk stage's best (acq51's trunk walker fell at 0.75 s with the hip springs at
# half, at 1.7 s with the heading spring at half, at 2.3 s with a quarter of both cut).
if [ "$HIPS_FIRST" = 0 ]; then
  prev=$OUT/trunk_3d.par
  reached=0
else
  stage "hips-$HIPS_FIRST" "$OUT/trunk_3d.par" 1 "$GEN_STAGE" 1 3d "" "$(hips_parts "$HIPS_FIRST")"
  prev=$STAGE_DIR/best.par
  reached=$HIPS_FIRST
fi
# before each step: hip shaping switched on in a run whose last walked level had none: that
# level again with it, before the next step (and on a rerun, again the same way)
hips_again() {
  cons=hips-$reached-h
  if [ -n "$TRACK_HIPS" ] && [ "$reached" != 0 ] && [ ! -f "$(dirname "$prev")/track_hips" ] &&
     { [ -d "$OUT/$cons" ] || [ ! -d "$OUT/hips-$cut" ]; }; then
    stage "$cons" "$prev" 1 "$GEN_STAGE" 1 3d "" "$(hips_parts "$reached")"
    prev=$STAGE_DIR/best.par
  fi
}
stage_sigma=$STEP_SIGMA
cut_steps hips "$HIPS_STEP" "$HIPS_MIN_STEP" hips_parts "the hip and heading springs" hips_again
# then the pull toward 1.3 m/s goes (the walk must propel itself), with every parameter
# searched again; with PULL_WITH_HIPS it went with the hip springs
if [ "$PULL_WITH_HIPS" != 1 ] && [ "$pull_off" != 1 ]; then
  stage pull "$prev" 1 "$GEN_STAGE" 1 3d "" "$(pp thorax,hips,heading,harness,pull)"
fi
# and last the pelvis spring, the one part without which every candidate fell at once,
# lowered level by level (LEVELS) to 0
prev=$STAGE_DIR/best.par
i=0
for L in $LEVELS; do
  awk -v l="$L" -v p="$PELVIS_WITH_HIPS" 'BEGIN { exit !(l < 1 - p - 1e-9) }' || continue
  i=$((i + 1))
  stage "pelvis$i-$L" "$prev" "$L" "$GEN_STAGE" 1 3d "" "$(pp thorax,hips,heading,harness,pull)"
  prev=$STAGE_DIR/best.par
done
# The paper does not give omega.  Before the criterion stage it is set so that omega D = S
# for the walk handed on (a run of it at the last level), so that the two terms of
# C = 1/(S + omega D) start with equal weight; the start's 4e-22 was set that way from a
# falling run of session 1 (D 1e22), and the assisted walkers have D near 5e16, for which
# it makes omega D negligible.
if [ ! -f "$OUT/final_start.par" ]; then
  lastL=0
  for L in $LEVELS; do lastL=$L; done
  rm -f "$STAGE_DIR/best-run/summary.json"
  best_load "$STAGE_DIR" "$lastL" 3d "$(pp thorax,hips,heading,harness,pull)" > /dev/null || true
  S=$(json_field "$STAGE_DIR/best-run/summary.json" specific_power)
  D=$(json_field "$STAGE_DIR/best-run/summary.json" tension_rate)
  w=$(awk -v s="$S" -v d="$D" 'BEGIN { if (s > 0 && d > 0) printf "%.6g", s / d }')
  if [ -n "$w" ]; then
    { grep -v '^omega ' "$prev"; echo "omega $w"; } > "$OUT/final_start.par.tmp"
    echo "acquire: omega = $w (S $S, D $D of the walk handed on)"
  else
    cp "$prev" "$OUT/final_start.par.tmp"
  fi
  mv "$OUT/final_start.par.tmp" "$OUT/final_start.par"
fi
prev=$OUT/final_start.par
stage final "$prev" 0 "$GEN_FINAL" 0
end=$(date +%s)
total=0
for d in "$OUT"/sagittal* "$OUT"/frontal* "$OUT"/transverse* "$OUT"/trunk* "$OUT"/hips* \
  "$OUT"/pull* "$OUT"/pelvis* "$OUT"/final*; do
  [ -f "$d/history.csv" ] || continue
  n=$(tail -n 1 "$d/history.csv" | cut -d, -f2)
  total=$((total + n))
  echo "acquire: $(basename "$d"): $n evaluations"
done
echo "acquire: $total evaluations in all; this call took $((end - start)) s wall"
echo "best parameters: $STAGE_DIR/best.par (check: $NMS simulate --params $STAGE_DIR/best.par --duration 60 --report --out out/best)"
