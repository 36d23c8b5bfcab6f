# Sloshing: the second standing-wave mode of a closed tank 1 m long and 0.5 m deep, started from
# the surface z = a cos(2 pi x / 1 m) with the water at rest. Linear theory:
# omega^2 = g k tanh(k h), k = 2 pi / 1 m: period 0.8018 s. scripts/waves.py --standing OUTDIR
# measures the period from the gauge array. --set hybrid=false runs it with particles to the
# bottom.
name: sloshing
description: Mode-2 standing wave in a closed 1 m x 0.5 m tank, hybrid with d = 0.15 m
spacing: 0.01
mps: {pressure_gradient: corrected_minimum}
time: {end: 4.0, dt_max: 1.0e-3, output_interval: 0.1, probe_interval: 0.01}
geometry:
  channel: {length: 1.0, depth: 0.5, wall_height: 0.1, standing_wave: {amplitude: 0.02, mode: 2}}
hybrid: true
interface: {depth: 0.15}
gauges: {from: 0.025, to: 0.975, step: 0.05}
