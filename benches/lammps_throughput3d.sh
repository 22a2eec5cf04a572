#!/usr/bin/env bash
# 3D throughput of this engine vs LAMMPS, side by side in ONE run of this script, on the
# shipped settled 500-sphere column (models/scenes/column500.toml: D = 6σ cylinder, μ = 0.2,
# the docs/physics.md §4b law, gravity, dt = 1e-4): STEPS steps from the same initial state (the
# CSV, bit-identical through the deck's data file), same law, walls, gravity, dt and skin, in
#   1. lmp serial                      (the deck of `janssen lammps deck --scene`)
#   2. mpirun -np 2 lmp                (the same deck with --column-decomposition:
#                                       `processors 1 1 *` + `balance 1.0 shift z 20 1.0`,
#                                       LAMMPS's best set-up for a narrow column,
#                                       docs/physics.md §4b)
#   3. janssen simulate --threads 1
#   4. janssen simulate --threads 2
# Each configuration runs REPEAT times, round-robin (so a change in the machine's load hits all
# alike); the best of each is kept, and for each round the ratios janssen/lmp-serial of that
# round are taken, whose medians over the rounds are printed last (on a loaded machine the
# medians of same-round ratios are the numbers to quote). Wall clock is the whole process, start-up included (as in
# docs/physics.md §4b); CPU is user + system of the process and its children (/usr/bin/time).
# Printed: M particle-steps/s (wall and CPU), the ratios janssen/lmp-serial for 1 and 2
# threads and janssen-2-threads/mpirun-np-2, LAMMPS's own "Loop time", janssen's per-stage
# times from summary.json, and the load average (the machine is shared: read ratios with it).
# Usage: benches/lammps_throughput3d.sh [STEPS] [REPEAT]   (defaults 100000, 1)
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS=${1:-100000}
REPEAT=${2:-1}
SCENE=models/scenes/column500.toml
command -v lmp >/dev/null || { echo "lmp not on PATH: install Debian's lammps" >&2; exit 1; }
command -v mpirun >/dev/null || { echo "mpirun not on PATH: install Debian's openmpi-bin" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "/usr/bin/time is needed (Debian package 'time')" >&2; exit 1; }
MPIFLAGS=()
[ "$(id -u)" = 0 ] && MPIFLAGS+=(--allow-run-as-root)
cargo build --release -q
B=${CARGO_TARGET_DIR:-$PWD/target}/release/janssen
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$B" --quiet lammps deck --scene "$SCENE" --set "protocol.steps=$STEPS" --out "$T/serial"
"$B" --quiet lammps deck --scene "$SCENE" --set "protocol.steps=$STEPS" --column-decomposition --out "$T/mpi"
N=$(grep -c '^set atom' "$T/serial/in.deck")

# timed CMD...: runs CMD in the current folder, prints "wall cpu" (seconds)
timed() {
  /usr/bin/time -f "%e %U %S" -o "$T/time" "$@" >/dev/null 2>"$T/stderr" || { cat "$T/stderr" >&2; exit 1; }
  awk '{printf "%s %.2f\n", $1, $2 + $3}' "$T/time"
}
keep_best() { # name wall cpu: keeps the smallest wall clock (and its CPU) per name
  local f="$T/best_$1"
  if [ ! -f "$f" ] || awk -v w="$2" '{exit !(w < $1)}' "$f"; then echo "$2 $3" > "$f"; fi
  echo "$2 $3" > "$T/last_$1"
}
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq "$REPEAT"); do
  t=$(cd "$T/serial" && OMP_NUM_THREADS=1 timed lmp -in in.deck -log log.lammps -screen none)
  keep_best lmp1 $t
  t=$(cd "$T/mpi" && OMP_NUM_THREADS=1 timed mpirun "${MPIFLAGS[@]}" -np 2 lmp -in in.deck -log log.lammps -screen none)
  keep_best lmp2 $t
  for th in 1 2; do
    rm -rf "$T/j$th" # the previous round's run (a finished run is never overwritten)
    t=$(timed "$B" --quiet simulate "$SCENE" --set "protocol.steps=$STEPS" --threads "$th" --out "$T/j$th")
    keep_best "j$th" $t
  done
  read -r a _ < "$T/last_lmp1"; read -r b _ < "$T/last_j1"; read -r c _ < "$T/last_j2"
  echo "$a $b $c" | awk '{printf "%.4f %.4f\n", $1/$2, $1/$3}' >> "$T/ratios"
  echo "round $r: wall s lmp serial $a, janssen 1 thread $b, 2 threads $c; load $(cut -d' ' -f1 /proc/loadavg)"
