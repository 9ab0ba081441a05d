# Wave maker and slope (seed paper, scene 3): a vertical plate at x = 0 moves
# right at 0.8 m/s for 0.3 s, then stops; a flat floor runs to x = 0.5 m and a
# plane slope rises from (0.5, 0) at 5 degrees over 2.5 m. The water fills
# everything below y = 0.05 m inside these walls. The plate drives a bore; after
# it stops the surge runs up the slope, its crest overtakes its foot and plunges.
#
#   parsph cases/wave_maker.yaml
#   mpirun -n 2 parsph cases/wave_maker.yaml
#   python scripts/wave_gauge.py wave_maker.h5 --x 0.4 0.6 0.8
#
# The paper's fixed dt = 1e-4 s is past the acoustic limit (0.25 h / c0 =
# 8.2e-5 s with c0 = 10 sqrt(2 g 0.05) = 9.9 m/s at dx = 2.5 mm), so dt is auto.
name: wave_maker
time:
  end: 1.5
  dt: auto
particles:
  dx: 0.0025
physics:
  alpha: 0.01
walls:
  - {name: plate, start: [0.0, 0.0], end: [0.0, 0.5], motion: plate}
  - {name: floor, start: [0.0, 0.0], end: [0.5, 0.0]}
  - {name: slope, start: [0.5, 0.0], angle: 5.0, length: 2.5, side: left}
motions:
  plate: {kind: constant, velocity: [0.8, 0.0], duration: 0.3}
fluid:
  # the block is cut by the slope: only what lies above it is water
  - {name: still water, x: [0.0, 1.2], y: [0.0, 0.05]}
domain:
  x: [-0.05, 3.05]
  y: [-0.05, .inf]
output:
  interval: 0.02
