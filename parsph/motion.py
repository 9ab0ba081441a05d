"""Prescribed wall motions: velocity as a function of time, and its exact integral.

Each motion gives, at time t, the displacement of its walls from where they
start, their velocity and their acceleration (the last for dummy walls, whose
pressure feels g - a_w, Adami et al. 2012). Positions are the exact integral
of the velocity, not a time-stepped one. A motion has as many components as
its velocity or amplitude (D).
"""

from __future__ import annotations

import math

import numpy as np


class Translation:
    """What every translating motion gives: points placed at their set-up
    position plus the displacement, all with the motion's velocity and
    acceleration; vectors (normals) as they were."""
    rotates = False

    def place(self, points: np.ndarray, t: float) -> np.ndarray:
        return points + self.displacement(t)

    def point_velocity(self, points: np.ndarray, t: float) -> np.ndarray:
        return np.broadcast_to(self.velocity(t), points.shape)

    def point_acceleration(self, points: np.ndarray, t: float) -> np.ndarray:
        return np.broadcast_to(self.acceleration(t), points.shape)

    def turn(self, vectors: np.ndarray, t: float) -> np.ndarray:
        return vectors

    def speed_bound(self, t: float, frame_velocity=0.0) -> float:
        """The largest speed of a point moving with it at t, relative to a frame
        moving at ``frame_velocity``, m/s."""
        return float(np.linalg.norm(self.velocity(t) - frame_velocity))


class ConstantMotion(Translation):
    """Velocity ``u`` from ``start`` for ``duration`` seconds, at rest before and after
    (the wave maker's plate). The start is impulsive (the seed paper's plate) or,
    with ``ramp`` > 0, the velocity grows linearly from 0 to ``u`` over the first
    ``ramp`` seconds; the stop is impulsive."""

    def __init__(self, velocity, start: float, duration: float, ramp: float = 0.0):
        self.u = np.asarray(velocity, dtype=float)
        self.start = start
        self.duration = duration
        self.ramp = ramp

    @property
    def top_speed(self) -> float:
        """The largest speed the motion reaches, m/s."""
        return math.hypot(*self.u)   # (no overflow warning for a huge value)

    def _moving_time(self, t: float) -> float:
        return min(max(t - self.start, 0.0), self.duration)

    def displacement(self, t: float) -> np.ndarray:
        s, tr = self._moving_time(t), self.ramp
        if s <= tr:   # int_0^s (q / tr) dq
            return self.u * (0.5 * s * s / tr if tr > 0.0 else 0.0)
        return self.u * (s - 0.5 * tr)

    def velocity(self, t: float) -> np.ndarray:
        if not self.start <= t < self.start + self.duration:
            return np.zeros_like(self.u)
        s = t - self.start
        return self.u * (s / self.ramp) if s < self.ramp else self.u.copy()

    def acceleration(self, t: float) -> np.ndarray:
        s = t - self.start
        if 0.0 <= s < self.ramp and s < self.duration:
            return self.u / self.ramp
        return np.zeros_like(self.u)


class SineMotion(Translation):
    """u(t) = A r(t) sin(2 pi f t), with an optional linear start ramp
    r(t) = min(t / ramp, 1) (off when ramp = 0): the sloshing tank."""

    def __init__(self, amplitude, frequency: float, ramp: float):
        self.a = np.asarray(amplitude, dtype=float)
        self.w = 2.0 * math.pi * frequency
        self.ramp = ramp

    @property
    def top_speed(self) -> float:
        """The largest speed the motion reaches (|A|: the ramp and the sine stay
        within 1), m/s."""
        return math.hypot(*self.a)

    def _shape(self, t: float):
        """(integral of r sin(w s) ds from 0 to t, r sin(w t), d/dt of that)."""
        w, tr = self.w, self.ramp
        if tr <= 0.0 or t >= tr:
            base = 0.0
            t0 = 0.0
            if tr > 0.0:
                base = (math.sin(w * tr) / w ** 2 - tr * math.cos(w * tr) / w) / tr
                t0 = tr
            integral = base + (math.cos(w * t0) - math.cos(w * t)) / w
            return integral, math.sin(w * t), w * math.cos(w * t)
        # inside the ramp: int (s / tr) sin(w s) ds = (sin(w t) / w^2 - t cos(w t) / w) / tr
        integral = (math.sin(w * t) / w ** 2 - t * math.cos(w * t) / w) / tr
        return integral, t / tr * math.sin(w * t), (math.sin(w * t) + t * w * math.cos(w * t)) / tr

    def displacement(self, t: float) -> np.ndarray:
        return self.a * self._shape(t)[0]

    def velocity(self, t: float) -> np.ndarray:
        return self.a * self._shape(t)[1]

    def acceleration(self, t: float) -> np.ndarray:
        return self.a * self._shape(t)[2]


