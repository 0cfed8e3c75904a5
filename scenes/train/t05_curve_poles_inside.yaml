# Training scene: a left curve; poles on the inside (left), trees outside.
seed: 205
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 30
    - arc: { radius: 55, angle_deg: 60 }
    - straight: 90
ego: { lane: 1, run_length: 150 }
objects:
  - pole: {}
    row: { side: left, offset: 7.8, start: 4, end: 172, spacing: 7, jitter: 0.5 }
  - tree: { foliage_density: 1.0 }
    row: { side: right, offset: 9.0, start: 4, end: 172, spacing: 5, jitter: 1.0, lateral_jitter: 0.5 }
