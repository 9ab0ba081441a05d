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


class ConstantMotion:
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


class SineMotion:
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


def make_motion(cfg):
    """A motion object from its validated case section."""
    if cfg.kind == "constant":
        return ConstantMotion(cfg.velocity, cfg.start, cfg.duration, cfg.ramp)
    return SineMotion(cfg.amplitude, cfg.frequency, cfg.ramp)


def move_walls(walls, motions, t: float, with_acceleration: bool) -> None:
    """Put every wall entry (owned and halo) whose ``motion`` indexes ``motions``
    where that motion has it at t: the exact integral of the prescribed
    velocity, computed alike on every rank; with ``with_acceleration`` also set
    ``walls.acc`` (the boundary methods that feel it)."""
    for k, motion in enumerate(motions):
        mine = walls.motion == k
        walls.pos[mine] = walls.origin[mine] + motion.displacement(t)
        walls.vel[mine] = motion.velocity(t)
        if with_acceleration:
            walls.acc[mine] = motion.acceleration(t)


def fastest_wall(motions, t: float, frame_velocity=0.0) -> float:
    """Largest speed of any wall motion at t relative to a frame moving at
    ``frame_velocity``, m/s (0 without motions)."""
    return max((float(np.linalg.norm(m.velocity(t) - frame_velocity)) for m in motions),
               default=0.0)


def common_motion(lines):
    """The motion every wall of ``lines`` (:class:`parsph.scene.WallLines`) moves
    with (the sloshing tank's), or None when some wall is fixed or walls move
    differently: the frame in which the neighbour lists measure displacements."""
    kinds = set(int(k) for k in lines.motion)
    if len(kinds) != 1 or min(kinds) < 0:
        return None
    return lines.motions[kinds.pop()]
