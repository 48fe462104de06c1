#!/usr/bin/env bash
# The Cortex-M4F instruction profile of docs/performance.md: builds embedded/profile.cpp for each
# part of the PMSM estimator (update() of the surface and the salient model, the surface model's
# update_filters alone and with update_estimate, and update_filters alone with float time
# stamps), runs each under qemu with its execution trace (-d in_asm,exec,nochain), counts the
# instructions of the updates of samples 8000 to 8200 (0.4 s of the drive: both stages running)
# by class and by drem source (tests/embedded/profile.py, which checks its count against
# SysTick's), and prints the tables. Not part of scripts/test (six and a half minutes on the
# shared 2-core machine; the trace of one part is about 1 GB, deleted once read).
# usage: tests/embedded/profile.sh [BUILD_DIR]   (BUILD_DIR: a host build with the embedded test's
#        recorded samples, default build/release; run `ctest --preset release -R embedded` first)
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-build/release}" && pwd)
samples="$build/tests/embedded/m4/samples.inc"
[ -f "$samples" ] || { echo "profile: no $samples (run the embedded test first)" >&2; exit 1; }
work="$build/tests/embedded/profile"
mkdir -p "$work"
names=("update, surface" "update, salient" "update_filters" "update_filters + update_estimate"
  "update_filters, float time")
jsons=()
for part in 0 1 2 3 4; do
  dir="$work/part$part"
  cmake -S "$src/embedded" -B "$dir" -DCMAKE_TOOLCHAIN_FILE="$src/cmake/arm-none-eabi.cmake" \
    -DCMAKE_BUILD_TYPE=Release -DDREM_SAMPLES_INC="$samples" -DDREM_PROFILE_PART=$part \
    -DDREM_PROFILE_SAMPLES=8200 -DDREM_PROFILE_FROM=8000 > "$dir.configure.log"
  cmake --build "$dir" > "$dir.build.log" 2>&1 || { cat "$dir.build.log"; exit 1; }
  timeout 300 qemu-system-arm -M mps2-an386 -icount shift=0 -nographic -monitor none \
    -serial none -semihosting-config enable=on,target=native -kernel "$dir/drem_m4" \
    -d in_asm,exec,nochain -D "$dir.trace" > "$dir.out" 2>&1
  /usr/bin/python3 "$src/tests/embedded/profile.py" "$dir/drem_m4" "$dir.trace" 200 \
    --name "${names[$part]}" --json "$dir.json" --ticks "$dir.out"
  rm -f "$dir.trace"
  jsons+=("$dir.json")
done
/usr/bin/python3 "$src/tests/embedded/profile.py" --table "${jsons[@]}"
