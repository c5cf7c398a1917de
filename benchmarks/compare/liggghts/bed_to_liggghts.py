#!/usr/bin/python3
"""Convert a settled fedem bed (`x y z r` per line, metres) into a LIGGGHTS 3.8 data file and a
parameter include that reproduce fedem-bench-de's contact law on it (benchmarks/de/bench_de.cpp).

fedem's K_N (Eq. 5, contact_law.hpp) depends on the pair's radii: K_N = 2 E r_i r_j / (r_i + r_j)
for two spheres of one modulus, K_N = E r for a sphere on a wall (the wall takes the sphere's
radius). LIGGGHTS' hooke/stiffness takes K_N per *atom-type pair*, so the spheres are sorted into
`--bins` log-spaced radius classes (one atom type each, radius kept exactly per atom) and every
type pair gets the law's parameters at the class mean radii. Type bins+1 is the wall.

Usage: bed_to_liggghts.py BED OUTDIR [--bins 32]
Writes OUTDIR/bed.data, OUTDIR/params.liggghts, OUTDIR/bed.json (dt, counts, binning error).
Exit 2 with a message naming the file and line on bad input.
"""
import argparse
import json
import math
import os
import sys

# Pullout sand of Table 1 (fedem/de/paper_materials.hpp), Cundall damping of the benchmark.
DENSITY = 2640.0        # kg/m^3
YOUNG = 100e6           # Pa
ALPHA = 0.1             # K_T / K_N
FRICTION = 0.54         # tan(phi) sand-sand; walls are frictionless
BETA_R = 0.05           # rolling stiffness factor, Eq. 10
ETA_R = 0.1             # rolling limit factor, Eq. 9
LOCAL_DAMPING = 0.2     # fedem's Cundall coefficient
BOX = (0.30, 0.15)      # plan [m]; walls at x = 0, 0.30, y = 0, 0.15, floor z = 0
# LIGGGHTS epsd3: K_r = c K_N mu_r^2 r_eff^2 with c >= 1 enforced in SI units; fedem's law needs
# c = beta_r alpha / eta_r^2 = 0.5, so LIGGGHTS' rolling spring is c/0.5 times stiffer.
ROLL_STIFFNESS_C = 1.0


def fail(msg):
    print(f"bed_to_liggghts: {msg}", file=sys.stderr)
    sys.exit(2)


def read_bed(path):
    spheres = []
    try:
        with open(path) as f:
            for lineno, line in enumerate(f, 1):
                s = line.split('#', 1)[0].split()
                if not s:
                    continue
                if len(s) != 4:
                    fail(f"{path}:{lineno}: expected `x y z r`, got {len(s)} fields")
                try:
                    x, y, z, r = (float(v) for v in s)
                except ValueError:
                    fail(f"{path}:{lineno}: not a number in `{line.strip()}`")
                if not (r > 0.0) or not all(math.isfinite(v) for v in (x, y, z, r)):
                    fail(f"{path}:{lineno}: radius must be positive and all values finite")
                spheres.append((x, y, z, r))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    if not spheres:
        fail(f"{path}: no spheres")
    return spheres


