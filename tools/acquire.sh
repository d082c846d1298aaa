#!/bin/sh
# The acquisition of walking from scratch (docs/search.md): one command, `make acquire`.
#   1. start parameters: params/taga.par with an initial state from measured walking
#      (tools/reference_init.c: the reference's joint angles and rates at right heel strike,
#      the pelvis moving forward at 1.2 m/s; the oscillators settled alone in antiphase, at the
#      right hip extensor's peak);
#   2. CMA-ES over all 125 parameters with the staged score (falls rank by distance and time,
#      walks by the paper's criterion C), the paper's initial-condition update once it walks.
#      The evaluations integrate with Heun at 0.2 ms: at the paper's 0.4 ms the stiff per-joint
#      spine limits make many falling candidates diverge numerically (docs/acquisition.md).
# Resumable: run it again and it continues from runs/acquire/checkpoint.
# Environment: GENERATIONS (default 3000), SEED (1), THREADS (0 = all cores), OUT (runs/acquire).
set -e
cd "$(dirname "$0")/.."
GENERATIONS=${GENERATIONS:-3000}
SEED=${SEED:-1}
THREADS=${THREADS:-0}
OUT=${OUT:-runs/acquire}
mkdir -p "$(dirname "$OUT")"
start=$(date +%s)
if [ -f "$OUT/checkpoint" ]; then
  ./build/nmsgait optimize --resume "$OUT" --generations "$GENERATIONS" --threads "$THREADS"
else
  { cat params/taga.par; ./build/reference_init --phase 0 --speed 1.2 --params params/taga.par; } > "$OUT.start.par"
  ./build/nmsgait optimize --params "$OUT.start.par" --algorithm cmaes --sigma 0.01 --dt 0.0002 \
    --seed "$SEED" --generations "$GENERATIONS" --threads "$THREADS" --out "$OUT"
fi
end=$(date +%s)
evals=$(tail -n 1 "$OUT/history.csv" | cut -d, -f2)
echo "acquire: $evals evaluations in total; this call took $((end - start)) s wall"
echo "best parameters: $OUT/best.par (simulate it: build/nmsgait simulate --params $OUT/best.par --duration 60 --report --out out/best)"
