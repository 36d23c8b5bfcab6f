# Wave channel of the seed paper's Table 1 with a fixed bottom: h = d = 0.15 m, pure MPS (no
# lower region), plunger period T = 1.0 s, amplitude 2.5 cm. Linear theory: wavelength 1.09 m
# (the paper: 1.08 m).
name: channel_T1.0_h0.15
description: Plunger-generated regular waves, T = 1.0 s, h = 0.15 m, particles to the bottom (the paper's "fixed bottom" case)
spacing: 0.01
mps: {pressure_gradient: corrected_minimum}   # best wave propagation, see docs/case-format.md
time:
  end: 10.0
  dt_max: 1.0e-3
  output_interval: 0.1
  probe_interval: 0.02
geometry:
  channel: {length: 5.0, depth: 0.15, wall_height: 0.15}
hybrid: false
wavemaker: {type: plunger, period: 1.0, amplitude: 0.025, ramp_periods: 2, draft: 0.08, width: 0.3, top: 0.1}
gauges: {from: 0.4, to: 4.9, step: 0.1}