class TableMotion(Translation):
    """A displacement given at times t_0 < t_1 < ... (``times`` (n,), ``points``
    (n, D)), interpolated by the cubic spline through them with the
    not-a-knot ends (de Boor 1978, ch. IV: the third derivative continuous at
    t_1 and t_(n-2)); the velocity and the acceleration are the spline's
    first and second derivatives, so a probe or a wall riding with the motion
    feels the acceleration of the path it follows. Displacements count from
    the spline's value at t = 0 (the walls start where the case puts them).
    The spline's error for a smooth path sampled every dt is O(dt^4) in the
    displacement, O(dt^3) in the velocity and O(dt^2) in the acceleration."""

    def __init__(self, times, points):
        self.t = np.asarray(times, dtype=float)
        self.y = np.asarray(points, dtype=float).reshape(len(self.t), -1)
        self.m = spline_curvatures(self.t, self.y)
        self.zero = self._evaluate(0.0)[0]

    def _evaluate(self, t: float):
        """(S(t), S'(t), S''(t)) of the spline (its end pieces continued past the ends)."""
        t_, y, m = self.t, self.y, self.m
        k = int(np.clip(np.searchsorted(t_, t, side="right") - 1, 0, len(t_) - 2))
        h = t_[k + 1] - t_[k]
        a, b = t_[k + 1] - t, t - t_[k]
        s = (m[k] * a ** 3 + m[k + 1] * b ** 3) / (6.0 * h) \
            + (y[k] / h - m[k] * h / 6.0) * a + (y[k + 1] / h - m[k + 1] * h / 6.0) * b
        v = (-m[k] * a * a + m[k + 1] * b * b) / (2.0 * h) \
            + (y[k + 1] - y[k]) / h - (m[k + 1] - m[k]) * h / 6.0
        acc = (m[k] * a + m[k + 1] * b) / h
        return s, v, acc

    @property
    def top_speed(self) -> float:
        """The largest speed along the spline (eight points per interval), m/s."""
        best = 0.0
        for k in range(len(self.t) - 1):
            for q in np.linspace(self.t[k], self.t[k + 1], 8):
                best = max(best, float(np.linalg.norm(self._evaluate(q)[1])))
        return best

    def displacement(self, t: float) -> np.ndarray:
        return self._evaluate(t)[0] - self.zero

    def velocity(self, t: float) -> np.ndarray:
        return self._evaluate(t)[1]

    def acceleration(self, t: float) -> np.ndarray:
        return self._evaluate(t)[2]


