#!/usr/bin/env python
"""The wall-impact case (cases/wall_impact.yaml, Lobovsky et al. 2014, H = 0.3 m)
in DualSPHysics 5.4, to compare the two codes on the same scene, spacing and
cores.

    python scripts/dualsphysics_wall_impact.py run DP THREADS OUTDIR [--tmax T]
    python scripts/wall_impact.py RUN.h5 --dualsphysics OUTDIR:THREADS

``run`` writes the case's definition (``wall_impact_Def.xml``) into OUTDIR, runs
GenCase and the solver there (the binaries of the DualSPHysics anchor, unpacked
by its ``bin.sh``, or ``$DSPH_BIN``), and converts the solver's pressure gauges
into ``probes.csv`` (t in s, S1-S4 in Pa at the wall face and at the standoff
DualSPHysics advises for its walls). ``scripts/wall_impact.py --dualsphysics``
measures that file as it measures a parsph run.

The scene is parsph's case: a column 0.6 x 0.3 m against the left wall of a
tank 1.61 m long and 0.6 m high (open top), sensors on the downstream wall at
z = 3, 15, 30 and 80 mm. The wall faces lie half-way between the first layer
of wall particles and the first layer of water, as in parsph: water particles
from dp / 2 off each face, wall particles from dp / 2 behind it, in 4 layers
(2h = 4 dp, the layers parsph's dynamic walls get).

DualSPHysics' settings are its usual ones for this flow (those of the anchor's
SPHERIC Test 2): DBC walls (the dynamic boundary of Crespo et al. 2007, which
parsph's dynamic walls follow), Symplectic, Wendland with h = 2 dp,
artificial viscosity alpha 0.01, Fourtakas density diffusion 0.1, coefsound
20, CFL 0.2. Pressure comes from its mesh gauges: the kernel-corrected density
of the fluid at a point (fluid particles only, as parsph's probes), through
the run's equation of state. DBC walls keep the water about h off them, so
DualSPHysics' documentation advises reading at 1.5 h off the wall
(``--standoff``); the face's reading is also written.
"""

from __future__ import annotations

import argparse
import csv
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ANCHOR = Path(__file__).resolve().parents[2] / "shared" / "anchors" / "dualsphysics"
SENSORS = {"S1": 0.003, "S2": 0.015, "S3": 0.03, "S4": 0.08}
TANK = (1.61, 0.6)          # length, height (m)
COLUMN = (0.6, 0.3)         # length, height (m)
LAYERS = 4
GAUGE_DT = 0.0005           # s, parsph's case: probes.interval
STANDOFF_STEPS = 7          # the standoffs 0, dp / 2, ..., 3 dp (1.5 h with h = 2 dp)
GRAVITY, RHO0 = 9.81, 1000.0
#: the solver's parameters (TimeMax: the run's end time, set per run)
PARAMETERS = {
    "SavePosDouble": 0, "Boundary": 1, "StepAlgorithm": 2, "Kernel": 2,
    "ViscoTreatment": 1, "Visco": 0.01, "ViscoBoundFactor": 1, "DensityDT": 2,
    "DensityDTvalue": 0.1, "Shifting": 0, "RigidAlgorithm": 1, "FtPause": 0.0,
    "CoefDtMin": 0.05, "DtIni": 0, "DtMin": 0, "DtFixed": 0, "DtFixedFile": "NONE",
    "DtAllParticles": 0, "TimeMax": None, "TimeOut": 0.02, "RhopOutMin": 700, "RhopOutMax": 1300,
    "MinFluidStop": 0}


def _box(x0, z0, x1, z1, fill="solid") -> str:
    """A GenCase box through the particle centres x0..x1, z0..z1 (2D: y spans
    the plane)."""
    return (f'<drawbox><boxfill>{fill}</boxfill><point x="{x0:.6g}" y="-1" z="{z0:.6g}" />'
            f'<size x="{x1 - x0:.6g}" y="2" z="{z1 - z0:.6g}" /></drawbox>')


