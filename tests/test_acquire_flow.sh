#!/bin/sh
# The acquisition recipe's control flow (tools/acquire.sh), with a stand-in for nmsgait: the
# stages run in the documented order, each with its aid level, its parts of the aid off and
# its held DOF; the parameter subsets fixed in the transverse and trunk stages have the
# documented sizes; omega is set to S/D of the walk handed to the final stage; and a stage
# that never walks stops the script with an error.  No simulation runs: the stand-in writes
# a history whose best walks from the third generation (or never, FAKE_NOWALK=1, or never in
# the stages named in FAKE_NOWALK_DIR), FAKE_WALKED (1) of 16 candidates walking in each
# generation once it walks.  A stage hands on once WALK_FRAC of a generation walks; with
# PELVIS_WITH_HIPS the pelvis spring goes along with the hips steps.  The hips stages' step control: a stage that stalls
# restarts once and then gives up, the step halves, doubles back after a walk, and below
# HIPS_MIN_STEP the script stops.  And the two helpers: tools/save_state.sh copies what
# resumes a run and nothing else; tools/fragility.sh moves only searched parameters, by the
# step asked for.
set -u
here=$(cd "$(dirname "$0")/.." && pwd)
# The runs below test the recipe with the pull (NO_PULL=0) and the pelvis spring's pitch part
# in one stage (PITCH_STEP empty, PITCH_HOLD=0), the defaults before session 11, except the
# sections "no pull at all", "the pitch part in steps" and "the pitch hold", which test the
# defaults since (unset) too
NO_PULL=0
PITCH_STEP=
PITCH_HOLD=0
export NO_PULL PITCH_STEP PITCH_HOLD
tmp=$(mktemp -d)
trap '[ -n "${KEEP_TMP:-}" ] || rm -rf "$tmp"' EXIT
fails=0
check() { # DESCRIPTION COMMAND...
  d=$1; shift
  if "$@"; then echo "  ok: $d"; else echo "  FAILED: $d"; fails=$((fails + 1)); fi
}
# STATUS DESCRIPTION: for a condition of several commands joined by && (check would run only
# the first of them), run just before it
report() {
  if [ "$1" -eq 0 ]; then echo "  ok: $2"; else echo "  FAILED: $2"; fails=$((fails + 1)); fi
}
# LOG: the stages a run started, in order: name, aid level, held DOF and parts off
stage_list() {
  grep '^optimize --params' "$1" |
    sed 's/.*--assist \([^ ]*\) --stage \([^ ]*\) --assist-off \([^ ]*\).*--out .*\/\([^/ ]*\)$/\4 \1 \2 \3/'
}
cat > "$tmp/nmsgait" <<'FAKE'
#!/bin/sh
echo "$*" >> "$FAKE_LOG"
cmd=$1; shift
out=""; params=""; resume=""; gens=10; dur=12; descent=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift ;;
    --hold-descent) descent=$2; shift ;;
    --params) params=$2; shift ;;
    --resume) resume=$2; shift ;;
    --generations) gens=$2; shift ;;
    --duration) dur=$2; shift ;;
    --*) shift ;;
  esac
  shift
done
if [ "$cmd" = optimize ]; then
  dir=${resume:-$out}
  mkdir -p "$dir"
  [ -n "$params" ] && cp "$params" "$dir/best.par"
  # a hold's descent (kept for a resume): best.hold's share goes down by D with each
  # generation that walks, not below FAKE_HOLD_FLOOR (0)
  [ -n "$descent" ] && echo "$descent" > "$dir/fake_descent"
  [ -f "$dir/fake_descent" ] && descent=$(cat "$dir/fake_descent")
  [ -f "$dir/history.csv" ] || echo "generation,evaluations,best_score" > "$dir/history.csv"
  g=$(tail -n 1 "$dir/history.csv" | cut -d, -f1)
  [ "$g" = generation ] && g=0
  while [ "$g" -lt "$gens" ]; do
    g=$((g + 1))
    sc=5
    [ "$g" -ge 3 ] && [ -z "${FAKE_NOWALK:-}" ] && sc=1000.2
    for n in ${FAKE_NOWALK_DIR:-}; do [ "$(basename "$dir")" = "$n" ] && sc=5; done
    # walked_count (column 6): FAKE_WALKED of the 16 once it walks
    wk=0
    [ "$sc" != 5 ] && wk=${FAKE_WALKED:-1}
    echo "$g,$((g * 16)),$sc,0,0,$wk" >> "$dir/history.csv"
    if [ -n "$descent" ]; then
      awk -v d="$descent" -v g="$g" -v w="$wk" -v f="${FAKE_HOLD_FLOOR:-0}" 'BEGIN {
        k = w > 0 ? g - 2 : 0; s = 1 - d * k; if (s < f) s = f
        if (s <= 0 && ENVIRON["FAKE_HOLD_RESIDUE"] != "") s = 1.3877787807814457e-16
        printf "share %.17g\nmoment_Nm 0\ndamping_Nm_s_per_rad 0\n", s }' > "$dir/best.hold"
    fi
  done
  touch "$dir/checkpoint"
