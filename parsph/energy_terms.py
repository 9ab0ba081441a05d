"""Where a run's energy goes: the work of each term of the rates, summed over a run.

The fluid's energy (kinetic, gravitational, elastic: :mod:`parsph.kernels.budgets`)
changes at the rate

    dE/dt = sum_i m_i v_i . (a_i - g) + sum_i m_i (P_i / rho_i^2) d rho_i / dt,

the second sum being the elastic energy's rate (Tait's law: de/d rho = P / rho^2).
The rates are sums of terms, so their power is too. :class:`EnergyTerms` takes
the rates of the state at the end of a step again with one term after another
switched off and keeps each difference's power:

- ``damping``: the damping zones (:mod:`parsph.kernels.damping`);
- ``walls``: everything the boundary method adds (wall pressure, viscosity and
  forces; the work of moving walls is in it);
- ``viscosity``: the fluid's artificial (Monaghan) and laminar viscosity;
- ``diffusion``: the delta-SPH density diffusion;
- ``pressure``: what is left, the fluid-fluid pressure and continuity sums
  (0 to round-off with the seed paper's sums, whose pairs are antisymmetric; the
  Riemann solver's dissipation with ``physics.formulation: riemann``).

Each power is integrated over the run by the rectangle rule (the power at the
end of every ``every``-th step times the time since the last sample), so the
terms add up to the energy change to within that rule's error; with ``every``
= 1 the sum matched the run's energy change to 0.02% on the standing wave
(cases/standing_wave.yaml). It costs five evaluations per sample and is a
diagnostic: the run itself goes on bit for bit as without it (the rates the
loop carries are put back; :mod:`tests.test_energy_terms`).
"""

from __future__ import annotations

import numpy as np

from .hooks import Hook
from .kernels import eos

#: the terms, in the order they are switched off
TERMS = ("damping", "walls", "viscosity", "diffusion", "pressure")


class EnergyTerms(Hook):
    """A hook that samples the terms' power at the end of every ``every``-th step
    (collective: the sums are reduced over the ranks); ``energy`` holds each
    term's work on the fluid so far, J (per metre of width in 2D)."""

    def __init__(self, run, every: int = 1):
        if every < 1:
            raise ValueError(f"every = {every}: must be a whole number >= 1")
        self.run, self.every = run, int(every)
        self.energy = dict.fromkeys(TERMS, 0.0)
        self.sampled_to = run.t
        self.samples = 0

    def step_end(self, run, report) -> None:
        if run.step % self.every == 0:
            powers = self.powers()
            for name in TERMS:
                self.energy[name] += (run.t - self.sampled_to) * powers[name]
            self.sampled_to = run.t
            self.samples += 1

    def powers(self) -> dict:
        """Each term's power now, W, summed over the ranks."""
        run = self.run
        ev, fluid = run.evaluator, run.fluid
        # what the loop reads of the last evaluation, put back afterwards
        carried = (ev.drho_dt, ev.acc, ev.mu_max, ev.state, ev.pressure)
        kept = [a.copy() for a in carried]
        damping_power = ev.damping_power
        n = fluid.n_owned
        m, v = fluid.mass[:n], fluid.vel[:n]
        p = np.empty(n)
        eos.tait_pressure(n, fluid.rho, ev.eos, p)
        elastic = m * p / fluid.rho[:n] ** 2
        g = np.asarray(ev.flow.g)
        visc0, flow0, boundary0, damping0 = ev.visc, ev.flow, ev.boundary, ev.damping
        off = [dict(), dict(damping=()), dict(boundary=None),
               dict(visc=visc0._replace(alpha=0.0, beta=0.0, on=False, nu=0.0, wall_nu=0.0)),
               dict(flow=flow0._replace(diffusion=0.0))]
        power = []
        try:
            for change in off:   # each switches one more term off
                for name, value in change.items():
                    setattr(ev, name, value)
                ev.evaluate(fluid, run.exchange.start_refresh(fluid))
                power.append(float(np.sum(m * np.einsum("ij,ij->i", v, ev.acc - g))
                                   + np.sum(elastic * ev.drho_dt)))
        finally:
            ev.visc, ev.flow, ev.boundary, ev.damping = visc0, flow0, boundary0, damping0
            ev.damping_power = damping_power
            for a, b in zip(carried, kept):
                a[...] = b
        local = np.array([power[k] - power[k + 1] for k in range(len(TERMS) - 1)] + [power[-1]])
        total = run.comm.allreduce(local)
        return dict(zip(TERMS, map(float, total)))
