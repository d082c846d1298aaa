#!/bin/sh
# tools/twin.sh against the search's own twin (optimize --twin): the same candidate, searched
# with and without --twin W, scores W * twin_s more (a fall); the tool, on that candidate's
# best.par with the search's options, must report the same twin_s.  A change of 0 keeps the
# twin to the end; a larger change leaves sooner.  The growth rate optimize reports for its
# best (--twin-rank) is the tool's.
here=$(cd "$(dirname "$0")/.." && pwd)
NMS=${NMSGAIT_BIN:-$here/build/nmsgait}
case $NMS in /*) ;; *) NMS=$here/$NMS ;; esac
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
report() { if [ "$1" -eq 0 ]; then echo "  ok: $2"; else echo "  FAIL: $2"; fails=$((fails + 1)); fi; }
echo "tools/twin.sh"
cd "$here"
for w in 0 8; do
  "$NMS" optimize --params params/default.par --assist 1 --stage sagittal --population 4 \
    --generations 1 --seed 3 --max-time 1 --threads 1 $([ $w = 0 ] || echo --twin $w) \
    --out "$tmp/o$w" > /dev/null 2>&1 || { echo "  FAIL: optimize (twin $w) failed"; exit 1; }
done
s0=$(sed -n 2p "$tmp/o0/history.csv" | cut -d, -f3)
s8=$(sed -n 2p "$tmp/o8/history.csv" | cut -d, -f3)
opts="--assist 1 --hold sagittal --duration 1 --fall-height 0.8 --fall-tilt 45 --fall-yaw 45 --fall-flight 0.05"
NMS=$NMS sh tools/twin.sh "$tmp/o0/best.par" -- $opts > "$tmp/t.out"
tw=$(sed -n 's/^twin_s \([^ ]*\) .*/\1/p' "$tmp/t.out")
echo "  scores $s0 and $s8 (twin 8): twin_s $(awk -v a="$s0" -v b="$s8" 'BEGIN { print (b - a) / 8 }') s; tools/twin.sh: $tw s"
cmp -s "$tmp/o0/best.par" "$tmp/o8/best.par" &&
  awk -v a="$s0" -v b="$s8" -v t="$tw" 'BEGIN { exit !(t > 0 && (b - a) / 8 - t < 1e-6 && t - (b - a) / 8 < 1e-6) }'
report $? "the tool's twin_s is the search's (the score's difference over W, the same best)"
NMS=$NMS sh tools/twin.sh "$tmp/o0/best.par" 0 -- $opts > "$tmp/z.out"
end=$(sed -n 's/^twin_s [^ ]* (the run: \([^ ]*\) s)/\1/p' "$tmp/z.out")
[ "$(sed -n 's/^twin_s \([^ ]*\) .*/\1/p' "$tmp/z.out")" = "$end" ] && grep -q '^rate none' "$tmp/z.out"
report $? "a change of 0: the twin stays to the end of the run ($end s), no growth"
NMS=$NMS sh tools/twin.sh "$tmp/o0/best.par" 1e-3 0.05 -- $opts > "$tmp/a.out"
NMS=$NMS sh tools/twin.sh "$tmp/o0/best.par" 1e-2 0.05 -- $opts > "$tmp/b.out"
ta=$(sed -n 's/^twin_s \([^ ]*\) .*/\1/p' "$tmp/a.out")
tb=$(sed -n 's/^twin_s \([^ ]*\) .*/\1/p' "$tmp/b.out")
echo "  0.05 deg: twin_s $ta s after 1e-3, $tb s after 1e-2"
awk -v a="$ta" -v b="$tb" -v e="$end" 'BEGIN { exit !(b < a && a < e) }'
report $? "a larger change leaves sooner, both before the end"
# the starts' twins (optimize --twin-starts all): default.par itself (a step of 1e-12, so
# that the candidates are it and keep their order: the same best.par), two starts, the second
# from 1.1 of the initial speeds, a change of 1e-3 and 0.05 deg (so that the second start's
# twin leaves before its run ends); with every start's twin the score is W * twin_s(1.1) / 2
# more
for a in first all; do
  "$NMS" optimize --params params/default.par --assist 1 --stage sagittal --population 4 \
    --generations 1 --seed 3 --max-time 1 --threads 1 --sigma 1e-12 --starts 2 --twin 8 \
    --twin-eps 1e-3 --twin-threshold 0.05 --twin-starts $a --out "$tmp/s$a" > /dev/null 2>&1 ||
    { echo "  FAIL: optimize (twin starts $a) failed"; exit 1; }
done
sf=$(sed -n 2p "$tmp/sfirst/history.csv" | cut -d, -f3)
sa=$(sed -n 2p "$tmp/sall/history.csv" | cut -d, -f3)
SPEED=1.1 NMS=$NMS sh tools/twin.sh "$tmp/sall/best.par" 1e-3 0.05 -- $opts > "$tmp/s.out"
t1=$(sed -n 's/^twin_s \([^ ]*\) .*/\1/p' "$tmp/s.out")
r1=$(sed -n 's/^twin_s [^ ]* (the run: \([^ ]*\) s)/\1/p' "$tmp/s.out")
echo "  two starts, scores $sf and $sa (every start's twin): twin_s $(awk -v a="$sf" -v b="$sa" 'BEGIN { print 2 * (b - a) / 8 }') s at the second; tools/twin.sh SPEED=1.1: $t1 s of $r1 s"
cmp -s "$tmp/sfirst/best.par" "$tmp/sall/best.par" &&
  awk -v a="$sf" -v b="$sa" -v t="$t1" -v r="$r1" 'BEGIN { d = 2 * (b - a) / 8; exit !(t > 0 && t < r && d - t < 1e-6 && t - d < 1e-6) }'
