#!/usr/bin/env python
"""Error against run time over a ladder of particle spacings, for variants of a scene.

    python scripts/study.py SCENE --dx 0.02 0.01 0.005 [--variant NAME | NAME=KEY=VAL,KEY=VAL ...]
                            [--set KEY=VAL ...] [--ranks N] [--out DIR] [--results DIR] [--reuse]
                            [--dx-for NAME=DX,DX ...] [--timeout S]

SCENE is one of dam_break, still_water, wave_maker, sloshing, gravity_wave.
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

The variant ``paper`` (the case as it is) always runs; ``--variant`` adds
built-in ones (delta, wendland, dummy, dynamic, kdk, viscous) or NAME=KEY=VAL,KEY=VAL of your own.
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
import csv
import json
import math
import re
import shutil
import signal
import sys
import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

from parsph import launch  # noqa: E402
from parsph.io import read_attrs  # noqa: E402

#: Shorthand variants: the case's options beyond the seed paper's method.
BUILTIN_VARIANTS = {
    "paper": [],
    "delta": ["physics.density_diffusion=0.1"],
    "wendland": ["particles.kernel=wendland_c2", "particles.h_factor=2.0"],
    "dummy": ["boundary.method=dummy"],
    # dynamic walls need the predictor-corrector (a case may choose the other scheme)
    "dynamic": ["boundary.method=dynamic", "time.scheme=predictor_corrector"],
    "kdk": ["time.scheme=kick_drift_kick"],
    # water's own viscosity with no-slip walls (Morris et al. 1997), dummy walls
    "viscous": ["physics.viscosity=1e-6", "boundary.method=dummy", "boundary.slip=no_slip"],
}

RUN_COLUMNS = ["scene", "variant", "dx", "ranks", "particles", "fluid_particles", "steps",
               "dt_min", "dt_max", "wall_seconds", "loop_seconds", "outcome"]


# --------------------------------------------------------------------------- scenes

def pressure_noise(path, t0, t1):
    """The mean over the snapshots in [t0, t1] of the fluid's particle-to-particle
    pressure noise (:func:`parsph.analysis.pressure_noise`), relative to
    rho0 g depth."""
    from parsph.analysis import pressure_noise as noise
    from parsph.io import read_snapshot, read_times
    par = read_attrs(path, "/parameters")
    values = [noise(read_snapshot(path, k), float(par["h"]), int(par["kernel"]))
              for k, t in enumerate(read_times(path)) if t0 - 1e-9 <= t <= t1 + 1e-9]
    if not values:
        return float("nan")
    return float(np.mean(values)) / (float(par["rho0"]) * float(par["gravity"]) *
                                     float(par["depth"]))


def dam_break_errors(path):
    from dam_break_front import evaluate
    r = evaluate(path)
    return ({"front_rms_raw": r["raw"], "front_rms_shifted": r["shifted"]},
            {"shift_T": r["shift"], "pressure_noise": pressure_noise(path, 0.1, 0.5),
             # the front's history, for the estimate of the converged front (not written)
             "_front": (r["t"], r["x"] / r["width"], r["width"], r["gravity"])})


def richardson(coarse, middle, fine, ratio=2.0):
    """Richardson estimate from three solutions at spacings r^2 h, r h, h (arrays on
    the same points): (observed order p, extrapolated solution), or (p, None)
    when the differences do not shrink (p <= 0 or not finite)."""
    d_cm = math.sqrt(np.mean((coarse - middle) ** 2))
    d_mf = math.sqrt(np.mean((middle - fine) ** 2))
    if d_mf == 0.0 or d_cm == 0.0:
        return float("nan"), None
    p = math.log(d_cm / d_mf) / math.log(ratio)
    if not (math.isfinite(p) and p > 0.0):
        return p, None
    return p, fine + (fine - middle) / (ratio ** p - 1.0)


def halving_ladder(rows, variant, needed):
    """The variant's successful rows that have every key of ``needed``, coarse to
    fine, if the three finest halve dx step by step; else []."""
    ok = sorted((r for r in rows if r["variant"] == variant and r["outcome"] == "ok"
                 and all(r.get(k) is not None for k in needed)), key=lambda r: -r["dx"])
    if len(ok) < 3 or not all(math.isclose(a["dx"], 2.0 * b["dx"])
                              for a, b in zip(ok[-3:-1], ok[-2:])):
        return []
    return ok


def scalar_numerics(rows, value, reference, name, resolution=None):
    """Per variant, from a measured scalar ``value`` at the three finest halving dx:
    its converged estimate (Richardson), each run's error against it
    (``NAME_numerics``), the observed order (``NAME_order``), and the outside
    reference's error of the estimate (``NAME_model``: the model's error, the
    numerics taken out; not set when ``reference`` is None). Nothing is set where the values do not converge
    monotonically, or where the two finest differ by no more than the
    measurement resolves (``resolution(dx)``, in the value's units)."""
    for variant in dict.fromkeys(r["variant"] for r in rows):
        for r in rows:   # computed afresh (a merged table is finished again)
            if r["variant"] == variant:
                for key in (f"{name}_order", f"{name}_numerics", f"{name}_model"):
                    r.pop(key, None)
        ok = halving_ladder(rows, variant, [value])
        if not ok:
            continue
        c, m, f = (r[value] for r in ok[-3:])
        if resolution is not None and abs(m - f) <= resolution(ok[-1]["dx"]):
            continue
        p, converged = richardson(np.array([c]), np.array([m]), np.array([f]))
        if (c - m) * (m - f) < 0.0:   # oscillating: the extrapolation has no direction
            converged = None
        for r in ok:
            r[f"{name}_order"] = p
            if converged is not None:
                r[f"{name}_numerics"] = abs(r[value] / converged[0] - 1.0)
                if reference is not None:
                    r[f"{name}_model"] = abs(converged[0] / reference - 1.0)


def wave_maker_finish(rows):
    from wave_maker_bore import piston_bore
    h1, W = piston_bore(0.8, 0.05)
    scalar_numerics(rows, "h1", h1, "h1")
    # W is the slope of fronts found in bins of dx at the snapshots of 0.2-0.3 s:
    # it resolves about 3.5 dx per second
    scalar_numerics(rows, "W", W, "W", resolution=lambda dx: 3.5 * dx)


def sloshing_finish(rows):
    scalar_numerics(rows, "f1_hz", sloshing_frequency(), "f1")


def dam_break_finish(rows):
    """The error of the numerics: each run's front against the converged front of
    its variant, estimated by Richardson extrapolation from the three finest runs
    (spacings halving; T <= 3.3), and the experiment's error of that estimate
    (the model's error, the numerics taken out)."""
    from dam_break_front import T_MAX
    from parsph.analysis import front_errors, read_reference
    ref = read_reference()
    keep_ref = ref["T"] <= T_MAX
    for variant in dict.fromkeys(r["variant"] for r in rows):
        ok = halving_ladder(rows, variant, ["_front"])
        if not ok:
            continue
        t, _, width, gravity = ok[-1]["_front"]
        T = t * math.sqrt(gravity / width)
        window = T <= T_MAX
        fronts = []
        for r in ok:
            tr, z = r["_front"][0], r["_front"][1]
            if len(tr) != len(t) or not np.allclose(tr, t):
                break
            fronts.append(z[window])
        if len(fronts) != len(ok):
            continue
        p, converged = richardson(*fronts[-3:])
        for r, z in zip(ok, fronts):
            r["front_order"] = p
            if converged is not None:
                r["front_numerics"] = math.sqrt(np.mean((z - converged) ** 2))
        if converged is not None:
            raw, _, shifted = front_errors(t[window], converged * width, width, gravity,
                                           ref["T"][keep_ref], ref["Z"][keep_ref])
            for r in ok:
                r["model_front_raw"], r["model_front_shifted"] = raw, shifted


def still_water_errors(path, settle=0.5):
    from still_water_check import check
    rows, settled = check(path, settle)
    if not settled:
        raise ValueError(f"no snapshot after {settle:g} s")
    return ({"pressure_l2": max(r["l2"] for r in settled)},
            {"bottom_error": max((r["bottom_error"] for r in settled), key=abs),
             "max_disp_dx": max(r["max_disp"] for r in rows)})


def wave_maker_errors(path, U=0.8, h0=0.05):
    from wave_maker_bore import measure, piston_bore
    h1, W = piston_bore(U, h0)
    r = measure(path, h0=h0)
    if not (math.isfinite(r["h1"]) and math.isfinite(r["W"])):
        raise ValueError("no bore found over 0.2-0.3 s")
    return ({"h1_error": abs(r["h1"] / h1 - 1.0), "W_error": abs(r["W"] / W - 1.0)},
            {"h1": r["h1"], "W": r["W"]})


def dominant_frequency(t, s, band=(0.3, 1.0), step=1e-4):
    """The frequency in ``band`` whose least-squares fit a cos + b sin + c explains
    most of the signal (as tests/test_scenes.py measures it); returns (f, amplitude)."""
    ok = np.isfinite(s)
    t, s = t[ok], s[ok]
    best, best_f = -1.0, float("nan")
    for f in np.arange(band[0], band[1], step):
        m = np.column_stack([np.cos(2 * np.pi * f * t), np.sin(2 * np.pi * f * t),
                             np.ones_like(t)])
        coef, *_ = np.linalg.lstsq(m, s, rcond=None)
        explained = math.hypot(coef[0], coef[1])
        if explained > best:
            best, best_f = explained, float(f)
    return best_f, best


def sloshing_frequency(width=1.0, depth=0.15, g=9.81):
    """First natural frequency of a tank, linear theory: omega^2 = g k tanh(k h), k = pi / L."""
    k = math.pi / width
    return math.sqrt(g * k * math.tanh(k * depth)) / (2 * math.pi)


def sloshing_errors(path):
    from wave_gauge import gauge_history
    t, eta = gauge_history(path, [0.05, 0.95], moving=True)
    keep = t > 0.5
    # the first mode is antisymmetric: left minus right doubles it and cancels the even modes
    f, amplitude = dominant_frequency(t[keep], eta[keep, 0] - eta[keep, 1])
    return ({"f1_error": abs(f / sloshing_frequency() - 1.0)},
            {"f1_hz": f, "amplitude": amplitude})


def gravity_wave_errors(path, t=0.55):
    from gravity_wave_crests import analyse
    r = analyse(path, t)
    return ({"height_asymmetry": abs(r["height_asymmetry"])},
            {"crest_speed": 0.5 * (r["speed_left"] + r["speed_right"])})


def gravity_wave_finish(rows):
    """Crest speed error against the finest successful run of the same variant,
    and against the variant's converged speed (Richardson, three finest): there
    is no outside reference for the crest speed of this nonlinear wave."""
    for variant in {r["variant"] for r in rows}:
        ok = [r for r in rows if r["variant"] == variant and r["outcome"] == "ok"]
        if not ok:
            continue
        finest = min(ok, key=lambda r: r["dx"])
        for r in ok:
            r["speed_error"] = abs(r["crest_speed"] / finest["crest_speed"] - 1.0)
    # crests are found in bins of dx at 0.55 s and at the first snapshot after
    # 0.2 s: the speed resolves dx / 0.35 s
    scalar_numerics(rows, "crest_speed", None, "speed", resolution=lambda dx: dx / 0.35)


def still_water_finish(rows):
    """The observed order of the pressure error, from the two finest runs of a
    ladder of at least three halving dx (set on the ladder's rows). The
    model's converged answer is the outside reference itself (hydrostatic
    pressure, to the Tait law's 1e-4), so the error against it is the
    numerics' error."""
    for variant in dict.fromkeys(r["variant"] for r in rows):
        for r in rows:
            if r["variant"] == variant:
                r.pop("pressure_order", None)
        ok = halving_ladder(rows, variant, ["pressure_l2"])
        if ok and ok[-1]["pressure_l2"] > 0.0 and ok[-2]["pressure_l2"] > 0.0:
            p = math.log(ok[-2]["pressure_l2"] / ok[-1]["pressure_l2"]) / math.log(2.0)
            for r in ok:
                r["pressure_order"] = p


@dataclass
class Scene:
    settings: list
    errors: dict            # column -> axis label
    measured: list          # further measured values, not errors
    evaluate: object        # path -> (errors, measured)
    finish: object = None   # rows -> None: errors that need the whole ladder
    title: str = ""
    #: other codes on the same scene and machine: (label, error column, seconds
    #: (low, high), error), drawn as labelled points
    anchors: tuple = ()


#: The dam break in other codes, run on this machine with the scene's geometry,
#: the front measured by scripts/dam_break_front.py; whole-process wall times.
DAM_BREAK_ANCHORS = (
    ("DualSPHysics 5.4 CPU, 5 mm, 1 core", "front_rms_shifted", (41.0, 52.0), 0.200),
    ("DualSPHysics 5.4 CPU, 2.5 mm, 2 threads", "front_rms_shifted", (194.9, 194.9), 0.232),
    ("PySPH 1.0, 5 mm, 1 core", "front_rms_shifted", (35.9, 35.9), 0.185),
)


SCENES = {
    "dam_break": Scene(
        ["output.interval=0.005"],
        {"front_rms_raw": "front RMS error in Z, raw",
         "front_rms_shifted": "front RMS error in Z, after best time shift",
         "front_numerics": "front RMS in Z against the variant's converged front\n"
                           "(Richardson, three finest runs): the numerics' error"},
        ["shift_T", "pressure_noise", "front_order", "model_front_raw",
         "model_front_shifted"], dam_break_errors, finish=dam_break_finish,
        title="Dam break: surge front against Martin & Moyce (1952), T <= 3.3",
        anchors=DAM_BREAK_ANCHORS),
    "still_water": Scene(
        [],
        {"pressure_l2": "pressure L2 error against rho0 g (H - y), after 0.5 s"},
        ["bottom_error", "max_disp_dx", "pressure_order"], still_water_errors,
        finish=still_water_finish,
        title="Still water: hydrostatic pressure (the model's own answer: the "
              "numerics' error)"),
    "wave_maker": Scene(
        ["time.end=0.32"],
        {"h1_error": "|h1 / h1_piston - 1|", "W_error": "|W / W_piston - 1|",
         "h1_numerics": "|h1 / h1_converged - 1| (Richardson, three finest)",
         "W_numerics": "|W / W_converged - 1| (Richardson, three finest)"},
        ["h1", "W", "h1_order", "W_order", "h1_model", "W_model"], wave_maker_errors,
        finish=wave_maker_finish,
        title="Wave maker: bore against the piston solution (Stoker 1957)"),
    "sloshing": Scene(
        ["time.end=6", "output.interval=0.02", "motions.tank.kind=constant",
         "motions.tank.velocity=[0.1,0]", "motions.tank.duration=0.2"],
        {"f1_error": "|f1 / f1_linear - 1|",
         "f1_numerics": "|f1 / f1_converged - 1| (Richardson, three finest)"},
        ["f1_hz", "amplitude", "f1_order", "f1_model"], sloshing_errors,
        finish=sloshing_finish,
        title="Sloshing: first natural frequency against linear theory"),
    "gravity_wave": Scene(
        ["time.end=0.55"],
        {"height_asymmetry": "|left - right crest height| (m), t = 0.55 s",
         "speed_error": "|crest speed / finest run's - 1| (self-convergence)",
         "speed_numerics": "|crest speed / converged - 1| (Richardson, three finest)"},
        ["crest_speed", "speed_order"], gravity_wave_errors, finish=gravity_wave_finish,
        title="Gravity wave: symmetry; crest speed against the finest run "
              "(self-convergence)"),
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


# --------------------------------------------------------------------------- fits, table, plot

def fit_slope(x, y):
    """Least-squares slope of log y against log x over the points with x > 0,
    y > 0, both finite; None with fewer than 2 such points (or one x only)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    if ok.sum() < 2 or np.ptp(np.log(x[ok])) == 0:
        return None
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0])


def fits(rows, error):
    """Per variant: (observed order p against dx, slope against loop time), from the
    successful runs."""
    out = {}
    for variant in dict.fromkeys(r["variant"] for r in rows):
        ok = [r for r in rows if r["variant"] == variant and r["outcome"] == "ok"
              and r.get(error) is not None]
        out[variant] = (fit_slope([r["dx"] for r in ok], [r[error] for r in ok]),
                        fit_slope([r["loop_seconds"] for r in ok], [r[error] for r in ok]))
    return out


def fmt(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def columns(scene_name):
    scene = SCENES[scene_name]
    return RUN_COLUMNS + list(scene.errors) + scene.measured


def read_csv(path):
    """Rows of a table written by :func:`write_csv`, numbers as numbers, empty
    cells left out (as in rows the study makes)."""
    rows = []
    with open(path, newline="") as fh:
        for raw in csv.DictReader(fh):
            row = {}
            for k, v in raw.items():
                if v == "":
                    continue
                if k in ("ranks", "particles", "fluid_particles", "steps"):
                    row[k] = int(v)
                elif k in ("scene", "variant", "outcome"):
                    row[k] = v
                else:
                    try:
                        row[k] = float(v)
                    except ValueError:
                        row[k] = v
            rows.append(row)
    return rows


def merge_rows(old, new):
    """``old`` rows without those of the variants in ``new``, then ``new``, in
    the order the variants first appear."""
    replaced = {r["variant"] for r in new}
    kept = [r for r in old if r["variant"] not in replaced]
    order = list(dict.fromkeys([r["variant"] for r in kept] + [r["variant"] for r in new]))
    merged = kept + new
    return sorted(merged, key=lambda r: order.index(r["variant"]))


def write_csv(rows, path, scene_name):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        cols = columns(scene_name)
        w.writerow(cols)
        for r in rows:
            w.writerow([fmt(r.get(c)) for c in cols])


def table(rows, scene_name):
    cols = [c for c in columns(scene_name) if c not in ("scene", "outcome")] + ["outcome"]
    cells = [[fmt(r.get(c)) for c in cols] for r in rows]
    widths = [max([len(c)] + [len(row[k]) for row in cells]) for k, c in enumerate(cols)]
    lines = ["  ".join(c.rjust(w) for c, w in zip(cols, widths))]
    lines += ["  ".join(v.rjust(w) for v, w in zip(row, widths)) for row in cells]
    return "\n".join(lines)


def order_text(p):
    return "n/a" if p is None else f"{p:.2f}"


def plot(rows, path, scene_name):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    scene = SCENES[scene_name]
    errors = list(scene.errors)
    fig, axes = plt.subplots(1, len(errors), figsize=(6.2 * len(errors), 4.8), squeeze=False)
    markers = "osD^vP*X"
    variants = list(dict.fromkeys(r["variant"] for r in rows))
    for ax, error in zip(axes[0], errors):
        slopes = fits(rows, error)
        plotted = 0
        for k, variant in enumerate(variants):
            ok = sorted((r for r in rows if r["variant"] == variant and r["outcome"] == "ok"
                         and r.get(error) is not None and r[error] > 0
                         and r["loop_seconds"] > 0), key=lambda r: -r["dx"])
            p, q = slopes[variant]
            label = f"{variant}: p = {order_text(p)}, slope vs time = {order_text(q)}"
            if not ok:
                ax.plot([], [], marker=markers[k % len(markers)], ls="-", label=label + " (no points)")
                continue
            t = [r["loop_seconds"] for r in ok]
            e = [r[error] for r in ok]
            line, = ax.plot(t, e, marker=markers[k % len(markers)], ls="-", label=label)
            plotted += len(ok)
            for r in ok:
                ax.annotate(f"{r['dx']:g}", (r["loop_seconds"], r[error]),
                            textcoords="offset points", xytext=(4, 4), fontsize=7,
                            color=line.get_color())
        for label, column, (low, high), value in scene.anchors:
            if column != error:
                continue
            mid = math.sqrt(low * high)
            ax.errorbar([mid], [value], xerr=[[mid - low], [high - mid]], fmt="k*", ms=9,
                        capsize=3, label=f"{label} (whole run)")
            ax.annotate(label.split(",")[0], (mid, value), textcoords="offset points",
                        xytext=(5, -10), fontsize=7)
            plotted += 1
        if plotted:
            ax.set_xscale("log")
            ax.set_yscale("log")
        else:
            ax.text(0.5, 0.5, "no successful run with an error > 0", ha="center",
                    transform=ax.transAxes)
        ax.set_xlabel("loop wall time (s, first step excluded)")
        ax.set_ylabel(scene.errors[error])
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, title="p: slope of log error vs log dx", title_fontsize=7)
    ranks = {r["ranks"] for r in rows}
    title = f"{scene.title}; points labelled with dx (m); ranks {'/'.join(map(str, sorted(ranks)))}"
    # one line per ~11 characters per inch of figure, so a one-panel title is not clipped
    fig.suptitle(textwrap.fill(title, width=int(11 * 6.2 * len(errors))), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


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
