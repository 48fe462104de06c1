#!/usr/bin/env bash
# End-to-end throughput of `drem estimate pmsm` on a 10-million-row CSV file (docs/performance.md):
# rows per second for the whole command, for the framework alone (the hidden `echo` model: the same
# CSV reading, checks and output, no estimator), and for reading alone (--every with a huge N:
# nothing written), then where the instructions go, from callgrind on the first 200000 rows.
# usage: bench/cli_throughput.sh [BUILD_DIR] [ROWS]
set -euo pipefail
build=${1:-build/release}
rows=${2:-10000000}
drem="$build/drem"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The input: the paper's drive at 100 kHz would take minutes to simulate at this length, so the
# file is a rotating-field pattern of the same shape (six columns, six to nine digits each).
/usr/bin/python3 - "$rows" "$work/in.csv" <<'PY'
import sys, numpy as np
rows, path = int(sys.argv[1]), sys.argv[2]
block = 100000
with open(path, "w") as f:
    f.write("t,theta,i_alpha,i_beta,u_alpha,u_beta\n")
    for start in range(0, rows, block):
        k = np.arange(start, min(rows, start + block))
        t = k * 1e-5
        th = 16.5 * t
        e = 5 * th
        cols = [t, th, 1.0 * np.cos(e + 1.6), 1.0 * np.sin(e + 1.6), 29 * np.cos(e + 1.7),
                29 * np.sin(e + 1.7)]
        np.savetxt(f, np.column_stack(cols), fmt=["%.5f", "%.7f", "%.6f", "%.6f", "%.5f", "%.5f"],
                   delimiter=",")
PY
size=$(du -m "$work/in.csv" | cut -f1)
echo "input: $rows rows, $size MB"

run() {  # label, then the drem arguments: wall time, and CPU time of both threads (user + sys)
  local label=$1
  shift
  /usr/bin/time -f "%e %U %S" -o "$work/time" "$drem" "$@" > /dev/null
  read -r wall user sys < "$work/time"
  awk -v l="$label" -v w="$wall" -v u="$user" -v s="$sys" -v n="$rows" 'BEGIN {
    printf "%-44s wall %6.2f s %5.2f M rows/s   cpu %6.2f s %5.2f M rows/cpu-s\n",
      l, w, n / w / 1e6, u + s, n / (u + s) / 1e6 }'
}
run "estimate pmsm, every row written" estimate pmsm --input "$work/in.csv" --set motor.pole_pairs=5
run "estimate pmsm, nothing written (--every)" estimate pmsm --input "$work/in.csv" \
  --set motor.pole_pairs=5 --every 1000000000
echo_cols='columns=["theta","i_alpha","i_beta","u_alpha","u_beta"]'
run "framework alone (echo), every row written" estimate echo --input "$work/in.csv" \
  --set "$echo_cols"
run "framework alone (echo), nothing written" estimate echo --input "$work/in.csv" \
  --set "$echo_cols" --every 1000000000

# Where the instructions go (inclusive shares of the top functions), 200000 rows.
head -n 200001 "$work/in.csv" > "$work/small.csv"
valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$drem" estimate pmsm \
  --input "$work/small.csv" --set motor.pole_pairs=5 -o "$work/out.csv" > /dev/null 2>&1
callgrind_annotate --inclusive=yes "$work/cg.out" 2>/dev/null |
  grep -E "PROGRAM TOTALS|Pmsm::update|pmsm::Estimator|to_chars|from_chars|parse_number|format_number|BackgroundWriter|CsvReader" |
  head -12 | cut -c1-150