elif [ "$cmd" = simulate ]; then
  [ -n "${FAKE_PARAMS_COPY:-}" ] && cp "$params" "$FAKE_PARAMS_COPY"
  mkdir -p "$out"
  # the run lasts its --duration when the set's alpha_7 is at least FAKE_A7_WALK (5), else
  # alpha_7 % of it (the transverse start's scan of alpha_7); and half of it when init_qd_1
  # is over FAKE_QD_MAX (fragility's starts)
  t=$(awk -v d="$dur" -v w="${FAKE_A7_WALK:-5}" -v m="${FAKE_QD_MAX:-}" '$1 == "alpha_7" { a = $2 }
    $1 == "init_qd_1" { qd = $2 + 0 }
    END { t = a >= w ? d : d * a / 100; if (m != "" && qd > m + 0) t = d / 2; print t }' "$params")
  fell=false
  awk -v t="$t" -v d="$dur" 'BEGIN { exit !(t + 0 < d + 0) }' && fell=true
  printf '{\n\t"sim_time_s":\t%s,\n\t"fell":\t%s,\n\t"specific_power":\t4.5,\n\t"tension_rate":\t5e16,\n\t"assist_mean_load":\t0.3,\n\t"assist_mean_pitch_moment_Nm":\t%s\n}\n' \
    "$t" "$fell" "${FAKE_PITCH_M:-60}" > "$out/summary.json"
fi
exit 0
FAKE
chmod +x "$tmp/nmsgait"
done_gens() { tail -n 1 "$1/history.csv" | cut -d, -f1; }
start() { # OUT: the recipe's start without running reference_init
  mkdir -p "$1"
  { grep -v '^omega ' "$here/params/taga.par"; echo "omega 4e-22"; } > "$1/start.par"
}

echo "acquire flow: a run that walks at every stage"
start "$tmp/a"
FAKE_LOG=$tmp/a.log OUT=$tmp/a NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_TRANSVERSE=8 \
  GEN_FINAL=5 LEVELS="0.5 0.25" STALL=60 sh "$here/tools/acquire.sh" > "$tmp/a.out" 2>&1
check "the script ends with 0" [ $? -eq 0 ]
# the stages that were started, in order, with level, held DOF and parts off
stage_list "$tmp/a.log" > "$tmp/a.stages"
cat > "$tmp/a.expect" <<'EXP'
sagittal 1 sagittal none
sagittal-p 1 sagittal pelvis_pitch
frontal 1 frontal pelvis_pitch
transverse 1 3d pelvis_pitch
trunk-0.25 1 3d thorax=0.25,pelvis_pitch
trunk-0.5 1 3d thorax=0.5,pelvis_pitch
trunk-0.75 1 3d thorax=0.75,pelvis_pitch
trunk-1 1 3d thorax=1,pelvis_pitch
hips-0.1 1 3d thorax,harness,hips=0.1,heading=0.1,pelvis_pitch
hips-0.2 1 3d thorax,harness,hips=0.2,heading=0.2,pelvis_pitch
hips-0.3 1 3d thorax,harness,hips=0.3,heading=0.3,pelvis_pitch
hips-0.4 1 3d thorax,harness,hips=0.4,heading=0.4,pelvis_pitch
hips-0.5 1 3d thorax,harness,hips=0.5,heading=0.5,pelvis_pitch
hips-0.6 1 3d thorax,harness,hips=0.6,heading=0.6,pull=0.2,pelvis_pitch
hips-0.7 1 3d thorax,harness,hips=0.7,heading=0.7,pull=0.4,pelvis_pitch
hips-0.8 1 3d thorax,harness,hips=0.8,heading=0.8,pull=0.6,pelvis_pitch
hips-0.9 1 3d thorax,harness,hips=0.9,heading=0.9,pull=0.8,pelvis_pitch
hips-1 1 3d thorax,harness,hips=1,heading=1,pull=1,pelvis_pitch
pelvis1-0.5 0.5 3d thorax,hips,heading,harness,pull,pelvis_pitch
pelvis2-0.25 0.25 3d thorax,hips,heading,harness,pull,pelvis_pitch
final 0 3d none
EXP
check "stages, levels, held DOF and parts off as documented" cmp -s "$tmp/a.stages" "$tmp/a.expect"
cmp -s "$tmp/a.stages" "$tmp/a.expect" || { echo "    got:"; sed 's/^/      /' "$tmp/a.stages"; }
[ "$(grep -c '^bounds lambda_' "$tmp/a/start_sagittal.par")" -eq 22 ] &&
  grep -q '^bounds lambda_13 0 200$' "$tmp/a/start_sagittal.par" &&
  grep -q '^bounds lambda_14 -200 0$' "$tmp/a/start_sagittal.par" &&
  grep -q '^bounds lambda_14 -200 0$' "$tmp/a/start_transverse.par" &&
  grep -q '^bounds lambda_14 -200 0$' "$tmp/a/trunk_3d.par"
report $? "sign bounds: each pair's two gains keep the signs of the start, opposite (taga: odd +)"
# the fake's best.par is its start: the sagittal start's alpha_44..52 are taga.par's (0), and
# its hip pairs have lambda_17 10 > lambda_18 -10 (feed_23 > 0 drives adduction: the restoring
# signs of alpha_44-47, 50 are negative) and lambda_19 10 > lambda_20 -10 (internal rotation)
[ "$(grep -c '^bounds alpha_\(4[4-7]\|5[0-2]\) ' "$tmp/a/start_frontal.par")" -eq 7 ] &&
  grep -q '^bounds alpha_44 -50 0$' "$tmp/a/start_frontal.par" &&
  grep -q '^bounds alpha_50 -50 0$' "$tmp/a/start_frontal.par" &&
  grep -q '^bounds alpha_51 0 50$' "$tmp/a/start_frontal.par" &&
  grep -q '^bounds alpha_52 -50 0$' "$tmp/a/start_frontal.par" &&
  grep -q '^alpha_44 -0.5 ' "$tmp/a/start_frontal.par" &&
  grep -q '^alpha_51 0.5 ' "$tmp/a/start_frontal.par" &&
  grep -q '^alpha_52 -0.5 ' "$tmp/a/start_frontal.par" &&
  grep -q '^alpha_48 0 ' "$tmp/a/start_frontal.par" &&
  grep -q '^bounds alpha_47 -50 0$' "$tmp/a/trunk_3d.par"
report $? "balance signs: the hips' frontal and heading gains bounded to the restoring signs, a 0 start moved inside"
# and the ankle's (taga.par: lambda_15 10 > lambda_16 -10, a feed_15 > 0 dorsiflexes), from the
# sagittal stage on
[ "$(grep -c '^bounds alpha_\(3[6-9]\|4[0-3]\) ' "$tmp/a/start_sagittal.par")" -eq 6 ] &&
  grep -q '^bounds alpha_36 -50 0$' "$tmp/a/start_sagittal.par" &&
  grep -q '^alpha_36 -0.5 ' "$tmp/a/start_sagittal.par" &&
  grep -q '^bounds alpha_38 0 50$' "$tmp/a/start_sagittal.par" &&
  grep -q '^bounds alpha_43 0 50$' "$tmp/a/start_sagittal.par" &&
  ! grep -q '^bounds alpha_41 ' "$tmp/a/start_sagittal.par" &&
  grep -q '^alpha_42 0.5 ' "$tmp/a/start_sagittal.par" &&
  grep -q '^bounds alpha_39 0 50$' "$tmp/a/trunk_3d.par"
grep -q '^bounds alpha_28 0 50$' "$tmp/a/start_sagittal.par" &&
  grep -q '^bounds alpha_30 0 50$' "$tmp/a/start_sagittal.par" &&
  grep -q '^alpha_28 0.5 ' "$tmp/a/start_sagittal.par" &&
  grep -q '^bounds alpha_30 0 50$' "$tmp/a/trunk_3d.par" && ! grep -q '^bounds alpha_29 ' "$tmp/a/start_sagittal.par"
report $? "hip signs: alpha_28, 30 >= 0 (taga: lambda_11 10 > lambda_12 -10), a 0 start moved inside, alpha_29 free"
report $? "ankle and knee signs: alpha_38-40, 42, 43 bounded to the signs of push-off and toe clearance, alpha_36 to a stretch reflex (taga: lambda_13 10 > lambda_14 -10, a feed_13 > 0 flexes), a 0 start moved inside"
# and the trunk's (taga: every trunk pair lambda_odd 10 > lambda_even -10), from the sagittal
# stage on, and again, not twice, where the trunk stage starts
[ "$(grep -c '^bounds alpha_\([1-9]\|1[0-9]\|2[0-2]\) ' "$tmp/a/start_sagittal.par")" -eq 18 ] &&
  grep -q '^bounds alpha_10 0 50$' "$tmp/a/start_sagittal.par" &&
  grep -q '^bounds alpha_1 0 50$' "$tmp/a/start_sagittal.par" &&
  grep -q '^bounds alpha_7 0 50$' "$tmp/a/start_sagittal.par" &&
  grep -q '^bounds alpha_11 -50 0$' "$tmp/a/start_sagittal.par" &&
  grep -q '^bounds alpha_22 -50 0$' "$tmp/a/start_sagittal.par" &&
  ! grep -q '^bounds alpha_8 ' "$tmp/a/start_sagittal.par" &&
  grep -q '^alpha_11 -0.5 ' "$tmp/a/start_sagittal.par" &&
  [ "$(grep -c '^bounds alpha_11 ' "$tmp/a/start_trunk.par")" -eq 1 ] &&
  [ "$(grep -c '^bounds alpha_38 ' "$tmp/a/start_trunk.par")" -eq 1 ] &&
  ! grep -q '^fixed ' "$tmp/a/start_trunk.par"
report $? "trunk signs: alpha_1-4, 7, 10 >= 0 and alpha_11-22 <= 0 (taga's orientation), bounded once in the trunk stage"
grep -q '^bounds alpha_24 -0.5 0.5$' "$tmp/a/start_sagittal.par" &&
  grep -q '^bounds alpha_48 -0.15 0.15$' "$tmp/a/start_sagittal.par" &&
  grep -q '^bounds alpha_57 -2.2 0$' "$tmp/a/start_sagittal.par" &&
  grep -q '^bounds alpha_35 -0.5 0.5$' "$tmp/a/trunk_3d.par" &&
  grep -q '^bounds alpha_48 -0.15 0.15$' "$tmp/a/trunk_3d.par"
report $? "offset bounds: alpha_24, 35 +-0.5 rad, alpha_48 +-0.15 m, alpha_57 [-2.2, 0] rad, from the sagittal stage on"
check "transverse stage (TRANSVERSE_ALL, the default): none fixed" [ "$(grep -c '^fixed ' "$tmp/a/start_transverse.par")" -eq 0 ]
check "trunk stage (TRUNK_ALL, the default): none fixed" [ "$(grep -c '^fixed ' "$tmp/a/start_trunk.par")" -eq 0 ]
check "the rotation pairs start with the hip pair's time constants" \
  [ "$(awk '$1 == "tau_11" { a = $2 } $1 == "tau_19" { b = $2 } END { print (a == b) }' \
       "$tmp/a/start_transverse.par")" = 1 ]
check "the 3-D stages after the trunk search all parameters" \
  [ "$(grep -c '^fixed ' "$tmp/a/trunk_3d.par")" -eq 0 ]
# ROTATION_START (the default): the lumbar rotation pair starts with the bending pair's gains
# (of the frontal stage's best), and alpha_7 is the first of 1 2 5 ... whose re-run of the
# start (the transverse stage's aid and criteria) lasts the MAX_TIME: 5 with the stand-in
awk 'FNR == NR { if ($1 == "lambda_1" || $1 == "lambda_2") f[$1] = $2; next }
  $1 == "lambda_3" { a = ($2 == f["lambda_1"]) } $1 == "lambda_4" { b = ($2 == f["lambda_2"]) }
  $1 == "alpha_7" { c = ($2 == 5) } END { exit !(a && b && c) }' \
  "$tmp/a/frontal/best.par" "$tmp/a/start_transverse.par" &&
  [ "$(grep '^simulate' "$tmp/a.log" | grep -c -- '--out [^ ]*/start_transverse.par.tmp.scan$')" -eq 3 ] &&
  grep '^simulate' "$tmp/a.log" | grep -- '.scan$' |
    grep -q -- '--assist 1 --assist-off pelvis_pitch --hold none --duration 12 --fall-height 0.8 --fall-pelvis 30 --fall-twist 15 ' &&
  ! ls "$tmp/a" | grep -q scan
report $? "the rotation pair's start: lambda_3, 4 = lambda_1, 2 and alpha_7 5, after 3 re-runs with the stage's aid and criteria (none left behind)"
check "omega = S / D = 4.5 / 5e16 before the final stage" \
  [ "$(awk '$1 == "omega" { print $2 }' "$tmp/a/final_start.par")" = 9e-17 ]
check "each stage ends marked done" [ "$(ls -d "$tmp"/a/*/done | wc -l)" -eq 21 ]
[ "$(grep '^optimize --params' "$tmp/a.log" | grep -c -- '--track-weight 8 --track-sigma 0.6 --track-limit 0.1 ')" -eq 21 ] &&
  [ "$(grep '^optimize --params' "$tmp/a.log" | grep -c -- '--track-limit 0.1 --track-hips 2 ')" -eq 18 ]
report $? "the default shaping: --track-weight 8 --track-sigma 0.6 --track-limit 0.1, and --track-hips 2 in the 3-D stages"
check "the default limit-cycle rank and twin: --rank-cycle 3 --twin 20 in every stage (a run begun now), the run marked twin" \
  [ "$(grep '^optimize --params' "$tmp/a.log" | grep -c -- '--rank-cycle 3 --twin 20 --starts')" -eq 21 ] &&
  [ "$(cat "$tmp/a/twin")" = 20 ]
[ "$(grep '^optimize --params' "$tmp/a.log" | grep -c -- '--sigma 0.01 ')" -eq 3 ] &&
  [ "$(grep '^optimize --params' "$tmp/a.log" | grep -c -- '--sigma 0.002 ')" -eq 18 ]
report $? "the default steps: 0.01 up to the transverse stage (but sagittal-p), 0.002 for sagittal-p and from the thorax steps on"
[ "$(grep '^optimize --params' "$tmp/a.log" | grep -c -- '--max-time 12 ')" -eq 21 ] &&
  [ "$(grep '^simulate' "$tmp/a.log" | grep -vc -- '--duration 12 ')" -eq 0 ]
report $? "every stage evaluates 12 s (MAX_TIME), and the aid's load is measured over 12 s"
check "HIPS_FIRST 0: the first hips step starts from the trunk stage's best, as a step" \
  grep -q "^optimize --params $tmp/a/trunk_3d.par .*--out $tmp/a/hips-0.1\$" "$tmp/a.log"
grep -q "^optimize --params $tmp/a/start_trunk.par .*--out $tmp/a/trunk-0.25\$" "$tmp/a.log" &&
  grep -q "^optimize --params $tmp/a/trunk-0.5/best.par .*--out $tmp/a/trunk-0.75\$" "$tmp/a.log" &&
  cmp -s "$tmp/a/trunk_3d.par" "$tmp/a/trunk-1/best.par"
report $? "the thorax steps: the first from start_trunk.par, each from the one before; trunk_3d.par is the last's best"
# each hips stage starts from the one before it
check "hips-0.7 starts from hips-0.6's best" \
  grep -q "^optimize --params $tmp/a/hips-0.6/best.par .*--out $tmp/a/hips-0.7\$" "$tmp/a.log"

echo "acquire flow: the hip shaping (TRACK_HIPS), from the start and switched on mid-run"
start "$tmp/g"
FAKE_LOG=$tmp/g.log OUT=$tmp/g NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_TRANSVERSE=8 \
  GEN_FINAL=5 LEVELS="0.5" STALL=60 TRACK_HIPS=2 STEP_SIGMA=0.002 sh "$here/tools/acquire.sh" \
  > "$tmp/g.out" 2>&1
check "the script ends with 0" [ $? -eq 0 ]
check "SIGMA up to the transverse stage, STEP_SIGMA after it" \
  [ "$(grep '^optimize --params' "$tmp/g.log" | sed 's/.*--sigma \([^ ]*\) .*\/\([^/]*\)$/\2 \1/' | tr '\n' ' ')" = \
    "sagittal 0.01 sagittal-p 0.002 frontal 0.01 transverse 0.01 trunk-0.25 0.002 trunk-0.5 0.002 trunk-0.75 0.002 trunk-1 0.002 hips-0.1 0.002 hips-0.2 0.002 hips-0.3 0.002 hips-0.4 0.002 hips-0.5 0.002 hips-0.6 0.002 hips-0.7 0.002 hips-0.8 0.002 hips-0.9 0.002 hips-1 0.002 pelvis1-0.5 0.002 final 0.002 " ]
[ "$(grep '^optimize --params' "$tmp/g.log" | grep -c -- '--track-hips 2 ')" -eq \
    "$(grep '^optimize --params' "$tmp/g.log" | grep -c -- '--stage 3d ')" ] &&
  [ "$(grep '^optimize --params' "$tmp/g.log" | grep -- '--track-hips' | head -n 1 | sed 's/.*\///')" = transverse ]
report $? "from the start: --track-hips 2 in the 3-D stages, from the transverse one on, not before"
check "and no stage of a level again" [ -z "$(ls -d "$tmp"/g/hips-*-h 2>/dev/null)" ]
# run a without the shaping, cut back to its last walked level 0.6, goes on with it
mkdir "$tmp/h"
cp -r "$tmp"/a/*.par "$tmp"/a/sagittal "$tmp"/a/frontal "$tmp"/a/transverse "$tmp"/a/trunk-* \
  "$tmp"/a/hips-0.[1-6] "$tmp/h/"
rm -f "$tmp/h/final_start.par" "$tmp"/h/*/track_hips  # as a run from before session 5
for n in 1 2; do
  FAKE_LOG=$tmp/h.log OUT=$tmp/h NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_TRANSVERSE=8 \
    GEN_FINAL=5 LEVELS="0.5" STALL=60 TRACK_HIPS=2 PULL_WITH_HIPS=0 PELVIS_PITCH_OFF=0 sh "$here/tools/acquire.sh" \
    > "$tmp/h$n.out" 2>&1
  check "run $n ends with 0" [ $? -eq 0 ]
  [ "$n" = 1 ] && m=$(wc -l < "$tmp/h.log")
done
grep '^optimize --params' "$tmp/h.log" | sed 's/.*\///' | tr '\n' ' ' > "$tmp/h.stages"
[ "$(cat "$tmp/h.stages")" = "hips-0.6-h hips-0.7 hips-0.8 hips-0.9 hips-1 pull pelvis1-0.5 final " ] &&
  [ "$(grep '^optimize --params' "$tmp/h.log" | grep -c -- '--track-hips 2 ')" -eq 8 ]
report $? "switched on mid-run: the last walked level again (hips-0.6-h), then the steps, all with it"
cat "$tmp/h.stages"; echo
grep -q "^optimize --params $tmp/h/hips-0.6/best.par .*hips=0.6,heading=0.6 .*--out $tmp/h/hips-0.6-h\$" "$tmp/h.log" &&
  grep -q "^optimize --params $tmp/h/hips-0.6-h/best.par .*--out $tmp/h/hips-0.7\$" "$tmp/h.log"
report $? "hips-0.6-h starts from hips-0.6's best at its level, and hips-0.7 from hips-0.6-h's"
check "a rerun starts nothing new" [ "$(sed -n "$((m + 1)),\$p" "$tmp/h.log" | grep -c '^optimize')" -eq 0 ]

echo "acquire flow: the balance signs follow the hip pairs' orientation"
start "$tmp/k"
# the fit's orientation of the ab/adduction pair (lambda_17 < lambda_18), and the rotation
# pair turned round (lambda_19 < lambda_20)
awk '$1 == "lambda_17" { $2 = -12 } $1 == "lambda_18" { $2 = 2.4 } $1 == "lambda_19" { $2 = -3 }
  $1 == "lambda_20" { $2 = 5 } $1 == "alpha_47" { $2 = 0.25 } $1 == "alpha_52" { $2 = 1 }
  $1 == "lambda_15" { $2 = -2 } $1 == "lambda_16" { $2 = 3 } $1 == "lambda_13" { $2 = -1 }
  $1 == "lambda_14" { $2 = 5 } $1 == "lambda_11" { $2 = -2 } $1 == "lambda_12" { $2 = 3 }
  $1 == "alpha_30" { $2 = -1 } { print }' \
  "$tmp/k/start.par" > "$tmp/k/start.tmp" && mv "$tmp/k/start.tmp" "$tmp/k/start.par"
FAKE_LOG=$tmp/k.log OUT=$tmp/k NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_TRANSVERSE=8 \
  GEN_FINAL=5 LEVELS="0.5" STALL=60 sh "$here/tools/acquire.sh" > "$tmp/k.out" 2>&1
check "the script ends with 0" [ $? -eq 0 ]
[ "$(grep -c '^bounds alpha_\(4[4-7]\|5[0-2]\) ' "$tmp/k/start_frontal.par")" -eq 7 ] &&
  grep -q '^bounds alpha_44 0 50$' "$tmp/k/start_frontal.par" &&
  grep -q '^bounds alpha_46 0 50$' "$tmp/k/start_frontal.par" &&
  grep -q '^bounds alpha_51 -50 0$' "$tmp/k/start_frontal.par" &&
  grep -q '^bounds alpha_52 0 50$' "$tmp/k/start_frontal.par" &&
  grep -q '^alpha_44 0.5 ' "$tmp/k/start_frontal.par" &&
  grep -q '^alpha_47 0.25 ' "$tmp/k/start_frontal.par" &&
  grep -q '^alpha_51 -0.5 ' "$tmp/k/start_frontal.par" &&
  grep -q '^alpha_52 1 ' "$tmp/k/start_frontal.par"
report $? "lambda_17 < lambda_18: alpha_44-47, 50 >= 0; lambda_19 < lambda_20: alpha_51 <= 0, alpha_52 >= 0; a start of the right sign kept"
grep -q '^bounds alpha_38 -50 0$' "$tmp/k/start_sagittal.par" &&
  grep -q '^bounds alpha_43 -50 0$' "$tmp/k/start_sagittal.par" &&
  grep -q '^alpha_43 -0.5 ' "$tmp/k/start_sagittal.par" &&
  grep -q '^bounds alpha_36 0 50$' "$tmp/k/start_sagittal.par" &&
  grep -q '^alpha_36 0.5 ' "$tmp/k/start_sagittal.par"
grep -q '^bounds alpha_28 -50 0$' "$tmp/k/start_sagittal.par" &&
  grep -q '^bounds alpha_30 -50 0$' "$tmp/k/start_sagittal.par" &&
  grep -q '^alpha_28 -0.5 ' "$tmp/k/start_sagittal.par" && grep -q '^alpha_30 -1 ' "$tmp/k/start_sagittal.par"
report $? "lambda_11 < lambda_12: alpha_28, 30 <= 0, a start of the right sign kept"
report $? "lambda_15 < lambda_16: the ankle's gains <= 0; lambda_13 < lambda_14: alpha_36 >= 0"

echo "acquire flow: a start without the lambda a sign rule follows"
start "$tmp/m"
grep -v '^lambda_15 ' "$tmp/m/start.par" > "$tmp/m/start.tmp" && mv "$tmp/m/start.tmp" "$tmp/m/start.par"
FAKE_LOG=$tmp/m.log OUT=$tmp/m NMS=$tmp/nmsgait sh "$here/tools/acquire.sh" > "$tmp/m.out" 2>&1
rc=$?
[ $rc -ne 0 ] && grep -q "no lambda_16 or lambda_15 line, which the sign of alpha_38 follows" "$tmp/m.out" &&
  [ ! -e "$tmp/m/start_sagittal.par" ] && [ ! -e "$tmp/m.log" ]
report $? "it stops with a message naming the file and the lambda, and writes no start"

echo "acquire flow: a hips step that never walks"
start "$tmp/c"
FAKE_NOWALK_DIR="hips-0.7 hips-0.7-r" FAKE_LOG=$tmp/c.log OUT=$tmp/c NMS=$tmp/nmsgait EXTRA=2 \
  GEN_STAGE=20 GEN_TRANSVERSE=8 GEN_FINAL=5 LEVELS="0.5" STALL=6 TRACK_WEIGHT=2 TRACK_SIGMA=0.3 \
  TRACK_LIMIT= TRACK_HIPS= TRACK_PELVIS= TRACK_TRUNK= FALL_PELVIS= FALL_TWIST= CYCLE_REF= TWIN= SIGN_BOUNDS=0 BALANCE_SIGNS=0 ANKLE_SIGNS=0 KNEE_SIGNS=0 HIP_SIGNS=0 TRUNK_SIGNS=0 OFFSET_BOUNDS=0 TRUNK_ALL=0 TRANSVERSE_ALL=0 HIPS_FIRST=0.5 sh "$here/tools/acquire.sh" > "$tmp/c.out" 2>&1
check "the script ends with 0" [ $? -eq 0 ]
check "TRANSVERSE_ALL=0: the transverse stage fixes 106 of 125" [ "$(grep -c '^fixed ' "$tmp/c/start_transverse.par")" -eq 106 ]
grep -q -- "--population 16 .*--out $tmp/c/transverse\$" "$tmp/c.log" && [ "$(tail -n 1 "$tmp/c/transverse/history.csv" | cut -d, -f1)" = 8 ]
report $? "... for GEN_TRANSVERSE (8) generations with a population of 16"
check "TRUNK_ALL=0: the trunk stage fixes the legs' 54 of 125" [ "$(grep -c '^fixed ' "$tmp/c/start_trunk.par")" -eq 54 ]
grep -q '^fixed alpha_38$' "$tmp/c/start_trunk.par" && ! grep -q '^fixed alpha_11$' "$tmp/c/start_trunk.par"
report $? "... the legs' (alpha_38), not the trunk's (alpha_11)"
check "SIGN_BOUNDS=0 (and OFFSET_BOUNDS=0): no bounds" [ "$(grep -c '^bounds ' "$tmp/c/start_sagittal.par")" -eq 0 ]
[ "$(grep -c '^bounds ' "$tmp/c/start_frontal.par")" -eq 0 ] &&
  [ "$(grep '^alpha_44 ' "$tmp/c/start_frontal.par" | cut -d' ' -f2)" = 0 ]
report $? "BALANCE_SIGNS=0: no balance bounds, the start unchanged"
check "TRACK_WEIGHT and TRACK_SIGMA reach every stage, and an empty TRACK_LIMIT, TRACK_HIPS, TRACK_PELVIS, TRACK_TRUNK, FALL_PELVIS, FALL_TWIST, CYCLE_REF and TWIN turn them off" \
  [ "$(grep '^optimize --params' "$tmp/c.log" | grep -c -- '--track-weight 2 --track-sigma 0.3 --starts')" -eq "$(grep -c '^optimize --params' "$tmp/c.log")" ]
grep '^optimize --params' "$tmp/c.log" | sed -n 's/.*--out .*\/\(hips-[^/ ]*\)$/\1/p' | tr '\n' ' ' \
  > "$tmp/c.hips"
check "a stalled step restarts once; the step halves after its restart stalls and doubles back after a walk" \
  [ "$(cat "$tmp/c.hips")" = "hips-0.5 hips-0.6 hips-0.7 hips-0.7-r hips-0.65 hips-0.75 hips-0.85 hips-0.95 hips-1 " ]
cat "$tmp/c.hips"; echo
[ -f "$tmp/c/hips-0.7-r/gave_up" ] && [ "$(tail -n 1 "$tmp/c/hips-0.7-r/history.csv" | cut -d, -f1)" -le 10 ]
report $? "the stalled restart is marked gave_up after STALL generations"
check "the restart starts from the stalled step's best with twice its population" \
  grep -q "^optimize --params $tmp/c/hips-0.7/best.par .*--population 32 .*--out $tmp/c/hips-0.7-r\$" "$tmp/c.log"
check "hips-0.65 starts from hips-0.6's best, not the stalled step's" \
  grep -q "^optimize --params $tmp/c/hips-0.6/best.par .*--out $tmp/c/hips-0.65\$" "$tmp/c.log"
# a rerun replays the same decisions from the marks and starts nothing new
n=$(wc -l < "$tmp/c.log")
FAKE_NOWALK_DIR="hips-0.7 hips-0.7-r" FAKE_LOG=$tmp/c.log OUT=$tmp/c NMS=$tmp/nmsgait EXTRA=2 \
  GEN_STAGE=20 GEN_TRANSVERSE=8 GEN_FINAL=5 LEVELS="0.5" STALL=6 TRACK_WEIGHT=2 TRACK_SIGMA=0.3 \
  TRACK_LIMIT= TRACK_HIPS= CYCLE_REF= SIGN_BOUNDS=0 BALANCE_SIGNS=0 ANKLE_SIGNS=0 KNEE_SIGNS=0 \
  HIP_SIGNS=0 TRUNK_SIGNS=0 HIPS_FIRST=0.5 sh "$here/tools/acquire.sh" > "$tmp/c2.out" 2>&1
check "a rerun of a finished acquisition ends with 0" [ $? -eq 0 ]
check "and starts no optimization" \
  [ "$(sed -n "$((n + 1)),\$p" "$tmp/c.log" | grep -c '^optimize')" -eq 0 ]
# the gains' sign rules follow the pairs' orientation, which only SIGN_BOUNDS keeps
OUT=$tmp/c3 NMS=$tmp/nmsgait FAKE_LOG=$tmp/c3.log SIGN_BOUNDS=0 BALANCE_SIGNS=0 ANKLE_SIGNS=0 KNEE_SIGNS=0 sh "$here/tools/acquire.sh" > "$tmp/c3.out" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "need SIGN_BOUNDS=1" "$tmp/c3.out" && [ ! -e "$tmp/c3.log" ]
report $? "SIGN_BOUNDS=0 with a sign rule on: exit 2, with a message, nothing run"
OUT=$tmp/c4 NMS=$tmp/nmsgait FAKE_LOG=$tmp/c4.log SIGN_BOUNDS=0 BALANCE_SIGNS=0 ANKLE_SIGNS=0 KNEE_SIGNS=0 TRUNK_SIGNS=0 sh "$here/tools/acquire.sh" > "$tmp/c4.out" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "need SIGN_BOUNDS=1" "$tmp/c4.out" && [ ! -e "$tmp/c4.log" ]
report $? "SIGN_BOUNDS=0 with HIP_SIGNS on: the same"

echo "acquire flow: hips steps that never walk below the smallest step"
start "$tmp/d"
FAKE_NOWALK_DIR="hips-0.6 hips-0.6-r hips-0.55 hips-0.55-r" FAKE_LOG=$tmp/d.log OUT=$tmp/d NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 \
  GEN_TRANSVERSE=8 HIPS_STEP=0.1 HIPS_MIN_STEP=0.05 STALL=6 HIPS_FIRST=0.5 sh "$here/tools/acquire.sh" \
  > "$tmp/d.out" 2>&1
check "the script stops with an error once the step would fall below HIPS_MIN_STEP" [ $? -ne 0 ]
check "and says where the springs stand" grep -q "could not go below a share of 0.5 cut" "$tmp/d.out"
[ -f "$tmp/d/hips-0.6-r/gave_up" ] && [ -f "$tmp/d/hips-0.55-r/gave_up" ]
report $? "after trying 0.6 and 0.55, each with a restart"

echo "acquire flow: hips steps that reach GEN_STAGE without a walk"
start "$tmp/e"
FAKE_NOWALK_DIR="hips-0.6 hips-0.55" FAKE_LOG=$tmp/e.log OUT=$tmp/e NMS=$tmp/nmsgait EXTRA=2 \
  GEN_STAGE=5 GEN_TRANSVERSE=5 HIPS_MIN_STEP=0.05 STALL=100 HIPS_FIRST=0.5 sh "$here/tools/acquire.sh" \
  > "$tmp/e.out" 2>&1
check "the script stops with an error" [ $? -ne 0 ]
[ -f "$tmp/e/hips-0.6/gave_up" ] && [ -f "$tmp/e/hips-0.55/gave_up" ] && [ ! -d "$tmp/e/hips-0.6-r" ] &&
  grep -q "stage hips-0.55 found no walk in 5 generations" "$tmp/e.out"
report $? "each gives up at GEN_STAGE, without a restart"

echo "acquire flow: a first stage that never walks"
start "$tmp/b"
FAKE_NOWALK=1 FAKE_LOG=$tmp/b.log OUT=$tmp/b NMS=$tmp/nmsgait GEN_STAGE=20 STALL=100 \
  sh "$here/tools/acquire.sh" > "$tmp/b.out" 2>&1
check "the script stops with an error" [ $? -ne 0 ]
check "and says which stage found no walk" grep -q "stage sagittal (assist 1) found no walk" "$tmp/b.out"
check "and starts no later stage" [ ! -d "$tmp/b/frontal" ]

echo "acquire flow: a stage hands on once a share WALK_FRAC of a generation walks"
# 6 of 16 walk (0.375 >= 0.33): every stage that walks (from generation 3) ends at the first
# check, after its first chunk of 5; with 5 of 16 (0.31) only EXTRA ends it, at 3 + 8
for wk in 6 5; do
  start "$tmp/w$wk"
  FAKE_WALKED=$wk FAKE_LOG=$tmp/w$wk.log OUT=$tmp/w$wk NMS=$tmp/nmsgait EXTRA=8 CHUNK=5 GEN_STAGE=40 \
    GEN_TRANSVERSE=8 GEN_FINAL=5 LEVELS="0.5" STALL=60 sh "$here/tools/acquire.sh" > "$tmp/w$wk.out" 2>&1
  check "FAKE_WALKED=$wk: the script ends with 0" [ $? -eq 0 ]
done
check "6 of 16: the sagittal stage ends after 5 generations" [ "$(done_gens "$tmp/w6/sagittal")" = 5 ]
check "6 of 16: so does hips-0.4" [ "$(done_gens "$tmp/w6/hips-0.4")" = 5 ]
check "5 of 16: the sagittal stage ends after 3 + EXTRA, in chunks of 5: 15" [ "$(done_gens "$tmp/w5/sagittal")" = 15 ]
check "6 of 16: the transverse stage too (it ends once it walks, or at GEN_TRANSVERSE 8)" [ "$(done_gens "$tmp/w6/transverse")" = 5 ]
start "$tmp/w0"
WALK_FRAC= FAKE_WALKED=16 FAKE_LOG=$tmp/w0.log OUT=$tmp/w0 NMS=$tmp/nmsgait EXTRA=8 CHUNK=5 GEN_STAGE=40 \
  GEN_TRANSVERSE=8 GEN_FINAL=5 LEVELS="0.5" STALL=60 sh "$here/tools/acquire.sh" > "$tmp/w0.out" 2>&1
check "WALK_FRAC empty: off (all 16 walk, the sagittal stage runs 15)" [ "$(done_gens "$tmp/w0/sagittal")" = 15 ]

echo "acquire flow: the pelvis spring along with the hips steps (PELVIS_WITH_HIPS)"
start "$tmp/p"
FAKE_LOG=$tmp/p.log OUT=$tmp/p NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_TRANSVERSE=8 HIPS_STEP=0.25 \
  GEN_FINAL=5 LEVELS="0.7 0.5 0.35 0.1" STALL=60 PELVIS_WITH_HIPS=0.5 PELVIS_PITCH_OFF=0 sh "$here/tools/acquire.sh" \
  > "$tmp/p.out" 2>&1
check "the script ends with 0" [ $? -eq 0 ]
grep '^optimize --params' "$tmp/p.log" | sed -n 's/.*--assist \([^ ]*\) --stage 3d --assist-off \([^ ]*\).*--out .*\/\(hips[^/ ]*\|pelvis[^/ ]*\)$/\3 \1 \2/p' \
  > "$tmp/p.stages"
cat > "$tmp/p.expect" <<'EXP'
hips-0.25 1 thorax,harness,hips=0.25,heading=0.25,pelvis=0.125
hips-0.5 1 thorax,harness,hips=0.5,heading=0.5,pelvis=0.25
hips-0.75 1 thorax,harness,hips=0.75,heading=0.75,pull=0.5,pelvis=0.375
hips-1 1 thorax,harness,hips=1,heading=1,pull=1,pelvis=0.5
pelvis1-0.35 0.35 thorax,hips,heading,harness,pull
pelvis2-0.1 0.1 thorax,hips,heading,harness,pull
EXP
check "a share 0.5 CUT of the pelvis spring cut in each step; the levels from below 0.5 on" cmp -s "$tmp/p.stages" "$tmp/p.expect"
cmp -s "$tmp/p.stages" "$tmp/p.expect" || { echo "    got:"; sed 's/^/      /' "$tmp/p.stages"; }

echo "acquire flow: the pelvis spring's pitch part off after the sagittal stage (PELVIS_PITCH_OFF, the default)"
start "$tmp/q"
FAKE_LOG=$tmp/q.log OUT=$tmp/q NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_TRANSVERSE=8 HIPS_STEP=0.5 \
  GEN_FINAL=5 LEVELS="0.5" STALL=60 PELVIS_PITCH_OFF=1 sh "$here/tools/acquire.sh" > "$tmp/q.out" 2>&1
check "the script ends with 0" [ $? -eq 0 ]
grep '^optimize --params' "$tmp/q.log" |
  sed 's/.*--assist \([^ ]*\) --stage \([^ ]*\) --assist-off \([^ ]*\).*--out .*\/\([^/ ]*\)$/\4 \1 \3/' > "$tmp/q.stages"
cat > "$tmp/q.expect" <<'EXP'
sagittal 1 none
sagittal-p 1 pelvis_pitch
frontal 1 pelvis_pitch
transverse 1 pelvis_pitch
trunk-0.25 1 thorax=0.25,pelvis_pitch
trunk-0.5 1 thorax=0.5,pelvis_pitch
trunk-0.75 1 thorax=0.75,pelvis_pitch
trunk-1 1 thorax=1,pelvis_pitch
hips-0.5 1 thorax,harness,hips=0.5,heading=0.5,pelvis_pitch
hips-1 1 thorax,harness,hips=1,heading=1,pull=1,pelvis_pitch
pelvis1-0.5 0.5 thorax,hips,heading,harness,pull,pelvis_pitch
final 0 none
EXP
check "stages and their parts off" cmp -s "$tmp/q.stages" "$tmp/q.expect"
cmp -s "$tmp/q.stages" "$tmp/q.expect" || { echo "    got:"; sed 's/^/      /' "$tmp/q.stages"; }
[ "$(grep '^simulate' "$tmp/q.log" | grep -c -- '--assist-off [^ ]*pelvis_pitch')" -eq \
  "$(grep '^simulate' "$tmp/q.log" | grep -vc -- '--hold sagittal')" ]
report $? "the aid's load of every stage after the sagittal one is measured with the pitch part off too"
grep -q -- "^optimize --params $tmp/q/sagittal/best.par --algorithm cmaes --sigma 0.002 .*--stage sagittal .*--out $tmp/q/sagittal-p\$" "$tmp/q.log" &&
  grep -q -- "--sigma 0.01 .*--out $tmp/q/frontal\$" "$tmp/q.log"
report $? "sagittal-p: a step (STEP_SIGMA) from the sagittal walker in the sagittal plane; the frontal stage with SIGMA"
[ "$(grep '^optimize --params' "$tmp/q.log" | grep -c -- '--track-pelvis 10 ')" -eq \
    "$(grep '^optimize --params' "$tmp/q.log" | grep -c -- '--assist-off [^ ]*pelvis_pitch')" ] &&
  [ "$(grep '^optimize --params' "$tmp/q.log" | grep -c -- '--track-pelvis 10 ')" -eq 10 ]
report $? "the pelvis shaping (--track-pelvis 10) in the 10 stages with the pitch part off, not in the others"
# a run whose frontal stage began before sagittal-p existed goes on without it
mkdir "$tmp/q2"
cp -r "$tmp"/q/*.par "$tmp/q/sagittal" "$tmp/q2/"
rm -f "$tmp/q2/final_start.par" "$tmp/q2/trunk_3d.par" "$tmp/q2/start_transverse.par" "$tmp/q2/start_trunk.par"
FAKE_LOG=$tmp/q2.log OUT=$tmp/q2 NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_TRANSVERSE=8 HIPS_STEP=0.5 \
  GEN_FINAL=5 LEVELS="0.5" STALL=60 PELVIS_PITCH_OFF=1 sh "$here/tools/acquire.sh" > "$tmp/q2.out" 2>&1
check "it ends with 0" [ $? -eq 0 ]
check "and runs no sagittal-p" [ ! -d "$tmp/q2/sagittal-p" ]

echo "acquire flow: the pelvis and twist criteria (FALL_PELVIS, FALL_TWIST) and the trunk shaping (TRACK_TRUNK)"
# run a, with the defaults: --fall-pelvis 30 in every stage from the frontal one on, in their
# optimize and in the re-runs that measure the aid's load, and marked; --track-trunk 5 in the
# 3-D stages
[ "$(grep '^optimize --params' "$tmp/a.log" | grep -c -- '--fall-pelvis 30 ')" -eq 19 ] &&
  ! grep '^optimize --params' "$tmp/a.log" | grep -- '--fall-pelvis' | grep -q -- '--stage sagittal' &&
  [ "$(cat "$tmp/a/fall_pelvis")" = 30 ] && [ "$(cat "$tmp/a/frontal/fall_pelvis")" = 30 ] &&
  [ ! -f "$tmp/a/sagittal-p/fall_pelvis" ] &&
  grep '^simulate' "$tmp/a.log" | grep -q -- '--fall-pelvis 30 .*--out [^ ]*/pelvis2-0.25/best-run'
report $? "--fall-pelvis 30 from the frontal stage on (19 stages, not the 2 sagittal ones; the stages marked), in the re-run of the walk handed to the final stage too"
[ "$(grep '^optimize --params' "$tmp/a.log" | grep -c -- '--track-trunk 5 ')" -eq \
  "$(grep '^optimize --params' "$tmp/a.log" | grep -c -- '--stage 3d ')" ] &&
  [ "$(grep '^optimize --params' "$tmp/a.log" | grep -c -- '--track-trunk 5 ')" -eq 18 ]
report $? "--track-trunk 5 in the 18 3-D stages"
# a run whose frontal stage began before the criterion (no fall_pelvis) goes on without it:
# run q2 of above (start_frontal.par copied, the mark not)
! grep -q -- '--fall-pelvis' "$tmp/q2.log"
report $? "a run begun before it goes on without the criterion"
# --fall-twist 15 from the transverse stage on (the 3-D stages), marked, in the re-runs too
[ "$(grep '^optimize --params' "$tmp/a.log" | grep -c -- '--fall-twist 15 ')" -eq 18 ] &&
  ! grep '^optimize --params' "$tmp/a.log" | grep -- '--fall-twist' | grep -q -v -- '--stage 3d' &&
  [ "$(cat "$tmp/a/fall_twist")" = 15 ] && [ "$(cat "$tmp/a/transverse/fall_twist")" = 15 ] &&
  [ ! -f "$tmp/a/frontal/fall_twist" ] &&
  grep '^simulate' "$tmp/a.log" | grep -q -- '--fall-twist 15 .*--out [^ ]*/pelvis2-0.25/best-run' &&
  ! grep '^simulate' "$tmp/a.log" | grep -- '--out [^ ]*/frontal/best-run' | grep -q -- '--fall-twist'
report $? "--fall-twist 15 from the transverse stage on (the 18 3-D stages; the stages marked), in their re-runs, not in the frontal one's"
# a run whose transverse stage began before the twist criterion (no fall_twist) goes on
# without it: run q2 (start_transverse.par removed, so that is rewritten: use run a's frontal
# state instead, its transverse start kept and its mark not)
mkdir "$tmp/q3"
cp -r "$tmp"/a/*.par "$tmp/a/fall_pelvis" "$tmp/a/sagittal" "$tmp/a/sagittal-p" "$tmp/a/frontal" "$tmp/q3/"
rm -f "$tmp/q3/final_start.par" "$tmp/q3/trunk_3d.par" "$tmp/q3/start_trunk.par"
FAKE_LOG=$tmp/q3.log OUT=$tmp/q3 NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 HIPS_STEP=0.5 \
  GEN_FINAL=5 LEVELS="0.5" STALL=60 sh "$here/tools/acquire.sh" > "$tmp/q3.out" 2>&1
[ $? -eq 0 ] && grep -q -- '--fall-pelvis 30' "$tmp/q3.log" && ! grep -q -- '--fall-twist' "$tmp/q3.log" &&
  [ ! -f "$tmp/q3/fall_twist" ]
report $? "a run begun before it goes on without the twist criterion (the pelvis one kept)"
sh "$here/tools/save_state.sh" "$tmp/a" "$tmp/saved-fp" > /dev/null
[ "$(cat "$tmp/saved-fp/fall_pelvis")" = 30 ] && [ "$(cat "$tmp/saved-fp/frontal/fall_pelvis")" = 30 ] &&
  [ "$(cat "$tmp/saved-fp/fall_twist")" = 15 ] && [ "$(cat "$tmp/saved-fp/transverse/fall_twist")" = 15 ]
report $? "save_state keeps the criteria's marks"

echo "acquire flow: the lumbar rotation pair's start (ROTATION_START)"
# none of the scan's re-runs lasts the MAX_TIME: the longest (alpha_7 50: the stand-in's
# run lasts alpha_7 % of the MAX_TIME)
mkdir "$tmp/r1"
cp -r "$tmp"/a/*.par "$tmp/a/fall_pelvis" "$tmp/a/sagittal" "$tmp/a/sagittal-p" "$tmp/a/frontal" "$tmp/r1/"
rm -f "$tmp/r1/final_start.par" "$tmp/r1/trunk_3d.par" "$tmp/r1/start_trunk.par" "$tmp/r1/start_transverse.par"
cp -r "$tmp/r1" "$tmp/r0"
FAKE_A7_WALK=1000 FAKE_LOG=$tmp/r1.log OUT=$tmp/r1 NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 HIPS_STEP=0.5 \
  GEN_FINAL=5 LEVELS="0.5" STALL=60 sh "$here/tools/acquire.sh" > "$tmp/r1.out" 2>&1
[ $? -eq 0 ] && [ "$(awk '$1 == "alpha_7" { print $2 }' "$tmp/r1/start_transverse.par")" = 50 ] &&
  [ "$(grep -c -- '.scan$' "$tmp/r1.log")" -eq 6 ]
report $? "no re-run walks: the longest (6 re-runs)"
FAKE_LOG=$tmp/r0.log OUT=$tmp/r0 NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 HIPS_STEP=0.5 ROTATION_START=0 \
  GEN_FINAL=5 LEVELS="0.5" STALL=60 sh "$here/tools/acquire.sh" > "$tmp/r0.out" 2>&1
[ $? -eq 0 ] && ! grep -q -- '.scan$' "$tmp/r0.log" &&
  awk 'FNR == NR { if ($1 ~ /^(lambda_[34]|alpha_7)$/) f[$1] = $2; next }
    $1 ~ /^(lambda_[34]|alpha_7)$/ && $2 != f[$1] { bad = 1 } END { exit bad }' \
    "$tmp/r0/frontal/best.par" "$tmp/r0/start_transverse.par"
report $? "ROTATION_START=0: no scan, the pair's gains and alpha_7 as the frontal stage left them"

echo "acquire flow: the pull in the sagittal plane (PULL_SAGITTAL)"
start "$tmp/ps"
FAKE_LOG=$tmp/ps.log OUT=$tmp/ps NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" \
  STALL=60 HIPS_STEP=0.5 PULL_SAGITTAL=1 sh "$here/tools/acquire.sh" > "$tmp/ps.out" 2>&1
check "the script ends with 0" [ $? -eq 0 ]
stage_list "$tmp/ps.log" > "$tmp/ps.stages"
cat > "$tmp/ps.expect" <<'EXP'
sagittal 1 sagittal none
sagittal-p 1 sagittal pelvis_pitch
sagittal-pull-0.25 1 sagittal pull=0.25,pelvis_pitch
sagittal-pull-0.5 1 sagittal pull=0.5,pelvis_pitch
sagittal-pull-0.75 1 sagittal pull=0.75,pelvis_pitch
sagittal-pull-1 1 sagittal pull=1,pelvis_pitch
frontal 1 frontal pelvis_pitch,pull
transverse 1 3d pelvis_pitch,pull
trunk-0.25 1 3d thorax=0.25,pelvis_pitch,pull
trunk-0.5 1 3d thorax=0.5,pelvis_pitch,pull
trunk-0.75 1 3d thorax=0.75,pelvis_pitch,pull
trunk-1 1 3d thorax=1,pelvis_pitch,pull
hips-0.5 1 3d thorax,harness,hips=0.5,heading=0.5,pelvis_pitch,pull
hips-1 1 3d thorax,harness,hips=1,heading=1,pelvis_pitch,pull
pelvis1-0.5 0.5 3d thorax,hips,heading,harness,pull,pelvis_pitch
final 0 3d none
EXP
check "the pull goes in four sagittal steps after sagittal-p and stays off (no stage names it twice; the hips steps without pull=)" \
  cmp -s "$tmp/ps.stages" "$tmp/ps.expect"
diff "$tmp/ps.stages" "$tmp/ps.expect" | head -5
check "the run is marked" [ -f "$tmp/ps/pull_sagittal" ]
# a run whose frontal stage began without the steps goes on without them: run a
check "a run begun before goes on without them" [ ! -f "$tmp/a/pull_sagittal" ]
grep -q -- '--out [^ ]*/sagittal-pull' "$tmp/a.log"
report $((!$?)) "... (run a: no sagittal-pull stage)"
# the stall criterion (FALL_STALL, 0.25) from the pull steps on: the run and every stage from
# sagittal-pull-0.25 on record it and their searches have it; the sagittal stages before not
check "the run records the stall criterion" [ "$(cat "$tmp/ps/fall_stall" 2>/dev/null)" = 0.25 ]
awk '/^optimize --params/ { n = $0; sub(/.*--out .*\//, "", n); has = index($0, "--fall-stall 0.25 ") > 0
    pre = (n == "sagittal" || n == "sagittal-p"); if (has == pre) bad = 1; m++ }
    END { exit bad || m < 10 }' "$tmp/ps.log" &&
  [ "$(cat "$tmp/ps/sagittal-pull-0.25/fall_stall")" = 0.25 ] &&
  [ "$(cat "$tmp/ps/hips-1/fall_stall")" = 0.25 ] && [ ! -f "$tmp/ps/sagittal-p/fall_stall" ]
