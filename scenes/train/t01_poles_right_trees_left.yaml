# Training scene: poles on the right every 5 m, porous trees on the left.
seed: 201
road: { width: 14, lanes: 4, pieces: [ { straight: 175 } ] }
ego: { lane: 1, run_length: 150 }
objects:
  - pole: {}
    row: { side: right, offset: 7.8, start: 5, end: 172, spacing: 5, jitter: 0.5 }
  - tree: { foliage_density: 0.8 }
    row: { side: left, offset: 9.0, start: 3, end: 172, spacing: 6, jitter: 1.0, lateral_jitter: 0.5 }
