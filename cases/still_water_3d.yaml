# Still water in 3D (hydrostatic test): a tank 0.5 m long, 0.25 m wide and
# 0.4 m high, open at the top, with 0.25 m of water at rest, for 1 s. The
# particles must stay where they are and the pressure must stay at
# rho0 g (H - z): gravity acts along -z in a 3D case.
#
#   parsph cases/still_water_3d.yaml
#   mpirun -n 2 parsph cases/still_water_3d.yaml
#
# The tank is one box wall (`open: [top]`): its five faces meet at edges and
# corners, which the wall particles fill without gaps or doubles. As in the 2D
# tank (cases/still_water.yaml): dummy-particle walls (Adami et al. 2012),
# the Wendland C2 kernel and density diffusion 0.1 with the hydrostatic part
# removed; h = 1.5 dx keeps a particle's neighbours near 110 (at 2 dx, as in
# 2D, it would be 270). The probes sit on the floor, at mid-depth and on a
# side wall; the elevation probe on the vertical line through the middle.
name: still_water_3d
time:
  end: 1.0
  dt: auto
particles:
  dx: 0.0125
  h_factor: 1.5
  kernel: wendland_c2
physics:
  alpha: 0.01
  density_diffusion: 0.1
boundary:
  method: dummy
walls:
  - {name: tank, x: [0.0, 0.5], y: [0.0, 0.25], z: [0.0, 0.4], open: [top]}
fluid:
  - {name: water, x: [0.0, 0.5], y: [0.0, 0.25], z: [0.0, 0.25]}
probes:
  pressure:
    - {name: floor, at: [0.25, 0.125, 0.0]}
    - {name: middle, at: [0.25, 0.125, 0.125]}
    - {name: side, at: [0.0, 0.125, 0.05]}
  elevation:
    - {name: surface, x: 0.25, y: 0.125}
output:
  interval: 0.1
