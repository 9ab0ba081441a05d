#!/usr/bin/env python
"""Error against run time over a ladder of particle spacings, for variants of a scene.

    python scripts/study.py SCENE --dx 0.02 0.01 0.005 [--variant NAME | NAME=KEY=VAL,KEY=VAL ...]
                            [--set KEY=VAL ...] [--ranks N] [--out DIR] [--results DIR] [--reuse]
                            [--dx-for NAME=DX,DX ...] [--timeout S]

SCENE is one of dam_break, still_water, wave_maker, sloshing, gravity_wave,
wall_impact.
Every (variant, dx) is one run of ``python -m parsph cases/SCENE.yaml`` (under
``mpirun -n N`` with ``--ranks N``), with the scene's own settings, then the
variant's, then ``--set``; the last value of a key wins. Each scene's error is
measured against a reference that does not come from the code:

    dam_break     surge-front RMS in Z = x/a against Martin & Moyce (1952), raw and
                  after the best time shift (the experiment's gate-opening delay)
    still_water   relative L2 error of the pressure against rho0 g (H - y), the
                  largest over the snapshots after 0.5 s
    wave_maker    relative errors of the bore height h1 and speed W against the
                  shallow-water piston solution (Stoker 1957), to t = 0.32 s
    sloshing      relative error of the first natural frequency of the free
                  oscillation after a short push, against linear theory
    gravity_wave  left/right crest-height asymmetry at t = 0.55 s (the scene is
                  symmetric), and the crest speed against the finest run of the
                  same variant (self-convergence, not a reference)
    wall_impact   sensor 2 against the band of Lobovsky et al. (2014): its noise,
                  the plateau against the band's median, the impact peak
                  outside the band's peaks

The variant ``paper`` (the case as it is) always runs; ``--variant`` adds
built-in ones (delta, wendland, dummy, dynamic, kdk, viscous, riemann) or NAME=KEY=VAL,KEY=VAL of your own.
A run that exits with a nonzero status (refused case, stability guard,
timeout) is a row whose outcome is ``stopped: <its last stderr line>``, with
empty errors. Writes DIR/SCENE.csv and DIR/SCENE.png (error against the loop
wall time, first step excluded, log-log, each point labelled with its dx;
the legend gives the observed order p, the least-squares slope of log error
against log dx, and the slope against log time) and prints the table.
Output files are DIR/SCENE_VARIANT_dxDX.h5 (default DIR: study_SCENE/), each
with a .log (the run's output) and a .json record (its overrides, exit status
and outcome). ``--reuse`` keeps the files that already hold a /summary, and
the recorded outcome of a run that stopped, unless the record shows other
overrides or ranks. ``--dx-for NAME=DX,DX`` gives a variant its own ladder. ``--merge CSV`` runs
only the variants named (not ``paper``) and puts their rows into an existing
table in place of any rows of the same variants, keeping the others; the
CSV and PNG are then drawn from the merged table.
Each rank uses NUMBA_NUM_THREADS threads (1 unless set).
"""

import argparse
import json
import re
import shutil
import signal
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

from parsph import launch  # noqa: E402
from parsph.convergence import fits  # noqa: E402
from parsph.io import read_attrs  # noqa: E402

# the scenes, their table and plot (scripts/study_scenes.py); their measures are
# parsph.measure's, the ladder's numerics parsph.convergence's
from study_scenes import (SCENES, merge_rows, order_text, plot, read_csv, table,  # noqa: E402
                          write_csv)

#: Shorthand variants: the case's options beyond the seed paper's method.
BUILTIN_VARIANTS = {
    "paper": [],
    "delta": ["physics.density_diffusion=0.1"],
    "wendland": ["particles.kernel=wendland_c2", "particles.h_factor=2.0"],
    "dummy": ["boundary.method=dummy"],
    # dynamic walls with the paper's scheme (the tables were made so; a case may
    # choose the other scheme)
    "dynamic": ["boundary.method=dynamic", "time.scheme=predictor_corrector"],
    "kdk": ["time.scheme=kick_drift_kick"],
    # water's own viscosity with no-slip walls (Morris et al. 1997), dummy walls
    "viscous": ["physics.viscosity=1e-6", "boundary.method=dummy", "boundary.slip=no_slip"],
    # the Riemann-solver sums (Zhang, Hu & Adams 2017) in place of the
    # artificial viscosity
    "riemann": ["physics.formulation=riemann", "physics.alpha=0", "physics.beta=0"],
}


# --------------------------------------------------------------------------- variants

def split_top_level(text, sep=","):
    """Split at ``sep`` outside brackets, so walls.0.end=[3,0] stays one item."""
    items, depth, cur = [], 0, ""
    for ch in text:
        if ch in "[{(":
            depth += 1
        elif ch in "]})":
            depth -= 1
        if ch == sep and depth == 0:
            items.append(cur)
            cur = ""
        else:
            cur += ch
    items.append(cur)
    return [i.strip() for i in items if i.strip()]


