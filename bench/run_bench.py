#!/usr/bin/env python3
"""Settling-pile benchmark of pair_style granular/superellipsoid.

Pours N grains (diameters 1.4 x 1.0 x 0.8, random orientations) onto a floor
of frozen spheres, settles them, then times a fixed number of steps in the
dense pile, against volume-equivalent spheres with pair_style granular and the
same contact settings. Settled piles are cached in bench/work/. Prints one
table and writes it as CSV. Run by hand (never in CI):

    python3 bench/run_bench.py [--lmp build/lmp] [--cases NAME ...] [--ntime STEPS] [--repeat K]
    python3 bench/run_bench.py --memory     # 10 x 10,000 steps of the 1k pile: memory in use

Each timing is repeated --repeat times and the fastest kept (on a shared machine
the other jobs only ever add time); one-rank runs take the cores of --cores in
turn (pinned with taskset), since on a shared VM one core can run much slower
than the other for minutes at a time.
"""

import argparse
import csv
import math
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PILE = os.path.join(HERE, "pile")
HALF_AXES = (0.7, 0.5, 0.4)

# name: (N-cube side, n1, n2, pair_style options, timing ranks, source of the timed state);
# source "pour": the pouring phase (in.settle from the lattice until settled, 1 rank);
# ranks "1x2": 1 rank with 2 OpenMP threads of the /omp style ("1x1": one thread)
CASES = {
    "blocky-1k": (10, 4.0, 3.0, "", 1, "restart"),
    "blocky-1k-from-data": (10, 4.0, 3.0, "", 1, "data"),
    "ellipsoid-1k": (10, 2.0, 2.0, "", 1, "restart"),
    "very-blocky-1k-from-data": (10, 8.0, 8.0, "", 1, "data"),
    "blocky-8k": (20, 4.0, 3.0, "", 1, "restart"),
    "blocky-27k": (30, 4.0, 3.0, "", 1, "restart"),
    "blocky-8k-2ranks": (20, 4.0, 3.0, "", 2, "restart"),
    "blocky-8k-geometric": (20, 4.0, 3.0, "geometric", 1, "restart"),
    "blocky-8k-no_bounding_box": (20, 4.0, 3.0, "no_bounding_box", 1, "restart"),
    "blocky-8k-from-data": (20, 4.0, 3.0, "", 1, "data"),
    "ellipsoid-8k": (20, 2.0, 2.0, "", 1, "restart"),
    "equal-integer-8k": (20, 4.0, 4.0, "", 1, "restart"),
    "non-integer-8k": (20, 3.5, 2.5, "", 1, "restart"),
    "very-blocky-8k": (20, 8.0, 8.0, "", 1, "restart"),
    "very-blocky-8k-from-data": (20, 8.0, 8.0, "", 1, "data"),
    "blocky-8k-omp-1thread": (20, 4.0, 3.0, "", "1x1", "restart"),
    "blocky-8k-omp-2threads": (20, 4.0, 3.0, "", "1x2", "restart"),
    "pour-1k": (10, 4.0, 3.0, "", 1, "pour"),
}


def threads(ranks):
    """(MPI ranks, OpenMP threads of the /omp style or 0 for the plain style) of a case."""
    if isinstance(ranks, str):
        r, t = ranks.split("x")
        return int(r), int(t)
    return ranks, 0


def superellipsoid_volume(a, b, c, n1, n2):
    """Volume of |x/a|^n2 + |y/b|^n2)^(n1/n2) + |z/c|^n1 <= 1 (Jaklic et al. 2000)."""
    def beta(x, y):
        return math.gamma(x) * math.gamma(y) / math.gamma(x + y)
    e1, e2 = 2.0 / n1, 2.0 / n2
    return 2.0 * a * b * c * e1 * e2 * beta(e1 / 2.0 + 1.0, e1) * beta(e2 / 2.0, e2 / 2.0)


def run_lammps(lmp, ranks, workdir, script, variables, log, core=None, omp=0):
    """core (one rank only): the CPU(s) to pin the run to ("0,1" for two threads), None:
    mpirun's own binding; omp > 0: the /omp styles with omp threads per rank."""
    pin = ["taskset", "-c", str(core)] if core is not None else []
    bind = ["--bind-to", "none"] if core is not None else []
    cmd = pin + ["mpirun", "--allow-run-as-root"] + bind + ["-np", str(ranks), lmp, "-in",
                                                          os.path.join(PILE, script), "-log",
                                                          log, "-screen", "none"]
    if omp:
        cmd += ["-sf", "omp", "-pk", "omp", str(omp)]
    for name, value in dict(variables, pile_dir=PILE).items():
        cmd += ["-var", name, str(value)]
    env = dict(os.environ, OMP_NUM_THREADS=str(max(omp, 1)),
               OMPI_MCA_rmaps_base_oversubscribe="1")
    subprocess.run(cmd, cwd=workdir, env=env, check=True)
    with open(os.path.join(workdir, log)) as f:
        return f.read()


