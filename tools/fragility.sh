#!/bin/sh
# How fragile a walk is (docs/acquisition.md, "Chaotic walkers"): re-runs a parameter set N
# times with every searched parameter moved by SIGMA times its search range (the
# "default bounds" comments that nmsgait writes into a .par, or its `bounds NAME LO HI` lines,
# as CMA-ES's normalized step does; clamped to them),
# a Gaussian step from a fixed seed, and counts the runs that stay up for the whole duration.
#   tools/fragility.sh BEST.par SIGMA [N (12)] -- [nmsgait simulate options]
# e.g. tools/fragility.sh runs/acq24/hips-0.5-r-r/best.par 0.001 12 -- --assist 1 \
#        --assist-off thorax,harness,hips=0.5,heading=0.5 --duration 6 --fall-height 0.8 \
#        --fall-tilt 45 --fall-yaw 45 --fall-flight 0.05
# Prints each run's time up and the count.  A walk on a stable limit cycle survives small
# steps; session 4 measured the acq24 walkers falling at a step of 1e-5.
# SPEEDS="1 1.1 0.9" runs each copy from each of these starts (every init_qd_i times F, as
# optimize --starts does and tools/twin.sh's SPEED; default "1"): a copy stays up when it
# stays up from every start, its times are given as a/b/c in the order of SPEEDS, and the
# count for each start follows (session 19: about
# r5's best, 7 of 8 copies walk 12 s from x1, 1.1 and 0.9).
set -e
set -f                                   # (SPEEDS is split into words, never globbed)
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: tools/fragility.sh BEST.par SIGMA [N] -- [simulate options]" >&2; exit 2; }
par=$1 sigma=$2 n=12
shift 2
if [ $# -gt 0 ] && [ "$1" != -- ]; then n=$1; shift; fi
[ $# -gt 0 ] && [ "$1" = -- ] && shift
[ -r "$par" ] || { echo "tools/fragility.sh: $par: cannot read" >&2; exit 2; }
speeds=${SPEEDS:-1}
num='^[0-9]*[.]?[0-9]+([eE][-+]?[0-9]+)?$|^[0-9]+[.]([eE][-+]?[0-9]+)?$'
[ -n "$(echo $speeds)" ] || { echo "tools/fragility.sh: SPEEDS is empty" >&2; exit 2; }
for f in $speeds; do
  awk -v f="$f" -v re="$num" 'BEGIN { exit !(f ~ re && f + 0 > 0) }' ||
    { echo "tools/fragility.sh: SPEEDS: '$f' must be a number > 0" >&2; exit 2; }
done
several=1                                # (starts other than the set's own alone)
[ "$(echo $speeds)" = 1 ] && several=0
if [ "$several" = 1 ]; then
  grep -q '^init_qd_[0-9]* ' "$par" ||
    { echo "tools/fragility.sh: SPEEDS scales init_qd_* lines, and $par has none" >&2; exit 2; }
fi
NMS=${NMS:-./build/nmsgait}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
up=0
times=""
j=0
for f in $speeds; do j=$((j + 1)); eval "up_$j=0"; done
i=0
while [ "$i" -lt "$n" ]; do
  i=$((i + 1))
  awk -v s="$sigma" -v seed="$i" 'BEGIN { srand(seed); lo = hi = 0 }
    function gauss() { return sqrt(-2 * log(1 - rand())) * cos(6.283185307179586 * rand()) }
    /default bounds \[/ { b = $0; sub(/.*default bounds \[/, "", b); sub(/\].*/, "", b)
                          split(b, lh, ", "); lo = lh[1] + 0; hi = lh[2] + 0 }
    /^fixed / { fixed[$2] = 1 }
    /^bounds / { xlo[$2] = $3 + 0; xhi[$2] = $4 + 0 }
    { line[NR] = $0 ; blo[NR] = lo; bhi[NR] = hi }
    END { for (k = 1; k <= NR; k++) {
            split(line[k], f, " ")
            if (f[1] in xlo) { blo[k] = xlo[f[1]]; bhi[k] = xhi[f[1]] }
            if (line[k] !~ /^#/ && f[1] ~ /^(tau|tau2|lambda|alpha)_[0-9]+$|^beta$|^u0$/ &&
                !(f[1] in fixed) && bhi[k] > blo[k]) {
              v = f[2] + s * (bhi[k] - blo[k]) * gauss()
              if (v < blo[k]) v = blo[k]
              if (v > bhi[k]) v = bhi[k]
              sub(/^[^ ]+ +[^ ]+/, f[1] " " sprintf("%.17g", v), line[k])
            }
            print line[k] } }' "$par" > "$tmp/p.par"
  all=1 row="" j=0
  for f in $speeds; do
    j=$((j + 1))
    # the start: each init_qd_i times f (in double precision, as the search's)
    awk -v f="$f" '/^init_qd_[0-9]+ / { sub(/^[^ ]+ +[^ ]+/, $1 " " sprintf("%.17g", $2 * f)) }
      { print }' "$tmp/p.par" > "$tmp/s.par"
    "$NMS" simulate --params "$tmp/s.par" "$@" --output-rate 10 --out "$tmp/run" > /dev/null 2>&1 ||
      { echo "tools/fragility.sh: nmsgait simulate failed on run $i (SPEED $f)" >&2; exit 1; }
    t=$(sed -n 's/.*"sim_time_s":[[:space:]]*\([-0-9.eE+]*\).*/\1/p' "$tmp/run/summary.json")
    if grep -q '"fell":[[:space:]]*false' "$tmp/run/summary.json"; then
      eval "up_$j=\$((up_$j + 1))"
    else
      all=0
    fi
    row="${row:+$row/}$t"
  done
  [ "$all" = 1 ] && up=$((up + 1))
  times="$times $row"
done
echo "times up (s):$times"
if [ "$several" = 1 ]; then
  line="" j=0
  for f in $speeds; do j=$((j + 1)); eval "line=\"\$line \$f: \$up_$j\""; done
  echo "stay up from each start (SPEED: copies):$line"
fi
echo "sigma $sigma: $up of $n stay up"
