"""The reduced validation campaign of the 2021 paper's study, run on this machine, and its report.

    tools/lubrough-validate [--out doc] [--quick] [--skip-resuspension]

1. Homogeneous simple shear (examples/in.shear, mu = 0.5, rolling lubrication on and off) at a few
   volume fractions: eta_r, eta_22, eta_33, lambda_3 against the paper's expressions for
   eta_22(phi), eta_33(phi), lambda_3(phi) (lubrough.correlations, phi_m = 0.58 for mu = 0.5).
2. Viscous resuspension in the gradient and vorticity directions (examples/in.resusp.*) at one
   Shields number each: the phi(y) profile, eta_22 and eta_33 from it by the suspension balance
   (lubrough.sbm.eta_from_profile), h/h0 and the Acrivos number; and the paper's Re_p inset
   (part inertia): the vorticity scene at one Acrivos number, Re_p 3e-3 ... 5e-2, N = 1000.
3. Stress-controlled shear (examples/in.shear.stress, fix lubrough/shearstress) at the stresses the
   rate-controlled runs of part 1 measured (so the rate should come out 1), and a packing above
   phi_m under a small stress (the rate must vanish): eta_r both ways, phi_m from both.
4. The paper at its scale (lubrough.paper): homogeneous shear at the paper's settings, N = 1000
   (3 packings), 4000 and 10^4 (2 MPI ranks), rolling on and off, checkpointed points that resume
   where a cut left them, the extrapolation in 1/N (parts paper-shear-rolling-yes/-no); and the
   stress series of pair lubrough and Yade 2023.02a on the same packings side by side (part
   yade-crosscheck: installs Debian's yade, so it runs only when named in --parts).
5. One setting for every scene (part shear-resusp-setting): homogeneous shear at the resuspension
   scenes' interaction setting (cutoff 1, k~ 1e6), so that the headline compares the resuspension
   profiles with shear of the same suspension as well as with the paper-setting shear; and the
   other way round, the resuspension scenes at the paper-scale setting (cutoff 2, k~ 1e7, N = 400):
   the gradient scene in part gradient-forcing, the vorticity scene in part resusp-paper-setting.
6. Inertia and stiffness with several packings (part paper-shear-inertia): the N = 1000
   rolling-on points of part 4 at phi 0.45, 0.50, 0.55 again at St = Re_p = 1e-2 and 3e-2 and at
   k~ = 3e6, against the campaign's St 3e-3, k~ 1e7; St 1e-2 and 3e-2 also on 6 more packings,
   each run at both settings, so that their verdicts rest on 9 pairs.
7. Which convention reproduces the paper (part convention-grid): homogeneous shear at N = 1000
   for each setting of the lubrication range and the torques that a state of Yade's history
   integrates, the stiffness axis and the rigid-rough search (lubrough.campaigns.convention); the
   authors' own protocol in Yade (part yade-authors, opt-in: installs yade); phi = 0.995 phi_m at
   N = 10^4 (part hardest-case, opt-in: hours on 2 ranks, resumable).
8. The friction sweep (part friction-sweep): homogeneous shear at N = 1000 for mu 0.1, 0.2, 0.3,
   0.5 and 0, phi 0.35 ... 0.995 phi_m(mu), 3 packings, each phi at its rigid-rough k~
   (lubrough.campaigns.friction): phi_m(mu), the collapse on phi/phi_m, lambda_1 and lambda_3 per
   mu, the contact/lubrication split and where eta_22 and eta_33 vanish (friction_stats, and
   friction_report for the section).
9. Resuspension at the paper's N = 10^4 (part resusp-large, opt-in: hours per point on 2 ranks,
   resumable): both scenes at Sh 0.5 and 1, and a vorticity point still developing after 32 strain
   units continued from its last restart file to 64 (lubrough.campaigns.resusp_large).
10. The solid volume fraction of the shear packings (part packing-phi): the campaigns run in.shear
   with phidef nominal, whose phi sizes the box with the mean radius; the ratio of each campaign
   packing's solid fraction to it (lubrough.campaigns.packing).
Writes <out>/validation.md, the plots under <out>/validation/ and the raw tables (CSV) there;
the sweeps resume (a re-run skips finished points). Prints the time it took.
"""

import argparse
import sys
import time
from pathlib import Path

from . import (convention, forcing, friction, hardest, packing, paper_inertia, paper_shear, report, resusp,
               resusp_large, resusp_setting, shear, stress, yade, yade_authors)
from .common import PHIS, REPO, SEEDS, SIZES, VORTICITY_STRAIN, Campaign

PARTS = ("shear-rolling-yes", "shear-rolling-no", "shear-stress", "resusp-gradient", "resusp-vorticity",
         "inertia", "paper-shear-rolling-yes", "paper-shear-rolling-no", "shear-resusp-setting",
         "yade-crosscheck", "gradient-forcing", "resusp-paper-setting", "paper-shear-inertia",
         "convention-grid", "yade-authors", "hardest-case", "friction-sweep", "resusp-large", "packing-phi")
#: parts that run only when named (they install Debian's yade)
OPT_IN = ("yade-crosscheck", "yade-authors", "hardest-case", "resusp-large")