def definition(dp: float, tmax: float) -> str:
    """The case's GenCase definition at spacing dp (m)."""
    length, height = TANK
    half = 0.5 * dp
    outer = half + (LAYERS - 1) * dp          # the outermost layer's centre behind a face
    if any(abs(round(size / dp) * dp - size) > 1e-9 for size in TANK + COLUMN):
        raise ValueError(f"dp = {dp} m does not divide the tank and the column")
    # the lattice: points at dp / 2 + k dp, so the faces x = 0, x = 1.61, z = 0 lie
    # half-way between wall and water
    ref = -outer
    gauges = []
    for name, z in SENSORS.items():
        gauges.append(
            f'<mesh name="{name}"><point x="{length:.6g}" y="0" z="{z:.6g}" />'
            '<vec1 x="0" y="0" z="1" /><vec2 x="-1" y="0" z="0" />'
            f'<size1 length="0" distpt="{dp:.6g}" />'
            f'<size2 length="{(STANDOFF_STEPS - 1) * half:.6g}" distpt="{half:.6g}" />'
            '<outputdata value="rhop" /><outputfmt value="csv" />'
            '<kclimit value="0.1" /><kcdummy value="0" /></mesh>')
    params = PARAMETERS | {"TimeMax": tmax}   # (in its place: a dict keeps its keys' order)
    lines = "\n".join(f'            <parameter key="{k}" value="{v}" />' for k, v in params.items())
    return f"""<?xml version="1.0" encoding="UTF-8" ?>
<!-- Lobovsky et al. (2014), H = 0.3 m, 2D: parsph's cases/wall_impact.yaml for DualSPHysics 5.4,
     written by parsph's scripts/dualsphysics_wall_impact.py (dp = {dp:g} m, h = 2 dp, {LAYERS} wall layers). -->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-{GRAVITY:g}" />
            <rhop0 value="{RHO0:g}" />
            <rhopgradient value="2" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <hdp value="2" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="{dp:.6g}">
                <pointref x="{ref:.6g}" y="0" z="{ref:.6g}" />
                <pointmin x="{ref - dp:.6g}" y="0" z="{ref - dp:.6g}" />
                <pointmax x="{length + outer + dp:.6g}" y="0" z="{1.5 * height:.6g}" />
            </definition>
            <commands>
                <mainlist>
                    <setdrawmode mode="full" />
                    <setmkbound mk="0" />
                    {_box(-outer, -outer, length + outer, height - half)}
                    <setmkvoid />
                    {_box(half, half, length - half, height + outer)}
                    <setmkfluid mk="0" />
                    {_box(half, half, COLUMN[0] - half, COLUMN[1] - half)}
                </mainlist>
            </commands>
        </geometry>
    </casedef>
    <execution>
        <special>
            <gauges>
                <default>
                    <savevtkpart value="false" />
                    <computedt value="{GAUGE_DT:g}" />
                    <output value="true" />
                    <outputdt value="0" />
                </default>
                {"".join(gauges)}
            </gauges>
        </special>
        <parameters>
{lines}
            <simulationdomain>
                <posmin x="default" y="default" z="default" />
                <posmax x="default" y="default" z="default + 50%" />
            </simulationdomain>
        </parameters>
    </execution>
</case>
"""


def binaries() -> Path:
    """The folder of GenCase and the solver: $DSPH_BIN, else the anchor's cache
    (unpacked by its bin.sh)."""
    if os.environ.get("DSPH_BIN"):
        return Path(os.environ["DSPH_BIN"])
    if not (ANCHOR / "bin.sh").is_file():
        sys.exit(f"no DualSPHysics: {ANCHOR / 'bin.sh'} is missing; set DSPH_BIN to the folder "
                 "of GenCase_linux64 and DualSPHysics5.4CPU_linux64")
    out = subprocess.run(["bash", "-c", f'source "{ANCHOR / "bin.sh"}" && echo "$BIN"'],
                         check=True, capture_output=True, text=True)
    return Path(out.stdout.strip())


