# YADE script (run inside `yade`, not plain python): times YADE on a settled fedem bed.
# Called by run_bench.py, which passes its settings in FEDEM_YADE_* environment variables and
# reads the one JSON line this prints. The scene is fedem-bench-de's: pullout sand of Table 1,
# 0.30 x 0.15 m box of smooth walls (floor z = 0, x = 0 / 0.30 m, y = 0 / 0.15 m, no lid), gravity,
# Cundall local damping 0.2, a fixed step of half the p-wave step, the same Verlet skin.
import json
import math
import os
import resource
import time

import yade
import yade.config
from yade import utils

bed_file = os.environ["FEDEM_YADE_BED"]
steps = int(os.environ["FEDEM_YADE_STEPS"])
warmup = int(os.environ["FEDEM_YADE_WARMUP"])
rolling = os.environ["FEDEM_YADE_ROLLING"] == "1"
threads = int(os.environ.get("FEDEM_YADE_THREADS", "1"))

# Table 1, pullout sand; K_T/K_N = 0.1 is FrictMat's `poisson` (YADE's ratio ks/kn).
RHO, E, ALPHA, TAN_PHI, BETA_R, ETA_R, DAMPING = 2640.0, 100e6, 0.1, 0.54, 0.05, 0.1, 0.2
LX, LY = 0.30, 0.15

bed = []
with open(bed_file) as f:
    for line in f:
        v = line.split()
        if len(v) == 4 and not line.lstrip().startswith("#"):
            bed.append(tuple(float(t) for t in v))
if not bed:
    raise SystemExit(f"bench.py: no `x y z r` lines in {bed_file}")
r_min = min(b[3] for b in bed)
dt = 0.5 * r_min / math.sqrt(E / RHO)
skin = 0.4 * r_min

if rolling:
    # Eqs. 8-10 through CohFrictMat without cohesion: kr = alphaKr ks r1 r2, |M_r| <= etaRoll
    # min(r1, r2) F_N (the rolling limit of the Ip2/Law2 pair below), twisting off.
    sand = O.materials.append(CohFrictMat(young=E, poisson=ALPHA, density=RHO, frictionAngle=math.atan(TAN_PHI),
                                          isCohesive=False, momentRotationLaw=True, alphaKr=BETA_R,
                                          alphaKtw=0.0, etaRoll=ETA_R))
    smooth = O.materials.append(CohFrictMat(young=E, poisson=ALPHA, density=RHO, frictionAngle=0.0,
                                            isCohesive=False, momentRotationLaw=False))
else:
    sand = O.materials.append(FrictMat(young=E, poisson=ALPHA, density=RHO, frictionAngle=math.atan(TAN_PHI)))
    smooth = O.materials.append(FrictMat(young=E, poisson=ALPHA, density=RHO, frictionAngle=0.0))

for x, y, z, r in bed:
    O.bodies.append(utils.sphere((x, y, z), r, material=sand))
n = len(bed)
for pos, axis, sense in (((0, 0, 0), 2, 1), ((0, 0, 0), 0, 1), ((LX, 0, 0), 0, -1), ((0, 0, 0), 1, 1),
                         ((0, LY, 0), 1, -1)):
    O.bodies.append(utils.wall(pos, axis, sense=sense, material=smooth))

if rolling:
    geoms = [Ig2_Sphere_Sphere_ScGeom6D(), Ig2_Wall_Sphere_ScGeom()]
    phys = [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys()]
    laws = [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(always_use_moment_law=True, useIncrementalForm=True),
            Law2_ScGeom_FrictPhys_CundallStrack()]
else:
    geoms = [Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()]
    phys = [Ip2_FrictMat_FrictMat_FrictPhys()]
    laws = [Law2_ScGeom_FrictPhys_CundallStrack()]

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()], verletDist=skin),
    InteractionLoop(geoms, phys, laws),
    NewtonIntegrator(damping=DAMPING, gravity=(0, 0, -9.81)),
]
O.dt = dt


def pair_contacts():
    """Sphere-sphere interactions with a positive overlap."""
    c = 0
    for i in O.interactions:
        if i.isReal and i.id1 < n and i.id2 < n and i.geom.penetrationDepth > 0:
            c += 1
    return c


def wall_contacts():
    c = 0
    for i in O.interactions:
        if i.isReal and (i.id1 >= n or i.id2 >= n) and i.geom.penetrationDepth > 0:
            c += 1
    return c


def zmean():
    return sum(O.bodies[i].state.pos[2] for i in range(n)) / n


O.run(warmup, True)
contacts_start, z0 = pair_contacts(), zmean()
cpu0 = resource.getrusage(resource.RUSAGE_SELF)
t0 = time.perf_counter()
O.run(steps, True)
seconds = time.perf_counter() - t0
cpu1 = resource.getrusage(resource.RUSAGE_SELF)
cpu = (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)
ke = [0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel.squaredNorm() for i in range(n)]
out = {
    "benchmark": "de_bed_yade", "code": "YADE " + yade.config.version, "rolling": "cohfrict" if rolling else "none",
    "particles": n, "threads": O.numThreads, "steps": steps, "dt": dt, "skin": skin,
    "contacts": pair_contacts(), "contacts_start": contacts_start, "wall_contacts": wall_contacts(),
    "seconds": seconds, "seconds_per_step": seconds / steps, "particle_steps_per_second": n * steps / seconds,
    "cpu_seconds_per_step": cpu / steps, "unbalanced_force": utils.unbalancedForce(),
    "mean_ke_end": sum(ke) / n, "zmean_drift": zmean() - z0, "warmup_steps": warmup,
}
print("FEDEM_YADE_JSON " + json.dumps(out, separators=(",", ":")))
