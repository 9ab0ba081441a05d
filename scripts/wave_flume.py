#!/usr/bin/env python
"""Wave flume: waves at the gauges against the paddle's target and theory.

    python scripts/wave_flume.py RUN.h5 [RUN2.h5 ...] [--csv flume.csv] [--plot flume.png]

For each run of cases/wave_flume.yaml (any dx, any zone): per gauge the mean
height, period, crest and trough of the zero up-crossing waves of the steady
train against the target H, T and the second-order Stokes crest and trough;
the incident wave's height along the flume with the reflection taken out
(Goda & Suzuki 1976 on each pair of neighbouring G gauges: rows of kind
"incident"), its decay per wavelength and the height it extrapolates to at
the paddle; the decay of the gauges' own heights (which mixes the partial
standing wave of the reflection into it); the reflection coefficient from R1
and R2; the mass kept and the run time.
"""

import argparse
import csv
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402

from parsph.io import read_attrs, read_probes  # noqa: E402
from parsph.measure import wave_flume  # noqa: E402


def rows(path, r):
    par = read_attrs(path, "parameters")
    summary = read_attrs(path, "summary")
    mass = float(summary["mass_final"]) / float(summary["mass_initial"]) - 1.0
    base = dict(run=Path(path).name, dx=float(par["dx"]), H_dx=r["H"] / float(par["dx"]),
                reflection=r.get("reflection"), decay_per_L=r["decay_per_wavelength"],
                crossing_decay_per_L=r["crossing_decay_per_wavelength"],
                incident_at_paddle=r["incident_at_paddle"], target_height=r["H"],
                wave_number=r["wave_number"], wave_number_linear=2 * math.pi / r["L"],
                mass_change=mass, seconds=float(summary["wall_seconds"]))
    nan = float("nan")
    for pair in r["along"]:
        yield dict(base, kind="incident", gauge="-".join(pair["gauges"]), x=pair["x"],
                   height=pair["incident"], height_error=pair["incident"] / r["H"] - 1.0,
                   period=nan, period_error=nan, crest=nan, crest_theory=r["crest_theory"],
                   trough=nan, trough_theory=r["trough_theory"], waves=0,
                   pair_reflection=pair["reflection"])
    for name, g in r["gauges"].items():
        yield dict(base, kind="gauge", gauge=name, x=g["x"], height=g["height"],
                   height_error=g["height"] / r["H"] - 1.0, period=g["period"],
                   period_error=g["period"] / r["T"] - 1.0, crest=g["crest"],
                   crest_theory=r["crest_theory"], trough=g["trough"],
                   trough_theory=r["trough_theory"], waves=g["waves"], pair_reflection=nan)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--csv", help="table (default: wave_flume.csv beside the first run)")
    ap.add_argument("--plot", help="figure (default: wave_flume.png beside the first run)")
    args = ap.parse_args()
    measured = {path: wave_flume(path) for path in args.runs}
    table = [row for path in args.runs for row in rows(path, measured[path])]
    print(f"{'run':24s} {'gauge':7s} {'x':>5s} {'H/dx':>5s} {'height':>7s} {'err':>7s} "
          f"{'period':>7s} {'crest':>6s} {'(th)':>6s} {'trough':>6s} {'(th)':>6s} {'Kr':>6s} "
          f"{'decay/L':>8s} {'mass':>9s} {'s':>7s}")
    for r in table:
        print(f"{r['run']:24s} {r['gauge']:7s} {r['x']:5.2f} {r['H_dx']:5.1f} "
              f"{r['height']:7.4f} {r['height_error']:+7.3f} {r['period']:7.4f} "
              f"{r['crest']:6.4f} {r['crest_theory']:6.4f} {r['trough']:6.4f} "
              f"{r['trough_theory']:6.4f} {r['reflection'] or float('nan'):6.3f} "
              f"{r['decay_per_L']:+8.4f} {r['mass_change']:+9.2e} {r['seconds']:7.1f}")
    print("incident wave at the paddle (x = 0), extrapolated from the incident pairs; decay "
          "per L (incident; gauges' own heights); the train's k against linear theory's:")
    for r in table:
        if r["gauge"] == "G1":
            print(f"  {r['run']:24s} {r['incident_at_paddle']:.4f} m "
                  f"({r['incident_at_paddle'] / r['target_height'] - 1:+.3f}), "
                  f"{r['decay_per_L']:.4f}; {r['crossing_decay_per_L']:+.4f}; "
                  f"k {r['wave_number'] / r['wave_number_linear'] - 1:+.4f}")
    out = args.csv or str(Path(args.runs[0]).with_name("wave_flume.csv"))
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    print(out)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(args.runs) + 1, 1, figsize=(8, 2.6 * (len(args.runs) + 1)),
                             squeeze=False)
    along = axes[-1, 0]
    for k, path in enumerate(args.runs):
        m = measured[path]
        colour = f"C{k}"
        g = [(v["x"], v["height"]) for n, v in m["gauges"].items() if n.startswith("G")]
        along.plot(*zip(*[(x, h / m["H"]) for x, h in g]), "o", color=colour, ms=4,
                   label=f"{Path(path).name}: gauges")
        if m["along"]:
            along.plot([p["x"] for p in m["along"]], [p["incident"] / m["H"] for p in m["along"]],
                       "s", mfc="none", color=colour, ms=6, label="incident (pairs)")
            xs = np.linspace(0.0, max(x for x, _ in g), 50)
            trend = m["incident_at_paddle"] / m["H"] * np.exp(-m["incident_decay_rate"] * xs)
            along.plot(xs, trend, "-", color=colour, lw=0.8)
    along.axhline(1.0, color="k", lw=0.6)
    along.set_xlabel("x, m")
    along.set_ylabel("height / H")
    along.legend(fontsize=6, ncol=2, loc="lower left")
    for ax, path in zip(axes[:-1, 0], args.runs):
        probes = read_probes(path)
        d = measured[path]["d"]
        for name in ("G1", "G3", "G5"):
            if name in probes:
                ax.plot(probes["time"], probes[name] - d, lw=0.8, label=name)
        ax.set_ylabel("elevation, m")
        ax.set_title(Path(path).name, fontsize=9)
        ax.legend(fontsize=7, loc="upper left")
    axes[-2, 0].set_xlabel("t, s")
    fig.tight_layout()
    plot = args.plot or str(Path(args.runs[0]).with_name("wave_flume.png"))
    fig.savefig(plot, dpi=110)
    print(plot)


if __name__ == "__main__":
    sys.exit(main())
