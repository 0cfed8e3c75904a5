# trees_porous: tree rows on both sides, the benchmark's default trees
# (porous canopies), for the odometry study (docs/odometry-study.md).
seed: 205
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 175
ego:
  lane: 1
  run_length: 150
objects:
  - tree: {}
    row: { side: left, offset: 8.5, start: 3, end: 172, spacing: 5, jitter: 0.8, lateral_jitter: 0.5 }
  - tree: {}
    row: { side: right, offset: 8.5, start: 5, end: 172, spacing: 5, jitter: 0.8, lateral_jitter: 0.5 }
