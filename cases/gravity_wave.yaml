# Gravity waves from a hump (seed paper, scene 2): an open tank 3 m long with
# walls 0.5 m high holds a still layer 0.15 m deep carrying a half-sine hump
# 0.15 m high over 1.25 <= x <= 1.75 m. The hump collapses and splits into two
# equal waves running left and right.
#
#   parsph cases/gravity_wave.yaml
#   mpirun -n 2 parsph cases/gravity_wave.yaml
#   python scripts/wave_gauge.py gravity_wave.h5 --x 0.75 1.5 2.25
#
# About 80 000 particles at the paper's dx = 2.5 mm. The paper's fixed
# dt = 1e-4 s is past the acoustic limit (0.25 h / c0 = 3.3e-5 s with
# c0 = 10 sqrt(2 g 0.3), the hump's top setting the depth), so dt is auto.
name: gravity_wave
time:
  end: 0.55
  dt: auto
particles:
  dx: 0.0025
physics:
  alpha: 0.01
walls:
  - {name: floor, start: [0.0, 0.0], end: [3.0, 0.0]}
  - {name: left wall, start: [0.0, 0.0], end: [0.0, 0.5]}
  - {name: right wall, start: [3.0, 0.0], end: [3.0, 0.5]}
fluid:
  - {name: layer with hump, x: [0.0, 3.0], y: [0.0, 0.15], hump_height: 0.15,
     hump_x: [1.25, 1.75]}
output:
  interval: 0.05
