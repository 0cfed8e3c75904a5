# poles_alone_12m: the ablation's pole row (one pole every 12 m on the
# left) with nothing opposite: the drift-physics study's item (a), set
# against scenes/ablation/pole_spacing_12m.yaml (the same with trees).
seed: 212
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
    row: { side: left, offset: 7.8, start: 4, end: 172, spacing: 12, jitter: 0.3 }
