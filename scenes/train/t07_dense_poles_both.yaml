# Training scene: poles on both sides, dense on the left, sparse on the right.
seed: 207
road: { width: 14, lanes: 4, pieces: [ { straight: 175 } ] }
ego: { lane: 1, run_length: 150 }
objects:
  - pole: {}
    row: { side: left, offset: 7.8, start: 4, end: 172, spacing: 4, jitter: 0.4 }
  - pole: {}
    row: { side: right, offset: 7.8, start: 6, end: 172, spacing: 12, jitter: 0.8 }
  - tree: {}
    row: { side: right, offset: 11.0, start: 8, end: 172, spacing: 9, jitter: 1.5, lateral_jitter: 0.6 }
