# Reflection of the absorbing zone (issue 6): regular piston waves of kh = 2 in h = 0.3 m
# (T = 0.7913 s, linear wavelength 0.9425 m), target height 3 cm by Biesel's transfer function,
# pure MPS at l0 = 0.01 m. Gauges every 0.05 m over one wavelength from 0.6 m (two depths from the
# paddle, where its evanescent modes have died out); a quarter wavelength further on starts the
# default absorber (the last 1.5 wavelengths of the channel). scripts/validate.py --only absorber
# runs it at kh = 1, 2 and 3 (--set wavemaker.period=..., geometry.channel.length=...,
# gauges.to=...) and separates the incident and reflected waves over the gauge array
# (scripts/waves.py, reflection_array).
name: piston_reflection
description: kh = 2 piston waves, H = 3 cm, h = 0.3 m, for the absorber's reflection coefficient
spacing: 0.01
mps: {pressure_gradient: corrected_minimum}
time: {end: 19.0, dt_max: 1.0e-3, output_interval: 5.0, probe_interval: 0.02}
geometry:
  channel: {length: 3.2, depth: 0.3, wall_height: 0.12}
wavemaker: {type: piston, period: 0.7913, height: 0.03, ramp_periods: 2}
absorber: {}
gauges: {from: 0.6, to: 1.55, step: 0.05}
