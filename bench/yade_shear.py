# Yade 2023.02a baseline of bench/run.py yade: read a LAMMPS data file (atom_style sphere, an
# orthogonal periodic box) into a fresh Yade scene and shear it with Yade's implementation of the
# same law (LubricationPhys, Law2_ScGeom_ImplicitLubricationPhys). Run by bench/run.py as
#     yade -j1 -n -x bench/yade_shear.py DATA E KTRATIO MU EPS CUTOFF THETA DT WARM STEPS MODE
# MODE "fixed": time STEPS steps at DT after WARM steps; MODE "gsts": let Yade's
# GlobalStiffnessTimeStepper (safety 0.8) choose the step during WARM steps, then time STEPS steps
# at that step. MODE "series:PATH:EVERY": run STEPS steps at DT (after WARM) and write to PATH, every
# EVERY steps and at the start, the strain and the xx, yy, zz, xy components of the four stress parts
# (normal contact, shear contact, normal lubrication, shear lubrication: getTotalStresses()).
# Prints one line "YADE_RESULT {json}". Not run by the tests and not needed by the
# README's commands: the bench installs Debian's yade only when asked for.
import json
import math
import sys
import time

from yade import (ForceResetter, FrictMat, GlobalStiffnessTimeStepper, InsertionSortCollider,
                  InteractionLoop, Bo1_Sphere_Aabb, Ig2_Sphere_Sphere_ScGeom,
                  Ip2_FrictMat_FrictMat_LubricationPhys, Law2_ScGeom_ImplicitLubricationPhys,
                  Matrix3, NewtonIntegrator, O, Vector3, utils)


def read_lammps_sphere(path):
    """Box lengths and (x, y, z, radius, density) of the atoms of a LAMMPS data file."""
    lines = open(path).read().splitlines()
    box, tilt, atoms = {}, (0.0, 0.0, 0.0), []
    i = 0
    while i < len(lines):
        w = lines[i].split()
        if len(w) == 4 and w[2] in ("xlo", "ylo", "zlo"):
            box[w[2][0]] = (float(w[0]), float(w[1]))
        elif len(w) == 6 and w[3:] == ["xy", "xz", "yz"]:
            tilt = tuple(float(v) for v in w[:3])
        elif w and w[0] == "Atoms":
            i += 2
            while i < len(lines) and lines[i].strip():
                a = lines[i].split()
                # id type diameter density x y z
                atoms.append((float(a[4]), float(a[5]), float(a[6]), 0.5 * float(a[2]), float(a[3])))
                i += 1
            break
        i += 1
    if any(abs(t) > 0.0 for t in tilt):
        sys.exit("yade_shear.py: the data file's box must be orthogonal (xy xz yz = 0)")
    return box, atoms


def main():
    (data, young, ktratio, mu, eps, cutoff, theta, dt, warm, steps, mode) = sys.argv[1:12]
    young, ktratio, mu, eps, cutoff, theta, dt = map(float, (young, ktratio, mu, eps, cutoff, theta, dt))
    warm, steps = int(warm), int(steps)
    box, atoms = read_lammps_sphere(data)
    rhos = {rho for *_, rho in atoms}
    if len(rhos) != 1:
        sys.exit("yade_shear.py: one density for all spheres expected")
    lo = {k: v[0] for k, v in box.items()}
    lx, ly, lz = (box[k][1] - box[k][0] for k in "xyz")

    O.periodic = True
    O.cell.hSize = Matrix3(lx, 0, 0, 0, ly, 0, 0, 0, lz)
    # flip the sheared cell to its most compact image as LAMMPS' fix deform ... flip yes does; an
    # unflipped cell grows ever more skewed over a long run (Cell.flipFlippable defaults to false)
    O.cell.flipFlippable = True
    mat = O.materials.append(FrictMat(young=young, poisson=ktratio, frictionAngle=math.atan(mu),
                                      density=rhos.pop()))
    for x, y, z, r, _ in atoms:
        O.bodies.append(utils.sphere((x - lo["x"], y - lo["y"], z - lo["z"]), r, material=mat))
    # a pair interacts while u_n < cutoff * (r_i + r_j)/2, i.e. |l| < (1 + cutoff/2)(r_i + r_j)
    factor = 1.0 + 0.5 * cutoff
    law = Law2_ScGeom_ImplicitLubricationPhys(MaxDist=cutoff, theta=theta, resolution=0,
                                              activateTangencialLubrication=True,
                                              activateRollLubrication=True,
                                              activateTwistLubrication=True)
    engines = [ForceResetter(),
               InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=factor)]),
               InteractionLoop([Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=factor)],
                               [Ip2_FrictMat_FrictMat_LubricationPhys(eta=1.0, eps=eps)], [law]),
               NewtonIntegrator(damping=0.0)]
    if mode == "gsts":
        engines.insert(3, GlobalStiffnessTimeStepper(timestepSafetyCoefficient=0.8,
                                                     timeStepUpdateInterval=10, defaultDt=dt))
    O.engines = engines
    # simple shear u_x = gdot y, gdot = 1 (Yade adds velGrad . pos to the velocities at the first
    # step, so the spheres start on the affine field)
    O.cell.velGrad = Matrix3(0, 1.0, 0, 0, 0, 0, 0, 0, 0)

    # the pairs in range before anything moves: one step at a negligible time step
    O.dt = 1e-9 * dt
    O.step()
    npairs = sum(1 for i in O.interactions if i.isReal)
    O.dt = dt
    if warm > 0:  # O.run(0) would run without end
        O.run(warm, True)
    dt_used = O.dt
    if mode == "gsts":
        O.engines = [e for e in O.engines if not isinstance(e, GlobalStiffnessTimeStepper)]
        O.dt = dt_used
    t0 = time.time()
    if mode.startswith("series:"):
        _, path, every = mode.split(":")
        every = int(every)
        with open(path, "w") as out:
            out.write("# strain" + "".join(f" {p}_{c}" for p in ("NC", "SC", "NL", "SL")
                                           for c in ("xx", "yy", "zz", "xy")) + "\n")
            done = 0
            while True:
                s = law.getTotalStresses()
                vals = []
                for k in range(4):
                    m = s[k]
                    vals += [m[0, 0], m[1, 1], m[2, 2], 0.5 * (m[0, 1] + m[1, 0])]
                out.write(f"{O.time:.10g} " + " ".join(f"{v:.12g}" for v in vals) + "\n")
                out.flush()
                if done >= steps:
                    break
                n = min(every, steps - done)
                O.run(n, True)
                done += n
    elif steps > 0:
        O.run(steps, True)
    wall = time.time() - t0
    stresses = law.getTotalStresses()
    total = stresses[0] + stresses[1] + stresses[2] + stresses[3]
    print("YADE_RESULT " + json.dumps(dict(
        atoms=len(atoms), pairs_at_start=npairs, pairs_at_end=sum(1 for i in O.interactions if i.isReal),
        dt=dt_used, steps=steps, wall=wall, sxy=total[0, 1], syy=total[1, 1],
        vmean_top=float(sum(b.state.vel[0] for b in O.bodies if b.state.pos[1] > 0.75 * ly) /
                        max(1, sum(1 for b in O.bodies if b.state.pos[1] > 0.75 * ly))))), flush=True)


main()
sys.exit(0)
