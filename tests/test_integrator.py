"""Both time schemes are second order in time; auto steps respect the limit."""

import numpy as np
import pytest

from conftest import SMALL_TANK, run_cli
from parsph.io import read_snapshot


def run_fixed(tmp_path, tmp_case, dt, end, scheme="predictor_corrector"):
    out = tmp_path / f"dt_{dt:.3e}.h5"
    r = run_cli(tmp_case(SMALL_TANK), "--output", out, "--set", f"time.dt={dt!r}",
                "--set", f"time.end={end!r}", "--set", f"output.interval={end!r}",
                "--set", f"time.scheme={scheme}")
    assert r.returncode == 0, r.stderr
    snap = read_snapshot(out, -1)
    assert snap["time"] == pytest.approx(end, abs=1e-14)
    fluid = snap["kind"] == 0
    return snap["position"][fluid], snap["velocity"][fluid]


@pytest.mark.parametrize("scheme", ["predictor_corrector", "kick_drift_kick"])
def test_second_order_in_time(tmp_path, tmp_case, scheme):
    # a column collapsing in a small tank: fixed steps dt, dt/2, dt/4 against dt/16
    base, end = 1.6e-4, 0.032
    runs = [run_fixed(tmp_path, tmp_case, base / k, end, scheme) for k in (1, 2, 4, 16)]
    ref_pos, ref_vel = runs[-1]
    err = [np.abs(v - ref_vel).max() for _, v in runs[:-1]]
    orders = np.log2(np.array(err[:-1]) / np.array(err[1:]))
    # Richardson against dt/16 slightly inflates the last ratio; second order is 2
    print("errors", err, "orders", orders)
    assert np.all(orders > 1.7) and np.all(orders < 2.6), (err, orders)


def test_auto_step_within_limit(tmp_path, tmp_case):
    out = tmp_path / "auto.h5"
    r = run_cli(tmp_case(SMALL_TANK), "--output", out)
    assert r.returncode == 0
    import h5py
    with h5py.File(out, "r") as f:
        s = f["summary"].attrs
        p = f["parameters"].attrs
        # acoustic limit with the reference sound speed: the auto step is never above it
        assert 0 < s["dt_min"] <= s["dt_max"] <= 0.25 * p["h"] / p["c0"] * 1.001
