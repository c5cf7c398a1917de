#!/usr/bin/python3
"""Time LIGGGHTS 3.8 on a settled fedem bed and print one JSON line in fedem-bench-de's keys.

  run_bench.py BED [--ranks 1] [--steps 1000] [--warmup 100] [--rolling epsd2|epsd3] [--bins 32]

Converts BED (`x y z r`) with bed_to_liggghts.py, runs bench.liggghts under `mpirun -np RANKS`
(the Debian build is MPI-only, no OpenMP), and reads the timed run's "Loop time" (wall clock of
the time-stepping loop, set-up excluded) and the bed state from the LIGGGHTS log. `threads` in
the output is the MPI rank count, so the line lines up with fedem-bench-de's. Exit 2 on bad input
or a failed run.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def fail(msg):
    print(f"run_bench: {msg}", file=sys.stderr)
    sys.exit(2)


def thermo_blocks(log):
    """Thermo tables of each run: a list (one per run) of rows {column: float}. LIGGGHTS
    heads a compute's column without its `c_`."""
    blocks, header = [], None
    for line in log.splitlines():
        f = line.split()
        if f and f[0] == "Step":
            header, rows = f, []
            blocks.append(rows)
        elif header and f and line.startswith("Loop time"):
            header = None
        elif header and len(f) == len(header):
            try:
                rows.append(dict(zip(header, (float(v) for v in f))))
            except ValueError:
                pass
    return blocks


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("bed")
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--steps", type=int, default=1000, help="timed steps")
    ap.add_argument("--warmup", type=int, default=100, help="untimed steps before")
    ap.add_argument("--rolling", choices=("epsd2", "epsd3"), default="epsd2")
    ap.add_argument("--bins", type=int, default=32, help="radius classes for the per-pair K_N")
    ap.add_argument("--workdir", help="keep the data, params and log here (default: a temporary dir)")
    ap.add_argument("--liggghts", default="liggghts")
    ap.add_argument("--mpirun", default="mpirun")
    a = ap.parse_args()
    if a.ranks < 1 or a.steps < 1 or a.warmup < 0:
        fail("--ranks and --steps must be >= 1, --warmup >= 0")

    work = a.workdir or tempfile.mkdtemp(prefix="liggghts-bench-")
    conv = subprocess.run([sys.executable, os.path.join(HERE, "bed_to_liggghts.py"), a.bed, work,
                           "--bins", str(a.bins)], capture_output=True, text=True)
    if conv.returncode != 0:
        sys.stderr.write(conv.stderr)
        sys.exit(2)
    bed = json.loads(conv.stdout)

    env = dict(os.environ, OMP_NUM_THREADS="1")
    if os.geteuid() == 0:  # Open MPI refuses root without these
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    logfile = os.path.join(work, "log.liggghts")
    stamps = os.path.join(work, "cpu_stamps.txt")
    if os.path.exists(stamps):
        os.remove(stamps)
    cmd = [a.mpirun, "-np", str(a.ranks), "--bind-to", "none", a.liggghts,
           "-in", os.path.join(HERE, "bench.liggghts"), "-log", logfile, "-screen", "none",
           "-var", "data", os.path.join(work, "bed.data"), "-var", "params", os.path.join(work, "params.liggghts"),
           "-var", "dt", repr(bed["dt"]), "-var", "skin", repr(bed["skin"]), "-var", "rolling", a.rolling,
           "-var", "state", os.path.join(HERE, "state.liggghts"),
           "-var", "stamp", os.path.join(HERE, "cpu_stamp.sh"), "-var", "stamps", stamps,
           "-var", "warmup", str(a.warmup), "-var", "steps", str(a.steps)]
    run = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=work)
    log = open(logfile).read() if os.path.exists(logfile) else ""
    if run.returncode != 0 or "ERROR" in log:
        err = [l for l in log.splitlines() if "ERROR" in l]
        fail(f"LIGGGHTS failed (exit {run.returncode}): {' | '.join(err) or run.stderr.strip()[-500:]} (log {logfile})")

    loops = re.findall(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", log)
    pair_t = re.findall(r"Pair  time \(%\) = (\S+)", log)
    comm_t = re.findall(r"Comm  time \(%\) = (\S+)", log)
    builds = re.findall(r"Neighbor list builds = (\d+)", log)
    blocks = thermo_blocks(log)
    # Runs: warm-up, state (0 steps), timed, state (0 steps).
    if len(loops) != 4 or len(blocks) != 4:
        fail(f"unexpected log layout: {len(loops)} runs, {len(blocks)} thermo tables (log {logfile})")
    seconds, procs, steps, atoms = float(loops[2][0]), int(loops[2][1]), int(loops[2][2]), int(loops[2][3])
    before, after = blocks[1][-1], blocks[3][-1]
    # CPU time of the timed run (rank 0; with one rank the whole process, as fedem-bench-de's).
    ticks = [sum(int(v) for v in l.split()[1:3]) for l in open(stamps)] if os.path.exists(stamps) else []
    cpu = (ticks[1] - ticks[0]) / os.sysconf("SC_CLK_TCK") if len(ticks) == 2 else None
    n = bed["particles"]
    out = {
        "benchmark": "de_bed_liggghts", "code": "LIGGGHTS-PUBLIC 3.8.0", "rolling": a.rolling,
        "optimized_contact_model": "not located in any whitelist" not in log,
        "particles": n, "threads": procs, "ranks": procs, "steps": steps, "dt": bed["dt"],
        "contacts": int(round(after["ncont"] / 2)),  # contact/atom counts each pair twice
        "contacts_start": int(round(before["ncont"] / 2)),
        "rebuilds": int(builds[2]) if len(builds) > 2 else None, "lost_atoms": n - atoms,
        "seconds": seconds, "seconds_per_step": seconds / steps,
        "particle_steps_per_second": n * steps / seconds,
        # LIGGGHTS' own split of the loop (rank average): contact forces, and communication,
        # which includes waiting for the other ranks.
        "pair_seconds": float(pair_t[2]) if len(pair_t) > 2 else None,
        "comm_seconds": float(comm_t[2]) if len(comm_t) > 2 else None,
        "cpu_seconds_per_step": cpu / steps if cpu is not None and procs == 1 else None,
        "rank0_cpu_seconds_per_step": cpu / steps if cpu is not None else None,
        # Bed state at the start and end of the timed run: mean translational KE per sphere [J]
        # of all spheres and of those touching another sphere, fastest sphere of each [m/s],
        # spheres touching no sphere, drift of the mean height [m].
        "mean_ke_start": before["ket"] / n, "mean_ke_end": after["ket"] / n,
        "mean_ke_touching_end": after["kec"] / max(after["ntouch"], 1.0),
        "vmax_end": after["vall"], "vmax_touching_end": after["vc"],
        "free_spheres": int(n - after["ntouch"]), "zmean_drift": after["zmean"] - before["zmean"],
        "warmup_steps": a.warmup, "radius_classes": bed["types"] - 1,
        "max_rel_radius_error": bed["max_rel_radius_error"],
    }
    print(json.dumps(out, separators=(",", ":")))


if __name__ == "__main__":
    main()
