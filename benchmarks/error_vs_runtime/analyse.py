#!/usr/bin/python3
"""Table and plot of error against wall time for the runs of error_vs_runtime.sh.

For every run (DIR/runs.tsv): wall and CPU time, steps, elements, particles, the error of its
curve (x, y series) against the finest run's -- on the finest run's x points, interpolated along
the run's recording as fedem-run does for reference curves (src/scene/reference_error.cpp) --
and the errors against each reference curve the case names (from the run's summary JSON).
Relative errors are divided by max |y| of the curve compared with. Run by Debian's
/usr/bin/python3 (python3-h5py, python3-matplotlib).
"""
import argparse
import csv
import json
import math
import os
import sys

import h5py
import numpy as np


def curve(path, x, y, points):
    with h5py.File(path, "r") as f:
        xs, ys = f["series"][x][:], f["series"][y][:]
        if points == "stage-ends":
            stage = f["series"]["stage"][:]
            rows = [i for i in range(len(stage)) if i + 1 == len(stage) or stage[i + 1] != stage[i]]
            xs, ys = xs[rows], ys[rows]
    return xs, ys


def error(ref_x, ref_y, xm, ym):
    """RMS and max of |y_model - y_ref| on ref's points (first bracketing segment), and count."""
    slack = 1e-9 * (np.max(np.abs(xm)) if len(xm) else 0.0)
    diffs = []
    for x, yr in zip(ref_x, ref_y):
        for k in range(len(xm) - 1):
            lo, hi = min(xm[k], xm[k + 1]), max(xm[k], xm[k + 1])
            if not (lo - slack <= x <= hi + slack):
                continue
            t = 0.0 if xm[k + 1] == xm[k] else min(1.0, max(0.0, (x - xm[k]) / (xm[k + 1] - xm[k])))
            diffs.append(abs(ym[k] + t * (ym[k + 1] - ym[k]) - yr))
            break
    if not diffs:
        return float("nan"), float("nan"), 0
    scale = float(np.max(np.abs(ref_y))) or 1.0
    d = np.array(diffs)
    return math.sqrt(float(np.mean(d * d))) / scale, float(np.max(d)) / scale, len(diffs)


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("dir")
    p.add_argument("--x", required=True)
    p.add_argument("--y", required=True)
    p.add_argument("--points", default="stage-ends", choices=["stage-ends", "all"])
    p.add_argument("--finest")
    p.add_argument("--case", default="")
    a = p.parse_args()
    with open(os.path.join(a.dir, "runs.tsv")) as f:
        runs = list(csv.DictReader(f, delimiter="\t"))
    if not runs:
        sys.exit("analyse.py: no runs")
    finest = a.finest or runs[0]["label"]
    by_label = {r["label"]: r for r in runs}
    if finest not in by_label:
        sys.exit(f"analyse.py: no run labelled {finest}")
    fx, fy = curve(os.path.join(a.dir, by_label[finest]["h5"]), a.x, a.y, a.points)
    refs = []
    rows = []
    for r in runs:
        with open(os.path.join(a.dir, r["json"])) as f:
            s = json.load(f)
        xm, ym = curve(os.path.join(a.dir, r["h5"]), a.x, a.y, a.points)
        rms, mx, n = error(fx, fy, xm, ym)
        row = {
            "label": r["label"], "sets": r["sets"], "load": r["load"],
            "wall_s": s["wall_seconds"], "cpu_s": s["cpu_seconds"], "elements": s["elements"],
            "particles": s["particles"], "fe_steps": s["fe_steps"], "de_steps": s["de_steps"],
            "converged": s["converged"], "finest_points": n, "finest_rms_rel": rms, "finest_max_rel": mx,
        }
        for name, e in s["errors"].items():
            if name not in refs:
                refs.append(name)
            row[f"{name}_max_rel"] = e["max_rel"]
            row[f"{name}_rms_rel"] = e["rms_rel"]
        rows.append(row)

    cols = ["label", "sets", "load", "wall_s", "cpu_s", "elements", "particles", "fe_steps", "de_steps", "converged",
            "finest_points", "finest_rms_rel", "finest_max_rel"]
    for name in refs:
        cols += [f"{name}_rms_rel", f"{name}_max_rel"]
    with open(os.path.join(a.dir, "table.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)

    def fmt(v):
        if isinstance(v, float):
            return "nan" if math.isnan(v) else f"{v:.3g}"
        return str(v)

    md = [f"Error of `{a.y}` against `{a.x}` ({a.points}) for {a.case or 'the case'}; finest run: `{finest}`. "
          "Relative errors are divided by max |y| of the curve compared with; load = load average at the run's start.",
          "",
          "| run | overrides | wall [s] | CPU [s] | load | elements | particles | steps (FE/DE) | vs finest max rel | "
          + " | ".join(f"vs {n} max rel" for n in refs) + " |",
          "|" + "---|" * (9 + len(refs))]
    for row in rows:
        md.append(f"| {row['label']} | {row['sets'] or '(case as is)'} | {fmt(row['wall_s'])} | {fmt(row['cpu_s'])} | "
                  f"{row['load']} | {row['elements']} | {row['particles']} | {row['fe_steps']}/{row['de_steps']} | "
                  f"{fmt(row['finest_max_rel'])} | " + " | ".join(fmt(row.get(f'{n}_max_rel', float('nan'))) for n in refs)
                  + " |")
    with open(os.path.join(a.dir, "table.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    series = [("finest run", "finest_max_rel", "o")] + [(n, f"{n}_max_rel", "s") for n in refs]
    for title, key, marker in series:
        pts = [(row["wall_s"], row.get(key, float("nan")), row["label"]) for row in rows
               if not (row["label"] == finest and key == "finest_max_rel")]
        pts = [q for q in pts if not math.isnan(q[1])]
        if not pts:
            continue
        ax.plot([q[0] for q in pts], [max(q[1], 1e-12) for q in pts], marker, label=f"vs {title}")
        for q in pts:
            ax.annotate(q[2], (q[0], max(q[1], 1e-12)), fontsize=7, textcoords="offset points", xytext=(3, 3))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel(f"max relative error of {a.y}")
    ax.set_title(os.path.basename(a.case) or "error against run time")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.dir, "error_vs_runtime.png"), dpi=120)


if __name__ == "__main__":
    main()
