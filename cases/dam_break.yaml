# Dam break (seed paper, scene 1): a 0.3 m x 0.3 m water column of 60 x 60
# particles collapses onto a floor 3 m long; there is a wall on the left only,
# and water running past x = 3 m leaves the domain (removed and counted).
#
#   parsph cases/dam_break.yaml
#   mpirun -n 2 parsph cases/dam_break.yaml
#
# The paper steps with a fixed dt = 1e-4 s. At dx = 0.005 m, h = 1.3 dx and
# c0 = 10 sqrt(2 g 0.3) = 24.3 m/s the acoustic limit 0.25 h / c0 is 6.7e-5 s,
# so a fixed 1e-4 s is refused; the stable step is taken each step instead.
#
# For pressures and loads add --set physics.density_diffusion=0.1: the paper's
# method gives a pressure field whose particle-to-particle noise is 0.7 rho0 g H
# at this dx (0.44 at 2.5 mm), density diffusion 0.08 (0.04); see the README's
# "Error against run time". --set time.scheme=kick_drift_kick gives the same
# front in 0.65 of the time (one evaluation of the rates per step).
name: dam_break
time:
  end: 0.6          # s; the Martin & Moyce data end at T = t sqrt(g/a) = 3.32, t = 0.58 s
  dt: auto
particles:
  dx: 0.005
  h_factor: 1.3
physics:
  rho0: 1000.0
  gravity: 9.81
  sound_speed_factor: 10.0
  alpha: 0.01
  beta: 0.0
boundary:
  p1: 4
  p2: 2
walls:
  - {name: floor, start: [0.0, 0.0], end: [3.0, 0.0]}
  - {name: left wall, start: [0.0, 0.0], end: [0.0, 0.5]}
fluid:
  - {name: column, x: [0.0, 0.3], y: [0.0, 0.3]}
domain:
  x: [-0.05, 3.0]   # past the end of the floor the water is gone
  y: [-0.05, .inf]
output:
  interval: 0.01