def run(dp: float, threads: int, outdir: Path, tmax: float) -> None:
    outdir.mkdir(parents=True, exist_ok=True)
    if any(outdir.iterdir()):
        sys.exit(f"{outdir} is not empty; give a new or empty folder")
    bin_dir = binaries()
    env = dict(os.environ, LD_LIBRARY_PATH=f"{bin_dir}:{os.environ.get('LD_LIBRARY_PATH', '')}")
    (outdir / "wall_impact_Def.xml").write_text(definition(dp, tmax))
    with open(outdir / "gencase_stdout.log", "w") as log:
        subprocess.run([str(bin_dir / "GenCase_linux64"), str(outdir / "wall_impact_Def"),
                        str(outdir / "wall_impact"), "-save:all"], check=True, stdout=log,
                       stderr=subprocess.STDOUT, env=env)
    start = time.perf_counter()
    with open(outdir / "solver_stdout.log", "w") as log:
        subprocess.run([str(bin_dir / "DualSPHysics5.4CPU_linux64"), str(outdir / "wall_impact"),
                        str(outdir), f"-ompthreads:{threads}", "-svres:1", f"-tmax:{tmax:g}"],
                       check=True, stdout=log, stderr=subprocess.STDOUT, env=env)
    seconds = time.perf_counter() - start
    (outdir / "wall_seconds.txt").write_text(f"{seconds:.3f}\n")
    write_probes(outdir)
    print(f"{outdir}: {seconds:.1f} s on {threads} thread{'s' * (threads > 1)}; "
          f"{outdir / 'probes.csv'}")


def constants(outdir: Path) -> dict:
    """The equation of state and spacing the solver printed in Run.out."""
    text = (outdir / "Run.out").read_text(errors="replace")
    out = {}
    for key in ("Dp", "KernelH", "CteB", "Gamma", "RhopZero", "Cs0"):
        m = re.search(rf"^{key}=([-+0-9.eE]+)", text, re.M)
        if m:
            out[key] = float(m.group(1))
    missing = {"Dp", "KernelH", "CteB", "Gamma", "RhopZero"} - set(out)
    if missing:
        sys.exit(f"{outdir / 'Run.out'}: {', '.join(sorted(missing))} not found")
    return out


def read_mesh(path: Path):
    """A mesh gauge's CSV: times (K,) and densities (K, standoffs)."""
    lines = path.read_text().splitlines()
    rows = [[float(v) for v in ln.split(";") if v.strip()] for ln in lines[3:] if ln.strip()]
    data = np.array(rows)
    return data[:, 0], data[:, 1:]


def write_probes(outdir: Path, standoff_h: float = 1.5) -> Path:
    """probes.csv: t (s) and per sensor the pressure (Pa) at the face (``S1``..)
    and at standoff_h h off it (``S1_standoff``..); 0 density (no fluid at the
    point) gives NaN, as parsph's probes do."""
    c = constants(outdir)
    k_off = round(standoff_h * c["KernelH"] / (0.5 * c["Dp"]))
    cols, t = {}, None
    for name in SENSORS:
        tm, rho = read_mesh(outdir / f"GaugesMesh_{name}_Rhop.csv")
        if rho.shape[1] <= k_off:
            sys.exit(f"{name}: {rho.shape[1]} standoffs, not {k_off + 1}")
        t = tm if t is None else t
        for key, k in ((name, 0), (f"{name}_standoff", k_off)):
            r = rho[:, k]
            cols[key] = np.where(r > 0, c["CteB"] * ((np.where(r > 0, r, c["RhopZero"])
                                                      / c["RhopZero"]) ** c["Gamma"] - 1.0), np.nan)
    path = outdir / "probes.csv"
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["t_s"] + list(cols))
        for i in range(len(t)):
            w.writerow([f"{t[i]:.6g}"] + [f"{cols[k][i]:.6g}" for k in cols])
    return path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="write the case, run GenCase and the solver, write probes.csv")
    r.add_argument("dp", type=float, help="particle spacing (m): 0.01, 0.005, 0.0025")
    r.add_argument("threads", type=int, help="OpenMP threads of the solver")
    r.add_argument("outdir", type=Path)
    r.add_argument("--tmax", type=float, default=1.25, help="end time (s), the case's 1.25")
    p = sub.add_parser("probes", help="(re)write probes.csv of a finished run")
    p.add_argument("outdir", type=Path)
    args = ap.parse_args(argv)
    if args.command == "run":
        if args.threads < 1:
            ap.error("threads must be at least 1")
        run(args.dp, args.threads, args.outdir, args.tmax)
    else:
        print(write_probes(args.outdir))
    return 0


if __name__ == "__main__":
    sys.exit(main())
