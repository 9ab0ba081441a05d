# Sloshing tank (seed paper, scene 4): a tank 1 m wide with walls 0.5 m high
# holds water 0.15 m deep and sways horizontally with u(t) = sin(2 pi 2 t) m/s.
# The walls squeeze the water; waves run from each wall across and collide.
# The 2 Hz forcing is close to the tank's fifth natural mode (1.958 Hz) and
# accelerates the tank at 2 pi 2 = 12.6 m/s^2, 1.3 g: an extreme case.
#
#   mpirun -n 2 parsph cases/sloshing.yaml
#   parsph cases/sloshing.yaml --set time.end=5
#   python scripts/wave_gauge.py sloshing.h5 --x 0.02 0.98 --moving
#
# At dx = 2.5 mm (24 000 particles) the paper's fixed dt = 1e-4 s is past the
# acoustic limit (0.25 h / c0), so dt is auto.
#
# Not the paper's settings (the paper's walls, Lennard-Jones, are kept):
# - The Riemann-solver sums (Zhang, Hu & Adams 2017) in place of the artificial
#   viscosity, with the Wendland kernel at h = 2 dx (the settings for wall
#   loads, docs/validation.md "Wall loads"): the pressure follows the flow
#   instead of showing the sound. At dx = 5 mm over t = 0.5-2 s against the
#   seed paper's sums with density diffusion 0.1 (cubic spline, h = 1.3 dx):
#   the particle-to-particle pressure noise 0.073 against 0.244 rho0 g h, the
#   wall probes' noise (2 and 5 cm up the left wall) 0.17 and 0.22 against 0.24
#   and 0.31, the largest density deviation 0.055 against 0.145
#   (scripts/probe_noise.py, scripts/results/probe_noise_sloshing.txt). The
#   cost, this file's 1 s at 2.5 mm on 2 ranks back to back: 22 314 steps in
#   222.8 s against 35 079 in 183.5 s, 1.21 times (docs/performance.md). At dx = 1 cm these settings run
#   the 2 Hz forcing to 5 s (largest density deviation 0.037) and give the
#   free first mode at 0.559 Hz against linear theory's 0.586 (-4.5%: h is
#   then depth / 7.5; the seed paper's sums gave 0.576); with dummy walls they
#   let a surface particle through the left wall at t = 5.07 s of the free
#   sloshing at 1 cm.
# - c0 = 15 sqrt(2 g 0.15) = 25.7 m/s (the paper's rule gives 17.2 m/s): the
#   colliding waves and the jets up the walls reach 6-9 m/s, Mach 0.4-0.5 at
#   the paper's c0, and compress the water where they meet (with the seed
#   paper's sums at dx = 5 mm the paper's c0 was stopped by the guard at
#   t = 1.54 s, 1302 kg/m^3 mid-tank).
# - The kick-drift-kick step (velocity Verlet, one evaluation of the rates per
#   step instead of the predictor-corrector's two): with the seed paper's sums
#   at dx = 2.5 mm the predictor-corrector was stopped by the guard at
#   t = 1.80 s (1307 kg/m^3), the kick-drift-kick ran to 5 s.
# Put pressure probes on the walls with the tank's motion so that they ride
# with it (probes.pressure: [{name: W1, at: [0.0, 0.05], motion: tank}]).
# The paper's settings: --set physics.formulation=standard --set physics.alpha=0.01
#                       --set particles.kernel=cubic_spline --set particles.h_factor=1.3
#                       --set physics.sound_speed_factor=10
#                       --set time.scheme=predictor_corrector
name: sloshing
time:
  end: 1.0
  dt: auto
  scheme: kick_drift_kick
particles:
  dx: 0.0025
  kernel: wendland_c2
  h_factor: 2.0
physics:
  formulation: riemann
  sound_speed_factor: 15.0
walls:
  - {name: floor, start: [0.0, 0.0], end: [1.0, 0.0], motion: tank}
  - {name: left wall, start: [0.0, 0.0], end: [0.0, 0.5], motion: tank}
  - {name: right wall, start: [1.0, 0.0], end: [1.0, 0.5], motion: tank}
motions:
  tank: {kind: sine, amplitude: [1.0, 0.0], frequency: 2.0}
fluid:
  - {name: water, x: [0.0, 1.0], y: [0.0, 0.15]}
domain:
  x: [-0.3, 1.3]
  y: [-0.05, .inf]
output:
  interval: 0.01