done
echo "load average after:  $(cut -d' ' -f1-3 /proc/loadavg)"
loop() { grep -m1 '^Loop time of' "$1" | awk '{print $4}'; }
echo "LAMMPS Loop time (last run): serial $(loop "$T/serial/log.lammps") s, mpirun -np 2 $(loop "$T/mpi/log.lammps") s"
for th in 1 2; do
  python3 - "$T/j$th/summary.json" "$th" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
t = s["timings_seconds"]
print("janssen --threads %s stages (last run, s): neighbours %.2f  forces %.2f  integrate %.2f  sync %.2f  observe %.2f  total %.2f  (%d list builds)"
      % (sys.argv[2], t["neighbours"], t["forces"], t["integrate"], t.get("sync", 0.0), t["observe"], t["total"], s.get("neighbour_builds", -1)))
EOF
done
read -r wl1 cl1 < "$T/best_lmp1"; read -r wl2 cl2 < "$T/best_lmp2"
read -r wj1 cj1 < "$T/best_j1"; read -r wj2 cj2 < "$T/best_j2"
awk -v n="$N" -v s="$STEPS" -v r="$REPEAT" \
    -v wl1="$wl1" -v cl1="$cl1" -v wl2="$wl2" -v cl2="$cl2" \
    -v wj1="$wj1" -v cj1="$cj1" -v wj2="$wj2" -v cj2="$cj2" 'BEGIN{
  ps = n * s;
  printf "settled column: %d spheres, %d steps (best of %d, wall clock incl. start-up)\n", n, s, r;
  printf "%-26s %8s %10s %8s %10s\n", "", "wall s", "M p-s/s", "CPU s", "M p-s/CPU-s";
  printf "%-26s %8.2f %10.2f %8.2f %10.2f\n", "lmp serial", wl1, ps/wl1/1e6, cl1, ps/cl1/1e6;
  printf "%-26s %8.2f %10.2f %8.2f %10.2f\n", "mpirun -np 2 lmp", wl2, ps/wl2/1e6, cl2, ps/cl2/1e6;
  printf "%-26s %8.2f %10.2f %8.2f %10.2f\n", "janssen --threads 1", wj1, ps/wj1/1e6, cj1, ps/cj1/1e6;
  printf "%-26s %8.2f %10.2f %8.2f %10.2f\n", "janssen --threads 2", wj2, ps/wj2/1e6, cj2, ps/cj2/1e6;
  printf "ratio janssen 1 thread  / lmp serial      = %.2f (wall), %.2f (CPU)   target >= 1.5\n", wl1/wj1, cl1/cj1;
  printf "ratio janssen 2 threads / lmp serial      = %.2f (wall)                target >= 2.5\n", wl1/wj2;
  printf "ratio janssen 2 threads / mpirun -np 2    = %.2f (wall), %.2f (CPU)\n", wl2/wj2, cl2/cj2 }'
median() { sort -g | awk '{a[NR]=$1} END{if (NR%2) print a[(NR+1)/2]; else printf "%.4f\n", (a[NR/2]+a[NR/2+1])/2}'; }
m1=$(cut -d' ' -f1 "$T/ratios" | median); m2=$(cut -d' ' -f2 "$T/ratios" | median)
echo "median over $REPEAT rounds of the same-round wall ratios: janssen 1 thread / lmp serial = $m1 (target >= 1.5), janssen 2 threads / lmp serial = $m2 (target >= 2.5)"
