"""The laminar viscous term (Morris et al. 1997) against the Laplacian it stands for."""

import math

import numpy as np
import pytest

from lattice import lattice, lattice_rates
from parsph.kernels import records
from parsph.kernels.pairs import FLUID_PAIRS, STANDARD, WALL_PAIRS
from parsph.kernels.smoothing import CUBIC_SPLINE, SUPPORT, WENDLAND_C2

NU = 1.0e-3     # m^2/s
RHO0 = 1000.0


def shear_rates(kernel, h_factor, nu, wall_nu=0.0, mode=FLUID_PAIRS, dx=0.005, k=2 * math.pi / 0.2):
    """Rates on a square lattice in still pressure (rho = rho0, no gravity, no
    artificial viscosity) with u_x = sin(k y), u_y = 0; returns (y, a_x) of the
    particles further than 2h from the lattice's edges."""
    n = 60
    pos = lattice(n, dx)
    vel = np.column_stack([np.sin(k * pos[:, 1]), np.zeros(len(pos))])
    m = len(pos)
    h = h_factor * dx
    eos = records.Tait(RHO0, 20.0, 7.0, RHO0 * 400.0 / 7.0)
    visc = records.Viscosity(0.0, 0.0, False, nu, wall_nu)
    flow = records.Flow((0.0, 0.0), 0.0, RHO0 / 400.0, STANDARD, RHO0, 0.0)
    _, acc = lattice_rates(pos, vel, np.full(m, RHO0), np.full(m, RHO0 * dx * dx), kernel, h,
                           eos, visc, flow, mode)
    edge = SUPPORT * h
    inner = ((pos > edge) & (pos < n * dx - edge)).all(axis=1)
    return pos[inner, 1], acc[inner, 0], k


@pytest.mark.parametrize("kernel,h_factor", [(CUBIC_SPLINE, 1.3), (WENDLAND_C2, 2.0)],
                         ids=["cubic_spline", "wendland_c2"])
def test_laminar_term_is_nu_times_the_laplacian(kernel, h_factor):
    y, ax, k = shear_rates(kernel, h_factor, NU)
    exact = -NU * k * k * np.sin(k * y)       # nu d^2 u / dy^2
    peak = NU * k * k
    err = np.abs(ax - exact).max() / peak
    print(f"largest error {err:.4f} of nu k^2")
    # the operator's error is O((k h)^2) (k h = 0.20 and 0.31 here) on a lattice
    assert err < 0.05


def test_laminar_term_is_off_at_zero_viscosity_and_in_free_slip_wall_pairs():
    _, ax, _ = shear_rates(CUBIC_SPLINE, 1.3, 0.0)
    assert np.abs(ax).max() < 1e-12            # the pressure is uniform: nothing else acts
    # with wall pairs (added to zeros here) free slip adds no drag, no slip does
    _, ax_free, _ = shear_rates(CUBIC_SPLINE, 1.3, NU, wall_nu=0.0, mode=WALL_PAIRS)
    _, ax_drag, _ = shear_rates(CUBIC_SPLINE, 1.3, NU, wall_nu=NU, mode=WALL_PAIRS)
    assert np.abs(ax_free).max() == 0.0 and np.abs(ax_drag).max() > 0.1 * NU


CHANNEL = """
name: channel
time: {end: 0.04}
particles: {dx: 0.005}
physics: {alpha: 0.0, viscosity: 0.01, depth: 0.1}
boundary: {method: dummy, slip: no_slip}
walls:
  - {name: floor, start: [0.0, 0.0], end: [0.6, 0.0]}
  - {name: lid, start: [0.6, 0.1], end: [0.0, 0.1]}
  - {name: left wall, start: [0.0, 0.0], end: [0.0, 0.1]}
  - {name: right wall, start: [0.6, 0.0], end: [0.6, 0.1]}
fluid:
  - {name: water, x: [0.0, 0.6], y: [0.0, 0.1]}
output: {interval: 0.01}
"""

#: runs CASE into OUT (overrides after them) with the water set moving as
#: u_x = U sin(2 pi y / H) at t = 0
SHEARED_START = """
import math, sys
from parsph.config import load_case
from parsph.simulation import Simulation
case = load_case(sys.argv[1], sys.argv[3:])
sim = Simulation(case, output=sys.argv[2], log=lambda *a: None)
n = sim.fluid.n_owned
sim.fluid.vel[:n, 0] = 0.1 * np.sin(2 * math.pi * sim.fluid.pos[:n, 1] / 0.1)
sim.run()
"""


def shear_amplitudes(tmp_path, slip):
    """u_x's sin(2 pi y / H) amplitude (relative) at the snapshots, from the water
    between x = 0.2 and 0.4 m (two channel heights from the ends)."""
    import subprocess
    import sys
    from parsph.io import read_snapshot, snapshot_names
    case, script, out = tmp_path / "channel.yaml", tmp_path / "start.py", tmp_path / f"{slip}.h5"
    case.write_text(CHANNEL)
    script.write_text("import numpy as np\n" + SHEARED_START)
    r = subprocess.run([sys.executable, str(script), str(case), str(out), f"boundary.slip={slip}"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    times, amplitudes = [], []
    for name in snapshot_names(out):
        s = read_snapshot(out, name)
        mid = (s["kind"] == 0) & (s["position"][:, 0] > 0.2) & (s["position"][:, 0] < 0.4)
        mode = np.sin(2 * math.pi * s["position"][mid, 1] / 0.1)
        times.append(s["time"])
        amplitudes.append(np.sum(s["velocity"][mid, 0] * mode) / np.sum(mode * mode) / 0.1)
    return np.array(times), np.array(amplitudes)


def test_no_slip_channel_shear_decays_at_the_viscous_rate(tmp_path):
    # u = U sin(k y), k = 2 pi / H, between walls at y = 0 and H with no slip is
    # an eigenmode of the diffusion equation: it decays as exp(-nu k^2 t) and has
    # no net flow (the end walls do not stop it). Re = U H / nu = 1.
    t, a = shear_amplitudes(tmp_path, "no_slip")
    rate = -np.polyfit(t, np.log(a), 1)[0]
    theory = 0.01 * (2 * math.pi / 0.1) ** 2       # 39.5 / s
    print(f"decay rate {rate:.2f} / s, theory {theory:.2f} / s; amplitudes {np.round(a, 4)}")
    # within 10%: the no-slip plane sits within half a wall-particle spacing of the
    # wall line, which moves the rate by up to 2 dx / H = 10%
    assert rate == pytest.approx(theory, rel=0.10)
    # free slip lets the water slide along the walls: the mode decays much less
    _, a_free = shear_amplitudes(tmp_path, "free")
    assert a_free[-1] > 1.5 * a[-1]
