#!/usr/bin/env bash
# Byte-identity check for refactors (issue 19, "Same bytes"): runs two `janssen` binaries on the
# same inputs and compares every output file, timing fields aside.
#
#   scripts/compare-outputs.sh REF_BIN NEW_BIN [WORK_DIR]
#
# REF_BIN is built from the commit before the change, NEW_BIN after it. The inputs are one
# checkout of DATA_REV (default: HEAD of this repository), cloned twice under WORK_DIR (default:
# a fresh temporary folder), so that `data/dem3d/derive.sh`, which rewrites files under data/,
# never touches a working tree. Compared, for each binary:
#   1. `janssen figures --quick --root CLONE --out OUT/figures` (every file it writes);
#   2. `data/dem3d/derive.sh` with JANSSEN=BIN: every file under data/ it writes or rewrites
#      (a file it leaves as shipped is the same on both sides by construction; one side changing
#      a file the other leaves shows as a different file list), and its stdout;
#   3. the shipped 2D studies from shipped runs: `janssen study data/dem2d/sweep-width --out
#      OUT/fit` and `janssen study data/dem2d --figures --out OUT/dem2d-figures`.
# Timing fields are removed before comparing: JSON keys and CSV columns whose name says
# seconds / time / wall / cpu / per-step cost, and in Markdown, text and captured stdout every
# "1.2 s" / "3.4 ms" (see `strip_timing` below). Files identical only after that are listed in
# the report. Exit status 0 when everything else is byte-identical. Expected difference after
# issue 19 item 1: figures/README.md names the figure jobs' library paths (janssen::figures::…
# where it said janssen::plot::…). Build both binaries with `cargo build --release` (REF in a
# clone at the base commit) and run, e.g.:
#   DATA_REV=<base> scripts/compare-outputs.sh /tmp/ref/target/release/janssen target/release/janssen
set -euo pipefail
REF_BIN=$(realpath -m "$1")
NEW_BIN=$(realpath -m "$2")
WORK=${3:-$(mktemp -d /tmp/compare-outputs.XXXXXX)}
HERE=$(cd "$(dirname "$0")/.." && pwd)
DATA_REV=${DATA_REV:-$(git -C "$HERE" rev-parse HEAD)}
mkdir -p "$WORK"
echo "inputs: $HERE at $DATA_REV; work: $WORK"

run_side() { # name bin
  local name=$1 bin=$2 clone=$WORK/$1/repo out=$WORK/$1/out
  rm -rf "$WORK/$name"
  mkdir -p "$out"
  git clone -q --no-checkout "$HERE" "$clone"
  git -C "$clone" checkout -q "$DATA_REV"
  (cd "$clone" && "$bin" --quiet figures --quick --root "$clone" --out "$out/figures" > "$out/figures.stdout")
  (cd "$clone" && JANSSEN="$bin" bash data/dem3d/derive.sh > "$out/derive.stdout")
  (cd "$clone" && git add -A data && git diff --cached --name-only -- data > "$out/derive.changed")
  mkdir -p "$out/derive"
  (cd "$clone" && while read -r f; do mkdir -p "$out/derive/$(dirname "$f")"; cp -P "$f" "$out/derive/$f"; done < "$out/derive.changed")
  (cd "$clone" && "$bin" --quiet study data/dem2d/sweep-width --out "$out/fit" > "$out/fit.stdout")
  (cd "$clone" && "$bin" --quiet study data/dem2d --figures --out "$out/dem2d-figures" > "$out/dem2d-figures.stdout")
}

# Timing fields: JSON keys and CSV columns named like these; values that change from run to run.
TIMING='seconds|_s$|_us$|_ms$|wall|cpu|elapsed|time|per_step|throughput|steps_per'
strip_timing() { # file -> stdout
  local f=$1
  case "$f" in
    *.json) python3 - "$f" "$TIMING" <<'EOF'
import json, re, sys
pat = re.compile(sys.argv[2])
def clean(v):
    if isinstance(v, dict):
        return {k: clean(x) for k, x in v.items() if not pat.search(k)}
    if isinstance(v, list):
        return [clean(x) for x in v]
    return v
try:
    print(json.dumps(clean(json.load(open(sys.argv[1]))), sort_keys=False, indent=1))
except Exception:
    sys.stdout.write(open(sys.argv[1]).read())
EOF
    ;;
    *.csv) python3 - "$f" "$TIMING" <<'EOF'
import re, sys
pat = re.compile(sys.argv[2])
lines = open(sys.argv[1]).read().split("\n")
drop = None
for line in lines:
    if drop is None and line and not line.startswith("#"):
        cols = line.split(",")
        drop = {i for i, c in enumerate(cols) if pat.search(c.strip())}
    if drop and line and not line.startswith("#"):
        print(",".join(c for i, c in enumerate(line.split(",")) if i not in drop))
    else:
        print(line)
EOF
    ;;
    *.md|*.txt|*.stdout) sed -E 's/[0-9]+(\.[0-9]+)?(e-?[0-9]+)? (s|ms)([^a-zA-Z]|$)/<t> \3\4/g' "$f" ;;
    *) cat "$f" ;;
  esac
}

# Each side writes into its own folder, and some outputs name it (figures/README.md, fit
# reports): the two folders' paths are replaced by one placeholder before comparing.
norm_side() { sed -E "s#$WORK/(ref|new)/(out|repo)#<side>/\2#g"; }

# ONLY=ref or ONLY=new runs one side (into the same WORK_DIR) and stops; a later call with
# SKIP=ref (or SKIP=new) runs the other side and compares; SKIP=both only compares.
[ "${SKIP:-}" = ref ] || [ "${SKIP:-}" = both ] || run_side ref "$REF_BIN"
[ "${ONLY:-}" = ref ] && { echo "ref side done in $WORK"; exit 0; }
[ "${SKIP:-}" = new ] || [ "${SKIP:-}" = both ] || run_side new "$NEW_BIN"
[ "${ONLY:-}" = new ] && { echo "new side done in $WORK"; exit 0; }

status=0
n_same=0
n_timing=0
report=$WORK/report.txt
: > "$report"
(cd "$WORK/ref/out" && find . -type f -o -type l | sort) > "$WORK/ref.files"
(cd "$WORK/new/out" && find . -type f -o -type l | sort) > "$WORK/new.files"
if ! diff -q "$WORK/ref.files" "$WORK/new.files" > /dev/null; then
  echo "DIFFERENT file lists:" | tee -a "$report"
  diff "$WORK/ref.files" "$WORK/new.files" | tee -a "$report" || true
  status=1
fi
while read -r f; do
  a=$WORK/ref/out/$f
  b=$WORK/new/out/$f
  [ -e "$b" ] || continue
  if cmp -s "$a" "$b"; then
    n_same=$((n_same + 1))
  elif cmp -s <(strip_timing "$a" | norm_side) <(strip_timing "$b" | norm_side); then
    n_timing=$((n_timing + 1))
    echo "same but timing or the side's folder name: $f" >> "$report"
  else
    echo "DIFFERENT: $f" | tee -a "$report"
    diff <(strip_timing "$a" | norm_side) <(strip_timing "$b" | norm_side) | head -20 | tee -a "$report" || true
    status=1
  fi
done < "$WORK/ref.files"
echo "byte-identical: $n_same files; identical but for timing fields and the side's folder name: $n_timing files" | tee -a "$report"
echo "report: $report"
exit $status
