# trees_porous: rows of trees on both sides, canopies with foliage density
# 0.7 /m (porous); otherwise identical to trees_solid.yaml.
seed: 23
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 80
ego:
  lane: 1
  run_length: 60
objects:
  - tree: { foliage_density: 0.7 }
    row: { side: left, offset: 9, start: 0, end: 80, spacing: 6, jitter: 1.0 }
  - tree: { foliage_density: 0.7 }
    row: { side: right, offset: 9, start: 3, end: 80, spacing: 6, jitter: 1.0 }
