#!/usr/bin/python3
"""Plot the curves of a fedem-run output file.

Run with Debian's interpreter, which has h5py and matplotlib (python3-h5py, python3-matplotlib):

    /usr/bin/python3 tools/plot_results.py OUT.h5 [-o FOLDER] [--x SERIES] [--y SERIES ...]

Without --y it draws, against --x (default: time), every recorded series except the x series,
`stage` and `steps`, one figure each, with the stage ends marked; the paper's figures come from
the series the protocols record: pullout force vs clamp displacement (Fig. 5), F_f and F_bt
(Fig. 8), footing pressure vs settlement (Fig. 11). Profiles (/profiles/<name>/stage_NNN) are
drawn as displacement along the line, one curve per stage (Figs. 6, 7, 13, 14). Reference curves
the case names are overlaid on their y series. PNG files are written to FOLDER (default: next to
the output, in OUT_plots/).
"""
import argparse
import csv
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def read_reference(path):
    xs, ys = [], []
    with open(path, newline="") as f:
        for row in csv.reader(line for line in f if not line.lstrip().startswith("#")):
            try:
                x, y = float(row[0]), float(row[1])
            except (ValueError, IndexError):
                continue  # a header line
            xs.append(x)
            ys.append(y)
    return xs, ys


def references(f, case_dir):
    """(name, csv file, x, y) of the case's reference curves, from the effective case text."""
    try:
        import yaml  # python3-yaml; optional
    except ImportError:
        return []
    case = yaml.safe_load(text(f.attrs["case_effective"])) or {}
    out = []
    for r in case.get("references", []) or []:
        path = r["file"] if os.path.isabs(r["file"]) else os.path.join(case_dir, r["file"])
        if os.path.exists(path):
            out.append((r["name"], path, r["x"], r["y"]))
    return out


def label(ds, name):
    units = text(ds.attrs.get("units", ""))
    return f"{name} [{units}]" if units and units != "-" else name


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("output", help="fedem-run HDF5 output")
    p.add_argument("-o", "--folder", help="where to write the PNG files")
    p.add_argument("--x", default="time", help="series on the x axis (default: time)")
    p.add_argument("--y", nargs="*", help="series to draw (default: all)")
    args = p.parse_args(argv)

    folder = args.folder or os.path.splitext(args.output)[0] + "_plots"
    os.makedirs(folder, exist_ok=True)
    written = []
    with h5py.File(args.output, "r") as f:
        series = f["series"]
        if args.x not in series:
            sys.exit(f"plot_results: no series '{args.x}' (have: {', '.join(series)})")
        x = series[args.x][:]
        stage = series["stage"][:] if "stage" in series else None
        case_dir = os.path.dirname(os.path.abspath(text(f.attrs.get("case_file", "."))))
        refs = references(f, case_dir)
        names = args.y or [n for n in series if n not in (args.x, "stage", "steps")]
        for name in names:
            if name not in series:
                sys.exit(f"plot_results: no series '{name}'")
            fig, ax = plt.subplots(figsize=(6, 4))
            ax.plot(x, series[name][:], label="fedem")
            if stage is not None:
                for k in range(1, len(stage)):
                    if stage[k] != stage[k - 1]:
                        ax.axvline(x[k - 1], color="0.8", lw=0.8)
            for ref_name, path, rx, ry in refs:
                if rx == args.x and ry == name:
                    xs, ys = read_reference(path)
                    ax.plot(xs, ys, "o", ms=4, label=ref_name)
            ax.set_xlabel(label(series[args.x], args.x))
            ax.set_ylabel(label(series[name], name))
            ax.legend()
            fig.tight_layout()
            png = os.path.join(folder, f"{name}_vs_{args.x}.png")
            fig.savefig(png, dpi=120)
            plt.close(fig)
            written.append(png)
        if "profiles" in f:
            for pname, group in f["profiles"].items():
                fig, ax = plt.subplots(figsize=(6, 4))
                for sname, sg in group.items():
                    s = sg["s"][:]
                    d = sg["displacement"][:]
                    if len(s):
                        ax.plot(s, d[:, 0], label=f"{sname} u_x")
                ax.set_xlabel("s along the line [m]")
                ax.set_ylabel("displacement [m]")
                ax.legend()
                fig.tight_layout()
                png = os.path.join(folder, f"profile_{pname}.png")
                fig.savefig(png, dpi=120)
                plt.close(fig)
                written.append(png)
    for w in written:
        print(w)


if __name__ == "__main__":
    main(sys.argv[1:])
