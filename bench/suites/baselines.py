"""bench/run.py baselines: pair lubrough against LAMMPS' pair granular (history) and others."""

import statistics
import tempfile

from .common import COEFF, RunFailed, bench_args, packing, run_lmp, time_point, write_csv


def stable_dt(data, pairstyle, paircoeff, steps, warm, dts, newton="on"):
    """The largest time step of ``dts`` over which the benchmark run stays finite."""
    for dt in sorted(dts, reverse=True):
        with tempfile.TemporaryDirectory() as d:
            try:
                run_lmp(bench_args(data, pairstyle, paircoeff, steps, warm, dt, newton), d,
                        fatal=False)
                return dt
            except RunFailed:
                continue
    return None


def bench_baselines(args):
    n, steps, warm = (500, 300, 100) if args.quick else (2000, 1500, 300)
    data = packing(n, 0.50)
    gran = "hooke 1e6 0.0 tangential linear_history 5e5 0.0 0.5 damping mass_velocity"
    # lubrough's neighbor range: max(r_i + r_j)(1 + cutoff/2) with radii up to 1.15 (5 %
    # polydisperse, 3 sigma) and cutoff 2
    lub_range = 4.6
    # LAMMPS' own lubrication (Ball-Melrose squeeze, log terms; no FLD, no volume-fraction
    # correction) over granular contacts, up to the same gap as lubrough's cutoff 2 (centre
    # distance 4 for two unit spheres); lubricate/poly needs newton off
    lubricate = f"lubricate/poly 2.002 {lub_range}"
    cases = [
        ("lubrough full model", "lubrough 1.0", COEFF, "on"),
        ("lubrough contact + friction only",
         "lubrough 1.0 normal no tangential no rolling no twisting no", COEFF, "on"),
        ("granular hooke + linear_history", "granular", "* * " + gran, "on"),
        ("granular hooke + linear_history, lubrough's neighbor range", "granular",
         f"* * {gran} cutoff {lub_range}", "on"),
        ("gran/hooke/history", "gran/hooke/history 1e6 5e5 0.0 0.0 0.5 1", "* *", "on"),
        ("lubrough full model, newton off", "lubrough 1.0", COEFF, "off"),
        ("lubricate/poly + granular overlay, newton off",
         "hybrid/overlay lubricate/poly 1.0 1 0 2.002 4.6 1 0 granular",
         (f"* * {lubricate}", f"* * granular {gran}"), "off"),
    ]
    rows = []
    for label, style, coeff, newton in cases:
        # every case at the benchmark's step 1e-5 if it stays finite there, else at the largest
        # smaller step that does (explicit lubrication: dt < m h_in / (6 pi eta a^2) ~ 1e-6 for one
        # pair at the inner cutoff, less with a dozen such neighbours)
        dts = (1e-5, 1e-6, 1e-7, 3e-8, 1e-8)
        dt = stable_dt(data, style, coeff, steps, warm, dts, newton)
        if dt is None:
            print(f"{label:45s} unstable at every time step of {dts}")
            rows.append([label, style, n, steps, 0, "unstable"] + [float("nan")] * 4)
            continue
        t = time_point(data, style, coeff, steps, warm, dt, args.repeats, newton)
        pairs = [b for _, b in t]
        loops = [a for a, _ in t]
        rows.append([label, style, n, steps, args.repeats, dt, min(loops), statistics.median(loops),
                     min(pairs), statistics.median(pairs)])
        print(f"{label:45s} pair {min(pairs) * 1e9:8.1f} ns/particle-step at dt {dt:g}")
    write_csv("baselines" + ("_quick" if args.quick else ""),
              ["case", "pair_style", "N", "steps", "repeats", "dt", "loop_min_s_per_particle_step",
               "loop_median", "pair_min_s_per_particle_step", "pair_median"], rows)
