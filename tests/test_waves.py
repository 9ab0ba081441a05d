"""Wave flumes: the wave record analysis against signals made from theory
(second-order Stokes waves, incident and reflected trains), the damping zone's
relaxation and energy, and the case rules of damping zones."""

import math
import os
import shutil

import h5py
import numpy as np
import pytest

from conftest import CASES
from parsph import launch
from parsph.measure import wave_flume
from parsph.config import CaseError, load_case
from parsph.kernels.damping import relax_velocities
from parsph.motion import wave_number
from parsph.waves import (decay_per_wavelength, exponential_trend, incident_along,
                          incident_reflected, train_wave_number, stokes_second_amplitude,
                          whole_periods, zero_up_crossing)

H, T, D, G = 0.08, 1.4, 0.4, 9.81
K = wave_number(2 * math.pi / T, D, G)


def stokes(t, x, height=H, k=K, phase=0.0):
    theta = k * x - 2 * math.pi / T * t + phase
    return height / 2 * np.cos(theta) + stokes_second_amplitude(height, k, D) * np.cos(2 * theta)


def test_zero_crossings_of_a_stokes_wave_give_its_height_period_and_crest():
    t = np.arange(0.0, 14.0, 0.02)
    heights, periods, crests, troughs = zero_up_crossing(t, stokes(t, 3.0))
    a2 = stokes_second_amplitude(H, K, D)
    # by hand: k = 2.626 /m, kd = 1.050, cosh kd = 1.604, cosh 2kd = 4.144,
    # sinh^3 kd = 1.972: a2 = 2.626 0.08^2 / 16 1.604 6.144 / 1.972 = 5.25 mm,
    # the crest 45.2 mm high, the trough 34.8 mm deep
    assert a2 == pytest.approx(0.00525, rel=0.01)
    assert len(heights) == 9
    # sampled every 0.02 s (1/70 T): the crest is caught within cos(pi / 70)
    np.testing.assert_allclose(heights, H, rtol=2e-3)
    np.testing.assert_allclose(periods, T, rtol=1e-3)
    np.testing.assert_allclose(crests, H / 2 + a2, rtol=3e-3)
    np.testing.assert_allclose(-troughs, H / 2 - a2, rtol=3e-3)


@pytest.mark.parametrize("reflection", [0.0, 0.1, 0.4])
def test_two_gauges_separate_incident_and_reflected_waves(reflection):
    # linear trains: incident of amplitude H / 2 towards +x, reflected towards -x
    # with its own phase; gauges 0.6 m apart (a quarter wavelength)
    t = np.arange(0.0, 20.0 * T, 0.02)
    w = 2 * math.pi / T
    def eta(x):
        return (H / 2 * np.cos(w * t - K * x)
                + reflection * H / 2 * np.cos(w * t + K * x + 0.7))
    use = whole_periods(t, 2.0, t[-1], T)
    a_i, a_r, kr = incident_reflected(t[use], eta(4.3)[use], eta(4.9)[use], 0.6, K, T)
    assert a_i == pytest.approx(H / 2, rel=1e-3)
    assert kr == pytest.approx(reflection, abs=1e-3)


