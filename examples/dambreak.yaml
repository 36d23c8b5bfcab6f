# Collapse of a water column (Martin & Moyce 1952; Koshizuka & Oka 1996, sec. IV.A):
# a column L wide and 2L high in a tank 4L wide, L = 0.146 m, released at t = 0.
# Reference data for the surge front: examples/data/dambreak_front.csv.
name: dambreak
description: Water column L = 0.146 m wide, 2L high, collapsing in a tank 4L wide
spacing: 0.00365          # L / 40
fluid:
  density: 1000.0
  kinematic_viscosity: 1.0e-6
time:
  end: 0.4
  cfl: 0.2
  dt_max: 5.0e-4
  output_interval: 0.02
  probe_interval: 0.005
geometry:
  fluid:
    - rectangle: {x: [0.0, 0.146], z: [0.0, 0.292]}
  walls:
    - points: [[0.0, 0.438], [0.0, 0.0], [0.584, 0.0], [0.584, 0.438]]
probes:
  - {name: front, kind: front}
  - {name: p_right_wall, kind: pressure, x: 0.582, z: 0.02}
