# trees_solid: trees_porous.yaml with solid canopies (foliage density
# 1000 /m), for the odometry study (docs/odometry-study.md).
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
  - tree: { foliage_density: 1000 }
    row: { side: left, offset: 8.5, start: 3, end: 172, spacing: 5, jitter: 0.8, lateral_jitter: 0.5 }
  - tree: { foliage_density: 1000 }
    row: { side: right, offset: 8.5, start: 5, end: 172, spacing: 5, jitter: 0.8, lateral_jitter: 0.5 }
