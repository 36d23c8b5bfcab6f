# 60 periods of regular piston waves with the absorbing zone (issue 6): kh = 1 in h = 0.2 m
# (T = 1.028 s, linear wavelength 1.257 m), target height 3 cm by Biesel's transfer function, a
# 5 m channel whose last 1.5 wavelengths (1.9 m) are the default absorber. Pure MPS, l0 = 0.01 m
# (coarse for the height: hywave check warns). scripts/validate.py --only wavemakers measures the
# height per period around 1 m and 2 m from the paddle and whether it stays steady. Gauges from
# 0.1 m show the height near the paddle; frames every 5 periods (5.14 s) are at one phase of the
# paddle, for the mean drift between two of them (waves.py --drift).
name: piston_longrun
description: 60 periods of kh = 1 piston waves, H = 3 cm, h = 0.2 m, absorber at the far end
spacing: 0.01
mps: {pressure_gradient: corrected_minimum}
time: {end: 61.68, dt_max: 1.0e-3, output_interval: 5.14, probe_interval: 0.02}
geometry:
  channel: {length: 5.0, depth: 0.2, wall_height: 0.12}
wavemaker: {type: piston, period: 1.028, height: 0.03, ramp_periods: 2}
absorber: {}
gauges: {from: 0.1, to: 3.0, step: 0.05}
