# Still water (hydrostatic test): a tank 1 m wide with walls 0.5 m high and
# 0.3 m of water at rest, for 2 s. The particles must stay where they are and
# the pressure must stay at rho0 g (H - y).
#
#   parsph cases/still_water.yaml
#   python scripts/still_water_check.py still_water.h5
#
# Beyond the seed paper's method, as its one Lennard-Jones row cannot hold
# water still: with it the bottom rows are squeezed against the wall (bottom
# pressure 30% high) and the square lattice, under the cubic spline at
# h = 1.3 dx, re-arranges by more than dx within a second. So this tank uses
#   - dummy-particle walls (Adami et al. 2012), which complete the kernel
#     support next to walls and carry the hydrostatic pressure,
#   - the Wendland C2 kernel at h = 2 dx, stable for a compressed lattice,
#   - delta-SPH density diffusion (delta = 0.1, hydrostatic part removed).
# The stable step (c0 = 10 sqrt(2 g 0.3) = 24.3 m/s, h = 0.02 m) is 2e-4 s.
name: still_water
time:
  end: 2.0
  dt: auto
particles:
  dx: 0.01
  h_factor: 2.0
  kernel: wendland_c2
physics:
  alpha: 0.01
  density_diffusion: 0.1
boundary:
  method: dummy
walls:
  - {name: floor, start: [0.0, 0.0], end: [1.0, 0.0]}
  - {name: left wall, start: [0.0, 0.0], end: [0.0, 0.5]}
  - {name: right wall, start: [1.0, 0.0], end: [1.0, 0.5]}
fluid:
  - {name: water, x: [0.0, 1.0], y: [0.0, 0.3]}
output:
  interval: 0.1
