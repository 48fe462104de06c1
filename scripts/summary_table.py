#!/usr/bin/env python3
"""Prints the parameters of one or more summary.json files (written by `drem simulate`) as a
table: run (the folder the summary is in), parameter, true value, estimate, relative error,
settled at."""
import json
import os
import sys


def fmt(v, spec):
    return "-" if v is None else format(v, spec)


def main(paths):
    rows = []
    for path in paths:
        with open(path) as f:
            summary = json.load(f)
        for name, p in summary["parameters"].items():
            run = os.path.basename(os.path.dirname(os.path.abspath(path))) or summary["scenario"]
            rows.append((run, name, fmt(p.get("true"), ".6g"),
                         fmt(p.get("estimate"), ".6g"), fmt(p.get("rel_error"), ".2e"),
                         fmt(p.get("settled_at"), ".3f")))
    head = ("run", "parameter", "true", "estimate", "rel. error", "settled at [s]")
    widths = [max(len(r[i]) for r in rows + [head]) for i in range(len(head))]
    line = "  ".join(h.ljust(w) for h, w in zip(head, widths))
    print(line)
    print("-" * len(line))
    for r in rows:
        print("  ".join(c.ljust(w) for c, w in zip(r, widths)))


if __name__ == "__main__":
    main(sys.argv[1:])
