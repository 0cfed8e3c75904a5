# Training scene: a right curve; buildings and poles on the left, sparse trees on the right.
seed: 209
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 50
    - arc: { radius: 80, angle_deg: -45 }
    - straight: 65
ego: { lane: 1, run_length: 150 }
objects:
  - building: { length: 30, depth: 12, height: 12 }
    at: { s: 5, d: 12 }
  - pole: {}
    row: { side: left, offset: 7.8, start: 40, end: 172, spacing: 8, jitter: 0.6 }
  - tree: {}
    row: { side: right, offset: 9.5, start: 4, end: 172, spacing: 10, jitter: 1.5, lateral_jitter: 0.5 }
traffic:
  - { lane: 0, start_s: 30, speed: 2.5, start_jitter: 4 }
