#!/usr/bin/env bash
# Cross-builds the embedded program for Cortex-M4F, runs it under qemu-system-arm (MPS2 AN386,
# semihosting, -icount shift=0: the virtual clock, and with it SysTick, advances with the
# instructions executed), runs the same computation in the host float build, compares the two,
# and holds the target's instructions per update within their budgets.
# usage: run.sh SOURCE_DIR WORK_DIR RECORDER HOST_PROGRAM
set -euo pipefail
src=$1 work=$2 recorder=$3 host=$4
mkdir -p "$work"
"$recorder" "$work/samples.inc.new"
cmp -s "$work/samples.inc.new" "$work/samples.inc" 2>/dev/null || mv "$work/samples.inc.new" "$work/samples.inc"
cmake -S "$src/embedded" -B "$work/build" -DCMAKE_TOOLCHAIN_FILE="$src/cmake/arm-none-eabi.cmake" \
  -DCMAKE_BUILD_TYPE=Release -DDREM_SAMPLES_INC="$work/samples.inc" > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
grep -E "FLASH|RAM" "$work/build.log" || true
arm-none-eabi-size -A "$work/build/drem_m4" | grep -E "^\.(text|rodata|data|bss|stack) "
timeout 300 qemu-system-arm -M mps2-an386 -icount shift=0 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native -kernel "$work/build/drem_m4" > "$work/target.txt" 2>&1
"$host" > "$work/host.txt"
# Budgets: the measured means (5216 and 6356 instructions per update, 4319 for the interrupt half
# update_filters and 4280 at most in one of its calls after the first 1000, 3170 for the
# mechanical model alone, 8093 for the chirp, 15805 for the timevarying model; docs/performance.md)
# and about 10 % for the compiler's and the code's drift; a regression beyond fails the test. The
# stack: 16432 bytes at most (the timevarying filter bank's first discretisation), of 32768.
# The chirp's tolerance: its first reports, in the transient (w = 0.45 at 0.1 s), differ by up to
# 1.7e-5 where newlib's and glibc's float functions differ in the last bits; the difference falls
# to 0 as the estimate converges.
/usr/bin/python3 "$src/tests/embedded/compare.py" "$work/target.txt" "$work/host.txt" \
  --budget surface=5700 --budget salient=7000 --budget surface_filters=4750 \
  --budget mechanical=3500 --budget chirp=8900 --budget timevarying=17400 \
  --worst-budget surface_filters=4750 --stack-budget 20480 --model-rtol chirp=3e-5
