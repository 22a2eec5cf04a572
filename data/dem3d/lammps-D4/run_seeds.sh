#!/bin/bash
# Runs the LAMMPS D = 4σ deposition seeds given as arguments one after another (serial lmp),
# each in its own scratch folder; a finished run is copied into data/dem3d/lammps-D4/seed{S}/
# (in.deposit, readings.csv, run.json, log.lammps.gz). Seeds already there are skipped, so
# rerunning continues where it stopped. Usage, from the repository root after
# `cargo build --release`:  data/dem3d/lammps-D4/run_seeds.sh 1 2 3 4 5 6 7 8 9 10
# Needs lmp (Debian lammps), jq, bc, gzip, /usr/bin/time. Scratch: $WORK (default /tmp/lammps-D4).
set -u
WT=$(git rev-parse --show-toplevel)
BIN=$WT/target/release/janssen
DEST=$WT/data/dem3d/lammps-D4
WORK=${WORK:-/tmp/lammps-D4}
export OMP_NUM_THREADS=1
for S in "$@"; do
  if [ -f "$DEST/seed$S/run.json" ]; then echo "seed $S already done"; continue; fi
  W=$WORK/seed$S
  rm -rf "$W"; mkdir -p "$W"; cd "$W"
  DECK_CMD="janssen lammps deck --diameter 4 --height 16 --mu 0.2 --seed $S --out in.deposit"
  $BIN lammps deck --diameter 4 --height 16 --mu 0.2 --seed $S --out in.deposit > deck.out 2>&1 || exit 1
  LMP_CMD="OMP_NUM_THREADS=1 nice -n 5 lmp -in in.deposit -log log.lammps"
  echo "seed $S start $(date -Is)"
  /usr/bin/time -f "%U %S %e" -o time.txt nice -n 5 lmp -in in.deposit -log log.lammps > screen.out 2>&1
  rc=$?
  if [ $rc -ne 0 ] || ! grep -q JANSSEN_DONE log.lammps; then echo "seed $S FAILED rc=$rc"; continue; fi
  INGEST_CMD="janssen lammps ingest log.lammps --settled-only --series lammps3d_D4_seed$S --out readings.csv"
  $BIN lammps ingest log.lammps --settled-only --series lammps3d_D4_seed$S --out readings.csv > ingest.out 2>&1 || { echo "ingest failed $S"; continue; }
  read U SY E < time.txt
  CPU=$(python3 -c "print(round($U+$SY,2))")
  BANNER=$(head -1 log.lammps)
  NREC=$(grep -c '^JANSSEN_RECORD' log.lammps)
  NSET=$(grep '^JANSSEN_RECORD' log.lammps | grep -c 'settled=1')
  TOTSTEPS=$(grep '^JANSSEN_RECORD' log.lammps | sed 's/.*steps=\([0-9]*\).*/\1/' | paste -sd+ | bc)
  NGR=$(grep '^JANSSEN_DONE' log.lammps | sed 's/.*n=\([0-9]*\).*/\1/')
  TOP=$(grep '^JANSSEN_DONE' log.lammps | sed 's/.*top=\([0-9.]*\).*/\1/')
  jq -n --arg banner "$BANNER" --arg deck "$DECK_CMD" --arg lmp "$LMP_CMD" --arg ingest "$INGEST_CMD" \
     --argjson cpu "$CPU" --argjson wall "$E" --argjson nrec "$NREC" --argjson nset "$NSET" \
     --argjson tot "$TOTSTEPS" --argjson ngr "$NGR" --argjson top "$TOP" --argjson seed "$S" \
     --arg pkg "$(dpkg-query -W -f='${Version}' lammps)" --arg date "$(date -Is)" '{
       engine: "lammps", engine_version: $banner, engine_package: ("Debian lammps " + $pkg),
       janssen_version: "0.1.0", geometry: "cylinder", diameter_sigma: 4, mu: 0.2, seed: $seed,
       target_height_sigma: 16, final_top_sigma: $top, grains: $ngr,
       ke_threshold: 1e-8, check_every: 1000, max_steps: 100000,
       mpi_tasks: 1, threads: 1, nice: 5,
       cpu_seconds: $cpu, wall_seconds: $wall,
       records: $nrec, records_settled: $nset, settled_fraction: ($nset / $nrec),
       total_steps: $tot, steps_per_grain: ($tot / $nrec),
       commands: [$deck, $lmp, $ingest], finished: $date }' > run.json
  gzip -9 -k log.lammps
  mkdir -p "$DEST/seed$S"
  cp in.deposit readings.csv run.json log.lammps.gz "$DEST/seed$S/"
  echo "seed $S done cpu=$CPU wall=$E $(cat ingest.out)"
done
echo ALL_DONE
