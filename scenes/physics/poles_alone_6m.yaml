# poles_alone_6m: the ablation's pole row (one pole every 6 m on the
# left) with nothing opposite: the drift-physics study's item (a), set
# against scenes/ablation/pole_spacing_6m.yaml (the same with trees).
seed: 206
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