def parse_variants(specs):
    """``paper`` first, then each spec: a built-in name, or NAME=KEY=VAL,KEY=VAL."""
    variants = {"paper": []}
    for spec in specs:
        name, _, rest = spec.partition("=")
        if not re.fullmatch(r"[A-Za-z0-9_.-]+", name):
            raise ValueError(f"variant {spec!r}: the name must be letters, digits, '_', '-' or '.'")
        if not rest:
            if name not in BUILTIN_VARIANTS:
                raise ValueError(f"variant {name!r} is not built in ({', '.join(BUILTIN_VARIANTS)}); "
                                 f"give NAME=KEY=VAL,KEY=VAL")
            variants[name] = list(BUILTIN_VARIANTS[name])
            continue
        overrides = split_top_level(rest)
        bad = [o for o in overrides if "=" not in o]
        if bad:
            raise ValueError(f"variant {name!r}: {bad[0]!r} is not KEY=VAL")
        variants[name] = overrides
    return variants


# --------------------------------------------------------------------------- runs

def has_summary(path):
    try:
        read_attrs(path, "summary")
        return True
    except (OSError, KeyError):
        return False


def last_message(stderr, status=None):
    """The line that says why a run stopped: the last 'parsph:' line, else the
    signal that killed it (from the exit status or a crash report), else the
    last line that is not a separator."""
    lines = [ln.strip() for ln in stderr.splitlines() if ln.strip()]
    named = [ln for ln in lines if ln.startswith("parsph")]
    if named:
        return named[-1]
    if status is not None and status < 0:
        try:
            return f"killed by {signal.Signals(-status).name}"
        except ValueError:
            return f"killed by signal {-status}"
    crash = [ln for ln in lines if "Signal:" in ln or "signal" in ln.lower().split(":")[0]]
    if crash:
        return crash[-1]
    plain = [ln for ln in lines if set(ln) - set("-=* ")]
    return plain[-1] if plain else f"exit status {status}"


def run_parsph(case, overrides, out, ranks, timeout):
    """One run; returns (exit status or None on timeout, stdout, stderr)."""
    args = ["-m", "parsph", str(case), "--output", str(out)]
    for o in overrides:
        args += ["--set", o]
    result = launch.run(args, ranks=ranks, timeout=timeout)
    return result.returncode, result.stdout, result.stderr


def read_record(path):
    """The record a run left beside its output file (its overrides, ranks, exit
    status and outcome), None if there is none."""
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None


