# Still water (hydrostatic test): a closed-bottom tank 1 m wide with 0.3 m of
# water at rest. The particles must stay where they are and the pressure must
# settle to rho g (H - y).
#
#   parsph cases/still_water.yaml
#
# The stable step (c0 = 10 sqrt(2 g 0.3) = 24.3 m/s, h = 0.013 m) is 1.3e-4 s.
name: still_water
time:
  end: 2.0
  dt: auto
particles:
  dx: 0.01
physics:
  alpha: 0.01
walls:
  - {name: floor, start: [0.0, 0.0], end: [1.0, 0.0]}
  - {name: left wall, start: [0.0, 0.0], end: [0.0, 0.5]}
  - {name: right wall, start: [1.0, 0.0], end: [1.0, 0.5]}
fluid:
  - {name: water, x: [0.0, 1.0], y: [0.0, 0.3]}
output:
  interval: 0.1
