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
# acoustic limit (0.25 h / c0 = 4.7e-5 s, c0 = 10 sqrt(2 g 0.15)), so dt is auto.
#
# Not the paper's settings: c0 = 15 sqrt(2 g 0.15) = 25.7 m/s (the paper's rule
# gives 17.2 m/s) and density diffusion 0.1 (delta-SPH). The colliding waves and
# the jets up the walls reach 6-9 m/s, Mach 0.4-0.5 at the paper's c0, and
# compress the water where they meet: at dx = 5 mm the paper's settings were
# stopped by the guard at t = 1.54 s (1302 kg/m^3 mid-tank), with diffusion
# alone at 4.48 s; with both, the run reached 5 s with at most 15.5% density
# deviation (c0 = 20 sqrt(2 g 0.15): 12.6%). The cost: 1.5 times the steps.
# With the predictor-corrector that was not enough at this file's dx = 2.5 mm:
# run to 5 s on 2 ranks, the guard stopped it at t = 1.80 s (1307 kg/m^3 at
# x = 0.60 m, y = 0.08 m; fastest particles 12.7 m/s). With the kick-drift-kick
# step below it runs to 5 s (largest density deviation 0.234; 0.19% of the
# water spills over the walls and leaves as outflow).
# Density diffusion also makes the wall pressures readable: in the dam break
# it cuts the particle-to-particle pressure noise tenfold (README, "Error
# against run time"); keep it for loads. Put pressure probes on the walls with
# the tank's motion so that they ride with it (probes.pressure: [{name: W1,
# at: [0.0, 0.05], motion: tank}]). These Lennard-Jones walls read 4-14% above
# hydrostatic in a tank at rest at dx = 1 cm (dummy walls: within 1.2%; README,
# "Probes"); dummy walls hold this 2 Hz forcing at dx = 5 mm (to 5 s, largest
# density deviation 0.212) but not at 1 cm: a particle of the jet up the right
# wall went through it at t = 2.03 s (0.44 m up), and with the
# predictor-corrector one went under the floor at 1.54 s. The wall probes'
# noise is alike (scripts/results/probe_noise_sloshing.txt).
#
# Also not the paper's: the kick-drift-kick step (velocity Verlet, one
# evaluation of the rates per step instead of the predictor-corrector's two).
# At this dx over the main job's 1 s on 2 ranks it took 166 s against 246 s,
# the elevations at the walls within 4 mm RMS of the predictor-corrector's
# (ranges 0.34 and 0.45 m), largest density deviation 0.160 against 0.148; at
# dx = 5 mm it also runs to 5 s (0.182).
# The paper's settings: --set physics.sound_speed_factor=10
#                       --set physics.density_diffusion=0
#                       --set time.scheme=predictor_corrector
name: sloshing
time:
  end: 1.0
  dt: auto
  scheme: kick_drift_kick
particles:
  dx: 0.0025
physics:
  alpha: 0.01
  sound_speed_factor: 15.0
  density_diffusion: 0.1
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