def spline_curvatures(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The second derivatives (n, D) at the knots of the not-a-knot cubic spline
    through (t_k, y_k), n >= 4: the tridiagonal system of the interior knots,
    with the not-a-knot conditions folded into its first and last rows, solved
    by the Thomas algorithm."""
    n = len(t)
    h = np.diff(t)
    slope = np.diff(y, axis=0) / h[:, None]
    rhs = 6.0 * (slope[1:] - slope[:-1])          # rows for knots 1 .. n-2
    sub = h[:-1].copy()                             # coefficient of M_(i-1)
    diag = 2.0 * (h[:-1] + h[1:])
    sup = h[1:].copy()                              # coefficient of M_(i+1)
    # M_0 = ((h0 + h1) M_1 - h0 M_2) / h1, M_(n-1) alike: folded into rows 1 and n-2
    diag[0] += h[0] * (h[0] + h[1]) / h[1]
    sup[0] -= h[0] * h[0] / h[1]
    diag[-1] += h[-1] * (h[-1] + h[-2]) / h[-2]
    sub[-1] -= h[-1] * h[-1] / h[-2]
    m_inner = thomas(sub, diag, sup, rhs)
    m = np.empty_like(y)
    m[1:-1] = m_inner
    m[0] = ((h[0] + h[1]) * m[1] - h[0] * m[2]) / h[1]
    m[-1] = ((h[-1] + h[-2]) * m[-2] - h[-1] * m[-3]) / h[-2]
    return m


def thomas(sub, diag, sup, rhs):
    """Solve the tridiagonal system sub[i] x[i-1] + diag[i] x[i] + sup[i] x[i+1] =
    rhs[i] (sub[0] and sup[-1] unused) for each column of ``rhs``."""
    n = len(diag)
    c = np.empty(n)
    d = np.empty_like(rhs)
    c[0] = sup[0] / diag[0]
    d[0] = rhs[0] / diag[0]
    for i in range(1, n):
        denom = diag[i] - sub[i] * c[i - 1]
        c[i] = sup[i] / denom if i < n - 1 else 0.0
        d[i] = (rhs[i] - sub[i] * d[i - 1]) / denom
    x = np.empty_like(rhs)
    x[-1] = d[-1]
    for i in range(n - 2, -1, -1):
        x[i] = d[i] - c[i] * x[i + 1]
    return x


def read_table(path, dim: int, angle: bool = False):
    """(times (n,), displacements (n, D)) of a motion file: comma-separated
    rows of time (s) and D displacement components (m), or with ``angle``
    time and one angle (degrees: a turning motion's file); blank lines and
    lines starting with '#' are skipped, and a first row that is not numbers
    is a header. Raises ValueError saying what is wrong (the caller names
    the key)."""
    columns = 1 if angle else dim
    rows = []
    with open(path) as f:
        lines = f.read().splitlines()
    for number, line in enumerate(lines, start=1):
        text_ = line.strip()
        if not text_ or text_.startswith("#"):
            continue
        cells = [c.strip() for c in text_.split(",")]
        try:
            values = [float(c) for c in cells]
        except ValueError:
            if not rows and all(c and not _is_number(c) for c in cells):
                continue   # a header
            raise ValueError(f"not a table of numbers: line {number} is {text_[:60]!r}")
        if len(values) != 1 + columns:
            needs = ("a turning motion's file (one with a pivot) needs 2: time and the angle "
                     "in degrees" if angle else f"a {dim}D case needs {1 + dim} (time, then "
                     f"the displacement's {dim} components)")
            raise ValueError(f"line {number} has {len(values)} columns; {needs}")
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"line {number} has a value that is not finite: {text_[:60]!r}")
        rows.append(values)
    if len(rows) < 4:
        raise ValueError(f"{len(rows)} rows of numbers; the spline needs at least 4")
    table = np.array(rows)
    steps = np.diff(table[:, 0])
    if (steps <= 0.0).any():
        k = int(np.flatnonzero(steps <= 0.0)[0])
        raise ValueError(f"time not increasing: t = {table[k + 1, 0]:g} s after "
                         f"t = {table[k, 0]:g} s (row {k + 2} of the table)")
    return table[:, 0], table[:, 1:]


def _is_number(text_: str) -> bool:
    try:
        float(text_)
    except ValueError:
        return False
    return True


def wave_number(omega: float, depth: float, gravity: float) -> float:
    """k of linear waves of angular frequency omega in water of the given depth:
    omega^2 = g k tanh(k d), by Newton's method from the deep-water value."""
    k = max(omega * omega / gravity, omega / math.sqrt(gravity * depth))
    for _ in range(100):
        t = math.tanh(k * depth)
        f = gravity * k * t - omega * omega
        df = gravity * (t + k * depth * (1.0 - t * t))
        step = f / df
        k -= step
        if abs(step) < 1e-15 * k:
            break
    return k


def piston_transfer(kd: float) -> float:
    """H / S of a piston wavemaker (Biesel's transfer function, linear
    wavemaker theory; Dean & Dalrymple 1991, ch. 6): 2 (cosh 2kd - 1) /
    (sinh 2kd + 2kd)."""
    return 2.0 * (math.cosh(2.0 * kd) - 1.0) / (math.sinh(2.0 * kd) + 2.0 * kd)


def breaking_height(wavelength: float, kd: float) -> float:
    """The steepest regular wave, H_max = 0.142 L tanh(kd) (Miche 1944)."""
    return 0.142 * wavelength * math.tanh(kd)


def cosine_ramp(t: float, ramp: float):
    """(r, r', r'') of r(t) = (1 - cos(pi t / ramp)) / 2 over the first ``ramp``
    seconds, 1 after (and throughout when ramp = 0)."""
    if ramp <= 0.0 or t >= ramp:
        return 1.0, 0.0, 0.0
    if t <= 0.0:
        return 0.0, 0.0, 0.0
    q = math.pi / ramp
    return 0.5 * (1.0 - math.cos(q * t)), 0.5 * q * math.sin(q * t), 0.5 * q * q * math.cos(q * t)


def flap_transfer(kd: float) -> float:
    """H / S of a flap wavemaker hinged at the bed, S its stroke at the still
    water level (Biesel's transfer function; Dean & Dalrymple 1991, ch. 6):
    4 (sinh kd / kd) (kd sinh kd - cosh kd + 1) / (sinh 2kd + 2kd)."""
    return (4.0 * math.sinh(kd) / kd * (kd * math.sinh(kd) - math.cosh(kd) + 1.0)
            / (math.sinh(2.0 * kd) + 2.0 * kd))


class PistonWaves(Translation):
    """A piston paddle making regular waves of height H and period T in water of
    depth d (moving along x). First order, the stroke S from Biesel's transfer
    function H / S = 2 (cosh 2kd - 1) / (sinh 2kd + 2kd), k from the linear
    dispersion relation: X(t) = r(t) (S / 2) sin(omega t). With ``order`` 2
    Madsen's (1971) correction, which cancels the free second harmonic a
    sinusoidal piston also makes (as DualSPHysics has it, Altomare et al.
    2017, Coastal Eng. 127, 37, eq. 4), is added:
    r(t)^2 (H^2 / (32 d)) (3 cosh kd / sinh^3 kd - 2 / m1) sin(2 omega t),
    m1 = H / S. The ramp r(t) = (1 - cos(pi t / ramp)) / 2 over the first
    ``ramp`` seconds (1 after; 1 throughout when ramp = 0) starts the paddle
    smoothly."""

    def __init__(self, height, period, depth, ramp, order, dim, gravity):
        self.omega = 2.0 * math.pi / period
        self.k = wave_number(self.omega, depth, gravity)
        kd = self.k * depth
        m1 = piston_transfer(kd)
        self.stroke = height / m1
        self.first = 0.5 * self.stroke
        self.second = (height * height / (32.0 * depth)
                       * (3.0 * math.cosh(kd) / math.sinh(kd) ** 3 - 2.0 / m1)) if order == 2 else 0.0
        self.ramp = ramp
        self.axis = np.zeros(dim)
        self.axis[0] = 1.0


    def _path(self, t: float):
        """(X, X', X'') along x."""
        w = self.omega
        r, dr, ddr = cosine_ramp(t, self.ramp)
        s1, c1 = math.sin(w * t), math.cos(w * t)
        s2, c2 = math.sin(2.0 * w * t), math.cos(2.0 * w * t)
        a, b = self.first, self.second
        x = r * a * s1 + r * r * b * s2
        v = dr * a * s1 + r * a * w * c1 + 2.0 * r * dr * b * s2 + r * r * b * 2.0 * w * c2
        acc = (ddr * a * s1 + 2.0 * dr * a * w * c1 - r * a * w * w * s1
               + (2.0 * dr * dr + 2.0 * r * ddr) * b * s2 + 2.0 * (2.0 * r * dr) * b * 2.0 * w * c2
               - r * r * b * 4.0 * w * w * s2)
        return x, v, acc

    @property
    def top_speed(self) -> float:
        """An upper bound of the paddle's speed: omega (S / 2 + 2 |second|) plus
        what the ramp adds, m/s."""
        bound = self.omega * (self.first + 2.0 * abs(self.second))
        if self.ramp > 0.0:
            bound += 0.5 * math.pi / self.ramp * (self.first + 2.0 * abs(self.second))
        return bound

    def displacement(self, t: float) -> np.ndarray:
        return self.axis * self._path(t)[0]

    def velocity(self, t: float) -> np.ndarray:
        return self.axis * self._path(t)[1]

    def acceleration(self, t: float) -> np.ndarray:
        return self.axis * self._path(t)[2]


class RotationMotion:
    """A turn about ``pivot`` by theta(t) = r(t) A sin(2 pi f t), the
    amplitude A in degrees, with the linear start ramp r(t) = min(t / ramp, 1)
    of the sine motion (off when ramp = 0): a tank rolled about a point (2D)
    or about the line through the pivot along ``axis`` (3D). A point set up at
    p is at c + R(theta) (p - c), c the pivot, R the turn by theta
    counter-clockwise (2D; in 3D right-handed about the unit axis a:
    Rodrigues' R = cos(theta) I + sin(theta) [a]x + (1 - cos(theta)) a a^T);
    with q its offset from c now, its velocity is omega a x q (2D: omega
    (-q_y, q_x)) and its acceleration alpha a x q + omega^2 a x (a x q) (2D:
    alpha (-q_y, q_x) - omega^2 q), omega = theta', alpha = theta''.
    ``reach`` is the largest distance from the pivot of what it turns (for the
    top speed)."""
    rotates = True

    def __init__(self, angle_deg: float, frequency: float, ramp: float, pivot, reach: float,
                 axis=None):
        self.a = math.radians(angle_deg)
        self.w = 2.0 * math.pi * frequency
        self.ramp = ramp
        self.pivot = np.asarray(pivot, dtype=float)
        self.reach = reach
        #: the unit vector the turn is about (3D); None in 2D, where it turns in the plane
        self.axis = None if axis is None else np.asarray(axis, dtype=float) / float(
            np.linalg.norm(axis))

    def angles(self, t: float):
        """(theta, omega, alpha) at t."""
        a, w, tr = self.a, self.w, self.ramp
        s, c = math.sin(w * t), math.cos(w * t)
        if tr > 0.0 and t < tr:
            r, dr = t / tr, 1.0 / tr
        else:
            r, dr = 1.0, 0.0
        return a * r * s, a * (dr * s + r * w * c), a * (2.0 * dr * w * c - r * w * w * s)

    @property
    def top_speed(self) -> float:
        """|A| w (1 + 1 / (w ramp)) times the reach: a bound of the fastest point, m/s."""
        extra = 1.0 / (self.w * self.ramp) if self.ramp > 0.0 else 0.0
        return abs(self.a) * self.w * (1.0 + extra) * self.reach

    def _matrix(self, theta: float) -> np.ndarray:
        c, s = math.cos(theta), math.sin(theta)
        if self.axis is None:
            return np.array([[c, -s], [s, c]])
        x, y, z = self.axis.tolist()
        u = 1.0 - c
        return np.array([[c + x * x * u, x * y * u - z * s, x * z * u + y * s],
                         [y * x * u + z * s, c + y * y * u, y * z * u - x * s],
                         [z * x * u - y * s, z * y * u + x * s, c + z * z * u]])

    def _across(self, q: np.ndarray) -> np.ndarray:
        """a x q for each row of q (2D: (-q_y, q_x))."""
        if self.axis is None:
            return np.column_stack([-q[:, 1], q[:, 0]])
        return np.cross(self.axis, q)

    def place(self, points: np.ndarray, t: float) -> np.ndarray:
        theta = self.angles(t)[0]
        return self.pivot + (points - self.pivot) @ self._matrix(theta).T

    def point_velocity(self, points: np.ndarray, t: float) -> np.ndarray:
        _, omega, _ = self.angles(t)
        q = self.place(points, t) - self.pivot
        return omega * self._across(q)

    def point_acceleration(self, points: np.ndarray, t: float) -> np.ndarray:
        _, omega, alpha = self.angles(t)
        q = self.place(points, t) - self.pivot
        if self.axis is None:
            return alpha * self._across(q) - omega * omega * q
        across = self._across(q)
        return alpha * across + omega * omega * self._across(across)

    def turn(self, vectors: np.ndarray, t: float) -> np.ndarray:
        return vectors @ self._matrix(self.angles(t)[0]).T

    def speed_bound(self, t: float, frame_velocity=0.0) -> float:
        return abs(self.angles(t)[1]) * self.reach + float(np.linalg.norm(frame_velocity))

    def displacement(self, t: float) -> np.ndarray:
        """Where the pivot's frame has moved a point at the pivot: nowhere (a
        snapshot's ``wall_shift`` of a turning wall is 0; its moved lines are
        in ``wall_start``, ``wall_end``)."""
        return np.zeros(len(self.pivot))


class FlapWaves(RotationMotion):
    """A flap paddle hinged at ``pivot`` on the bed making regular waves of
    height H and period T in water of depth d (first order): its stroke S at
    the still water level from Biesel's transfer function for a flap
    (:func:`flap_transfer`), the flap's top at still water level moving by
    X(t) = r(t) (S / 2) sin(omega t) along +x, r the (1 - cos) ramp: the flap
    turns by theta = -atan(X / d) (clockwise when it pushes towards +x)."""

    def __init__(self, height, period, depth, ramp, gravity, pivot, reach):
        super().__init__(0.0, 1.0 / period, ramp, pivot, reach)
        self.omega = 2.0 * math.pi / period
        self.k = wave_number(self.omega, depth, gravity)
        self.stroke = height / flap_transfer(self.k * depth)
        self.depth = depth

    def angles(self, t: float):
        w, a, d = self.omega, 0.5 * self.stroke, self.depth
        r, dr, ddr = cosine_ramp(t, self.ramp)
        s1, c1 = math.sin(w * t), math.cos(w * t)
        u = r * a * s1 / d                                       # X / d
        du = (dr * a * s1 + r * a * w * c1) / d
        ddu = (ddr * a * s1 + 2.0 * dr * a * w * c1 - r * a * w * w * s1) / d
        q = 1.0 + u * u
        return -math.atan(u), -du / q, -(ddu * q - 2.0 * u * du * du) / (q * q)

    @property
    def top_speed(self) -> float:
        """A bound: the flap's angular speed omega (S / 2) / d (1 + pi / (omega
        ramp)) times the reach, m/s."""
        extra = math.pi / (self.omega * self.ramp) if self.ramp > 0.0 else 0.0
        return self.omega * 0.5 * self.stroke / self.depth * (1.0 + extra) * self.reach


class TableRotation(RotationMotion):
    """A turn about ``pivot`` by the angle of a motion file (degrees against
    time, counter-clockwise positive), interpolated as :class:`TableMotion`
    interpolates a displacement (the not-a-knot cubic spline, counted from its
    value at t = 0, its derivatives the angular velocity and acceleration): a
    tank's roll recorded in the laboratory."""

    def __init__(self, times, angles_deg, pivot, reach: float, axis=None):
        super().__init__(0.0, 1.0, 0.0, pivot, reach, axis)
        self.table = TableMotion(times, np.radians(np.asarray(angles_deg, dtype=float)))

    def angles(self, t: float):
        s, v, a = self.table._evaluate(t)
        return float(s[0] - self.table.zero[0]), float(v[0]), float(a[0])

    @property
    def top_speed(self) -> float:
        """The spline's largest angular speed times the reach, m/s."""
        return self.table.top_speed * self.reach


def make_motion(cfg, gravity: float, reach: float = 0.0):
    """A motion object from its validated case section (``gravity`` for the
    dispersion relation of a wave paddle, ``reach`` the largest distance from
    a rotation's pivot of the walls it turns)."""
    if cfg.kind == "rotation":
        return RotationMotion(cfg.angle, cfg.frequency, cfg.ramp, cfg.pivot, reach, cfg.axis)
    if cfg.kind == "constant":
        return ConstantMotion(cfg.velocity, cfg.start, cfg.duration, cfg.ramp)
    if cfg.kind == "file" and cfg.pivot is not None:
        return TableRotation(*read_table(cfg.file, len(cfg.velocity), angle=True), cfg.pivot,
                             reach, cfg.axis)
    if cfg.kind == "file":
        return TableMotion(*read_table(cfg.file, len(cfg.velocity)))
    if cfg.kind == "waves" and cfg.paddle == "flap":
        return FlapWaves(cfg.height, cfg.period, cfg.depth, cfg.ramp, gravity, cfg.pivot, reach)
    if cfg.kind == "waves":
        return PistonWaves(cfg.height, cfg.period, cfg.depth, cfg.ramp, cfg.order,
                           len(cfg.velocity), gravity)
    return SineMotion(cfg.amplitude, cfg.frequency, cfg.ramp)


def move_walls(walls, motions, t: float, with_acceleration: bool) -> None:
    """Put every wall entry (owned and halo) whose ``motion`` indexes ``motions``
    where that motion has it at t: the exact integral of the prescribed
    velocity, computed alike on every rank; with ``with_acceleration`` also set
    ``walls.acc`` (the boundary methods that feel it)."""
    for k, motion in enumerate(motions):
        mine = walls.motion == k
        if not motion.rotates:   # (the arithmetic translations always had)
            walls.pos[mine] = walls.origin[mine] + motion.displacement(t)
            walls.vel[mine] = motion.velocity(t)
            if with_acceleration:
                walls.acc[mine] = motion.acceleration(t)
            continue
        origin = walls.origin[mine]
        walls.pos[mine] = motion.place(origin, t)
        walls.vel[mine] = motion.point_velocity(origin, t)
        if with_acceleration:
            walls.acc[mine] = motion.point_acceleration(origin, t)
        # what points along or into the water turns with the wall
        walls.normal[mine] = motion.turn(walls.normal_origin[mine], t)
        if "ghost" in walls.FIELDS:
            walls.ghost[mine] = motion.turn(walls.ghost_origin[mine], t)


def fastest_wall(motions, t: float, frame_velocity=0.0) -> float:
    """Largest speed of any wall motion at t relative to a frame moving at
    ``frame_velocity``, m/s (0 without motions)."""
    return max((m.speed_bound(t, frame_velocity) for m in motions), default=0.0)


def common_motion(lines):
    """The motion every wall of ``lines`` (:class:`parsph.scene.WallLines`) moves
    with (the sloshing tank's), or None when some wall is fixed or walls move
    differently: the frame in which the neighbour lists measure displacements."""
    kinds = set(int(k) for k in lines.motion)
    if len(kinds) != 1 or min(kinds) < 0:
        return None
    motion = lines.motions[kinds.pop()]
    return None if motion.rotates else motion