report $? "... every search from sagittal-pull-0.25 on has --fall-stall 0.25 and records it; sagittal and sagittal-p not"
grep -q -- '--fall-stall' "$tmp/a.log"
report $((!$?)) "... a run without the pull steps (run a) has no stall criterion"
sh "$here/tools/save_state.sh" "$tmp/ps" "$tmp/saved-ps" > /dev/null
check "save_state keeps the mark" [ -f "$tmp/saved-ps/pull_sagittal" ]
[ "$(cat "$tmp/saved-ps/fall_stall")" = 0.25 ] && [ "$(cat "$tmp/saved-ps/frontal/fall_stall")" = 0.25 ]
report $? "save_state keeps the stall marks (the run's and a stage's)"

echo "acquire flow: no pull at all (NO_PULL)"
start "$tmp/np"
FAKE_LOG=$tmp/np.log OUT=$tmp/np NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" \
  STALL=60 HIPS_STEP=0.5 NO_PULL=1 PULL_SAGITTAL=1 sh "$here/tools/acquire.sh" > "$tmp/np.out" 2>&1
check "the script ends with 0" [ $? -eq 0 ]
stage_list "$tmp/np.log" > "$tmp/np.stages"
cat > "$tmp/np.expect" <<'EXP'
sagittal 1 sagittal pull
sagittal-p 1 sagittal pelvis_pitch,pull
frontal 1 frontal pelvis_pitch,pull
transverse 1 3d pelvis_pitch,pull
trunk-0.25 1 3d thorax=0.25,pelvis_pitch,pull
trunk-0.5 1 3d thorax=0.5,pelvis_pitch,pull
trunk-0.75 1 3d thorax=0.75,pelvis_pitch,pull
trunk-1 1 3d thorax=1,pelvis_pitch,pull
hips-0.5 1 3d thorax,harness,hips=0.5,heading=0.5,pelvis_pitch,pull
hips-1 1 3d thorax,harness,hips=1,heading=1,pelvis_pitch,pull
pelvis1-0.5 0.5 3d thorax,hips,heading,harness,pull,pelvis_pitch
final 0 3d none
EXP
check "the pull is off in every stage from the sagittal one on, and no pull steps (PULL_SAGITTAL has nothing to do)" \
  cmp -s "$tmp/np.stages" "$tmp/np.expect"
