#!/usr/bin/env bash
# The bed benchmark, ours and LAMMPS side by side on the machine it runs on.
#
# Usage: bench/bed/run.sh [--n 20|40] [--rounds R] [--models "hertz jkr"] [--threads "1 2"]
#
# Each round runs, for every model, our engine (`cargo xtask bench-bed`)
# at each thread count and then LAMMPS (`lmp -in bed.in`, serial) on the
# same definition
# (README.md beside this script), alternating so that a change in the
# machine's speed falls on both. Our `hertz` bed is compared with LAMMPS's
# `hertz_tsuji` (Debian's build predates `damping coeff_restitution`), our
# `jkr` with its `jkr`. Prints one JSON line per run and a table of the
# timed seconds, the ratio LAMMPS / ours on one thread (above 1: ours is
# faster) and our scaling from one thread to the last count given.
# Needs LAMMPS as `lmp` (Debian: apt-get install -y lammps).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
n=20 rounds=2 models="hertz jkr" threads="1 2"
while [ $# -gt 0 ]; do
  case "$1" in
    --n) n="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --models) models="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
command -v lmp >/dev/null || { echo "LAMMPS not found as lmp (Debian: apt-get install -y lammps)" >&2; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$root"
cargo build --release -q -p xtask -p dem-bench
results="$work/results"
: > "$results"
for r in $(seq 1 "$rounds"); do
  for m in $models; do
    times=""
    for t in $threads; do
      ours="$(cargo xtask bench-bed --n "$n" --model "$m" --threads "$t" 2>/dev/null | tail -n 1)"
      echo "$ours"
      times="$times $(printf '%s' "$ours" | sed -E 's/.*"seconds":([0-9.eE+-]+).*/\1/')"
    done
    lm="$m"; [ "$m" = hertz ] && lm=hertz_tsuji
    (cd "$work" && lmp -in "$here/bed.in" -var n "$n" -var model "$lm" -log "$work/log.lammps" > "$work/out.txt")
    # The timed run is the second "Loop time" line.
    s_lmp="$(grep '^Loop time' "$work/log.lammps" | sed -n 2p | awk '{print $4}')"
    cpp="$(grep '^CONTACTS_PER_PARTICLE' "$work/log.lammps" | tail -n 1 | awk '{print $2}')"
    printf '{"engine":"lammps","model":"%s","particles":%d,"seconds":%s,"contacts_per_particle":%s}\n' \
      "$lm" $((n * n * n)) "${s_lmp:-null}" "${cpp:-null}"
    echo "$m $r ${s_lmp:-nan}$times" >> "$results"
  done
done
echo
echo "| bed ($((n * n * n)) particles) | round | LAMMPS (s) | ours (s), threads: $threads | LAMMPS / ours, 1 thread | scaling |"
echo "|---|---|---|---|---|---|"
awk '{ ours = ""; for (i = 4; i <= NF; i++) ours = ours (i > 4 ? " / " : "") sprintf("%.2f", $i);
       printf "| %s | %s | %.2f | %s | %.2fx | %.2fx |\n", $1, $2, $3, ours, $3 / $4, $4 / $NF }' "$results"
