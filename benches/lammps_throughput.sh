#!/usr/bin/env bash
# Throughput of this engine vs LAMMPS (single core) on the settled ~300-disk channel:
# settle models/scenes/channel300.toml with janssen, then run the settled state for the same
# number of steps (same initial state, law, walls, gravity, dt, skin) in both codes, best of
# REPEAT runs each, and print particle-steps per second and the ratio.
# Usage: benches/lammps_throughput.sh [STEPS] [REPEAT]   (defaults 20000, 3)
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS=${1:-20000}
REPEAT=${2:-3}
command -v lmp >/dev/null || { echo "lmp not on PATH: install Debian's lammps" >&2; exit 1; }
cargo build --release -q
B=target/release/janssen
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
$B --quiet simulate models/scenes/channel300.toml --out "$T/settle"
RUNSET=(--set "particles_csv=\"$T/settle/final.csv\"" --set generator.n=0 --set 'protocol.kind="run"'
        --set "protocol.steps=$STEPS" --set output.contacts=false --set output.snapshot=false)
$B --quiet simulate models/scenes/channel300.toml --out "$T/deckrun" "${RUNSET[@]}" --lammps-deck "$T/lmp"
N=$(($(wc -l < "$T/settle/final.csv") - 1))
best_j=0
for _ in $(seq "$REPEAT"); do
  $B --quiet simulate models/scenes/channel300.toml --out "$T/run" "${RUNSET[@]}"
  r=$(grep '"particle_steps_per_second"' "$T/run/summary.json" | sed 's/.*: *\([0-9.eE+-]*\).*/\1/')
  best_j=$(awk -v a="$best_j" -v b="$r" 'BEGIN{print (b>a)?b:a}')
done
best_l=0
for _ in $(seq "$REPEAT"); do
  (cd "$T/lmp" && OMP_NUM_THREADS=1 lmp -in in.deck -log log.lammps -screen none)
  loop=$(grep -m1 '^Loop time of' "$T/lmp/log.lammps" | awk '{print $4}')
  r=$(awk -v n="$N" -v s="$STEPS" -v t="$loop" 'BEGIN{print n*s/t}')
  best_l=$(awk -v a="$best_l" -v b="$r" 'BEGIN{print (b>a)?b:a}')
done
awk -v j="$best_j" -v l="$best_l" -v n="$N" -v s="$STEPS" 'BEGIN{
  printf "settled channel: %d disks, %d steps (best of runs)\n", n, s;
  printf "janssen: %.2f M particle-steps/s\n", j/1e6;
  printf "LAMMPS : %.2f M particle-steps/s (single core)\n", l/1e6;
  printf "ratio janssen/LAMMPS = %.2f\n", j/l }'