def test_incident_along_a_flume_takes_the_reflection_out_of_a_decaying_train():
    # an incident train decaying as exp(-alpha x) and a reflected one of a tenth
    # of its height, decaying the other way, at six gauges a metre apart: each
    # gauge's own height swings with the partial standing wave, the pairs read
    # the incident height at their mid-points, and the exponential through
    # them gives back alpha and the height at x = 0. Exact without decay
    # (1e-14); here a pair sees the amplitudes change by alpha dl = 2% across
    # it, which Goda & Suzuki's constant amplitudes mix (the reflected wave's
    # growth the other way too): measured within 2.2e-3 of the heights, alpha
    # 4.7% low, the height at x = 0 0.3% low
    w = 2 * math.pi / T
    t = np.arange(0.0, 20.0 * T, 0.02)
    where = {f"G{i}": float(i) for i in range(1, 7)}
    starts = dict.fromkeys(where, 2.0)

    def train(alpha, k=K):
        return {n: (H / 2 * np.exp(-alpha * x) * np.cos(w * t - k * x)
                    + 0.1 * H / 2 * np.exp(-alpha * (12.0 - x)) * np.cos(w * t + k * x + 0.7))
                for n, x in where.items()}
    for p in incident_along(t, train(0.0), where, K, T, starts):
        assert p["incident"] == pytest.approx(H, rel=1e-12)
        assert p["reflection"] == pytest.approx(0.1, rel=1e-12)
    # the separation at 0.42 L apart needs the train's own k: with linear
    # theory's for a train 1% shorter in k it reads 2-3% high; read off the
    # gauges by the fit of an incident and a reflected wave, k is the train's
    # (to the fit's last grid, 5e-5 of k), with or without decay
    shorter = train(0.0, 0.99 * K)
    biased = incident_along(t, shorter, where, K, T, starts)
    assert all(p["incident"] > 1.02 * H for p in biased)
    k_train = train_wave_number(t, shorter, where, T, 2.0, K)
    assert k_train == pytest.approx(0.99 * K, rel=1e-4)
    for p in incident_along(t, shorter, where, k_train, T, starts):
        assert p["incident"] == pytest.approx(H, rel=1e-3)
    assert train_wave_number(t, train(0.02), where, T, 2.0, K) == pytest.approx(K, rel=1e-4)
    alpha = 0.02
    records = train(alpha)
    along = incident_along(t, records, where, K, T, starts)
    assert [p["gauges"] for p in along] == [(f"G{i}", f"G{i + 1}") for i in range(1, 6)]
    for p in along:
        assert p["incident"] == pytest.approx(H * math.exp(-alpha * p["x"]), rel=3e-3)
    h0, rate = exponential_trend(np.array([p["x"] for p in along]),
                                 np.array([p["incident"] for p in along]))
    assert h0 == pytest.approx(H, rel=5e-3)
    assert rate == pytest.approx(alpha, rel=0.1)
    # a pair closer than 0.05 L or farther than 0.45 L apart is left out; one
    # with fewer than three whole periods or a NaN reads NaN
    for spacing in (0.05, 1.2):
        assert incident_along(t, {"a": records["G1"], "b": records["G2"]},
                              {"a": 0.0, "b": spacing}, K, T, {"a": 2.0, "b": 2.0}) == []
    late = incident_along(t, records, where, K, T, dict(starts, G2=t[-1] - 2.5 * T))
    assert math.isnan(late[0]["incident"]) and math.isfinite(late[1]["incident"])
    gap = dict(records, G3=np.where(t > 10.0, np.nan, records["G3"]))
    pairs = incident_along(t, gap, where, K, T, starts)
    assert [math.isnan(p["incident"]) for p in pairs] == [False, True, True, False, False]


def test_decay_per_wavelength_of_an_exponential():
    x = np.arange(1.0, 7.0)
    L = 2 * math.pi / K
    assert decay_per_wavelength(x, H * np.exp(-0.02 * x), L) == pytest.approx(
        1 - math.exp(-0.02 * L), rel=1e-12)


def test_the_damping_zone_relaxes_velocities_with_its_weight():
    # particles along x through a zone from 6 (weight 0) to 8 (weight 1 on)
    x = np.linspace(5.0, 9.0, 41)
    pos = np.column_stack([x, np.full_like(x, 0.2)])
    vel = np.column_stack([np.full_like(x, 0.3), np.full_like(x, -0.1)])
    mass = np.full_like(x, 0.4)
    acc, power = np.zeros_like(pos), np.zeros_like(x)
    relax_velocities(len(x), pos, vel, mass, 6.0, 8.0, 10.0, acc, power)
    xi = np.clip((x - 6.0) / 2.0, 0.0, 1.0)
    weight = xi * xi * (3 - 2 * xi)
    np.testing.assert_allclose(acc, -10.0 * weight[:, None] * vel, rtol=1e-14)
    np.testing.assert_allclose(power, mass * 10.0 * weight * 0.1, rtol=1e-14)
    assert acc[x < 6.0].tolist() == [[0.0, 0.0]] * int((x < 6.0).sum())
    # a zone at the left end: the weight grows towards smaller x
    acc2, power2 = np.zeros_like(pos), np.zeros_like(x)
    relax_velocities(len(x), pos, vel, mass, 7.0, 5.0, 10.0, acc2, power2)
    xi2 = np.clip((7.0 - x) / 2.0, 0.0, 1.0)
    np.testing.assert_allclose(acc2[:, 0], -10.0 * xi2 * xi2 * (3 - 2 * xi2) * 0.3, rtol=1e-14)


