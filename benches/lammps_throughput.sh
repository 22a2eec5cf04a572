#!/usr/bin/env bash
# Throughput of this engine vs LAMMPS (single core) on the settled ~300-disk channel:
# settle models/scenes/channel300.toml with janssen, then run the settled state for the same
# number of steps (same initial state, law, walls, gravity, dt, skin) in both codes and print
# particle-steps per second and the ratio. Both are timed by the CPU time of the whole process
# (user seconds, best of REPEAT runs), which stays meaningful on a shared, loaded machine; the
# wall-clock numbers (janssen's own timer, LAMMPS's "Loop time") are printed alongside.
# Usage: benches/lammps_throughput.sh [STEPS] [REPEAT]   (defaults 60000, 3)
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS=${1:-60000}
REPEAT=${2:-3}
command -v lmp >/dev/null || { echo "lmp not on PATH: install Debian's lammps" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "/usr/bin/time is needed (Debian package 'time')" >&2; exit 1; }
cargo build --release -q
B=$PWD/target/release/janssen
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
$B --quiet simulate models/scenes/channel300.toml --out "$T/settle"
RUNSET=(--set "particles_csv=\"$T/settle/final.csv\"" --set generator.n=0 --set 'protocol.kind="run"'
        --set "protocol.steps=$STEPS" --set output.contacts=false --set output.snapshot=false)
$B --quiet simulate models/scenes/channel300.toml --out "$T/deckrun" "${RUNSET[@]}" --lammps-deck "$T/lmp"
N=$(($(wc -l < "$T/settle/final.csv") - 1))
best() { awk -v a="$1" -v b="$2" 'BEGIN{print (a==0||b<a)?b:a}'; }
cj=0; wj=0; cl=0; wl=0
for _ in $(seq "$REPEAT"); do
  u=$( { /usr/bin/time -f "%U" "$B" --quiet simulate models/scenes/channel300.toml --out "$T/run" "${RUNSET[@]}"; } 2>&1 | tail -1)
  cj=$(best "$cj" "$u")
  w=$(grep -A6 '"timings_seconds"' "$T/run/summary.json" | grep '"total"' | sed 's/.*: *\([0-9.eE+-]*\).*/\1/')
  wj=$(best "$wj" "$w")
  u=$( { cd "$T/lmp" && OMP_NUM_THREADS=1 /usr/bin/time -f "%U" lmp -in in.deck -log log.lammps -screen none; } 2>&1 | tail -1)
  cl=$(best "$cl" "$u")
  w=$(grep -m1 '^Loop time of' "$T/lmp/log.lammps" | awk '{print $4}')
  wl=$(best "$wl" "$w")
done
awk -v n="$N" -v s="$STEPS" -v cj="$cj" -v cl="$cl" -v wj="$wj" -v wl="$wl" 'BEGIN{
  ps = n * s;
  printf "settled channel: %d disks, %d steps, best of runs\n", n, s;
  printf "janssen: %6.2f M particle-steps/s (CPU %.2f s)   wall: %6.2f M/s\n", ps/cj/1e6, cj, ps/wj/1e6;
  printf "LAMMPS : %6.2f M particle-steps/s (CPU %.2f s)   wall: %6.2f M/s (Loop time)\n", ps/cl/1e6, cl, ps/wl/1e6;
  printf "ratio janssen/LAMMPS = %.2f (CPU time), %.2f (wall clock)\n", cl/cj, wl/wj }'
