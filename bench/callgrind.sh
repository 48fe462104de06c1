#!/usr/bin/env bash
# Instructions per update of each workload, from callgrind (repeatable on a loaded machine):
# (Ir of N updates - Ir of 0 updates) / N. usage: bench/callgrind.sh [BUILD_DIR] [N] [BINARY]
# (BINARY: drem_count, the model workloads, or drem_count_extension, bench/CMakeLists.txt)
set -euo pipefail
build=${1:-build/release}
n=${2:-20000}
bin=${3:-drem_count}
count="$build/bench/$bin"
cmake --build "$build" --target "$bin" > /dev/null
ir() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$count" "$1" "$2" 2>&1 |
    sed -n 's/.*Collected : *\([0-9]*\).*/\1/p'
}
printf '%-28s %s\n' workload "instructions/update"
for w in $("$count" --list); do
  i0=$(ir "$w" 0)
  i1=$(ir "$w" "$n")
  awk -v w="$w" -v a="$i0" -v b="$i1" -v n="$n" 'BEGIN { printf "%-28s %.0f\n", w, (b - a) / n }'
done
