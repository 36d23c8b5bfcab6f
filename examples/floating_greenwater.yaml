# The seed paper's floating-body case (Figs. 9-11): the plunger channel of the hybrid issue
# (5 m long, h = 0.5 m, interface at z = -0.15 m, T = 1.0 s) with a moored rectangular hull of
# very small freeboard in its middle, in waves large enough to ship water onto its deck. The hull
# is 0.4 m long and 0.1 m high, of uniform density 900 kg/m^3, so it floats with a draft of
# 0.09 m and a freeboard of 0.01 m (one particle spacing); two horizontal springs (20 N/m per m
# each, pretension 5 N/m) stand for the paper's carriage and slider. --set hybrid=false runs it with particles down
# to the bottom. bodies.csv holds sway, heave, roll, loads and the water on deck;
# scripts/bodies.py OUTDIR --plot motions.png draws them (the paper's Fig. 11) and
# scripts/render.py OUTDIR --window 2.0,3.0,-0.2,0.15 a close-up (Fig. 10).
name: floating_greenwater
description: Moored hull with 10 mm freeboard in T = 1.0 s plunger waves, hybrid channel h = 0.5 m
spacing: 0.01
mps: {pressure_gradient: corrected_minimum}
time: {end: 10.0, dt_max: 1.0e-3, output_interval: 0.05, probe_interval: 0.01}
geometry:
  channel: {length: 5.0, depth: 0.5, wall_height: 0.15}
hybrid: true
interface: {depth: 0.15, smoothing: binomial, smoothing_width: 15}
wavemaker: {type: plunger, period: 1.0, amplitude: 0.035, ramp_periods: 2, draft: 0.08, width: 0.3, top: 0.1}
gauges: {from: 0.5, to: 2.1, step: 0.1}
bodies:
  - name: hull
    rectangle: {x: [2.3, 2.7], z: [-0.09, 0.01]}
    density: 900
    moorings:
      - {attachment: [2.3, 0.0], anchor: [1.5, 0.0], stiffness: 20, pretension: 5}
      - {attachment: [2.7, 0.0], anchor: [3.5, 0.0], stiffness: 20, pretension: 5}