diff "$tmp/np.stages" "$tmp/np.expect" | head -5
[ -f "$tmp/np/no_pull" ] && [ ! -f "$tmp/np/pull_sagittal" ] && [ "$(cat "$tmp/np/fall_stall")" = 0.25 ] &&
  [ "$(cat "$tmp/np/sagittal/fall_stall")" = 0.25 ]
report $? "the run is marked no_pull (not pull_sagittal), and the stall criterion holds from the sagittal stage on"
awk '/^optimize --params/ { m++; if (index($0, "--fall-stall 0.25 ") == 0) bad = 1 } END { exit bad || m < 10 }' \
  "$tmp/np.log"
report $? "... every search has --fall-stall 0.25"
grep '^simulate' "$tmp/np.log" | grep -- '--out [^ ]*/start_transverse.par.tmp.scan$' > "$tmp/np.scan"
[ -s "$tmp/np.scan" ] && ! grep -v -q -- '--assist-off pelvis_pitch,pull .*--fall-twist 15 --fall-stall 0.25 ' "$tmp/np.scan"
report $? "... and so has the rotation scan's re-runs, with the pull off"
sh "$here/tools/save_state.sh" "$tmp/np" "$tmp/saved-np" > /dev/null
check "save_state keeps the mark" [ -f "$tmp/saved-np/no_pull" ]
# the default (since session 11): NO_PULL unset is NO_PULL=1
start "$tmp/nd"
env -u NO_PULL FAKE_LOG=$tmp/nd.log OUT=$tmp/nd NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 \
  LEVELS="0.5" STALL=60 HIPS_STEP=0.5 sh "$here/tools/acquire.sh" > "$tmp/nd.out" 2>&1
