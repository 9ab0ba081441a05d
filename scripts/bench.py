#!/usr/bin/env python
"""Throughput of the dam break at the paper's resolution and at 4x the particles.

    NUMBA_NUM_THREADS=1 python scripts/bench.py [--end 0.15] [--record]
    NUMBA_NUM_THREADS=1 python scripts/bench.py --guard-cost [--record]

Prints, per resolution: particles, steps, wall seconds and particle-steps per
second (fluid particles, and all particles), with the numba compile time
measured apart (a fresh, private kernel cache is used, so compilation is real
and is not counted in the runs). ``--record`` also writes the table to
scripts/results/bench.txt.

``--guard-cost`` instead times each resolution with the run guard on and off,
alternately, three times each, and reports the ratio of the median loop times
(scripts/results/guard_cost.txt with ``--record``).

``--flat`` runs the dam break at dx = 2.5 mm (2 x 10^4 particles) for 1000
steps and at dx = 0.3 mm (10^6) for 30, each in a fresh process, and reports
the time per particle-step of each, their ratio, and the peak memory of each
process per particle (scripts/results/bench_flat.txt with ``--record``);
``--flat --dim 3`` does the same in 3D with SPHERIC Test 2
(cases/dam_break_3d.yaml) at dx = 4 cm (3.4 x 10^4 particles, fluid and
walls) for 400 steps and at 8.5 mm (1.4 x 10^6) for 20
(scripts/results/bench_flat_3d.txt).

``--against DIR`` times this checkout against another one (for example
``git worktree add /tmp/base COMMIT``), alternately, ``--repeat`` times each in
fresh processes, and reports the fastest loop of each and their ratio: on a
shared machine the ratio of runs made side by side is the figure that holds
(scripts/results/bench_against.txt with ``--record``; with ``--boundary B``,
bench_against_B.txt).
"""

