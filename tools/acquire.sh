#!/bin/sh
# The acquisition of walking from scratch (docs/acquisition.md, docs/search.md): `make acquire`.
#   1. Start: params/taga.par (Taga-like oscillator constants) with an initial state from
#      measured walking (tools/reference_init.c: the reference's joint angles and rates at
#      right heel strike, the pelvis moving forward at 1.2 m/s; the oscillators settled alone
#      in antiphase, at the right hip extensor's peak), and omega = 4e-22 (omega D = S for the
#      first walker the search found, docs/acquisition.md).
#   2. Sagittal stage: CMA-ES over all 125 parameters with the frontal and transverse DOF held
#      (--stage sagittal), the staged score (a fall ranks by distance and time, a six-step walk
#      by the paper's C) and the paper's initial-condition update once it walks.
#   3. 3-D stage: CMA-ES from the sagittal stage's best with every DOF free.
# The evaluations integrate with Heun at 0.2 ms: at the paper's 0.4 ms the stiff per-joint
# spine limits make many falling candidates diverge numerically (docs/acquisition.md).
# Resumable: run it again and each stage continues from its checkpoint.
# Environment: GEN_SAGITTAL (default 300), GEN_3D (3000), SEED (1), THREADS (0 = all cores),
# OUT (runs/acquire).
set -e
cd "$(dirname "$0")/.."
GEN_SAGITTAL=${GEN_SAGITTAL:-300}
GEN_3D=${GEN_3D:-3000}
SEED=${SEED:-1}
THREADS=${THREADS:-0}
OUT=${OUT:-runs/acquire}
mkdir -p "$OUT"
start=$(date +%s)

stage() { # stage NAME START.par GENERATIONS STAGE
  if [ -f "$OUT/$1/checkpoint" ]; then
    ./build/nmsgait optimize --resume "$OUT/$1" --generations "$3" --threads "$THREADS"
  else
    ./build/nmsgait optimize --params "$2" --algorithm cmaes --sigma 0.01 --dt 0.0002 \
      --stage "$4" --seed "$SEED" --generations "$3" --threads "$THREADS" --out "$OUT/$1"
  fi
}

if [ ! -f "$OUT/start.par" ]; then
  { grep -v '^omega ' params/taga.par; echo "omega 4e-22"
    ./build/reference_init --phase 0 --speed 1.2 --params params/taga.par; } > "$OUT/start.par"
fi
stage sagittal "$OUT/start.par" "$GEN_SAGITTAL" sagittal
stage 3d "$OUT/sagittal/best.par" "$GEN_3D" 3d
end=$(date +%s)
for s in sagittal 3d; do
  echo "acquire: $s stage: $(tail -n 1 "$OUT/$s/history.csv" | cut -d, -f2) evaluations"
done
echo "acquire: this call took $((end - start)) s wall"
echo "best 3-D parameters: $OUT/3d/best.par (check: build/nmsgait simulate --params $OUT/3d/best.par --duration 60 --report --out out/best)"
