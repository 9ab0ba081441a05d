# A standing wave's free decay: a closed tank 2.39 m long holds water 0.4 m
# deep on average (a layer 0.336 m deep carrying a half-sine hump 0.1 m high
# over the whole length). Released from rest, the hump is the tank's modes
# n = 0, 2, 4, ... (cos(n pi x / l)), mostly n = 2: wavelength l = 2.39 m,
# kd = 1.05, amplitude 0.042 m (4 / (3 pi) of the hump), linear period
# 1.399 s; mode 4 has a node at A (x = l / 8) and B (3 l / 8).
#
#   parsph cases/standing_wave.yaml
#   python scripts/energy_terms.py cases/standing_wave.yaml
#
# What it measures is the scheme's dissipation of a gravity wave in the
# flume's depth and wavelength, with the flume's settings (cases/wave_flume.yaml):
# the decay rate of the mode's amplitude at A, its period against linear
# theory (docs/validation.md, "Standing wave"), and where the energy goes
# (scripts/energy_terms.py). With the cubic spline at h = 1.3 dx, alpha 0.01
# and dummy walls (--set particles.kernel=cubic_spline --set
# particles.h_factor=1.3 --set physics.alpha=0.01 --set boundary.method=dummy)
# it loses 23% of its amplitude per period.
name: standing_wave
time:
  end: 14.0
  dt: auto
  scheme: kick_drift_kick
particles:
  dx: 0.02
  kernel: wendland_c2
  h_factor: 2.0
physics:
  alpha: 0.0
  density_diffusion: 0.1
boundary:
  method: dynamic
walls:
  - {name: floor, start: [0.0, 0.0], end: [2.39, 0.0]}
  - {name: left wall, start: [0.0, 0.0], end: [0.0, 0.7]}
  - {name: right wall, start: [2.39, 0.0], end: [2.39, 0.7]}
fluid:
  - {name: water, x: [0.0, 2.39], y: [0.0, 0.336], hump_height: 0.1, hump_x: [0.0, 2.39]}
probes:
  interval: 0.01
  elevation:
    - {name: A, x: 0.29875}
    - {name: B, x: 0.89625}
output:
  interval: 1.0
