#!/usr/bin/python3
"""Time YADE (Debian 12 package `yade`) on a settled fedem bed; print one JSON line in
fedem-bench-de's keys.

  run_bench.py BED [--threads 1] [--steps 1000] [--warmup 100] [--rolling | --no-rolling]

Runs bench.py inside `yade -n -x -jTHREADS` (no GUI, exit at the end). With --rolling (the
default) the spheres carry rolling resistance through CohFrictMat and
Law2_ScGeom6D_CohFrictPhys_CohesionMoment; --no-rolling times FrictMat with
Law2_ScGeom_FrictPhys_CundallStrack, YADE's cheapest frictional law. Exit 2 on bad input or a
failed run.
"""
import argparse
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def fail(msg):
    print(f"run_bench: {msg}", file=sys.stderr)
    sys.exit(2)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("bed")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--steps", type=int, default=1000, help="timed steps")
    ap.add_argument("--warmup", type=int, default=100, help="untimed steps before")
    ap.add_argument("--rolling", action=argparse.BooleanOptionalAction, default=True)
    ap.add_argument("--yade", default="yade")
    a = ap.parse_args()
    if a.threads < 1 or a.steps < 1 or a.warmup < 0:
        fail("--threads and --steps must be >= 1, --warmup >= 0")
    if not os.path.isfile(a.bed):
        fail(f"no bed file {a.bed}")
    env = dict(os.environ, FEDEM_YADE_BED=os.path.abspath(a.bed), FEDEM_YADE_STEPS=str(a.steps),
               FEDEM_YADE_WARMUP=str(a.warmup), FEDEM_YADE_ROLLING="1" if a.rolling else "0",
               FEDEM_YADE_THREADS=str(a.threads), OMP_NUM_THREADS=str(a.threads))
    run = subprocess.run([a.yade, "-n", "-x", f"-j{a.threads}", os.path.join(HERE, "bench.py")],
                         capture_output=True, text=True, env=env)
    lines = [l for l in run.stdout.splitlines() if l.startswith("FEDEM_YADE_JSON ")]
    if run.returncode != 0 or len(lines) != 1:
        fail(f"yade failed (exit {run.returncode}): {(run.stderr or run.stdout).strip()[-800:]}")
    print(lines[0].split(" ", 1)[1])


if __name__ == "__main__":
    main()