def parse_log(text):
    """Pair time, steps, ranks, solver statistics and contacts of the last run."""
    loop = re.findall(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps", text)[-1]
    pair = re.findall(r"^Pair\s+\|\s*([\d.eE+-]+)\s*\|\s*([\d.eE+-]+)", text, re.M)[-1]
    result = {"loop": float(loop[0]), "ranks": int(loop[1]), "steps": int(loop[2]),
              "pair": float(pair[1])}
    stats = re.findall(r"(\d+) midway solves, (\d+) contacts, ([\d.]+) mean Newton "
                       r"iterations, (\d+) not converged; (\d+) of the solves rejected by a "
                       r"separating plane, ([\d.]+) iterations per Newton solve", text)
    if stats:
        solves, contacts, iters, failed, plane, newton = stats[-1]
        result.update(solves=int(solves), contacts=int(contacts), iterations=float(iters),
                      failed=int(failed), plane=int(plane), newton_iterations=float(newton))
        kept = re.findall(r"(\d+) of these rejections proven by the plane of an earlier step", text)
        if kept:
            result["kept"] = int(kept[-1])
    else:    # spheres: c_ncontacts counts each contact twice, averaged over thermo rows
        rows = re.findall(r"^\s*\d+\s+\d+\s+[\d.eE+-]+\s+([\d.eE+-]+)\s+[\d.eE+-]+\s*$", text, re.M)
        if rows:
            result["contacts"] = int(sum(float(r) for r in rows) / len(rows) / 2 * result["steps"])
    return result


def pile(args, side, n1, n2, style):
    """Directory of a settled pile, built once."""
    name = f"{style}-{side}-{n1:g}-{n2:g}" if style == "super" else f"sphere-{side}-{n1:g}-{n2:g}"
    workdir = os.path.join(args.workdir, name)
    if os.path.exists(os.path.join(workdir, "pile.restart")):
        return workdir
    os.makedirs(workdir, exist_ok=True)
    volume = superellipsoid_volume(*HALF_AXES, n1, n2)
    variables = {"style": style, "nx": side, "nz": side, "n1": n1, "n2": n2, "mass": volume,
                 "dsphere": (6.0 * volume / math.pi) ** (1.0 / 3.0), "nsettle": args.nsettle}
    print(f"  settling {name} ({side**3} grains) ...", file=sys.stderr, flush=True)
    run_lammps(args.lmp, 2, workdir, "in.settle", variables, "log.settle")
    return workdir


def pour_once(args, side, n1, n2, options, style, core):
    """The pouring phase: in.settle from the lattice for --npour steps on one rank (its own
    directory, no pile written over)."""
    name = f"pour-{style}-{side}-{n1:g}-{n2:g}"
    workdir = os.path.join(args.workdir, name)
    os.makedirs(workdir, exist_ok=True)
    volume = superellipsoid_volume(*HALF_AXES, n1, n2)
    variables = {"style": style, "nx": side, "nz": side, "n1": n1, "n2": n2, "mass": volume,
                 "dsphere": (6.0 * volume / math.pi) ** (1.0 / 3.0), "nsettle": args.npour,
                 "write": "no"}
    if options:
        variables["options"] = options
    return parse_log(run_lammps(args.lmp, 1, workdir, "in.settle", variables, "log.pour", core))


def time_once(args, side, n1, n2, options, ranks, source, style, repeat=0):
    nranks, omp = threads(ranks)
    cores = args.cores
    if nranks == 1 and cores:
        core = ",".join(str(c) for c in cores) if omp > 1 else cores[repeat % len(cores)]
    else:
        core = None
    if source == "pour":
        return pour_once(args, side, n1, n2, options, style, core)
    workdir = pile(args, side, n1, n2, style)
    # empty options stay unset: a literal "" would reach pair_style as a keyword
    variables = {"style": style, "source": source, "ntime": args.ntime}
    if options:
        variables["options"] = options
    log = f"log.time-{style}-{ranks}-{source}-{options or 'default'}"
    return parse_log(
        run_lammps(args.lmp, nranks, workdir, "in.time", variables, log, core,
                   omp if style == "super" else 0))


def time_case(args, side, n1, n2, options, ranks, source):
    """Fastest of --repeat timings of the case and of its sphere baseline, taken in turns
    (the speed of a shared machine drifts: the ratio compares neighbouring runs)."""
    runs, spheres, serial = [], [], []
    nranks, omp = threads(ranks)
    for k in range(args.repeat):
        runs.append(time_once(args, side, n1, n2, options, ranks, source, "super", k))
        # the baseline of every shape class: spheres volume-equivalent to the (4,3) grains, on
        # one rank when the case uses threads; of the pouring phase, spheres poured
        baseline = "pour" if source == "pour" else "restart"
        spheres.append(time_once(args, side, 4.0, 3.0, "", nranks if not omp else 1, baseline,
                                 "sphere", k))
        # the same case on one rank (the plain style with threads), for the speed-up
        if nranks > 1 or omp:
            serial.append(time_once(args, side, n1, n2, options, 1, source, "super", k))
    fastest = lambda rs: min(rs, key=lambda r: r["pair"]) if rs else None
    return fastest(runs), fastest(spheres), fastest(serial)


def memory_check(args):
    """10 x 10,000 steps of the settled 1k (4,3) pile on one rank: memory after each run."""
    workdir = pile(args, 10, 4.0, 3.0, "super")
    variables = {"style": "super", "source": "restart", "ntime": 10000, "nrepeat": 10}
    text = run_lammps(args.lmp, 1, workdir, "in.time", variables, "log.memory")
    total = re.findall(r"Total dynamically allocated memory: ([\d.]+) Mbyte", text)
    pool = re.findall(r"Current reserved memory pool size: ([\d.]+) Mbyte", text)
    rss = re.findall(r"Maximum resident set size: ([\d.]+) Mbyte", text)
    failed = sum(int(f) for f in re.findall(r"(\d+) not converged", text))
    contacts = sum(int(c) for c in re.findall(r"(\d+) contacts,", text))
    print("run | steps | allocated MB | reserved pool MB | max resident MB (info memory)")
    for k, (t, p, r) in enumerate(zip(total, pool, rss)):
        print(f"{k + 1} | {10000 * (k + 1)} | {t} | {p} | {r}")
    print(f"{contacts} contact-steps, {failed} not converged (log: {workdir}/log.memory)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--lmp", default=os.path.join(HERE, "..", "build", "lmp"))
    parser.add_argument("--workdir", default=os.path.join(HERE, "work"))
    parser.add_argument("--csv", default=os.path.join(HERE, "work", "results.csv"))
    parser.add_argument("--cases", nargs="*", default=list(CASES), choices=list(CASES))
    parser.add_argument("--ntime", type=int, default=1000, help="timed steps")
    parser.add_argument("--nsettle", type=int, default=60000, help="maximum settling steps")
    parser.add_argument("--npour", type=int, default=None,
                        help="steps of the pouring phase at most (pour-* cases; default: "
                        "--nsettle, i.e. until the pile has settled)")
    parser.add_argument("--repeat", type=int, default=4, help="timings per case, fastest kept")
    parser.add_argument("--cores", default="0,1",
                        help="CPUs the one-rank runs take in turn (empty: no pinning)")
    parser.add_argument("--memory", action="store_true", help="memory check instead of timings")
    args = parser.parse_args()
    args.lmp = os.path.abspath(args.lmp)
    args.cores = [int(c) for c in args.cores.split(",") if c.strip()]
    if args.npour is None:
        args.npour = args.nsettle
    if args.memory:
        memory_check(args)
        return

    rows = []
    for name in args.cases:
        side, n1, n2, options, ranks, source = CASES[name]
        print(f"case {name}", file=sys.stderr, flush=True)
        r, b, serial = time_case(args, side, n1, n2, options, ranks, source)
        contacts_per_step = r.get("contacts", 0) / r["steps"]
        row = {
            "case": name, "N": side**3, "n1": n1, "n2": n2, "ranks": ranks,
            "pair_s": r["pair"],
            "pair_ms_per_step": 1e3 * r["pair"] / r["steps"],
            "loop_ms_per_step": 1e3 * r["loop"] / r["steps"],
            "contacts": round(contacts_per_step),
            "ns_per_contact_step": 1e9 * r["pair"] * r["ranks"] / max(r.get("contacts", 1), 1),
            "ns_per_particle_step": 1e9 * r["loop"] * r["ranks"] / (side**3 * r["steps"]),
            "newton_iterations": r.get("iterations", float("nan")),
            "plane_rejected_share": r.get("plane", 0) / max(r.get("solves", 1), 1),
            "iterations_per_newton_solve": r.get("newton_iterations", float("nan")),
            "plane_kept_share": r.get("kept", 0) / max(r.get("plane", 1), 1),
            "not_converged_per_contact_step": r.get("failed", 0) / max(r.get("contacts", 1), 1),
            "sphere_pair_ms_per_step": 1e3 * b["pair"] / b["steps"],
            "ratio_to_spheres": r["pair"] / b["pair"],
        }
        if serial:    # loop (pair) time on one rank over that of the case, runs taken in turns
            row["speedup"] = serial["loop"] / r["loop"]
            row["pair_speedup"] = serial["pair"] / r["pair"]
        rows.append(row)

    columns = ["case", "N", "n1", "n2", "ranks", "pair_s", "pair_ms_per_step", "loop_ms_per_step",
               "contacts",
               "ns_per_contact_step", "ns_per_particle_step", "newton_iterations",
               "plane_rejected_share", "iterations_per_newton_solve", "plane_kept_share",
               "not_converged_per_contact_step", "sphere_pair_ms_per_step", "ratio_to_spheres",
               "speedup", "pair_speedup"]
    os.makedirs(os.path.dirname(args.csv), exist_ok=True)
    with open(args.csv, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
    print(" | ".join(columns))
    for row in rows:
        print(" | ".join(f"{row[c]:.4g}" if isinstance(row.get(c), float) else str(row.get(c, ""))
                         for c in columns))
    print(f"(CSV: {args.csv})")


if __name__ == "__main__":
    main()