import argparse
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--end", type=float, default=0.15, help="simulated seconds per run")
    ap.add_argument("--dx", type=float, nargs="+", default=[0.005, 0.0025],
                    help="particle spacings to run (default: paper's and half of it)")
    ap.add_argument("--boundary", default=None,
                    help="boundary.method of the runs (default: the case's default)")
    ap.add_argument("--record", action="store_true", help="write scripts/results/bench.txt")
    ap.add_argument("--guard-cost", action="store_true",
                    help="time the run guard: on and off, alternately, three times each")
    ap.add_argument("--against", metavar="DIR", default=None,
                    help="time this checkout against the one in DIR, alternately")
    ap.add_argument("--repeat", type=int, default=5, help="runs of each checkout (--against)")
    ap.add_argument("--flat", action="store_true",
                    help="cost per particle-step and memory at 2 x 10^4 and 10^6 particles")
    ap.add_argument("--dim", type=int, choices=(2, 3), default=2,
                    help="--flat: the 2D dam break or the 3D one (SPHERIC Test 2)")
    args = ap.parse_args()
    if args.against:
        return against(args)
    if args.flat:
        return flat(args)

    cache = tempfile.mkdtemp(prefix="parsph-bench-cache-")
    os.environ["NUMBA_CACHE_DIR"] = cache        # before numba is imported: a cold compile
    import parsph
    from parsph.boundary import DEFAULT, METHODS
    args.boundary = args.boundary or DEFAULT
    if args.boundary not in METHODS:
        ap.error(f"--boundary {args.boundary}: one of {', '.join(METHODS)}")

    case_file = ROOT / "cases" / "dam_break.yaml"
    out = Path(tempfile.mkdtemp(prefix="parsph-bench-")) / "bench.h5"

    def run(overrides):
        return parsph.run(case_file, [*overrides, f"boundary.method={args.boundary}",
                                      "output.overwrite=true",
                                      "output.progress=false"], output=out)

    t0 = time.perf_counter()
    run(["time.end=0.0005", "particles.dx=0.02", "output.interval=1"])
    compile_s = time.perf_counter() - t0

    threads = os.environ.get("NUMBA_NUM_THREADS", "(numba default)")
    lines = [f"# parsph dam-break benchmark, {time.strftime('%Y-%m-%d')}, "
             f"{platform.processor() or platform.machine()}, NUMBA_NUM_THREADS={threads}, "
             f"boundary={args.boundary}, {args.end:g} s simulated",
             f"numba compile (cold cache, tiny run): {compile_s:.1f} s",
             f"{'dx':>8} {'fluid':>7} {'total':>7} {'steps':>6} {'wall_s':>8} "
             f"{'Mfluid-ps/s':>12} {'Mall-ps/s':>10}"]
    if args.guard_cost:
        lines[2:] = [f"{'dx':>8} {'fluid':>7} {'steps':>6} {'on_s':>8} {'off_s':>8} "
                     f"{'on/off':>7}"]
        for dx in args.dx:
            base = [f"time.end={args.end}", f"particles.dx={dx}", f"output.interval={args.end}"]
            loops = {True: [], False: []}
            for _ in range(3):
                for on in (True, False):
                    s = run(base + [f"guard.enabled={str(on).lower()}"])
                    loops[on].append(s.wall_seconds - s.first_step_seconds)
            on_s, off_s = sorted(loops[True])[1], sorted(loops[False])[1]
            lines.append(f"{dx:8.5f} {s.fluid_particles:7d} {s.steps:6d} {on_s:8.2f} "
                         f"{off_s:8.2f} {on_s / off_s:7.3f}")
        _report(lines, "guard_cost.txt" if args.record else None)
        return
    for dx in args.dx:
        s = run([f"time.end={args.end}", f"particles.dx={dx}", f"output.interval={args.end}"])
        loop = s.wall_seconds - s.first_step_seconds
        all_rate = s.particles * (s.steps - 1) / loop
        lines.append(f"{dx:8.5f} {s.fluid_particles:7d} {s.particles:7d} {s.steps:6d} "
                     f"{s.wall_seconds:8.2f} {s.particle_steps_per_second / 1e6:12.3f} "
                     f"{all_rate / 1e6:10.3f}")
    _report(lines, "bench.txt" if args.record else None)


# one run in a fresh process of the checkout on PYTHONPATH (its kernels warmed
# up by a tiny run first): prints [loop seconds, steps, fluid particles, all particles]
_ONE_RUN = """
import json, sys, parsph
case, out, sets = sys.argv[1], sys.argv[2], sys.argv[3:]
fixed = ["output.overwrite=true", "output.progress=false"]
parsph.run(case, sets + fixed + ["time.end=0.002", "output.interval=1"], output=out)
s = parsph.run(case, sets + fixed, output=out)
print(json.dumps([s.wall_seconds - s.first_step_seconds, s.steps, s.fluid_particles,
                  s.particles]))
"""


def against(args):
    import json
    import subprocess
    here, there = ROOT, Path(args.against).resolve()
    case = ROOT / "cases" / "dam_break.yaml"
    out = Path(tempfile.mkdtemp(prefix="parsph-bench-")) / "bench.h5"
    lines = [f"# parsph dam-break benchmark against {there}, {time.strftime('%Y-%m-%d')}, "
             f"NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS', '(numba default)')}, "
             f"{args.end:g} s simulated, {args.repeat} runs each, alternately; fastest loop"
             + (f"; boundary.method={args.boundary}" if args.boundary else ""),
             f"{'dx':>8} {'fluid':>7} {'steps':>6} {'this_s':>8} {'that_s':>8} "
             f"{'this/that':>9} {'M/s this':>9} {'M/s that':>9}"]
    for dx in args.dx:
        sets = [f"time.end={args.end}", f"particles.dx={dx}", f"output.interval={args.end}"]
        if args.boundary:
            sets.append(f"boundary.method={args.boundary}")
        best = {}
        for _ in range(args.repeat):
            for name, checkout in (("this", here), ("that", there)):
                env = dict(os.environ, PYTHONPATH=str(checkout))
                r = subprocess.run([sys.executable, "-c", _ONE_RUN, str(case), str(out), *sets],
                                   cwd=checkout, env=env, capture_output=True, text=True)
                if r.returncode != 0:
                    sys.exit(f"{checkout}: run failed:\n{r.stderr}")
                loop, steps, fluid, _ = json.loads(r.stdout.strip().splitlines()[-1])
                best[name] = min(best.get(name, (float("inf"),))[0], loop), steps, fluid
        (a, steps, fluid), (b, steps_b, _) = best["this"], best["that"]
        lines.append(f"{dx:8.5f} {fluid:7d} {steps:6d} {a:8.2f} {b:8.2f} {a / b:9.3f} "
                     f"{fluid * steps / a / 1e6:9.3f} {fluid * steps_b / b / 1e6:9.3f}")
    name = "bench_against" + (f"_{args.boundary}" if args.boundary else "") + ".txt"
    _report(lines, name if args.record else None)


