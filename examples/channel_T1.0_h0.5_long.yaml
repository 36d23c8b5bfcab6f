# The hybrid T = 1.0 s, h = 0.5 m channel of examples/channel_T1.0_h0.5.yaml lengthened to hold
# five wavelengths (linear theory: 1.513 m) between the wave maker and an absorbing zone, for
# issue 6's height-loss target (under 1 % per wavelength over the first five wavelengths):
# 10.3 m long, the last 2.3 m (1.5 wavelengths, the default) the absorber. Gauges every 0.1 m
# from 0.5 m to 8.0 m. scripts/validate.py --only long_channel runs it with each interface
# option and fits the height along the gauges.
name: channel_T1.0_h0.5_long
description: Plunger waves, T = 1.0 s, h = 0.5 m, hybrid d = 0.15 m, 10.3 m tank with absorber
spacing: 0.01
mps: {pressure_gradient: corrected_minimum}
time:
  end: 20.0
  dt_max: 1.0e-3
  output_interval: 1.0
  probe_interval: 0.02
geometry:
  channel: {length: 10.3, depth: 0.5, wall_height: 0.15}
hybrid: true
interface: {depth: 0.15, smoothing: binomial, smoothing_width: 15}
wavemaker: {type: plunger, period: 1.0, amplitude: 0.025, ramp_periods: 2, draft: 0.08, width: 0.3, top: 0.1}
absorber: {}
gauges: {from: 0.5, to: 8.0, step: 0.1}
