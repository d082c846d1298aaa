#!/bin/sh
# Makes a search's best set the shipped default: params/default.par = DIR/best.par with a
# header that says what it does (measured with `nmsgait simulate --duration 60`).
set -e
cd "$(dirname "$0")/.."
DIR=${1:?usage: tools/promote_best.sh RUN_DIR}
./build/nmsgait simulate --params "$DIR/best.par" --duration 60 --out "$DIR/check" > /dev/null
summary=$(python3 -c "import json;d=json.load(open('$DIR/check/summary.json'));print('fell %s at %s s (%s), %d steps, %.2f m' % (d['fell'], d['fall_time_s'], d['fall_cause'], d['steps'], d['distance_m']))")
gen=$(tail -n 1 "$DIR/history.csv" | cut -d, -f1)
evals=$(tail -n 1 "$DIR/history.csv" | cut -d, -f2)
{
  echo "# params/default.par: the best set the project has (tools/promote_best.sh $DIR)."
  echo "# Search: $DIR, generation $gen, $evals evaluations (make acquire; docs/search.md)."
  echo "# It does NOT walk yet: nmsgait simulate --duration 60 measured: $summary."
  echo "# The search's built-in starting values are params/taga.par."
  echo "#"
  cat "$DIR/best.par"
} > params/default.par.tmp
mv params/default.par.tmp params/default.par
echo "params/default.par <- $DIR/best.par: $summary"