def study(scene_name, dxs, variants, sets=(), ranks=1, out_dir=None, reuse=False,
          timeout=3600.0, log=print, ladders=None):
    """Run (or reuse) every (variant, dx) and measure it; returns the rows.
    ``ladders`` maps a variant to its own list of dx instead of ``dxs``."""
    scene = SCENES[scene_name]
    case = ROOT / "cases" / f"{scene_name}.yaml"
    out_dir = Path(out_dir or f"study_{scene_name}")
    out_dir.mkdir(parents=True, exist_ok=True)
    rows = []
    for variant, var_sets in variants.items():
        for dx in (ladders or {}).get(variant, dxs):
            stem = f"{scene_name}_{variant}_dx{dx:g}" + (f"_r{ranks}" if ranks > 1 else "")
            path = out_dir / f"{stem}.h5"
            row = {"scene": scene_name, "variant": variant, "dx": dx, "ranks": ranks}
            overrides = [*scene.settings, "output.progress=false", *var_sets, *sets,
                         f"particles.dx={dx}"]
            record = read_record(out_dir / f"{stem}.json")
            same = record is None or (record.get("overrides") == overrides
                                      and record.get("ranks") == ranks)
            # a run the guard stopped also has a /summary: its record decides first
            if reuse and same and record and record.get("status") != 0:
                log(f"{stem}: reusing the recorded outcome of the same run")
                row["outcome"] = record["outcome"]
            elif reuse and same and has_summary(path):
                log(f"{stem}: reusing {path}")
            else:
                path.unlink(missing_ok=True)
                log(f"{stem}: running" + (f" on {ranks} ranks" if ranks > 1 else "") + " ...")
                status, stdout, stderr = run_parsph(case, overrides, path, ranks, timeout)
                (out_dir / f"{stem}.log").write_text(
                    "$ parsph " + " ".join(f"--set {o}" for o in overrides) + "\n"
                    + stdout + stderr)
                if status is None:
                    row["outcome"] = f"stopped: timeout after {timeout:g} s"
                elif status != 0:
                    row["outcome"] = f"stopped: {last_message(stderr, status)}"
                (out_dir / f"{stem}.json").write_text(json.dumps(
                    {"overrides": overrides, "ranks": ranks, "status": status,
                     "outcome": row.get("outcome", "ok")}, indent=1) + "\n")
            if "outcome" not in row and not has_summary(path):
                row["outcome"] = "stopped: no /summary in the output file"
            if "outcome" not in row:
                s = read_attrs(path, "summary")
                for k in ("particles", "fluid_particles", "steps"):
                    row[k] = int(s[k])
                for k in ("dt_min", "dt_max", "wall_seconds"):
                    row[k] = float(s[k])
                row["ranks"] = int(s.get("ranks", ranks))
                row["loop_seconds"] = float(s["wall_seconds"] - s["first_step_seconds"])
                try:
                    errors, measured = scene.evaluate(str(path))
                    row.update(errors)
                    row.update(measured)
                    row["outcome"] = "ok"
                except Exception as err:  # a measurement that fails is a result, not a crash
                    row["outcome"] = f"analysis failed: {type(err).__name__}: {err}"
            log(f"{stem}: {row['outcome']}"
                + (f", {row['loop_seconds']:.1f} s" if "loop_seconds" in row else ""))
            rows.append(row)
    if scene.finish:
        scene.finish(rows)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", choices=list(SCENES))
    ap.add_argument("--dx", type=float, nargs="+", required=True, help="particle spacings, m")
    ap.add_argument("--dx-for", action="append", default=[], metavar="NAME=DX,DX",
                    help="this variant's own ladder instead of --dx (e.g. to leave the "
                         "finest spacing out for an expensive variant); may be repeated")
    ap.add_argument("--variant", nargs="+", action="extend", default=[], metavar="SPEC",
                    help=f"built-in ({', '.join(BUILTIN_VARIANTS)}) or NAME=KEY=VAL,KEY=VAL; "
                         "'paper' (the case as it is) always runs")
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VAL",
                    help="case override for every run (applied after the scene's and the "
                         "variant's); may be repeated")
    ap.add_argument("--ranks", type=int, default=1, help="MPI ranks per run (mpirun when > 1)")
    ap.add_argument("--out", help="directory for the runs, the CSV and the PNG "
                                  "(default study_SCENE/)")
    ap.add_argument("--results", help="also write the CSV and PNG here as study_SCENE.csv/.png")
    ap.add_argument("--reuse", action="store_true",
                    help="skip runs whose output file already has a /summary")
    ap.add_argument("--timeout", type=float, default=3600.0, help="seconds per run")
    ap.add_argument("--merge", metavar="CSV",
                    help="run only the named variants and merge their rows into this table")
    args = ap.parse_args(argv)
    try:
        variants = parse_variants(args.variant)
    except ValueError as err:
        ap.error(str(err))
    if args.merge:
        if not Path(args.merge).is_file():
            ap.error(f"--merge {args.merge}: no such file")
        if not args.variant:
            ap.error("--merge: name the variants to run with --variant")
        if "paper" not in [v.partition("=")[0] for v in args.variant]:
            variants.pop("paper")
    ladders = {}
    for spec in args.dx_for:
        name, _, values = spec.partition("=")
        try:
            ladders[name] = [float(v) for v in values.split(",") if v.strip()]
        except ValueError:
            ap.error(f"--dx-for {spec!r}: expected NAME=DX,DX,...")
        if name not in variants or not ladders[name]:
            ap.error(f"--dx-for {spec!r}: no such variant, or no dx")
    if args.ranks < 1:
        ap.error("--ranks must be at least 1")
    out_dir = Path(args.out or f"study_{args.scene}")
    rows = study(args.scene, args.dx, variants, args.sets, args.ranks, out_dir, args.reuse,
                 args.timeout, log=lambda m: print(m, flush=True), ladders=ladders)
    if args.merge:
        rows = merge_rows(read_csv(args.merge), rows)
        if SCENES[args.scene].finish:
            SCENES[args.scene].finish(rows)
    csv_path, png_path = out_dir / f"{args.scene}.csv", out_dir / f"{args.scene}.png"
    write_csv(rows, csv_path, args.scene)
    plot(rows, png_path, args.scene)
    print()
    print(table(rows, args.scene))
    for error in SCENES[args.scene].errors:
        print(f"\n{error}: observed order p (vs dx), slope vs loop time")
        for variant, (p, q) in fits(rows, error).items():
            print(f"  {variant:>12}: p = {order_text(p)}, slope vs time = {order_text(q)}")
    written = [csv_path, png_path]
    if args.results:
        res = Path(args.results)
        res.mkdir(parents=True, exist_ok=True)
        for src in (csv_path, png_path):
            dst = res / f"study_{src.name}"
            shutil.copyfile(src, dst)
            written.append(dst)
    print("\n" + "\n".join(map(str, written)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