report $? "SPEED=1.1: the tool's twin_s is the search's at the second start (the score's difference)"
# the twin's change and threshold (optimize --twin-eps, --twin-threshold): the search's twin_s
# with 1e-3 and 0.05 deg is the tool's with them, shorter than the run (default.par as above)
for e in 0 8; do
  "$NMS" optimize --params params/default.par --assist 1 --stage sagittal --population 4 \
    --generations 1 --seed 3 --max-time 1 --threads 1 --sigma 1e-12 \
    $([ $e = 0 ] || echo --twin $e --twin-eps 1e-3 --twin-threshold 0.05) \
    --out "$tmp/e$e" > "$tmp/e$e.out" 2>&1 || { echo "  FAIL: optimize (twin $e, 1e-3) failed"; exit 1; }
done
e0=$(sed -n 2p "$tmp/e0/history.csv" | cut -d, -f3)
e8=$(sed -n 2p "$tmp/e8/history.csv" | cut -d, -f3)
NMS=$NMS sh tools/twin.sh params/default.par 1e-3 0.05 -- $opts > "$tmp/e.out"
te=$(sed -n 's/^twin_s \([^ ]*\) .*/\1/p' "$tmp/e.out")
ee=$(sed -n 's/^twin_s [^ ]* (the run: \([^ ]*\) s)/\1/p' "$tmp/e.out")
echo "  --twin-eps 1e-3 --twin-threshold 0.05: twin_s $(awk -v a="$e0" -v b="$e8" 'BEGIN { print (b - a) / 8 }') s; tools/twin.sh 1e-3 0.05: $te s of $ee s"
awk -v a="$e0" -v b="$e8" -v t="$te" -v r="$ee" 'BEGIN { d = (b - a) / 8; exit !(t > 0 && t < r && d - t < 1e-6 && t - d < 1e-6) }'
report $? "the search's twin with --twin-eps and --twin-threshold is the tool's with them"
# and the growth rate up to the twin's leaving (a fall: the fit ends there in both)
es=$(sed -n 's/^the best.s twin .*growing at \([^ ]*\) \/s$/\1/p' "$tmp/e8.out")
et=$(sed -n 's/^rate \([^ ]*\) \/s$/\1/p' "$tmp/e.out")
echo "  up to the twin's leaving: the difference grows at $es /s (optimize); tools/twin.sh: $et /s"
awk -v a="$es" -v b="$et" 'BEGIN { d = a - b; exit !(a > 1 && (d < 0 ? -d : d) < 0.002 * a + 0.001) }'
report $? "the growth rate of a twin that leaves is the tool's (both fit up to its leaving)"
# the twin's growth rate (optimize's summary, with --twin-rank: the rate the rank divides by)
# against the tool's fit from the two runs' .sto files: start_reference.par walks its 1 s
# (one heel strike asked for, the plain fall criteria), its twin kept
wopts="--assist 1 --hold sagittal --duration 1 --fall-height 0.5"
"$NMS" optimize --params params/start_reference.par --assist 1 --stage sagittal --population 4 \
  --generations 1 --seed 3 --max-time 1 --steps 1 --threads 1 --fall-height 0.5 --fall-flight 0 \
  --fall-tilt 0 --fall-yaw 0 --twin 8 --twin-rank 0.5 --out "$tmp/r" > "$tmp/r.out" 2>&1 ||
  { echo "  FAIL: optimize (twin rank) failed"; exit 1; }
rs=$(sed -n 's/^the best.s twin .*growing at \([^ ]*\) \/s$/\1/p' "$tmp/r.out")
NMS=$NMS sh tools/twin.sh "$tmp/r/best.par" -- $wopts > "$tmp/r.tw"
rt=$(sed -n 's/^rate \([^ ]*\) \/s$/\1/p' "$tmp/r.tw")
echo "  a walk's twin grows at $rs /s (optimize); tools/twin.sh: $rt /s"
grep -q '^best score 100[0-9][.].*walks' "$tmp/r.out" &&
  awk -v a="$rs" -v b="$rt" 'BEGIN { d = a - b; exit !(a > 1 && (d < 0 ? -d : d) < 0.002 * a + 0.001) }'
report $? "the search's growth rate is the tool's (a walk, its twin kept)"
SPEED=0 NMS=$NMS sh tools/twin.sh "$tmp/o0/best.par" -- $opts > /dev/null 2>&1
[ $? -eq 2 ]
report $? "a bad SPEED: exit 2"
NMS=$NMS sh tools/twin.sh "$tmp/o0/best.par" abc -- $opts > /dev/null 2>&1
[ $? -eq 2 ]
report $? "a bad EPS: exit 2"
[ "$fails" -eq 0 ]