#: the --flat runs: case, (dx, steps) from ~2 x 10^4 to ~10^6 particles, the stable
#: step per metre of dx, the record's name
FLAT = {
    # 0.25 h / c0 with h = 1.3 dx, c0 = 24.26 m/s
    2: ("dam_break", ((0.0025, 1000), (0.0003, 30)), 0.0134, "bench_flat.txt"),
    # SPHERIC Test 2: 0.25 h / c0 with h = 1.5 dx, c0 = 32.85 m/s; 3.4 x 10^4 and
    # 1.4 x 10^6 particles (fluid and walls)
    3: ("dam_break_3d", ((0.04, 400), (0.0085, 20)), 0.0114, "bench_flat_3d.txt"),
}


def flat(args):
    import json
    import resource
    import subprocess
    name, sizes, dt_per_dx, record = FLAT[args.dim]
    case = ROOT / "cases" / f"{name}.yaml"
    out = Path(tempfile.mkdtemp(prefix="parsph-bench-")) / "bench.h5"
    lines = [f"# parsph {name} cost per particle-step by size, {time.strftime('%Y-%m-%d')}, "
             f"NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS', '(numba default)')}",
             f"{'dx':>8} {'fluid':>8} {'all':>8} {'steps':>6} {'loop_s':>8} "
             f"{'ns/fluid-ps':>11} {'ns/all-ps':>10} {'peak_MB':>8} {'bytes/particle':>14}"]
    rows = []
    for dx, steps in sizes:
        sets = [f"particles.dx={dx}", f"time.end={steps * dt_per_dx * dx:.6g}",
                "output.interval=1000", "probes.elevation=[]", "probes.pressure=[]",
                "probes.force=[]"]
        before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        r = subprocess.run([sys.executable, "-c", _ONE_RUN, str(case), str(out), *sets],
                           cwd=ROOT, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"run failed:\n{r.stderr}")
        peak_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        loop, n_steps, fluid, total = json.loads(r.stdout.strip().splitlines()[-1])
        ns = 1e9 * loop / (fluid * (n_steps - 1))
        ns_all = 1e9 * loop / (total * (n_steps - 1))
        peak = peak_kb if peak_kb > before else float("nan")   # the largest run so far
        rows.append(ns)
        lines.append(f"{dx:8.5f} {fluid:8d} {total:8d} {n_steps:6d} {loop:8.2f} {ns:11.1f} "
                     f"{ns_all:10.1f} {peak / 1024:8.0f} {1024 * peak / total:14.0f}")
    lines.append(f"# cost per fluid particle-step, largest / smallest: {rows[1] / rows[0]:.3f}; "
                 f"the peak memory includes the Python and numba runtime (about 180 MB)")
    _report(lines, record if args.record else None)


def _report(lines, record):
    text = "\n".join(lines)
    print(text)
    if record:
        path = ROOT / "scripts" / "results" / record
        path.write_text(text + "\n")
        print(f"recorded in {path}", file=sys.stderr)


if __name__ == "__main__":
    main()