def fmt_matrix(values):
    return " ".join(f"{v:.9g}" for v in values)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("bed")
    ap.add_argument("outdir")
    ap.add_argument("--bins", type=int, default=32, help="radius classes (atom types)")
    a = ap.parse_args()
    if a.bins < 1:
        fail("--bins must be >= 1")
    spheres = read_bed(a.bed)
    radii = [s[3] for s in spheres]
    rmin, rmax = min(radii), max(radii)

    # Log-spaced classes: the same relative radius error in each.
    nb = a.bins
    span = math.log(rmax / rmin) if rmax > rmin else 1.0
    def bin_of(r):
        return min(nb - 1, int(nb * math.log(r / rmin) / span)) if rmax > rmin else 0
    members = [[] for _ in range(nb)]
    for r in radii:
        members[bin_of(r)].append(r)
    # Empty classes get their geometric centre (no atom uses them).
    rep = [sum(m) / len(m) if m else rmin * math.exp((k + 0.5) * span / nb) for k, m in enumerate(members)]
    max_rel = max(abs(r - rep[bin_of(r)]) / r for r in radii)

    ntypes = nb + 1
    wall = nb  # 0-based index of the wall type
    mass = [DENSITY * 4.0 / 3.0 * math.pi * r ** 3 for r in rep]
    zeta = LOCAL_DAMPING / math.pi  # viscous ratio losing the same energy per cycle as Cundall's

    kn, kt, gn, mu, mur, zero = [], [], [], [], [], []
    for i in range(ntypes):
        for j in range(ntypes):
            if i == wall and j == wall:
                k, m, f, rr = 1.0, 1.0, 0.0, 0.0  # wall-wall: never used
            elif i == wall or j == wall:
                r = rep[j if i == wall else i]
                k = YOUNG * r                       # Eq. 5 with the wall taking r
                m = mass[j if i == wall else i]
                f, rr = 0.0, 0.0                    # smooth wall: no friction, no rolling
            else:
                ri, rj = rep[i], rep[j]
                k = 2.0 * YOUNG * ri * rj / (ri + rj)   # Eq. 5
                m = mass[i] * mass[j] / (mass[i] + mass[j])
                f = FRICTION
                # fedem: |M| <= eta_r rbar F_N, rbar = (ri+rj)/2; LIGGGHTS: |M| <= mu_r r_eff F_N,
                # r_eff = ri rj/(ri+rj): mu_r = eta_r rbar / r_eff.
                rr = ETA_R * 0.5 * (ri + rj) / (ri * rj / (ri + rj))
            kn.append(k)
            kt.append(ALPHA * k)
            gn.append(2.0 * zeta * math.sqrt(k / m))  # LIGGGHTS multiplies gamman by m_eff
            mu.append(f)
            mur.append(rr)
            zero.append(0.0)

    os.makedirs(a.outdir, exist_ok=True)
    top = max(s[2] + s[3] for s in spheres)
    margin = 2.0 * rmax
    with open(os.path.join(a.outdir, "bed.data"), "w") as f:
        f.write(f"LIGGGHTS data: fedem bed {os.path.basename(a.bed)}, {len(spheres)} spheres\n\n")
        f.write(f"{len(spheres)} atoms\n{ntypes} atom types\n\n")
        f.write(f"{-margin:.9g} {BOX[0] + margin:.9g} xlo xhi\n")
        f.write(f"{-margin:.9g} {BOX[1] + margin:.9g} ylo yhi\n")
        f.write(f"{-margin:.9g} {top + 5 * margin:.9g} zlo zhi\n\nAtoms\n\n")
        for n, (x, y, z, r) in enumerate(spheres, 1):
            # atom_style granular: id type diameter density x y z
            f.write(f"{n} {bin_of(r) + 1} {2 * r!r} {DENSITY!r} {x!r} {y!r} {z!r}\n")
    with open(os.path.join(a.outdir, "params.liggghts"), "w") as f:
        f.write(f"# Generated by bed_to_liggghts.py from {os.path.basename(a.bed)}: {nb} radius classes,"
                f" wall = type {ntypes}\n")
        f.write(f"variable wall_type equal {ntypes}\n")
        for name, vals in (("kn", kn), ("kt", kt), ("gamman", gn), ("gammat", zero),
                           ("coefficientFriction", mu), ("coefficientRollingFriction", mur),
                           ("coefficientRollingViscousDamping", zero)):
            f.write(f"fix p_{name} all property/global {name} peratomtypepair {ntypes} {fmt_matrix(vals)}\n")
        f.write(f"fix p_rollingStiffness all property/global rollingStiffness scalar {ROLL_STIFFNESS_C}\n")
    dt = 0.5 * rmin / math.sqrt(YOUNG / DENSITY)  # as fedem-bench-de: half the p-wave step
    info = {"particles": len(spheres), "dt": dt, "r_min": rmin, "r_max": rmax, "types": ntypes,
            "max_rel_radius_error": max_rel, "skin": 0.4 * rmin, "top": top}
    with open(os.path.join(a.outdir, "bed.json"), "w") as f:
        json.dump(info, f)
    print(json.dumps(info))


if __name__ == "__main__":
    main()
