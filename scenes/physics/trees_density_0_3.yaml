# trees_density_0_3: scenes/ablation/pole_spacing_8m.yaml with crowns of
# extinction 0.3 /m instead of 0.9: the drift-physics study's item (c).
seed: 208
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 175
ego:
  lane: 1
  run_length: 150
objects:
  - pole: {}
    row: { side: left, offset: 7.8, start: 4, end: 172, spacing: 8, jitter: 0.3 }
  - tree: { foliage_density: 0.3 }
    row: { side: right, offset: 8.5, start: 3, end: 172, spacing: 5, jitter: 0.8, lateral_jitter: 0.5 }
