# pole_spacing_6m: the paper's ablation (Table I, Fig. 8): one pole every
# 6 m on the left against dense trees on the right; only the pole density
# changes between the five ablation scenes.
seed: 206
# Its pole rows' spacing is the variable of the report's APE-against-density figure.
ablation: pole_spacing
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
    row: { side: left, offset: 7.8, start: 4, end: 172, spacing: 6, jitter: 0.3 }
  - tree: { foliage_density: 0.9 }
    row: { side: right, offset: 8.5, start: 3, end: 172, spacing: 5, jitter: 0.8, lateral_jitter: 0.5 }
