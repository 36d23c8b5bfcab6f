# Free roll decay of a floating box (issue 4): the box of floating_heave_decay.yaml (0.3 m x
# 0.15 m, density 500 kg/m^3, draft 0.075 m, metacentric height GM = KB + BM - KG = 0.0375 + 0.1
# - 0.075 = 0.0625 m), released at a roll angle of 0.1 rad with its sway held (a carriage), so
# that roll about G is the only free motion besides heave. Linear theory (tools/hywave_radiation):
# natural roll period 0.96 s (added inertia 0.114 kg m^2/m against 0.211), damping ratio 0.01.
name: floating_roll_decay
description: Free roll decay of a 0.3 m x 0.15 m box of density 500 kg/m^3, hybrid channel h = 0.5 m
spacing: 0.005
mps: {pressure_gradient: corrected_minimum}
time: {end: 5.0, dt_max: 1.0e-3, output_interval: 0.1, probe_interval: 0.005}
geometry:
  channel: {length: 4.0, depth: 0.5, wall_height: 0.15}
hybrid: true
interface: {depth: 0.15}
bodies:
  - name: box
    rectangle: {x: [1.85, 2.15], z: [-0.075, 0.075]}
    density: 500
    motion: {sway: fixed}
    initial: {angle: 0.1}
