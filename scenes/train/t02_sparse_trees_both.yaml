# Training scene: sparse trees on both sides, a few signs; little structure.
seed: 202
road: { width: 14, lanes: 4, pieces: [ { straight: 175 } ] }
ego: { lane: 1, run_length: 150 }
objects:
  - tree: {}
    row: { side: left, offset: 9.5, start: 5, end: 172, spacing: 14, jitter: 2.0, lateral_jitter: 0.8 }
  - tree: { foliage_density: 1.2 }
    row: { side: right, offset: 9.0, start: 10, end: 172, spacing: 11, jitter: 2.0, lateral_jitter: 0.8 }
  - sign: {}
    at: { s: 40, d: -7.6 }
  - sign: {}
    at: { s: 110, d: 7.6 }
