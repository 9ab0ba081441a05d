# A wave flume: a piston paddle at x = 0 makes regular waves of height
# H = 0.08 m and period T = 1.4 s in d = 0.4 m of water (kd = 1.05, L = 2.39 m,
# H / d = 0.2, the breaking limit 0.27 m); they run along a flat bed to a
# damping zone that absorbs them before the wall at the far end. Elevation
# probes G1..G6 every metre from the paddle on, and R1, R2 0.6 m apart (a
# quarter wavelength) for the reflection (Goda & Suzuki 1976).
#
#   parsph cases/wave_flume.yaml
#   mpirun -n 2 parsph cases/wave_flume.yaml
#   python scripts/wave_flume.py wave_flume.h5
#
# The paddle's stroke is linear wavemaker theory's (Biesel's transfer function)
# with Madsen's (1971) second-order correction, started over two periods.
#
# The Wendland kernel at h = 2 dx, no artificial viscosity: with the cubic
# spline at h = 1.3 dx the particles pair up (the median distance to the
# nearest neighbour falls to 0.45 dx within 3 s) and the viscosity that keeps
# that jitter down took a fifth of the wave's height per wavelength (G1 -6.6%,
# 19.7% per L, as the gauges read it then); here 3.6% per L for the incident
# wave (the reflection taken out), G1 -0.4% (docs/validation.md, "Wave
# flume"). Dynamic walls: dummy walls let a particle of the run-up through the
# wall of the standing wave with these settings (cases/standing_wave.yaml).
name: wave_flume
time:
  end: 15.0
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
  # the bed runs on behind the paddle, which swings 4 cm either way of x = 0;
  # listed first, its layers fill the corner (where two walls' layers meet the
  # first one listed keeps them: the paddle's would leave a hole in the bed
  # when it swings back)
  - {name: bed, start: [-0.2, 0.0], end: [9.0, 0.0]}
  - {name: paddle, start: [0.0, 0.0], end: [0.0, 0.7], motion: paddle}
  - {name: end wall, start: [9.0, 0.0], end: [9.0, 0.7]}
motions:
  paddle: {kind: waves, paddle: piston, height: 0.08, period: 1.4, depth: 0.4, order: 2,
           ramp: 2.8}
fluid:
  - {name: water, x: [0.0, 9.0], y: [0.0, 0.4]}
damping:
  - {start: 6.5, end: 9.0, strength: 10.0}
domain:
  x: [-0.3, 9.2]
probes:
  interval: 0.02
  elevation:
    - {name: G1, x: 1.0}
    - {name: G2, x: 2.0}
    - {name: G3, x: 3.0}
    - {name: G4, x: 4.0}
    - {name: G5, x: 5.0}
    - {name: G6, x: 6.0}
    - {name: R1, x: 4.3}
    - {name: R2, x: 4.9}
output:
  interval: 0.5
