"""Where the energy goes (parsph.energy_terms, scripts/energy_terms.py): the
terms' work adds up to the run's energy change, the pressure sums of the seed
paper do no net work (their pairs are antisymmetric), a term switched off does
none, the Riemann solver's dissipation sits in the pressure sums, the run goes
on bit for bit with the diagnostic, and 2 ranks give the serial terms; and the
standing wave's fit (parsph.waves.damped_oscillation) on a made-up record."""

import math
import os
import re
import shutil
import sys

import numpy as np
import pytest

from conftest import CASES, ROOT
from parsph import launch
from parsph.config import load_case
from parsph.energy_terms import TERMS, EnergyTerms
from parsph.simulation import Simulation
from parsph.waves import damped_oscillation

#: the standing wave at 4 cm with every term on: the cubic spline at h = 1.3 dx,
#: Monaghan's viscosity, density diffusion and dummy walls
COARSE = ["particles.dx=0.04", "output.interval=10", "particles.kernel=cubic_spline",
          "particles.h_factor=1.3", "physics.alpha=0.01", "physics.density_diffusion=0.1",
          "boundary.method=dummy"]


def run(tmp_path, sets, every=1, with_terms=True, name="run"):
    case = load_case(CASES / "standing_wave.yaml", COARSE + sets)
    sim = Simulation(case, output=tmp_path / f"{name}.h5", overwrite=True,
                     log=lambda *a, **k: None)
    terms = EnergyTerms(sim, every) if with_terms else None
    if terms is not None:
        sim.hooks.append(terms)
    summary = sim.run()
    return sim, terms, summary.energy_final - summary.energy_initial


def test_the_terms_add_up_to_the_energy_change(tmp_path):
    """Sampled every step, the terms' sum is the run's energy change to 0.5%
    (the rectangle rule's error: measured 0.02% over 1 s); the seed paper's
    pressure sums do no net work (1e-9 of the change); no zones, no work."""
    _, terms, change = run(tmp_path, ["time.end=1.0"])
    e = terms.energy
    assert change < 0.0
    assert sum(e.values()) == pytest.approx(change, rel=5e-3)
    assert abs(e["pressure"]) < 1e-9 * abs(change)
    assert e["damping"] == 0.0
    for name in ("walls", "viscosity", "diffusion"):
        assert e[name] < 0.0, name   # each dissipates here


def test_a_term_switched_off_does_no_work_and_riemann_dissipates_in_the_pressure(tmp_path):
    _, terms, _ = run(tmp_path, ["time.end=0.5", "physics.alpha=0",
                                 "physics.density_diffusion=0"], name="off")
    assert terms.energy["viscosity"] == 0.0 and terms.energy["diffusion"] == 0.0
    _, terms, change = run(tmp_path, ["time.end=0.5", "physics.formulation=riemann",
                                      "physics.density_diffusion=0"], name="riemann")
    assert terms.energy["viscosity"] == 0.0
    assert terms.energy["pressure"] < 0.0
    assert sum(terms.energy.values()) == pytest.approx(change, rel=2e-2)


@pytest.mark.parametrize("scheme", ["kick_drift_kick", "predictor_corrector"])
def test_the_run_goes_on_bit_for_bit_with_the_diagnostic(tmp_path, scheme):
    sets = ["time.end=0.3", f"time.scheme={scheme}"]
    a, _, _ = run(tmp_path, sets, every=3, name="with")
    b, _, _ = run(tmp_path, sets, with_terms=False, name="without")
    order_a, order_b = np.argsort(a.fluid.ids[:a.fluid.n_owned]), np.argsort(
        b.fluid.ids[:b.fluid.n_owned])
    for field in ("pos", "vel", "rho"):
        assert np.array_equal(getattr(a.fluid, field)[order_a], getattr(b.fluid, field)[order_b])
    assert a.step == b.step


@pytest.mark.mpi
def test_two_ranks_give_the_serial_terms(tmp_path):
    if shutil.which("mpirun") is None:
        pytest.skip("no mpirun")
    script = str(ROOT / "scripts" / "energy_terms.py")
    found = []
    for ranks in (1, 2):
        out = tmp_path / f"r{ranks}.h5"
        r = launch.run([script, str(CASES / "standing_wave.yaml"), "--every", "2",
                        "--output", str(out)] + [a for s in COARSE + ["time.end=0.3"]
                                                 for a in ("--set", s)],
                       ranks=ranks, timeout=600, env=dict(os.environ, NUMBA_NUM_THREADS="1"))
        assert r.returncode == 0, r.stderr
        found.append({m[0]: float(m[1]) for m in re.findall(r"^\s+(\w+)\s+([-+0-9.e]+) J",
                                                              r.stdout, re.M)})
    assert set(found[0]) == set(TERMS) | {"sum"}
    for name in ("walls", "viscosity", "diffusion", "sum"):
        # the same states (bit for bit); the ranks' shares summed in another order
        assert found[1][name] == pytest.approx(found[0][name], rel=1e-3), name


def test_the_fit_of_a_damped_oscillation_finds_its_rate_and_period():
    t = np.arange(0.0, 12.0, 0.01)
    noise = np.random.default_rng(3).standard_normal(len(t))
    eta = 0.4 + 0.03 * np.exp(-0.17 * t) * np.cos(4.3 * t + 0.7) + 0.002 * noise
    omega, rate, amplitude, mean, rms = damped_oscillation(t, eta, 4.49)
    assert omega == pytest.approx(4.3, rel=2e-3)
    assert rate == pytest.approx(0.17, abs=0.01)
    assert amplitude == pytest.approx(0.03, rel=0.03)
    assert mean == pytest.approx(0.4, abs=1e-3)
    assert rms == pytest.approx(0.002, rel=0.1)
