# The standard performance benchmark (issue 5): a water column 1 m wide and 2 m high collapsing
# in a tank 4 m long and 3 m high, l0 = 0.01 m (20,000 fluid particles), 0.2 s simulated.
# scripts/bench.py runs it as it stands and scales it with --set spacing=... for the size sweep;
# bench/micro_benchmarks.cpp builds its particle sets from it. Not a validation case: the
# dam-break physics is checked on examples/dambreak.yaml.
name: bench_dambreak
description: Benchmark dam break, column 1 m x 2 m in a tank 4 m x 3 m, l0 = 0.01 m
spacing: 0.01
fluid:
  density: 1000.0
  kinematic_viscosity: 1.0e-6
time:
  end: 0.2
  cfl: 0.2
  dt_max: 5.0e-4
  output_interval: 0.1
  probe_interval: 0.01
# Relative residual 1e-6 instead of the default 1e-8: 7.85 instead of 10.69 CG iterations a step,
# the front position the same to 1e-6 m (docs/case-format.md, pressure.tolerance).
pressure: {tolerance: 1.0e-6}
geometry:
  fluid:
    - rectangle: {x: [0.0, 1.0], z: [0.0, 2.0]}
  walls:
    - points: [[0.0, 3.0], [0.0, 0.0], [4.0, 0.0], [4.0, 3.0]]
probes:
  - {name: front, kind: front}
