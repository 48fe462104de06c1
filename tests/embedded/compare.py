#!/usr/bin/env python3
"""Compares the Cortex-M4F program's output with the host float build's, value by value.

Each line of estimates is "k v1 v2 ..." (the PMSM models) or "MODEL k v1 v2 ..." (chirp,
timevarying), every value a float's bit pattern in hex. Both runs must report the same samples of
each model; values must agree within --rtol (relative to max(1, |host value|)). Prints the
largest relative difference of each model.

The target also reports whether the surface model's two halves (update_filters, update_estimate)
gave update()'s estimate at every sample ("split_mismatches N", failing unless 0), the stack the
interrupt half takes ("filters_stack_bytes N"), and what its updates cost: "cost NAME updates
total worst worst_after_warm" in SysTick ticks, and "calibration INSTRUCTIONS TICKS" for a loop of
known length; under qemu's -icount shift=0 the ticks follow the instructions executed, so these
give Thumb instructions per update. --budget NAME=N fails the comparison when NAME's mean exceeds
N instructions per update; --worst-budget NAME=N when its largest after the first 1000 updates
does; --stack-budget N when the stack's high-water mark exceeds N bytes.
"""
import argparse
import struct
import sys

MODELS = ("pmsm", "chirp", "timevarying")


def parse(path):
    rows, extra = {}, {}
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0].isdigit():
                parts = ["pmsm"] + parts
            if parts[0] in MODELS and len(parts) > 1 and parts[1].isdigit():
                rows[(parts[0], int(parts[1]))] = [struct.unpack(">f", bytes.fromhex(p))[0]
                                                   for p in parts[2:]]
            elif parts[0] == "cost":
                extra.setdefault("cost", []).append(parts[1:])
            else:
                extra[parts[0]] = parts[1:]
    return rows, extra


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("target")
    ap.add_argument("host")
    ap.add_argument("--rtol", type=float, default=1e-5)
    ap.add_argument("--stack-budget", type=int, default=0,
                    help="N: fail when the target's stack high-water mark exceeds N bytes")
    ap.add_argument("--model-rtol", action="append", default=[],
                    help="MODEL=X: the tolerance of MODEL's estimates instead of --rtol")
    ap.add_argument("--budget", action="append", default=[],
                    help="NAME=N: at most N instructions per update on average")
    ap.add_argument("--worst-budget", action="append", default=[],
                    help="NAME=N: at most N instructions in any update after the first 1000")
    args = ap.parse_args()
    target, extra = parse(args.target)
    host, _ = parse(args.host)
    if not host:
        print("compare: the host run printed no estimates", file=sys.stderr)
        return 1
    if sorted(target) != sorted(host):
        print(f"compare: samples differ: target {sorted(target)[:5]}..., host {sorted(host)[:5]}...",
              file=sys.stderr)
        return 1
    rtol = {model: args.rtol for model in MODELS}
    for b in args.model_rtol:
        name, _, value = b.partition("=")
        if name not in rtol:
            print(f"compare: --model-rtol {b!r}: no model {name!r}", file=sys.stderr)
            return 2
        try:
            rtol[name] = float(value)
        except ValueError:
            print(f"compare: --model-rtol {b!r}: expected MODEL=X, X a number", file=sys.stderr)
            return 2
    ok = True
    for model in MODELS:
        keys = [key for key in host if key[0] == model]
        if not keys:
            print(f"compare: the host run printed no {model} estimates", file=sys.stderr)
            return 1
        largest, at = 0.0, None
        for key in keys:
            for i, (a, b) in enumerate(zip(target[key], host[key])):
                rel = abs(a - b) / max(1.0, abs(b))
                if rel > largest:
                    largest, at = rel, (key[1], i, a, b)
        print(f"compare: {model}: {len(keys)} samples, largest relative difference {largest:.3g}"
              + (f" at sample {at[0]} value {at[1]} ({at[2]!r} vs {at[3]!r})" if at else "")
              + f" (tolerance {rtol[model]:g})")
        ok = ok and largest <= rtol[model]
    if "stack_bytes" in extra:
        print(f"compare: target stack high-water mark {extra['stack_bytes'][0]} bytes")
        if args.stack_budget and int(extra["stack_bytes"][0]) > args.stack_budget:
            print(f"compare: the stack's high-water mark is over the budget of "
                  f"{args.stack_budget} bytes", file=sys.stderr)
            ok = False
    if "filters_stack_bytes" in extra:
        print(f"compare: update_filters takes {extra['filters_stack_bytes'][0]} bytes of stack "
              "at most (from the caller's stack pointer)")
    if "split_mismatches" in extra:
        mismatches = int(extra["split_mismatches"][0])
        print(f"compare: the halves differ from update() at {mismatches} samples")
        if mismatches:
            print("compare: update_filters with update_estimate must give update()'s estimate",
                  file=sys.stderr)
            ok = False
    budgets, worst_budgets = {}, {}
    for option, given, into in (("--budget", args.budget, budgets),
                                ("--worst-budget", args.worst_budget, worst_budgets)):
        for b in given:
            name, _, value = b.partition("=")
            try:
                into[name] = float(value)
            except ValueError:
                print(f"compare: {option} {b!r}: expected NAME=N, N a number", file=sys.stderr)
                return 2
    if (budgets or worst_budgets) and ("calibration" not in extra or "cost" not in extra):
        print("compare: the target reported no costs", file=sys.stderr)
        return 1
    if "calibration" in extra:
        instructions, ticks = (int(x) for x in extra["calibration"])
        per_tick = instructions / ticks
        print(f"compare: {per_tick:g} instructions per SysTick tick (a loop of {instructions})")
        for name, updates, total, worst_all, worst_warm in extra.get("cost", []):
            mean = int(total) / int(updates) * per_tick
            print(f"compare: {name}: {mean:.0f} Thumb instructions per update on average, "
                  f"at most {int(worst_warm) * per_tick:.0f} after the first 1000 updates "
                  f"({int(worst_all) * per_tick:.0f} in all), over {updates} updates")
            if name in budgets and mean > budgets[name]:
                print(f"compare: {name}: {mean:.0f} instructions per update, over the budget of "
                      f"{budgets[name]:.0f}", file=sys.stderr)
                ok = False
            worst_warm = int(worst_warm) * per_tick
            if name in worst_budgets and worst_warm > worst_budgets[name]:
                print(f"compare: {name}: {worst_warm:.0f} instructions in one update after the "
                      f"first 1000, over the budget of {worst_budgets[name]:.0f}", file=sys.stderr)
                ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