def run_part(outdir, c, part):
    if part == "shear-stress":
        stress.run_stress(outdir, c)
    elif part.startswith("shear-rolling-"):
        shear.run_shear(outdir, c, part.rsplit("-", 1)[1])
    elif part == "resusp-paper-setting":
        resusp.run_resusp(outdir, "vorticity", resusp.resusp_paper_points(c), resusp.resusp_paper_file(outdir),
                          c.jobs)
    elif part == "resusp-large":
        resusp_large.run_large(outdir, c.quick)
    elif part in ("resusp-gradient", "resusp-vorticity"):
        name = part.split("-", 1)[1]
        resusp.run_resusp(outdir, name, resusp.resusp_points(c, name),
                          resusp.resusp_file(outdir, name, c.resusp_N, c.strain_of[name]), c.jobs)
    elif part.startswith("paper-shear-rolling-"):
        paper_shear.run(outdir, part.rsplit("-", 1)[1], c.paper_sizes, c.paper_phis, c.paper_seeds,
                        c.paper_strain, c.paper_checkpoint, c.jobs)
    elif part == "shear-resusp-setting":
        resusp_setting.run_resusp_setting(outdir, 150 if c.quick else 1000, c.paper_phis,
                                          c.paper_strain, c.paper_checkpoint, c.jobs)
    elif part == "paper-shear-inertia":
        paper_inertia.run_inertia(outdir, (0.45,) if c.quick else paper_inertia.INERTIA_PHIS,
                                  c.paper_seeds, c.paper_strain, c.paper_checkpoint,
                                  N=150 if c.quick else 1000, jobs=c.jobs,
                                  extra_seeds=() if c.quick else paper_inertia.INERTIA_EXTRA_SEEDS)
    elif part == "hardest-case":
        hardest.run_hardest(outdir, c.quick)
    elif part == "yade-authors":
        yade_authors.run_authors(outdir, c.quick)
    elif part == "friction-sweep":
        friction.run_sweep(outdir, c.quick, c.jobs)
    elif part == "packing-phi":
        packing.run_packing(outdir, c.quick)
    elif part == "convention-grid":
        convention.run_grid(outdir, c.quick, c.jobs)
    elif part == "gradient-forcing":
        forcing.run_forcing(outdir, c.quick)
    elif part == "yade-crosscheck":
        yade.run_yade(outdir, strain=0.002 if c.quick else yade.YADE_STRAIN,
                      N=300 if c.quick else 1000)
    elif part == "inertia":
        resusp.run_resusp(outdir, "vorticity", resusp.inertia_points(c), resusp.inertia_file(outdir, c),
                          c.jobs)
    else:
        raise ValueError(f"unknown part {part!r}; the parts are {', '.join(PARTS)}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=str(REPO / "doc"))
    ap.add_argument("--quick", action="store_true", help="tiny and short: checks the pipeline only")
    ap.add_argument("--skip-resuspension", action="store_true")
    ap.add_argument("--parts", default=",".join(p for p in PARTS if p not in OPT_IN),
                    help="comma-separated parts to run (default all but " + ", ".join(OPT_IN)
                    + "): " + ", ".join(PARTS))
    ap.add_argument("--paper-N", type=int, nargs="+", default=list(SIZES),
                    help="sizes of the paper-scale shear (default 1000 4000 10000)")
    ap.add_argument("--paper-phi", type=float, nargs="+", default=list(PHIS))
    ap.add_argument("--paper-seeds", type=int, default=len(SEEDS),
                    help="independent packings at N = 1000 (1 to 3)")
    ap.add_argument("--no-run", action="store_true", help="only write the report from the tables")
    ap.add_argument("--no-report", action="store_true", help="only run (e.g. parts in parallel)")
    ap.add_argument("--jobs", type=int, default=1, help="points run at a time (subprocess runner)")
    ap.add_argument("--N", type=int, default=1000, help="spheres of the homogeneous shear")
    ap.add_argument("--strain", type=float, default=2.0, help="shear strain, rolling lubrication on")
    ap.add_argument("--strain-norolling", type=float, default=1.5, help="shear strain, rolling off")
    ap.add_argument("--resusp-N", type=int, default=1000)
    ap.add_argument("--resusp-strain", type=float, default=16.0)
    ap.add_argument("--resusp-strain-vorticity", type=float, default=VORTICITY_STRAIN,
                    help="strain of the vorticity scene (default %(default)s)")
    ap.add_argument("--shields", type=float, nargs="+", default=[0.5, 1.0],
                    help="Shields numbers of the vorticity scene")
    ap.add_argument("--shields-gradient", type=float, nargs="+", default=[0.5])
    args = ap.parse_args(argv)
    c = Campaign(args.quick, args.N, args.strain, args.strain_norolling, args.resusp_N,
                 args.resusp_strain, args.shields, args.shields_gradient, args.jobs,
                 args.paper_N, args.paper_phi, args.paper_seeds, args.resusp_strain_vorticity)
    outdir = Path(args.out)
    (outdir / "validation").mkdir(parents=True, exist_ok=True)
    parts = [p for p in args.parts.split(",") if p]
    for p in parts:
        if p not in PARTS:
            ap.error(f"unknown part {p!r}; the parts are {', '.join(PARTS)}")
    if args.skip_resuspension:
        parts = [p for p in parts if "shear" in p or p == "yade-crosscheck"]   # (not resusp-*, gradient-forcing)
    t0 = time.time()
    if not args.no_run:
        for p in parts:
            run_part(outdir / "validation", c, p)
            print(f"lubrough-validate: {p} done after {(time.time() - t0) / 60:.1f} min", flush=True)
    if not args.no_report:
        path = report.write_report(outdir, c, time.time() - t0, args.skip_resuspension)
        print(f"wrote {path} in {(time.time() - t0) / 60:.1f} min")


if __name__ == "__main__":
    sys.exit(main())
