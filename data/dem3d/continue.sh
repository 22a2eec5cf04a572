#!/usr/bin/env bash
# Continues the 3D runs that are not finished yet (simulated data), on two lanes in parallel,
# one core each. Every line is the sweep command of its data set (data/dem3d/README.md):
# finished runs are skipped, unfinished ones (`.tmp-seed{S}/` with a checkpoint) resume from
# it, byte for byte; a run folder another process is writing is refused, so running this twice
# mixes nothing. Kill it at any moment: the next call goes on from the last checkpoints.
#
#   data/dem3d/continue.sh            # both lanes, until everything is made (tens of CPU hours)
#   data/dem3d/continue.sh --status   # where every run stands, running nothing
#
# Lane 1, the long single-grain columns: tall-D8 to 3 seeds (25σ, about 4 CPU h each), D = 10σ
# and 12σ to 16σ (3 seeds each), then tall-D8 seeds 4-6. Lane 2, the 25σ arms of the open question (chunks of
# 12 with another wall friction or rolling resistance, 4 seeds each, under an hour each), then
# friction at D = 8σ (5 values of μ, 4 seeds each to 16σ, in chunks of 12 like the arms: about
# 20 CPU minutes a seed instead of 1.6 CPU hours), then it joins lane 1's sweeps (a run the other
# lane holds is refused and left to it, so the two lanes share the remaining seeds). The order
# is the issue's: partial results answer something at every stage.
set -euo pipefail
cd "$(dirname "$0")/../.."
J=${JANSSEN:-target/release/janssen}
[ -x "$J" ] || cargo build --release -q
S=models/scenes/deposit3d-balanced.toml
X=("$@")
[ ${#X[@]} -eq 0 ] && X=(--quiet)
one() { "$J" sweep "$S" "$@" --jobs 1 --threads 1 "${X[@]}"; }

tall() {
  one --set protocol.target_height=25 --set container.diameter=8 \
    --set 'output.wall_contacts_at=[1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23,24,25]' \
    --set 'output.contacts_at=[10,25]' --set output.wall_track_every=25 \
    --seeds "$1" --layout 'seed{seed}' --out data/dem3d/tall-D8
}

dw() { # D = 10σ and 12σ to 16σ, 3 seeds each, one grain at a time like D = 3-8σ
  one --param container.diameter=10,12 --seeds 3 --seeds-first \
    --layout 'D{container.diameter}/seed{seed}' --out data/dem3d/sweep-diameter-balanced
}

lane1() { # the floor of 3 tall seeds first, then D = 10, 12σ, then the other 3 tall seeds
  [ "${X[0]}" = --status ] || tall 3
  # (lane 2 shares these runs: a sweep ends with an error naming the runs the other lane holds,
  # which must not stop this lane before its next sweep)
  dw || [ "${X[0]}" = --status ]
  tall 6
}

lane2() {
  local b=(--set protocol.target_height=25 --set container.diameter=8 --set protocol.chunk=12)
  local o=(--out data/dem3d/protocol-D8) ns="2 3 4"
  [ "${X[0]}" = --status ] && ns=4 # (running: every arm gains a seed before any gains two)
  for n in $ns; do
    one "${b[@]}" --set material.mu_wall=0.1 --seeds $n --layout 'chunk12-muwall0.1/seed{seed}' "${o[@]}"
    one "${b[@]}" --set material.mu_wall=0.4 --seeds $n --layout 'chunk12-muwall0.4/seed{seed}' "${o[@]}"
    one "${b[@]}" --set effects.rolling=true --set material.mu_r=0.1 --seeds $n \
      --layout 'chunk12-rolling0.1/seed{seed}' "${o[@]}"
  done
  one --set container.diameter=8 --set protocol.chunk=12 --param material.mu=0.05,0.1,0.2,0.4,0.8 \
    --seeds 4 --seeds-first --layout 'mu{material.mu}/seed{seed}' --out data/dem3d/sweep-mu-D8
  [ "${X[0]}" = --status ] && return
  # then lane 1's remaining runs (a sweep ends with an error naming the runs lane 1 holds)
  dw || true
  tall 6 || true
}

if [ "${X[0]}" = --status ]; then
  lane1
  lane2
else
  lane1 &
  lane2 &
  wait
fi
