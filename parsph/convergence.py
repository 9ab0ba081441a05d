"""Convergence over a ladder of particle spacings: observed orders, Richardson
estimates of the converged answer, and the study's per-scene finishing.

Rows are the error-against-run-time study's (scripts/study.py): one mapping per
run with its ``variant``, ``dx``, ``outcome`` (``"ok"`` for a run that was
measured), ``loop_seconds`` and the scene's measured values
(:mod:`parsph.measure`). The ``*_finish`` functions set, on the rows of each
variant, the errors that need the whole ladder.
"""

from __future__ import annotations

import math

import numpy as np

from .analysis import front_errors, read_reference
from .measure import T_MAX, piston_bore, sloshing_frequency

# --------------------------------------------------------------------------- numerics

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


# --------------------------------------------------------------------------- scenes

def wave_maker_finish(rows):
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
