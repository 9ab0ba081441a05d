# SPHERIC Test 2 (Kleefsman et al. 2005, J. Comput. Phys. 206, 363; the MARIN
# experiment; Issa & Violeau 2006, SPHERIC test case 2): a dam break in a tank
# 3.22 x 1 x 1 m, open at the top, the water 1.228 m long, 1 m wide and 0.55 m
# deep against the wall at x = 3.22 m, running against a box 0.161 x 0.403 x
# 0.161 m standing on the floor. The geometry, the pressure sensors P1-P8 (on
# the box's front and top faces), the height gauges H1-H4 (vertical lines on
# the centreline; H4 in the reservoir) are those of
# parsph/data/spheric_test2_geometry.csv, in its frame (x from the wall
# opposite the reservoir, y across, z up); the measured heights are in
# parsph/data/spheric_test2_heights.csv (both with their sources). The probe F is the force of the water on the
# box (its components, N).
#
#   parsph cases/dam_break_3d.yaml
#   mpirun -n 2 parsph cases/dam_break_3d.yaml
#   python scripts/spheric_test2.py dam_break_3d.h5
#
# It checks a 3D flow against an experiment: the front's arrival at H3, H2,
# H1, its impact on the box and the heights at the gauges over 0-6 s.
# Settings: dynamic walls (as DualSPHysics' DBC, which the side-by-side runs
# use), Wendland C2 at h = 1.5 dx, density diffusion 0.1, the kick-drift-kick
# step; c0 = 10 sqrt(2 g 0.55) = 32.9 m/s. At dx = 2 cm and finer add
# --set physics.sound_speed_factor=14 (c0 = 46 m/s, about DualSPHysics' 45.2 m/s
# for this case): with 32.9 m/s the front went through the box's top at its
# impact (t = 0.35 s) at 2 cm; at 4 cm the higher c0 gave larger errors at H1
# and H2 (docs/validation.md; those runs were of the column with a tunnel
# through it, which the set-up no longer cuts). The default dx = 4 cm has
# 9 750 fluid and 24 928 wall particles (DualSPHysics' run of this case at
# dp = 4 cm, with the depth rounded up to 0.56 m, has 10 850 and 25 067).
name: dam_break_3d
time:
  end: 6.0
  dt: auto
  scheme: kick_drift_kick
particles:
  dx: 0.04
  h_factor: 1.5
  kernel: wendland_c2
physics:
  alpha: 0.01
  density_diffusion: 0.1
boundary:
  method: dynamic
walls:
  - {name: tank, x: [0.0, 3.22], y: [0.0, 1.0], z: [0.0, 1.0], open: [top]}
  - {name: box, x: [0.6635, 0.8245], y: [0.2985, 0.7015], z: [0.0, 0.161], open: [bottom]}
fluid:
  - {name: water, x: [1.992, 3.22], y: [0.0, 1.0], z: [0.0, 0.55]}
probes:
  interval: 0.005
  pressure:
    - {name: P1, at: [0.8245, 0.471, 0.021]}
    - {name: P2, at: [0.8245, 0.471, 0.061]}
    - {name: P3, at: [0.8245, 0.471, 0.101]}
    - {name: P4, at: [0.8245, 0.471, 0.141]}
    - {name: P5, at: [0.8035, 0.471, 0.161]}
    - {name: P6, at: [0.7635, 0.471, 0.161]}
    - {name: P7, at: [0.7235, 0.471, 0.161]}
    - {name: P8, at: [0.6835, 0.471, 0.161]}
  elevation:
    - {name: H1, x: 0.496, y: 0.5}
    - {name: H2, x: 0.992, y: 0.5}
    - {name: H3, x: 1.488, y: 0.5}
    - {name: H4, x: 2.638, y: 0.5}
  force:
    - {name: F, wall: box}
output:
  interval: 0.1
