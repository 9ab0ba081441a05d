# Dam break against a wall (Lobovsky, Botia-Vera, Castellana, Mas-Soler &
# Souto-Iglesias 2014, J. Fluids Struct. 48, 407-434; the H = 300 mm series):
# a water column 0.6 m long and 0.3 m high against the left wall of a tank
# 1.61 m long and 0.6 m high collapses, runs along the floor and hits the
# downstream wall at x = 1.61 m, where the experiment's pressure sensors 1-4
# sit at 3, 15, 30 and 80 mm above the floor (probes S1..S4, flush with the
# wall); F is the force of the water on that wall (N per metre of width).
#
#   parsph cases/wall_impact.yaml
#   mpirun -n 2 parsph cases/wall_impact.yaml
#   python scripts/wall_impact.py wall_impact.h5
#
# It checks a wall load against an experiment: sensor 2's impact peak and the
# pressure after it against the band of about 100 repetitions (2.5, 50 and
# 97.5 percentiles, parsph/data/lobovsky_2014_h300_sensor2_band.csv), sensors
# 1, 3 and 4 against one measured curve each, and the noise of the reading.
# The experiment's tank is 0.15 m wide; this case is its 2D section.
# dx = H / 60 = 5 mm (7 200 fluid particles); the run ends at
# t sqrt(g / H) = 7.15 (1.25 s), where the band ends.
# Settings for loads: dummy walls (a pressure at the wall from the fluid's,
# Adami et al. 2012) and density diffusion 0.1, the kick-drift-kick step.
name: wall_impact
time:
  end: 1.25
  dt: auto
  scheme: kick_drift_kick
particles:
  dx: 0.005
  h_factor: 1.3
physics:
  alpha: 0.01
  density_diffusion: 0.1
boundary:
  method: dummy
walls:
  - {name: floor, start: [0.0, 0.0], end: [1.61, 0.0]}
  - {name: left wall, start: [0.0, 0.0], end: [0.0, 0.6]}
  - {name: downstream wall, start: [1.61, 0.0], end: [1.61, 0.6]}
fluid:
  - {name: column, x: [0.0, 0.6], y: [0.0, 0.3]}
probes:
  interval: 0.0005
  pressure:
    - {name: S1, at: [1.61, 0.003]}
    - {name: S2, at: [1.61, 0.015]}
    - {name: S3, at: [1.61, 0.03]}
    - {name: S4, at: [1.61, 0.08]}
  force:
    - {name: F, wall: downstream wall}
output:
  interval: 0.02
