# The seed paper's sloshing tank (cases/sloshing.yaml) given a width: a tank
# 1 m long, 0.2 m wide and 0.5 m high, open at the top, holding water 0.15 m
# deep, swaying along x with u(t) = sin(2 pi 2 t) m/s, in 3D. The tank is one
# box wall that moves as a whole; probes ride with it.
#
#   mpirun -n 2 parsph cases/sloshing_3d.yaml
#
# The elevation probes `left` and `right` (on the centreline, 2 cm from the
# walls, riding with the tank) are the heights at the walls, in /probes.
# Check: as long as the flow stays two-dimensional (nothing drives it across
# the tank), the heights on the centreline near the walls follow those of the
# 2D tank at the same dx and settings (tests/test_three_d.py compares them).
# Settings as the 2D case's, except the kernel (Wendland C2 at h = 1.5 dx: a
# 3D particle at the cubic spline's h = 1.3 dx has too few neighbours for a
# sound pressure) and dynamic walls (the cheapest in 3D, whose walls are most of
# the particles: 15 400 fluid against 20 000 wall particles at this dx).
name: sloshing_3d
time:
  end: 1.0
  dt: auto
  scheme: kick_drift_kick
particles:
  dx: 0.0125
  h_factor: 1.5
  kernel: wendland_c2
physics:
  alpha: 0.01
  sound_speed_factor: 15.0
  density_diffusion: 0.1
boundary:
  method: dynamic
walls:
  - {name: tank, x: [0.0, 1.0], y: [0.0, 0.2], z: [0.0, 0.5], open: [top], motion: tank}
motions:
  tank: {kind: sine, amplitude: [1.0, 0.0, 0.0], frequency: 2.0}
fluid:
  - {name: water, x: [0.0, 1.0], y: [0.0, 0.2], z: [0.0, 0.15]}
domain:
  x: [-0.3, 1.3]
  y: [-0.1, 0.3]
  z: [-0.05, .inf]
probes:
  elevation:
    - {name: left, x: 0.02, y: 0.1, motion: tank}
    - {name: right, x: 0.98, y: 0.1, motion: tank}
  pressure:
    - {name: W1, at: [0.0, 0.1, 0.05], motion: tank}
output:
  interval: 0.02