@pytest.mark.parametrize("zone,words", [
    ("{start: 6.0, end: 6.0}", ["damping[0]", "start = end"]),
    ("{start: 6.0, end: 12.0}", ["damping[0].end = 12", "outside the domain", "[-0.3, 9.2]"]),
    ("{start: -3.0, end: 1.0}", ["damping[0].start = -3", "outside the domain"]),
    ("{start: 6.0, end: 8.0, strength: 0}", ["damping[0].strength"]),
])
def test_a_bad_damping_zone_is_refused_naming_it(zone, words):
    with pytest.raises(CaseError) as err:
        load_case(CASES / "wave_flume.yaml", [f"damping=[{zone}]"])
    for w in words:
        assert w in str(err.value), str(err.value)


@pytest.mark.slow
@pytest.mark.mpi
def test_the_wave_flume_against_theory(tmp_path):
    """cases/wave_flume.yaml as it is (dx = 2 cm, H / dx = 4) on 2 ranks: the
    period at every gauge within 1.5% of the paddle's (measured within 1.0%:
    at G6 the steady train lasts three waves, whose crossings jitter), the
    height at G1 and G2 within 5% and 8% of H (measured -0.4% and -5.6%: the
    decay and the partial standing wave of the reflection), the incident
    wave (the reflection taken out, with the train's own k, 0.9% below linear
    theory's) at the first pair G1-G2 and extrapolated to the paddle within
    5% (measured -3.9% and -1.9%), the reflection of the damping zone below
    10% (measured 3.4%), the incident wave's decay per wavelength below 5%
    (measured 3.5% over these 15 s; 6.9% at dx = 4 cm), no water lost, and the
    energy the zone took out counted."""
    if shutil.which("mpirun") is None:
        pytest.skip("no mpirun")
    out = tmp_path / "flume.h5"
    r = launch.run(["-m", "parsph", str(CASES / "wave_flume.yaml"), "--output", str(out)],
                   ranks=2, timeout=1500, env=dict(os.environ, NUMBA_NUM_THREADS="1"))
    assert r.returncode == 0, r.stderr
    m = wave_flume(out)
    for name, g in m["gauges"].items():
        assert g["period"] == pytest.approx(T, rel=0.015), name
        assert g["waves"] >= 2, name   # G6: the train is there for 3.4 periods
    assert m["gauges"]["G1"]["height"] == pytest.approx(H, rel=0.05)
    assert m["gauges"]["G2"]["height"] == pytest.approx(H, rel=0.08)
    assert m["along"][0]["gauges"] == ("G1", "G2")
    assert m["along"][0]["incident"] == pytest.approx(H, rel=0.05)
    assert m["incident_at_paddle"] == pytest.approx(H, rel=0.05)
    assert m["reflection"] < 0.10
    assert m["decay_per_wavelength"] < 0.05
    with h5py.File(out, "r") as f:
        s = f["summary"].attrs
        # (the sum over the particles in another order: equal to round-off)
        assert s["mass_final"] == pytest.approx(s["mass_initial"], rel=1e-12)
        assert s["removed"] == 0
        assert s["damped_energy"] > 0.0


@pytest.mark.slow
def test_the_standing_wave_keeps_the_period_of_linear_theory(tmp_path):
    """cases/standing_wave.yaml as it is (dx = 2 cm) for 6 s: the mode's period
    within 2% of linear theory's 1.399 s (measured -1.5% over 14 s; at kd =
    1.05 the standing wave's second-order frequency correction of Tadjbakhsh &
    Keller 1960 nearly vanishes), the fit reads the record (misfit below a
    quarter of the amplitude: measured 15% over 6 s, the hump's other modes and
    the particles' jitter, undamped without artificial viscosity, left in it),
    and the wave keeps its energy: inviscid theory
    has no decay, the bound is 10% of the amplitude per wavelength of a
    progressive wave (measured 3.6% over 14 s; the cubic spline with alpha
    0.01 loses 29.6%, docs/validation.md, "Standing wave")."""
    from parsph.measure import standing_wave
    out = tmp_path / "standing.h5"
    case = load_case(CASES / "standing_wave.yaml", ["time.end=6.0", "output.interval=6.0"])
    from parsph.simulation import Simulation
    Simulation(case, output=out, log=lambda *a, **k: None).run()
    m = standing_wave(out)
    assert m["period"] == pytest.approx(m["period_theory"], rel=0.02)
    assert m["misfit"] < 0.25 * m["amplitude"]
    assert m["loss_per_wavelength"] < 0.10
