# km_two_bends: a 1 km drive at 8 m/s, two 60-degree bends, poles every 4 m
# on the left, trees every 5 m on the right, bus stops: the odometry's drift
# at speed and scale (docs/odometry-study.md), not part of the benchmark.
seed: 301
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 230
    - arc: { radius: 120, angle_deg: 60 }
    - straight: 300
    - arc: { radius: 120, angle_deg: -60 }
    - straight: 300
ego:
  lane: 1
  v_des: 8
  run_length: 1000
objects:
  - pole: {}
    row: { side: left, offset: 7.8, start: 4, end: 1075, spacing: 4, jitter: 0.4 }
  - tree: {}
    row: { side: right, offset: 8.5, start: 3, end: 1075, spacing: 5, jitter: 0.8, lateral_jitter: 0.5 }
  - platform: {}
    row: { side: left, offset: 8.6, start: 25, end: 1075, spacing: 60, jitter: 2.0 }
