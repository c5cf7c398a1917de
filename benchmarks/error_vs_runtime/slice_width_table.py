#!/usr/bin/python3
"""Stage-end footing settlements of footing_slice_width.sh's runs, side by side.

Usage: slice_width_table.py DIR SEED... [--case CASE] [--sets TEXT]   (DIR/seed<S>/<W>.h5 for W in W11, W6, W3, W2;
TEXT: the overrides common to all runs, printed in the caption)
Prints a Markdown table: one row per width, the settlement [mm] at every loading stage end for
each seed, then the mean over the seeds and the spread (max - min), and the mean's difference
from the full width's (W11) mean, relative to it.
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from analyse import curve  # noqa: E402

WIDTHS = ["W11", "W6", "W3", "W2"]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    args, opts = sys.argv[1:], {"--sets": "", "--case": "cases/ci/footing_N0.yaml"}
    for key in opts:
        if key in args:
            k = args.index(key)
            opts[key], args = args[k + 1], args[:k] + args[k + 2:]
    sets, case = opts["--sets"], os.path.relpath(opts["--case"])
    root, seeds = args[0], args[1:]
    table = {}  # width -> seed -> stage-end settlements [mm] of the loading stages
    spheres = {}  # width -> sphere counts of its runs
    for w in WIDTHS:
        for seed in seeds:
            path = os.path.join(root, f"seed{seed}", f"{w}.h5")
            if not os.path.exists(path):
                continue
            _, settlement = curve(path, "stage", "footing_settlement", "stage-ends")
            table.setdefault(w, {})[seed] = 1e3 * np.asarray(settlement[1:])  # stage 0: settle
            with open(os.path.join(root, f"seed{seed}", f"{w}.json")) as f:
                spheres.setdefault(w, []).append(json.load(f)["particles"])
    if "W11" not in table:
        sys.exit("slice_width_table.py: no full-width (W11) run")
    stages = min(len(v) for runs in table.values() for v in runs.values())
    full_mean = np.mean([v[:stages] for v in table["W11"].values()], axis=0)
    head = ["pitches", "width [mm]", "spheres"] + [f"seed {s}" for s in seeds] + ["mean", "spread", "mean vs W11"]
    print(f"Stage-end settlement [mm] at each loading stage (stage 1, 2, ...), {case}"
          + (f" with {sets}" if sets else "") + "\n")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for w, runs in table.items():
        n = spheres[w]
        cells = [w[1:], f"{int(w[1:]) * 300 / 11:.1f}", f"{min(n)}-{max(n)}"]
        for seed in seeds:
            v = runs.get(seed)
            cells.append(" / ".join(f"{x:.2f}" for x in v[:stages]) if v is not None else "-")
        vals = np.array([v[:stages] for v in runs.values()])
        mean, spread = vals.mean(axis=0), vals.max(axis=0) - vals.min(axis=0)
        rel = (mean - full_mean) / full_mean
        cells += [" / ".join(f"{x:.2f}" for x in mean), " / ".join(f"{x:.2f}" for x in spread),
                  " / ".join(f"{100 * x:+.0f} %" for x in rel)]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