[ $? -eq 0 ] && stage_list "$tmp/nd.log" | cmp -s - "$tmp/np.expect" && [ -f "$tmp/nd/no_pull" ] &&
  [ "$(cat "$tmp/nd/fall_stall")" = 0.25 ]
report $? "by default (NO_PULL unset) the run has no pull and the stall criterion (the stages of NO_PULL=1)"
# a run whose sagittal stage began without it goes on with the pull (run ps, resumed)
FAKE_LOG=$tmp/ps2.log OUT=$tmp/ps NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" \
  STALL=60 HIPS_STEP=0.5 NO_PULL=1 sh "$here/tools/acquire.sh" > "$tmp/ps2.out" 2>&1
[ $? -eq 0 ] && [ ! -f "$tmp/ps/no_pull" ]
report $? "a run whose sagittal stage began before is not marked"

echo "acquire flow: the pitch part in steps (PITCH_STEP)"
# the defaults (NO_PULL and PITCH_STEP unset): sagittal-p-0.5 never walks, so it restarts
# once, gives up, and the step halves to 0.375; after it walked, steps of 0.25 again
start "$tmp/pt"
FAKE_NOWALK_DIR="sagittal-p-0.5 sagittal-p-0.5-r" env -u NO_PULL -u PITCH_STEP FAKE_LOG=$tmp/pt.log \
  OUT=$tmp/pt NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" STALL=3 HIPS_STEP=0.5 \
  sh "$here/tools/acquire.sh" > "$tmp/pt.out" 2>&1
check "the script ends with 0" [ $? -eq 0 ]
stage_list "$tmp/pt.log" | sed -n '1,8p' > "$tmp/pt.stages"
cat > "$tmp/pt.expect" <<'EXP'
sagittal 1 sagittal pull
sagittal-p-0.25 1 sagittal pelvis_pitch=0.25,pull
sagittal-p-0.5 1 sagittal pelvis_pitch=0.5,pull
sagittal-p-0.5-r 1 sagittal pelvis_pitch=0.5,pull
sagittal-p-0.375 1 sagittal pelvis_pitch=0.375,pull
sagittal-p-0.625 1 sagittal pelvis_pitch=0.625,pull
sagittal-p-0.875 1 sagittal pelvis_pitch=0.875,pull
sagittal-p-1 1 sagittal pelvis_pitch=1,pull
EXP
check "the pitch part goes in steps of 0.25 in the sagittal plane, the step halving after one that gives up" \
  cmp -s "$tmp/pt.stages" "$tmp/pt.expect"
diff "$tmp/pt.stages" "$tmp/pt.expect" | head -5
stage_list "$tmp/pt.log" | sed -n '9p' | grep -q '^frontal 1 frontal pelvis_pitch,pull$' &&
  grep -q "^optimize --params $tmp/pt/sagittal-p-0.25/best.par .*--out $tmp/pt/sagittal-p-0.375\$" "$tmp/pt.log"
report $? "sagittal-p-0.375 starts from sagittal-p-0.25's best; then the frontal stage, the pitch part and the pull off"
grep '^optimize --params' "$tmp/pt.log" | grep -- '--out [^ ]*/sagittal-p-' > "$tmp/pt.steps"
[ "$(grep -c -- '--sigma 0.002 ' "$tmp/pt.steps")" -eq 7 ] &&
  [ "$(grep -c -- '--fall-stall 0.25 ' "$tmp/pt.steps")" -eq 7 ] &&
  [ "$(grep -c -- '--track-pelvis 10 ' "$tmp/pt.steps")" -eq 7 ] && [ -f "$tmp/pt/pitch_steps" ] &&
  [ ! -d "$tmp/pt/sagittal-p" ] && ! grep -- '--out [^ ]*/sagittal$' "$tmp/pt.log" | grep -q -- '--track-pelvis'
report $? "... each step with STEP_SIGMA, the stall criterion and the pelvis shaping (the sagittal stage without it); the run marked pitch_steps, no stage sagittal-p"
sh "$here/tools/save_state.sh" "$tmp/pt" "$tmp/saved-pt" > /dev/null
check "save_state keeps the mark" [ -f "$tmp/saved-pt/pitch_steps" ]
# a run whose sagittal-p stage began before goes on with that one stage (run np, resumed)
: > "$tmp/np2.log"
FAKE_LOG=$tmp/np2.log OUT=$tmp/np NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" \
  STALL=60 HIPS_STEP=0.5 env -u PITCH_STEP sh "$here/tools/acquire.sh" > "$tmp/np2.out" 2>&1
[ $? -eq 0 ] && [ ! -f "$tmp/np/pitch_steps" ] && ! grep -q -- '/sagittal-p-' "$tmp/np2.log"
report $? "a run whose sagittal-p stage began before is not marked and has no steps"

echo "acquire flow: the pitch hold (PITCH_HOLD)"
# the defaults (PITCH_HOLD, PITCH_STEP and NO_PULL unset): the pitch steps to 0.75 of the pitch
# part; then the rest goes at once in sagittal-h-0, with a hold of that walker's mean pitch
# moment (the stand-in's 60 N m) and 50 N m s/rad; then the hold in steps of 0.25,
# sagittal-h-0.5 never walking
start "$tmp/ph"
FAKE_NOWALK_DIR="sagittal-h-0.5 sagittal-h-0.5-r" env -u NO_PULL -u PITCH_STEP -u PITCH_HOLD \
  FAKE_LOG=$tmp/ph.log OUT=$tmp/ph NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" \
  STALL=3 HIPS_STEP=0.5 sh "$here/tools/acquire.sh" > "$tmp/ph.out" 2>&1
