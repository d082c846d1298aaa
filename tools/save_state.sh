#!/bin/sh
# Copies an acquisition's resumable state (tools/acquire.sh's OUT) into the repository's
# search-state/: the top-level .par files and, for each stage, best.par, checkpoint,
# history.csv, best.hold (a hold's descent) and the markers done, gave_up, restarted_to,
# track_hips, fall_pelvis, fall_twist, fall_stall, pitch_hold, start_pitch_spread (a stage
# marked gave_up by hand, with no history, too), and the run's own fall_pelvis, fall_twist,
# fall_stall, pull_sagittal, no_pull, pitch_steps, pitch_hold, pitch_hold_moment,
# hold_spread, twin, hold_descent, thorax_descent and a branch's note BRANCH;
# not the re-runs (best-run, pitch_hold_run) nor the lock.  To resume:
#   cp -r search-state/NAME runs/NAME && OUT=runs/NAME tools/acquire.sh
#   tools/save_state.sh runs/acq41 search-state/acq41
set -e
[ $# -eq 2 ] || { echo "usage: tools/save_state.sh RUN_DIR DEST_DIR" >&2; exit 2; }
src=$1 dst=$2
[ -d "$src" ] || { echo "tools/save_state.sh: $src: no such directory" >&2; exit 2; }
mkdir -p "$dst"
for f in "$src"/*.par "$src/fall_pelvis" "$src/fall_twist" "$src/fall_stall" "$src/pull_sagittal" \
  "$src/no_pull" "$src/pitch_steps" "$src/pitch_hold" "$src/pitch_hold_moment" "$src/hold_spread" \
  "$src/twin" "$src/hold_descent" "$src/thorax_descent" "$src/BRANCH"; do
  [ -f "$f" ] && cp "$f" "$dst/"
done
for d in "$src"/*/; do
  # (and a stage marked given up by hand, which has no history)
  [ -f "$d/history.csv" ] || [ -f "$d/gave_up" ] || continue
  n=$(basename "$d")
  mkdir -p "$dst/$n"
  for f in best.par checkpoint history.csv best.hold done gave_up restarted_to track_hips fall_pelvis \
    fall_twist fall_stall pitch_hold start_pitch_spread; do
    [ -f "$d/$f" ] && cp "$d/$f" "$dst/$n/"
  done
done
echo "saved $src to $dst"
