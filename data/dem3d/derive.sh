#!/usr/bin/env bash
# Rebuilds every derived table of the 3D ensembles from the shipped runs (simulated data):
#   sweep-diameter/summary*.csv, fits_per_diameter.json, joint_fit.{json,txt},
#   compare-native-lammps-D4.{csv,txt}, mechanism/{fw_profile,fw_profile_mu,fw_band,rotation*,nc,network*}.csv,
#   sweep-mu/summary*.csv, threshold/threshold*.csv; from the runs at the default rule
#   sweep-diameter-balanced/fc*, protocol-D8/protocol*, tall-D8/tall*, sweep-narrow-cap2e7/summary*,
#   sweep-mu-D8/summary*.
# Takes a minute or two (the cluster bootstraps). Run from the repository root:
#   data/dem3d/derive.sh            (uses `cargo run --release`)
#   JANSSEN=/path/to/janssen data/dem3d/derive.sh
# The runs themselves come from `janssen sweep` (commands in data/dem3d/README.md).
set -euo pipefail
cd "$(dirname "$0")/../.."
J=${JANSSEN:-"cargo run --release --quiet --"}
D=data/dem3d
mkdir -p $D/mechanism

# The μ = 0.2 column of the friction sweep and the 1e-8 column of the threshold study are the
# D = 4σ runs of the diameter sweep (the same scene), linked rather than run twice.
mkdir -p $D/sweep-mu $D/threshold
[ -e $D/sweep-mu/mu0.2 ] || ln -s ../sweep-diameter/D4 $D/sweep-mu/mu0.2
[ -e $D/threshold/ke1e-8 ] || ln -s ../sweep-diameter/D4 $D/threshold/ke1e-8

# 1. measured wall contacts n_c(D) and packing fraction φ
$J --quiet ensemble mechanism $D/sweep-diameter --out $D/mechanism > /dev/null
# φ held at the measured mean over diameters (weighted by seeds)
PHI=$(awk -F, '!/^#/ && NR>1 && $5 != "" && $5 != "NaN" && $1 != "diameter_sigma" {s+=$5*$4; n+=$4} END {printf "%.4f", s/n}' $D/mechanism/nc.csv)
# ξ: columns filled to 16σ end a few σ below h*, where the Janssen branch is ≈ k u/ξ; only
# k/ξ is determined (k and ξ run off together when both are free), so ξ is held at the
# paper's 5.6σ (its Fig. 3d mobilisation length) and k is fitted.
FIX="--fix xi=5.6 --fix phi=$PHI --nc $D/mechanism/nc.csv"

# 2. per diameter: binned maxima and replicate-aware heights (a, b of n_c from the measured n_c)
$J ensemble summary $D/sweep-diameter $FIX --json $D/sweep-diameter/fits_per_diameter.json \
  > $D/sweep-diameter/summary.txt
# 3. the joint fit across diameters: shared ξ, h_a, h*, F_c; k per D
$J ensemble fit $D/sweep-diameter --joint --per-series k $FIX --out $D/sweep-diameter/joint_fit.json \
  > $D/sweep-diameter/joint_fit.txt
# 4. the fitted piecewise ⟨F_w⟩ against the measured wall friction; the friction sweep's profiles
$J --quiet ensemble mechanism $D/sweep-diameter --out $D/mechanism \
  --fits $D/sweep-diameter/joint_fit.json --friction $D/sweep-mu > /dev/null
# the strongest contact forces at D = 8σ (runs with contacts_h{H}.csv)
$J --quiet ensemble network $D/sweep-diameter --diameter 8 --heights 10,16 --out $D/mechanism > /dev/null
# 5. native against LAMMPS at D = 4σ, bin by bin
$J ensemble compare $D/sweep-diameter $D/lammps-D4 --diameter 4 \
  --out $D/compare-native-lammps-D4.csv > $D/compare-native-lammps-D4.txt
# 6. friction sweep and threshold study
$J --quiet ensemble friction $D/sweep-mu > /dev/null
if [ "$(ls -d $D/threshold/ke* | wc -l)" -ge 2 ]; then
  $J --quiet ensemble threshold $D/threshold > /dev/null
else
  echo "threshold study: fewer than two ke{KE} folders yet, skipped"
fi
# 7. runs with the wall stream ([output] wall_stream = true, the default equilibrium rule):
#    F_c(D), the premise of the 1/D law; the open question's arms; the tall columns
B=$D/sweep-diameter-balanced
$J --quiet ensemble fc $B --seeds-of 8=$D/tall-D8 --out $B > $B/fc_by_diameter.txt
[ -e $D/protocol-D8/single ] || ln -s ../tall-D8 $D/protocol-D8/single
$J --quiet ensemble protocol $D/protocol-D8 --bins 2:24:2 --min-records 1 --fix phi=$PHI \
  --nc $D/mechanism/nc.csv > $D/protocol-D8/protocol.md
if [ -e $D/tall-D8/seed1/run.json ]; then
  $J --quiet ensemble tall $D/tall-D8 > $D/tall-D8/tall.txt
else
  echo "tall columns: no finished tall-D8 run yet, skipped"
fi
# the same F_c(D) over one band of depths for every D (0-9σ, fills to 16σ): the test of the
# premise that compares like with like (docs/studies-3d.md)
mkdir -p $B/fc-band0-9
$J --quiet ensemble fc $B --seeds-of 8=$D/tall-D8 --band 0:9 --window 0:16 --out $B/fc-band0-9 \
  > $B/fc-band0-9/fc_by_diameter.txt
# 8. D < 2σ with every relaxation settled (step cap 2·10⁷): the Fig. S5 table
$J --quiet ensemble summary $D/sweep-narrow-cap2e7 --bins 2:20:2 > /dev/null
# friction at D = 8σ, once its first run has landed
if [ -e $D/sweep-mu-D8/mu0.05/seed1/run.json ]; then
  $J --quiet ensemble friction $D/sweep-mu-D8 > /dev/null
fi
echo "phi = $PHI; derived tables rebuilt under $D"