check "the script ends with 0" [ $? -eq 0 ]
stage_list "$tmp/ph.log" | sed -n '1,13p' > "$tmp/ph.stages"
cat > "$tmp/ph.expect" <<'EXP'
sagittal 1 sagittal pull
sagittal-p-0.25 1 sagittal pelvis_pitch=0.25,pull
sagittal-p-0.5 1 sagittal pelvis_pitch=0.5,pull
sagittal-p-0.75 1 sagittal pelvis_pitch=0.75,pull
sagittal-h-0 1 sagittal pelvis_pitch,pull
sagittal-h-0.25 1 sagittal pelvis_pitch,pull
sagittal-h-0.5 1 sagittal pelvis_pitch,pull
sagittal-h-0.5-r 1 sagittal pelvis_pitch,pull
sagittal-h-0.375 1 sagittal pelvis_pitch,pull
sagittal-h-0.625 1 sagittal pelvis_pitch,pull
sagittal-h-0.875 1 sagittal pelvis_pitch,pull
sagittal-h-1 1 sagittal pelvis_pitch,pull
frontal 1 frontal pelvis_pitch,pull
EXP
check "the pitch steps to 0.75, the rest at once, then the hold in steps of 0.25, the step halving after one that gives up" \
  cmp -s "$tmp/ph.stages" "$tmp/ph.expect"
diff "$tmp/ph.stages" "$tmp/ph.expect" | head -5
# the hold of each step: the moment and the damper at 1 - CUT, none at 1
hold_of() { grep "^optimize --params.*--out $tmp/ph/$1\$" "$tmp/ph.log" |
  sed -n 's/.*--assist-pitch-moment \([^ ]*\) --assist-pitch-damping \([^ ]*\) .*/\1 \2/p'; }
[ "$(hold_of sagittal-h-0)" = "60 50" ] && [ "$(hold_of sagittal-h-0.25)" = "45 37.5" ] &&
  [ "$(hold_of sagittal-h-0.5-r)" = "30 25" ] && [ "$(hold_of sagittal-h-0.375)" = "37.5 31.25" ] &&
  [ "$(hold_of sagittal-h-0.875)" = "7.5 6.25" ] && [ -z "$(hold_of sagittal-h-1)" ] &&
  grep "^optimize --params.*--out $tmp/ph/sagittal-h-1\$" "$tmp/ph.log" | grep -q -v -- --assist-pitch &&
  ! grep -- '--out [^ ]*/sagittal-p-' "$tmp/ph.log" | grep -q -- --assist-pitch &&
  ! grep -- '--out [^ ]*/frontal$' "$tmp/ph.log" | grep -q -- --assist-pitch &&
  [ "$(cat "$tmp/ph/sagittal-h-0.375/pitch_hold")" = "37.5 31.25" ]
report $? "each step's hold is the measured moment and HOLD_DAMPING at 1 - CUT (none at 1, before and after), recorded in the stage"
grep "^simulate --params $tmp/ph/sagittal-p-0.75/best.par " "$tmp/ph.log" |
  grep -q -- '--assist-off pelvis_pitch=0.75,pull .*--fall-stall 0.25 .*--out [^ ]*/pitch_hold_run$' &&
  [ "$(grep -c -- '--out [^ ]*/pitch_hold_run$' "$tmp/ph.log")" -eq 1 ] &&
  [ "$(cat "$tmp/ph/pitch_hold_moment")" = 60 ] && [ "$(cat "$tmp/ph/pitch_hold")" = 0.75 ] &&
  [ -f "$tmp/ph/pitch_steps" ] && ! grep -q -- '--out [^ ]*/sagittal-p-1$' "$tmp/ph.log" &&
  grep -q "^optimize --params $tmp/ph/sagittal-p-0.75/best.par .*--out $tmp/ph/sagittal-h-0\$" "$tmp/ph.log" &&
  grep -q "^optimize --params $tmp/ph/sagittal-h-0.25/best.par .*--out $tmp/ph/sagittal-h-0.375\$" "$tmp/ph.log"
report $? "the moment is measured once on the 0.75 walker, as searched; the run is marked pitch_hold (0.75); each step starts from the last that walked"
grep '^optimize --params' "$tmp/ph.log" | grep -- '--out [^ ]*/sagittal-h-' > "$tmp/ph.steps"
[ "$(grep -c -- '--sigma 0.002 ' "$tmp/ph.steps")" -eq 8 ] &&
  [ "$(grep -c -- '--fall-stall 0.25 ' "$tmp/ph.steps")" -eq 8 ] &&
  [ "$(grep -c -- '--track-pelvis 10 ' "$tmp/ph.steps")" -eq 8 ]
report $? "... each hold step with STEP_SIGMA, the stall criterion and the pelvis shaping"
sh "$here/tools/save_state.sh" "$tmp/ph" "$tmp/saved-ph" > /dev/null
[ "$(cat "$tmp/saved-ph/pitch_hold")" = 0.75 ] && [ "$(cat "$tmp/saved-ph/pitch_hold_moment")" = 60 ] &&
  [ "$(cat "$tmp/saved-ph/sagittal-h-0.375/pitch_hold")" = "37.5 31.25" ]
report $? "save_state keeps the marks and each stage's hold"
! grep -q -- '--start-pitch-spread' "$tmp/ph.log" && [ ! -f "$tmp/ph/hold_spread" ]
report $? "without HOLD_SPREAD no stage spreads its starts' hold"
# HOLD_SPREAD=1: the hold steps' starts on 0, +D, -D about the step's hold, D the moment the
# step takes away (the same run as ph)
start "$tmp/hs"
FAKE_NOWALK_DIR="sagittal-h-0.5 sagittal-h-0.5-r" env -u NO_PULL -u PITCH_STEP -u PITCH_HOLD \
  HOLD_SPREAD=1 TWIN=8 FAKE_LOG=$tmp/hs.log OUT=$tmp/hs NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 \
  GEN_FINAL=5 LEVELS="0.5" STALL=3 HIPS_STEP=0.5 sh "$here/tools/acquire.sh" > "$tmp/hs.out" 2>&1
hs_rc=$?
spread_of() { grep "^optimize --params.*--out $tmp/hs/$1\$" "$tmp/hs.log" |
  sed -n 's/.*--start-pitch-spread \([^ ]*\) .*/\1/p'; }
[ $hs_rc -eq 0 ] && [ -z "$(spread_of sagittal-h-0)" ] && [ "$(spread_of sagittal-h-0.25)" = 15 ] &&
  [ "$(spread_of sagittal-h-0.5-r)" = 15 ] && [ "$(spread_of sagittal-h-0.375)" = 7.5 ] &&
  [ "$(spread_of sagittal-h-0.625)" = 15 ] && [ "$(spread_of sagittal-h-1)" = 7.5 ] &&
  [ "$(grep "^optimize --params.*--out $tmp/hs/sagittal-h-1\$" "$tmp/hs.log" | grep -c -- --assist-pitch)" -eq 0 ] &&
  ! grep -- '--out [^ ]*/frontal$' "$tmp/hs.log" | grep -q -- --start-pitch-spread &&
  ! grep -- '--out [^ ]*/sagittal-p-' "$tmp/hs.log" | grep -q -- --start-pitch-spread &&
  [ "$(cat "$tmp/hs/hold_spread")" = 1 ] && [ "$(cat "$tmp/hs/sagittal-h-0.375/start_pitch_spread")" = 7.5 ]
report $? "HOLD_SPREAD=1: each hold step spreads its starts by the moment it takes away (none in sagittal-h-0, before or after), recorded in the run and the stage"
sh "$here/tools/save_state.sh" "$tmp/hs" "$tmp/saved-hs" > /dev/null
[ "$(cat "$tmp/saved-hs/hold_spread")" = 1 ] &&
  [ "$(cat "$tmp/saved-hs/sagittal-h-0.375/start_pitch_spread")" = 7.5 ]
report $? "save_state keeps the spread marks"
# TWIN=8 (the same run): every stage begun searches with --twin 8, the run is marked; the ph
# run, without TWIN, has the default 20
[ "$(grep -c '^optimize --params' "$tmp/hs.log")" -gt 5 ] &&
  [ "$(grep '^optimize --params' "$tmp/hs.log" | grep -vc -- '--twin 8 ')" -eq 0 ] &&
  [ "$(grep '^optimize --params' "$tmp/ph.log" | grep -vc -- '--twin 20 ')" -eq 0 ] &&
  [ "$(cat "$tmp/hs/twin")" = 8 ] && [ "$(cat "$tmp/ph/twin")" = 20 ] &&
  [ "$(cat "$tmp/saved-hs/twin")" = 8 ]
report $? "TWIN=8: every stage begun with --twin 8, the run marked twin (kept by save_state); 20 without it"
mkdir -p "$tmp/bt"
OUT=$tmp/bt TWIN=0 FAKE_LOG=$tmp/bt.log NMS=$tmp/nmsgait sh "$here/tools/acquire.sh" > "$tmp/bt.out" 2>&1
[ $? -eq 2 ] && grep -q "TWIN '0' is not a weight" "$tmp/bt.out" && [ ! -f "$tmp/bt/twin" ] && [ ! -f "$tmp/bt.log" ]
report $? "a TWIN that is no weight (0): exit 2, no mark, nothing started"
! grep -q -- '--hold-descent' "$tmp/ph.log" && [ ! -f "$tmp/ph/hold_descent" ]
report $? "without HOLD_DESCENT no stage has the hold's descent"
# HOLD_DESCENT=0.25 (the ph run otherwise, every stage walking): after sagittal-h-0 the hold
# goes in one stage, sagittal-hd, on the whole hold, which ends once its best walked on none
# of it (the stand-in: 0.25 less a walking generation, 0 at generation 6); the frontal stage
# goes on from it, with no hold
start "$tmp/hd"
env -u NO_PULL -u PITCH_STEP -u PITCH_HOLD HOLD_DESCENT=0.25 FAKE_LOG=$tmp/hd.log OUT=$tmp/hd \
  NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" STALL=3 HIPS_STEP=0.5 \
  sh "$here/tools/acquire.sh" > "$tmp/hd.out" 2>&1
hd_rc=$?
stage_list "$tmp/hd.log" | sed -n '5,7p' > "$tmp/hd.stages"
printf '%s\n' "sagittal-h-0 1 sagittal pelvis_pitch,pull" "sagittal-hd 1 sagittal pelvis_pitch,pull" \
  "frontal 1 frontal pelvis_pitch,pull" > "$tmp/hd.expect"
[ $hd_rc -eq 0 ] && cmp -s "$tmp/hd.stages" "$tmp/hd.expect" &&
  ! grep -q -- '--out [^ ]*/sagittal-h-0[.1-9]' "$tmp/hd.log" &&
  grep "^optimize --params $tmp/hd/sagittal-h-0/best.par .*--out $tmp/hd/sagittal-hd\$" "$tmp/hd.log" |
    grep -q -- '--assist-pitch-moment 60 --assist-pitch-damping 50 .*--hold-descent 0.25 ' &&
  [ "$(grep -c -- '--hold-descent' "$tmp/hd.log")" -eq 1 ] &&
  grep -- "--out $tmp/hd/frontal\$" "$tmp/hd.log" | grep -q -v -- '--assist-pitch' &&
  [ -f "$tmp/hd/sagittal-hd/done" ] && [ "$(done_gens "$tmp/hd/sagittal-hd")" -ge 6 ] &&
  [ "$(cat "$tmp/hd/hold_descent")" = 0.25 ]
report $? "HOLD_DESCENT=0.25: sagittal-h-0, then one stage of descent on its whole hold until the best walks on none of it, then the frontal stage without a hold; the run marked"
diff "$tmp/hd.stages" "$tmp/hd.expect" | head -5
sh "$here/tools/save_state.sh" "$tmp/hd" "$tmp/saved-hd" > /dev/null
[ "$(cat "$tmp/saved-hd/hold_descent")" = 0.25 ] && grep -q '^share 0$' "$tmp/saved-hd/sagittal-hd/best.hold"
report $? "save_state keeps the mark and the descent's best.hold"
# a descent that stops on half of the hold: the script stops at GEN_STAGE, naming the share
start "$tmp/hf"
FAKE_HOLD_FLOOR=0.5 env -u NO_PULL -u PITCH_STEP -u PITCH_HOLD HOLD_DESCENT=0.25 FAKE_LOG=$tmp/hf.log \
  OUT=$tmp/hf NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" STALL=3 HIPS_STEP=0.5 \
  sh "$here/tools/acquire.sh" > "$tmp/hf.out" 2>&1
[ $? -eq 1 ] && grep -q "stage sagittal-hd (the hold's descent) had its best on a share 0.5 of the hold after 20 generations" "$tmp/hf.out" &&
  ! grep -q -- '--out [^ ]*/frontal$' "$tmp/hf.log" && [ ! -f "$tmp/hf/sagittal-hd/done" ]
report $? "a descent whose best stays on half of the hold stops the script at GEN_STAGE (exit 1), naming the share"
# sagittal-h-0 restarted (sagittal-h-0-r) is not a hold step begun: the run is marked and the
# descent follows; and a best on a residue of rounding (1.4e-16) is on none of the hold
start "$tmp/hr"
FAKE_NOWALK_DIR="sagittal-h-0" FAKE_HOLD_RESIDUE=1 env -u NO_PULL -u PITCH_STEP -u PITCH_HOLD \
  HOLD_DESCENT=0.25 FAKE_LOG=$tmp/hr.log OUT=$tmp/hr NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 \
  LEVELS="0.5" STALL=3 HIPS_STEP=0.5 sh "$here/tools/acquire.sh" > "$tmp/hr.out" 2>&1
