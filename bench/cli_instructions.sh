#!/usr/bin/env bash
# Instructions per row of `drem estimate timevarying` end to end, with the defaults (no
# [estimator]: the Kreisselmeier extension, the refinement and the error bars of every written
# row), on the Nomoto example (degree-1 a(t) and b(t), 1 kHz, 10 s; `drem simulate nomoto`):
# callgrind over the whole record minus a run of its first 10 rows (the start-up), divided by the
# difference in rows; then the functions that take the most of it (docs/performance.md).
# usage: bench/cli_instructions.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build/release}
drem="$build/drem"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$drem" simulate nomoto -o "$work/sim" > /dev/null
cut -d, -f1,2,4 "$work/sim/estimates.csv" > "$work/full.csv"  # t, y, u
head -11 "$work/full.csv" > "$work/start.csv"
cat > "$work/tv.toml" <<'TOML'
[model]
output = "y"
[[parameter]]
name = "a"
regressor = "y*abs(y)"
degree = 1
[[parameter]]
name = "b"
regressor = "u"
degree = 1
TOML
ir() {
  valgrind --tool=callgrind --callgrind-out-file="$work/cg.$1" "$drem" estimate timevarying \
    --config "$work/tv.toml" --input "$work/$1.csv" --output "$work/out.$1.csv" 2>&1 |
    sed -n 's/.*Collected : *\([0-9]*\).*/\1/p'
}
rows_full=$(($(wc -l < "$work/full.csv") - 1))
rows_start=$(($(wc -l < "$work/start.csv") - 1))
i0=$(ir start)
i1=$(ir full)
awk -v a="$i0" -v b="$i1" -v n="$((rows_full - rows_start))" \
  'BEGIN { printf "drem estimate timevarying (defaults): %.0f instructions per row\n", (b - a) / n }'
echo "largest functions (self, whole run; divide by $rows_full for per row):"
callgrind_annotate "$work/cg.full" 2>/dev/null | grep -E '^ *[0-9,]+ \(' | sed -n 2,9p | cut -c1-150
