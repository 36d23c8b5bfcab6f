# Still water at rest: 1 m long and h = 0.5 m deep, calm surface at z = 0, bottom at z = -h.
# Checks: bottom pressure = rho g h, pressure linear in depth, flat surface, nothing lost.
name: hydrostatic
description: Still water 1 m x 0.5 m at rest for 2 s
spacing: 0.01
time:
  end: 2.0
  dt_max: 1.0e-3
  output_interval: 0.1
  probe_interval: 0.01
geometry:
  fluid:
    - rectangle: {x: [0.0, 1.0], z: [-0.5, 0.0]}
  walls:
    - points: [[0.0, 0.2], [0.0, -0.5], [1.0, -0.5], [1.0, 0.2]]
probes:
  - {name: p_bottom, kind: pressure, x: 0.5, z: -0.5}
  - {name: p_depth_40cm, kind: pressure, x: 0.5, z: -0.4}
  - {name: p_depth_30cm, kind: pressure, x: 0.5, z: -0.3}
  - {name: p_depth_20cm, kind: pressure, x: 0.5, z: -0.2}
  - {name: p_depth_10cm, kind: pressure, x: 0.5, z: -0.1}
  - {name: eta_x10cm, kind: elevation, x: 0.105}
  - {name: eta_x50cm, kind: elevation, x: 0.505}
  - {name: eta_x90cm, kind: elevation, x: 0.895}