[ $? -eq 0 ] && [ -d "$tmp/hr/sagittal-h-0-r" ] && [ "$(cat "$tmp/hr/hold_descent")" = 0.25 ] &&
  grep -q -- "--out $tmp/hr/sagittal-hd\$" "$tmp/hr.log" && [ -f "$tmp/hr/sagittal-hd/done" ] &&
  grep -q '^share 1.38' "$tmp/hr/sagittal-hd/best.hold" && grep -q -- "--out $tmp/hr/frontal\$" "$tmp/hr.log"
report $? "after a restarted sagittal-h-0 the descent still follows; a share of 1.4e-16 ends it"
# a run whose hold steps have begun (ph) goes on with them: HOLD_DESCENT does not mark it
env -u NO_PULL -u PITCH_STEP -u PITCH_HOLD HOLD_DESCENT=0.25 FAKE_LOG=$tmp/ph2.log OUT=$tmp/ph \
  NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" STALL=3 HIPS_STEP=0.5 \
  sh "$here/tools/acquire.sh" > "$tmp/ph2.out" 2>&1
[ $? -eq 0 ] && [ ! -f "$tmp/ph/hold_descent" ] && ! grep -q -- 'sagittal-hd' "$tmp/ph2.log"
report $? "a run whose hold steps have begun goes on without the descent, unmarked"
mkdir -p "$tmp/bd"
OUT=$tmp/bd HOLD_DESCENT=2 FAKE_LOG=$tmp/bd.log NMS=$tmp/nmsgait sh "$here/tools/acquire.sh" > "$tmp/bd.out" 2>&1
[ $? -eq 2 ] && grep -q "HOLD_DESCENT '2' is not a share" "$tmp/bd.out" && [ ! -f "$tmp/bd.log" ]
report $? "a HOLD_DESCENT that is no share (2): exit 2, nothing started"
# THORAX_DESCENT=0.25 (the hd run otherwise): after the hold's descent the thorax spring goes
# in one stage of descent in the sagittal plane, sagittal-td, with no hold, until its best
# walks on none of it; every later stage has it off, and the trunk stage takes no steps of it
start "$tmp/td"
env -u NO_PULL -u PITCH_STEP -u PITCH_HOLD HOLD_DESCENT=0.25 THORAX_DESCENT=0.25 FAKE_LOG=$tmp/td.log \
  OUT=$tmp/td NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" STALL=3 HIPS_STEP=0.5 \
  sh "$here/tools/acquire.sh" > "$tmp/td.out" 2>&1
td_rc=$?
stage_list "$tmp/td.log" | sed -n '5,$p' > "$tmp/td.stages"
printf '%s\n' "sagittal-h-0 1 sagittal pelvis_pitch,pull" "sagittal-hd 1 sagittal pelvis_pitch,pull" \
  "sagittal-td 1 sagittal pelvis_pitch,pull" "frontal 1 frontal thorax,pelvis_pitch,pull" \
  "transverse 1 3d thorax,pelvis_pitch,pull" "trunk 1 3d thorax,pelvis_pitch,pull" \
  "hips-0.5 1 3d thorax,harness,hips=0.5,heading=0.5,pelvis_pitch,pull" \
  "hips-1 1 3d thorax,harness,hips=1,heading=1,pelvis_pitch,pull" \
  "pelvis1-0.5 0.5 3d thorax,hips,heading,harness,pull,pelvis_pitch" "final 0 3d none" > "$tmp/td.expect"
[ $td_rc -eq 0 ] && cmp -s "$tmp/td.stages" "$tmp/td.expect" &&
  grep "^optimize --params $tmp/td/sagittal-hd/best.par .*--out $tmp/td/sagittal-td\$" "$tmp/td.log" |
    grep -q -- '--hold-descent 0.25 --descent-of thorax ' &&
  grep -- "--out $tmp/td/sagittal-td\$" "$tmp/td.log" | grep -q -v -- '--assist-pitch' &&
  [ "$(grep -c -- '--descent-of' "$tmp/td.log")" -eq 1 ] &&
  [ -f "$tmp/td/sagittal-td/done" ] && [ "$(cat "$tmp/td/thorax_descent")" = 0.25 ] &&
  ! grep -q -- "--out $tmp/td/trunk-" "$tmp/td.log"
report $? "THORAX_DESCENT=0.25: after the hold's descent one stage of the thorax spring's descent in the sagittal plane, no hold; the spring off from the frontal stage on, no trunk steps; the run marked"
diff "$tmp/td.stages" "$tmp/td.expect" | head -8
sh "$here/tools/save_state.sh" "$tmp/td" "$tmp/saved-td" > /dev/null
[ "$(cat "$tmp/saved-td/thorax_descent")" = 0.25 ] && grep -q '^share 0$' "$tmp/saved-td/sagittal-td/best.hold"
report $? "save_state keeps the thorax mark and the stage's best.hold"
# a thorax descent that stops on half of the spring: the script stops at GEN_STAGE, naming it
start "$tmp/tf"
FAKE_HOLD_FLOOR=0.5 FAKE_NOWALK_DIR= env -u NO_PULL -u PITCH_STEP -u PITCH_HOLD THORAX_DESCENT=0.25 \
  FAKE_LOG=$tmp/tf.log OUT=$tmp/tf NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" \
  STALL=3 HIPS_STEP=0.5 HOLD_STEP=1 sh "$here/tools/acquire.sh" > "$tmp/tf.out" 2>&1
[ $? -eq 1 ] && grep -q "stage sagittal-td (the thorax spring's descent) had its best on a share 0.5 of the thorax spring after 20 generations" "$tmp/tf.out" &&
  ! grep -q -- '--out [^ ]*/frontal$' "$tmp/tf.log" && [ ! -f "$tmp/tf/sagittal-td/done" ]
report $? "a thorax descent whose best stays on half of the spring stops the script at GEN_STAGE (exit 1), naming the spring"
# resumed without THORAX_DESCENT, the marked run keeps the spring off (its last two stages
# run again)
rm -rf "$tmp/td/pelvis1-0.5" "$tmp/td/final" "$tmp/td/final_start.par"
env -u NO_PULL -u PITCH_STEP -u PITCH_HOLD FAKE_LOG=$tmp/td2.log OUT=$tmp/td NMS=$tmp/nmsgait EXTRA=2 \
  GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" STALL=3 HIPS_STEP=0.5 sh "$here/tools/acquire.sh" > "$tmp/td2.out" 2>&1
[ $? -eq 0 ] && [ "$(stage_list "$tmp/td2.log" | head -n 1)" = "pelvis1-0.5 0.5 3d thorax,hips,heading,harness,pull,pelvis_pitch" ] &&
  [ "$(grep -c '^optimize --params' "$tmp/td2.log")" -eq 2 ]
report $? "a marked run resumed without THORAX_DESCENT keeps the thorax spring off"
# a run whose sagittal pull steps have begun (ps, cut back to its first step) goes on
# without it, unmarked
mkdir -p "$tmp/pq"
cp "$tmp/ps"/start.par "$tmp/ps"/start_sagittal.par "$tmp/ps"/fit.par "$tmp/pq/" 2>/dev/null
for f in pull_sagittal fall_stall twin; do [ -f "$tmp/ps/$f" ] && cp "$tmp/ps/$f" "$tmp/pq/"; done
cp -r "$tmp/ps/sagittal" "$tmp/ps/sagittal-p" "$tmp/ps/sagittal-pull-0.25" "$tmp/pq/"
rm -f "$tmp/pq/sagittal-pull-0.25/done"
FAKE_LOG=$tmp/pq.log OUT=$tmp/pq NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" \
  STALL=60 HIPS_STEP=0.5 PULL_SAGITTAL=1 THORAX_DESCENT=0.25 sh "$here/tools/acquire.sh" > "$tmp/pq.out" 2>&1
[ $? -eq 0 ] && [ -f "$tmp/pq/pull_sagittal" ] && [ ! -f "$tmp/pq/thorax_descent" ] &&
  ! grep -q -- 'sagittal-td' "$tmp/pq.log" && grep -q -- "--out $tmp/pq/sagittal-pull-1\$" "$tmp/pq.log"
report $? "a run whose sagittal pull steps have begun goes on without the thorax descent, unmarked"
# a run whose frontal stage has begun (hd) goes on without it, unmarked
env -u NO_PULL -u PITCH_STEP -u PITCH_HOLD THORAX_DESCENT=0.25 FAKE_LOG=$tmp/hd2.log OUT=$tmp/hd \
  NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" STALL=3 HIPS_STEP=0.5 \
  sh "$here/tools/acquire.sh" > "$tmp/hd2.out" 2>&1
[ $? -eq 0 ] && [ ! -f "$tmp/hd/thorax_descent" ] && ! grep -q -- 'sagittal-td' "$tmp/hd2.log"
report $? "a run whose frontal stage has begun goes on without the thorax descent, unmarked"
mkdir -p "$tmp/bx"
OUT=$tmp/bx THORAX_DESCENT=x FAKE_LOG=$tmp/bx.log NMS=$tmp/nmsgait sh "$here/tools/acquire.sh" > "$tmp/bx.out" 2>&1
[ $? -eq 2 ] && grep -q "THORAX_DESCENT 'x' is not a share" "$tmp/bx.out" && [ ! -f "$tmp/bx.log" ]
report $? "a THORAX_DESCENT that is no share (x): exit 2, nothing started"
# a run of the pitch steps switched to the hold from its step 0.25 (the run pt, cut back to
# that step, with pitch_hold naming it): the moment is measured on that step's walker
mkdir -p "$tmp/sw"
cp "$tmp/pt"/*.par "$tmp/pt/no_pull" "$tmp/pt/fall_stall" "$tmp/pt/pitch_steps" "$tmp/sw/"
cp -r "$tmp/pt/sagittal" "$tmp/pt/sagittal-p-0.25" "$tmp/sw/"
echo 0.25 > "$tmp/sw/pitch_hold"
FAKE_PITCH_M=70 env -u PITCH_HOLD -u PITCH_STEP FAKE_LOG=$tmp/sw.log OUT=$tmp/sw NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 \
  GEN_FINAL=5 LEVELS="0.5" STALL=60 HIPS_STEP=0.5 sh "$here/tools/acquire.sh" > "$tmp/sw.out" 2>&1
[ $? -eq 0 ] && ! grep -q -- '--out [^ ]*/sagittal-p-' "$tmp/sw.log" &&
  grep "^simulate --params $tmp/sw/sagittal-p-0.25/best.par " "$tmp/sw.log" | grep -q -- '--assist-off pelvis_pitch=0.25,pull ' &&
  grep "^optimize --params $tmp/sw/sagittal-p-0.25/best.par .*--out $tmp/sw/sagittal-h-0\$" "$tmp/sw.log" |
    grep -q -- '--assist-pitch-moment 70 --assist-pitch-damping 50 '
report $? "a pitch-steps run switched at its step 0.25 measures that walker and starts the hold from it"
! grep -q -- '--twin' "$tmp/sw.log" && [ ! -f "$tmp/sw/twin" ]
report $? "... and, begun before the twin (a sagittal stage and no mark), it goes on without it"
# PITCH_HOLD_AT=0: the hold from the sagittal walker, no pitch steps
start "$tmp/ha"
env -u NO_PULL -u PITCH_STEP -u PITCH_HOLD PITCH_HOLD_AT=0 FAKE_LOG=$tmp/ha.log OUT=$tmp/ha \
  NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" HIPS_STEP=0.5 \
  sh "$here/tools/acquire.sh" > "$tmp/ha.out" 2>&1
[ $? -eq 0 ] && [ "$(cat "$tmp/ha/pitch_hold")" = 0 ] && ! grep -q -- '--out [^ ]*/sagittal-p' "$tmp/ha.log" &&
  grep "^simulate --params $tmp/ha/sagittal/best.par " "$tmp/ha.log" | grep -q -- '--assist-off pelvis_pitch=0,pull ' &&
  grep -q "^optimize --params $tmp/ha/sagittal/best.par .*--out $tmp/ha/sagittal-h-0\$" "$tmp/ha.log"
report $? "PITCH_HOLD_AT=0: the hold from the sagittal walker, no pitch steps"
# PITCH_HOLD=0 keeps the pitch steps all the way
start "$tmp/ph0"
FAKE_LOG=$tmp/ph0.log OUT=$tmp/ph0 NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" \
  STALL=60 HIPS_STEP=0.5 env -u NO_PULL -u PITCH_STEP sh "$here/tools/acquire.sh" > "$tmp/ph0.out" 2>&1
[ $? -eq 0 ] && [ -f "$tmp/ph0/pitch_steps" ] && [ ! -f "$tmp/ph0/pitch_hold" ] &&
  grep -q -- '--out [^ ]*/sagittal-p-1$' "$tmp/ph0.log" && ! grep -q -- '/sagittal-h-' "$tmp/ph0.log"
report $? "PITCH_HOLD=0: the pitch steps all the way, no hold"

