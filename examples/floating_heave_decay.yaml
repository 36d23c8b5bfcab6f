# Free heave decay of a floating box (issue 4): box 0.3 m wide and 0.15 m high, density
# 500 kg/m^3 (draft 0.075 m at rest), released 15 mm above its rest position in the middle of a
# 4 m hybrid channel, h = 0.5 m, interface at z = -0.15 m. Linear theory (tools/hywave_radiation,
# the project's frequency-domain BEM): natural period 0.855 s, added mass 32.0 kg/m (1.42 times
# the mass), damping ratio 0.16. Radiated waves need about 5 s to come back from the end walls.
# scripts/validate.py --only floating compares the decay with theory.
name: floating_heave_decay
description: Free heave decay of a 0.3 m x 0.15 m box of density 500 kg/m^3, hybrid channel h = 0.5 m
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
    initial: {offset: [0, 0.015]}
