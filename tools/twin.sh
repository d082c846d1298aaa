#!/bin/sh
# How chaotic a gait is (docs/acquisition.md, "Session 14"): runs a parameter set and its
# twin, the same set with every initial speed changed by EPS (rad/s, m/s; default 1e-6), and
# prints
#   twin_s: the first output sample at which the two runs' rotational coordinates (paper
#           q1..q22, the coordinates.sto columns after time) differ by more than DEG (default
#           1) RMS, else the last sample both runs have: the twin of optimize --twin;
#   rate:   the growth rate of that difference (1/s), a least-squares fit of its logarithm
#           over the samples up to twin_s where it is between 1e-5 and 1e-1 deg (with fewer
#           than 10 such samples, "none" if it never reached 1e-5 deg, "too fast" if it did):
#           the rate optimize --twin-rank ranks walks by, and reports for its best.
# A stable gait (a limit cycle) keeps its twin to the end; every walker of sessions 12 and 13
# lost it within 0.7-4.5 s, the difference growing at 1.8-9.5 /s.
#   tools/twin.sh BEST.par [EPS [DEG]] -- [nmsgait simulate options]
# SPEED=F (default 1) runs the search's start of initial speeds times F (optimize --starts K:
# F = 1, 1.1, 0.9, 1.2, ...) and its twin (those speeds + EPS), as optimize --twin-starts all
# does at that start (without --start-pitch-spread, whose shift of a start's pitch hold is
# the search's, not the tool's: give that start's --assist-pitch-moment yourself).
# (paths as seen from where it is run; the binary is NMS, else build/nmsgait beside the script).
# The set must give its initial state inline (as best.par does), not through state_file.
# e.g. tools/twin.sh search-state/acq67/sagittal-h-1-r/best.par -- --assist 1 --hold sagittal \
#        --assist-off pull,pelvis_pitch --duration 12 --fall-height 0.8 --fall-tilt 45 \
#        --fall-yaw 45 --fall-flight 0.05 --fall-stall 0.25
set -e
here=$(cd "$(dirname "$0")/.." && pwd)
[ $# -ge 1 ] || { echo "usage: tools/twin.sh BEST.par [EPS [DEG]] -- [simulate options]" >&2; exit 2; }
par=$1 eps=1e-6 deg=1
shift
if [ $# -gt 0 ] && [ "$1" != -- ]; then eps=$1; shift; fi
if [ $# -gt 0 ] && [ "$1" != -- ]; then deg=$1; shift; fi
[ $# -gt 0 ] && [ "$1" = -- ] && shift
[ -r "$par" ] || { echo "tools/twin.sh: $par: cannot read" >&2; exit 2; }
num='^[0-9]*[.]?[0-9]+([eE][-+]?[0-9]+)?$|^[0-9]+[.]([eE][-+]?[0-9]+)?$'
awk -v e="$eps" -v d="$deg" -v re="$num" 'BEGIN { exit !(e ~ re && d ~ re && d + 0 > 0) }' ||
  { echo "tools/twin.sh: EPS '$eps' must be a number >= 0 and DEG '$deg' one > 0" >&2; exit 2; }
speed=${SPEED:-1}
awk -v f="$speed" -v re="$num" 'BEGIN { exit !(f ~ re && f + 0 > 0) }' ||
  { echo "tools/twin.sh: SPEED '$speed' must be a number > 0" >&2; exit 2; }
NMS=${NMS:-$here/build/nmsgait}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# the start: each init_qd_i times SPEED (as the search's start does, in double precision)
awk -v f="$speed" '/^init_qd_[0-9]+ / { sub(/^[^ ]+ +[^ ]+/, $1 " " sprintf("%.17g", $2 * f)) }
  { print }' "$par" > "$tmp/start.par"
# the twin: each init_qd_i (i = 1..25) + EPS; a speed the file leaves unset starts at 0
awk -v e="$eps" '/^init_qd_[0-9]+ / { n = substr($1, 9) + 0; seen[n] = 1
                                        sub(/^[^ ]+ +[^ ]+/, $1 " " sprintf("%.17g", $2 + e)) }
  { print }
  END { for (i = 1; i <= 25; i++) if (!(i in seen)) printf "init_qd_%d %.17g\n", i, e }' \
  "$tmp/start.par" > "$tmp/twin.par"
"$NMS" simulate --params "$tmp/start.par" "$@" --out "$tmp/a" > /dev/null 2>&1 ||
  { echo "tools/twin.sh: nmsgait simulate failed on $par" >&2; exit 1; }
"$NMS" simulate --params "$tmp/twin.par" "$@" --out "$tmp/b" > /dev/null 2>&1 ||
  { echo "tools/twin.sh: nmsgait simulate failed on the twin of $par" >&2; exit 1; }
awk -v deg="$deg" '
  FNR == 1 { f++; hdr = 0 }
  hdr == 1 { hdr = 2; next }                 # the column names
  /^endheader/ { hdr = 1; next }
  hdr == 2 { n[f]++; t[f, n[f]] = $1; for (c = 2; c <= 23; c++) q[f, n[f], c] = $c }
  END {
    m = n[1] < n[2] ? n[1] : n[2]
    left = ""; k = 0; sx = sy = sxx = sxy = 0
    for (r = 1; r <= m; r++) {
      e2 = 0
      for (c = 2; c <= 23; c++) { x = q[2, r, c] - q[1, r, c]; e2 += x * x }
      rms = sqrt(e2 / 22)
      if (left != "") continue               # (the fit ends where the twin leaves, as in the search)
      if (rms >= 1e-5) reached = 1
      if (rms > 1e-5 && rms < 1e-1) { k++; sx += t[1, r]; sy += log(rms); sxx += t[1, r] ^ 2; sxy += t[1, r] * log(rms) }
      if (rms > deg) left = t[1, r]
    }
    if (left == "") left = t[1, m]
    rate = k >= 10 ? sprintf("%.3f /s", (k * sxy - sx * sy) / (k * sxx - sx * sx)) : reached ? "too fast" : "none"
    printf "twin_s %s (the run: %s s)\nrate %s\n", left + 0, t[1, n[1]] + 0, rate
  }' "$tmp/a/coordinates.sto" "$tmp/b/coordinates.sto"