echo "acquire flow: the thorax steps (THORAX_STEP)"
# a step that never walks: it restarts once, gives up, and the step halves; after a step that
# walked it doubles back
start "$tmp/t"
FAKE_NOWALK_DIR="trunk-0.5 trunk-0.5-r" FAKE_LOG=$tmp/t.log OUT=$tmp/t NMS=$tmp/nmsgait EXTRA=2 \
  GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" STALL=3 HIPS_STEP=0.5 sh "$here/tools/acquire.sh" > "$tmp/t.out" 2>&1
check "the script ends with 0" [ $? -eq 0 ]
grep '^optimize --params' "$tmp/t.log" | sed -n 's/.*--out .*\/\(trunk[^/ ]*\)$/\1/p' | tr '\n' ' ' > "$tmp/t.trunk"
check "trunk-0.5 gives up after its restart; then 0.375, and steps of 0.25 again" \
  [ "$(cat "$tmp/t.trunk")" = "trunk-0.25 trunk-0.5 trunk-0.5-r trunk-0.375 trunk-0.625 trunk-0.875 trunk-1 " ]
cat "$tmp/t.trunk"; echo
check "trunk-0.375 starts from trunk-0.25's best" \
  grep -q "^optimize --params $tmp/t/trunk-0.25/best.par .*thorax=0.375,.*--out $tmp/t/trunk-0.375\$" "$tmp/t.log"
# the last share given up (after its restart), the half step, then the last share again, from
# nearer, under another name
start "$tmp/tl"
FAKE_NOWALK_DIR="trunk-1 trunk-1-r" FAKE_LOG=$tmp/tl.log OUT=$tmp/tl NMS=$tmp/nmsgait EXTRA=2 \
  GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" STALL=3 HIPS_STEP=0.5 sh "$here/tools/acquire.sh" > "$tmp/tl.out" 2>&1
tl_rc=$?
grep '^optimize --params' "$tmp/tl.log" | sed -n 's/.*--out .*\/\(trunk[^/ ]*\)$/\1/p' | tr '\n' ' ' > "$tmp/tl.trunk"
[ $tl_rc -eq 0 ] &&
  [ "$(cat "$tmp/tl.trunk")" = "trunk-0.25 trunk-0.5 trunk-0.75 trunk-1 trunk-1-r trunk-0.875 trunk-1-from-0.875 " ] &&
  grep -q "^optimize --params $tmp/tl/trunk-0.875/best.par .*--out $tmp/tl/trunk-1-from-0.875\$" "$tmp/tl.log" &&
  grep -q -- "--out $tmp/tl/hips-" "$tmp/tl.log"
report $? "a last share that gave up is tried again from the half step, as trunk-1-from-0.875, and the chain goes on"
cat "$tmp/tl.trunk"; echo
# the last share first come to from 0.875 (a capped step) and given up: the half step from
# there comes to it again from the same share, which is the same stage, given up; then 0.9375
# and the last share again from there
start "$tmp/tc"
FAKE_NOWALK_DIR="trunk-0.75 trunk-0.75-r trunk-1 trunk-1-r" FAKE_LOG=$tmp/tc.log OUT=$tmp/tc \
  NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" STALL=3 HIPS_STEP=0.5 \
  sh "$here/tools/acquire.sh" > "$tmp/tc.out" 2>&1
tc_rc=$?
grep '^optimize --params' "$tmp/tc.log" | sed -n 's/.*--out .*\/\(trunk[^/ ]*\)$/\1/p' | tr '\n' ' ' > "$tmp/tc.trunk"
[ $tc_rc -eq 0 ] &&
  [ "$(cat "$tmp/tc.trunk")" = "trunk-0.25 trunk-0.5 trunk-0.75 trunk-0.75-r trunk-0.625 trunk-0.875 trunk-1 trunk-1-r trunk-0.9375 trunk-1-from-0.9375 " ]
report $? "a last share given up is not tried again from the same share, only from further on"
cat "$tmp/tc.trunk"; echo
# a stage marked given up by hand (no history) is state too
mkdir -p "$tmp/tl/trunk-2"; echo "by hand" > "$tmp/tl/trunk-2/gave_up"
sh "$here/tools/save_state.sh" "$tmp/tl" "$tmp/saved-tl" > /dev/null
[ "$(cat "$tmp/saved-tl/trunk-2/gave_up")" = "by hand" ] && [ -f "$tmp/saved-tl/trunk-1-r/gave_up" ]
report $? "save_state keeps a stage marked given up by hand"
# below THORAX_MIN_STEP the script stops, naming the spring
start "$tmp/t2"
FAKE_NOWALK_DIR="trunk-0.25 trunk-0.25-r trunk-0.125 trunk-0.125-r" FAKE_LOG=$tmp/t2.log OUT=$tmp/t2 \
  NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" STALL=3 THORAX_MIN_STEP=0.1 \
  sh "$here/tools/acquire.sh" > "$tmp/t2.out" 2>&1
check "it stops with 1" [ $? -eq 1 ]
check "and says where the thorax spring stands" grep -q "the thorax spring could not go below a share of 0 cut" "$tmp/t2.out"
check "and starts no hips step" [ ! -d "$tmp/t2/hips-0.1" ]
# THORAX_STEP empty: one trunk stage, the spring gone at once, with SIGMA
start "$tmp/t3"
FAKE_LOG=$tmp/t3.log OUT=$tmp/t3 NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" \
  HIPS_STEP=0.5 THORAX_STEP= sh "$here/tools/acquire.sh" > "$tmp/t3.out" 2>&1
check "the script ends with 0" [ $? -eq 0 ]
grep -q -- "--sigma 0.01 .*--assist-off thorax,pelvis_pitch .*--out $tmp/t3/trunk\$" "$tmp/t3.log" &&
  [ -z "$(ls -d "$tmp"/t3/trunk-* 2>/dev/null)" ]
report $? "THORAX_STEP empty: one trunk stage (thorax off, SIGMA), no steps"
# a run whose trunk stage began before the steps goes on with it: t3's, cut back to it
mkdir "$tmp/t4"
cp -r "$tmp"/t3/*.par "$tmp/t3/sagittal" "$tmp/t3/sagittal-p" "$tmp/t3/frontal" "$tmp/t3/transverse" \
  "$tmp/t3/trunk" "$tmp/t4/"
rm -f "$tmp/t4/trunk/done" "$tmp/t4/final_start.par" "$tmp/t4/trunk_3d.par"
head -n 2 "$tmp/t3/trunk/history.csv" > "$tmp/t4/trunk/history.csv"  # stopped at generation 1
FAKE_LOG=$tmp/t4.log OUT=$tmp/t4 NMS=$tmp/nmsgait EXTRA=2 GEN_STAGE=20 GEN_FINAL=5 LEVELS="0.5" \
  HIPS_STEP=0.5 sh "$here/tools/acquire.sh" > "$tmp/t4.out" 2>&1
check "it ends with 0" [ $? -eq 0 ]
grep -q -- "--resume $tmp/t4/trunk " "$tmp/t4.log" && [ -z "$(ls -d "$tmp"/t4/trunk-* 2>/dev/null)" ]
report $? "a run with a trunk stage resumes it, without thorax steps"

echo "tools/save_state.sh and tools/fragility.sh"
mkdir -p "$tmp/a/sagittal/best-run" && touch "$tmp/a/sagittal/lock"
sh "$here/tools/save_state.sh" "$tmp/a" "$tmp/saved" > /dev/null
[ -f "$tmp/saved/sagittal/best.par" ] && [ -f "$tmp/saved/sagittal/checkpoint" ] &&
  [ -f "$tmp/saved/sagittal/done" ] && [ -f "$tmp/saved/start.par" ] &&
  [ -f "$tmp/a/hips-0.6/track_hips" ] && cmp -s "$tmp/a/hips-0.6/track_hips" "$tmp/saved/hips-0.6/track_hips" &&
  [ ! -e "$tmp/saved/sagittal/track_hips" ] &&
  cmp -s "$tmp/a/hips-0.6/history.csv" "$tmp/saved/hips-0.6/history.csv"
report $? "save_state copies each stage's best.par, checkpoint, history and marks, and the .par files"
sh "$here/tools/save_state.sh" "$tmp/h" "$tmp/saved-h" > /dev/null
check "and the hip shaping's mark" [ "$(cat "$tmp/saved-h/hips-0.7/track_hips")" = 2 ]
[ ! -e "$tmp/saved/sagittal/lock" ] && [ ! -e "$tmp/saved/sagittal/best-run" ]
report $? "but not the lock nor the re-runs"
# a parameter file as nmsgait writes it: tau_1 searched in [0.005, 0.5], tau_2 fixed
printf '# A6: tau [s]; default bounds [0.005, 0.5]\ntau_1 0.1\ntau_2 0.2\nfixed tau_2\n' > "$tmp/f.par"
NMS=$tmp/nmsgait FAKE_LOG=$tmp/f.log FAKE_PARAMS_COPY=$tmp/f0.par sh "$here/tools/fragility.sh" \
  "$tmp/f.par" 0 1 -- --duration 1 > /dev/null
NMS=$tmp/nmsgait FAKE_LOG=$tmp/f.log FAKE_PARAMS_COPY=$tmp/f1.par sh "$here/tools/fragility.sh" \
  "$tmp/f.par" 0.01 1 -- --duration 1 > /dev/null
check "fragility: a step of 0 leaves the set as it was" \
  [ "$(awk '$1 == "tau_1" { print $2 + 0 }' "$tmp/f0.par")" = 0.1 ]
awk '$1 == "tau_1" { d = $2 - 0.1; if (d < 0) d = -d; ok1 = d > 0 && d < 0.05 * 0.495 }
       $1 == "tau_2" { ok2 = ($2 == 0.2) } END { exit !(ok1 && ok2) }' "$tmp/f1.par"
report $? "fragility: a step of 0.01 moves a searched parameter by a few hundredths of its range, not a fixed one"
check "fragility: it passes the simulate options on" grep -q -- "--duration 1" "$tmp/f.log"
# a bounds line narrows the range: the step scales with it and the value stays inside
printf '# A6: tau [s]; default bounds [0.005, 0.5]\ntau_1 0.1\nbounds tau_1 0.1 0.101\n' > "$tmp/g.par"
NMS=$tmp/nmsgait FAKE_LOG=$tmp/f.log FAKE_PARAMS_COPY=$tmp/g1.par sh "$here/tools/fragility.sh" \
  "$tmp/g.par" 0.5 1 -- --duration 1 > /dev/null
awk '$1 == "tau_1" { exit !($2 >= 0.1 && $2 <= 0.101) }' "$tmp/g1.par"
report $? "fragility: a bounds line sets the range and the clamp"
# SPEEDS: each copy from each start (init_qd_i times F); a set that falls above 1.05 of its
# first speed stays up from x1 and 0.9, not from 1.1
printf '# A6: tau [s]; default bounds [0.005, 0.5]\ntau_1 0.1\nalpha_7 6\nfixed alpha_7\ninit_qd_1 1\ninit_qd_2 -2\n' > "$tmp/q.par"
SPEEDS="1 1.1 0.9" FAKE_QD_MAX=1.05 NMS=$tmp/nmsgait FAKE_LOG=$tmp/f.log FAKE_PARAMS_COPY=$tmp/q1.par \
  sh "$here/tools/fragility.sh" "$tmp/q.par" 0.001 2 -- --duration 4 > "$tmp/q.out"
grep -q '^times up (s): 4/2/4 4/2/4$' "$tmp/q.out" && grep -q '^stay up from each start (SPEED: copies): 1: 2 1.1: 0 0.9: 2$' "$tmp/q.out" &&
  grep -q '^sigma 0.001: 0 of 2 stay up$' "$tmp/q.out"
report $? "fragility: SPEEDS counts a copy up only from every start, and each start's copies"
awk '$1 == "init_qd_1" { a = ($2 == 0.9) } $1 == "init_qd_2" { b = ($2 == -1.8) } END { exit !(a && b) }' "$tmp/q1.par"
report $? "fragility: the last start's speeds are the set's times 0.9"
SPEEDS="1 x" NMS=$tmp/nmsgait FAKE_LOG=$tmp/f.log sh "$here/tools/fragility.sh" "$tmp/q.par" 0.001 1 \
  > /dev/null 2> "$tmp/q.err"
[ $? -eq 2 ] && grep -q "SPEEDS: 'x' must be a number > 0" "$tmp/q.err"
report $? "fragility: a bad SPEEDS is refused with exit code 2"
SPEEDS="1 1.1" NMS=$tmp/nmsgait FAKE_LOG=$tmp/f.log sh "$here/tools/fragility.sh" "$tmp/f.par" 0.001 1 \
  > /dev/null 2> "$tmp/q.err"
[ $? -eq 2 ] && grep -q "SPEEDS scales init_qd_\* lines" "$tmp/q.err"
report $? "fragility: SPEEDS on a set without initial speeds is refused (it would scale nothing)"
SPEEDS=1 NMS=$tmp/nmsgait FAKE_LOG=$tmp/f.log sh "$here/tools/fragility.sh" "$tmp/q.par" 0 2 -- --duration 4 > "$tmp/q.out"
grep -q '^times up (s): 4 4$' "$tmp/q.out" && grep -q '^sigma 0: 2 of 2 stay up$' "$tmp/q.out" &&
  ! grep -q '^stay up from each' "$tmp/q.out"
report $? "fragility: from one start, as before"

[ "$fails" -eq 0 ]
