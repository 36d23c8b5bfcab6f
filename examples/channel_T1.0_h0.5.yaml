# Hybrid MPS-BEM wave channel of the seed paper (Sueyoshi, Kihara & Kashiwagi, Table 1):
# tank 5 m long, water depth h = 0.5 m, interface at z = -d = -0.15 m, plunger wave maker
# oscillating with period T = 1.0 s and amplitude 2.5 cm. Linear theory: wavelength
# 1.51 m (the paper's hybrid result: 1.49 m).
# --set hybrid=false runs the same tank with particles down to the bottom.
# The tank has no absorber, so the far wall's reflection builds a standing wave over the tank
# within about 10 s; runs of 20 s complete at l0 = 0.01 and 0.005 m (interface.kinematics =
# nonlinear; with the paper's linear kinematics fluid slipped through the interface row at the
# standing wave's nodes from t = 14-17 s). examples/channel_T1.0_h0.5_long.yaml adds an absorber.
name: channel_T1.0_h0.5
description: Plunger-generated regular waves, T = 1.0 s, h = 0.5 m, hybrid with d = 0.15 m
spacing: 0.01
mps: {pressure_gradient: corrected_minimum}   # best wave propagation, see docs/case-format.md
# Relative residual 1e-6 instead of the default 1e-8: a quarter fewer GMRES iterations, the wave's
# length and height the same within the run-to-run scatter (docs/case-format.md, pressure.tolerance).
pressure: {tolerance: 1.0e-6}
time:
  end: 10.0
  # 1 ms. With 1.5 ms the l0 = 0.01 m channel ran its 20 s, but at l0 = 0.005 m fluid slipped
  # through the interface row at x = 0.95 m from t = 8.3 s and the run stopped at 9.36 s.
  dt_max: 1.0e-3
  output_interval: 0.1
  probe_interval: 0.02
geometry:
  channel: {length: 5.0, depth: 0.5, wall_height: 0.15}
hybrid: true
interface: {depth: 0.15, smoothing: binomial, smoothing_width: 15}
wavemaker: {type: plunger, period: 1.0, amplitude: 0.025, ramp_periods: 2, draft: 0.08, width: 0.3, top: 0.1}
gauges: {from: 0.4, to: 4.9, step: 0.1}
