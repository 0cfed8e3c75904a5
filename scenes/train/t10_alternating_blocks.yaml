# Training scene: blocks of poles and of trees alternating sides every 40 m.
seed: 210
road: { width: 14, lanes: 4, pieces: [ { straight: 175 } ] }
ego: { lane: 1, run_length: 150 }
objects:
  - pole: {}
    row: { side: left, offset: 7.8, start: 4, end: 45, spacing: 6, jitter: 0.5 }
  - tree: {}
    row: { side: right, offset: 9.0, start: 4, end: 45, spacing: 6, jitter: 1.0 }
  - pole: {}
    row: { side: right, offset: 7.8, start: 45, end: 90, spacing: 6, jitter: 0.5 }
  - tree: {}
    row: { side: left, offset: 9.0, start: 45, end: 90, spacing: 6, jitter: 1.0 }
  - pole: {}
    row: { side: left, offset: 7.8, start: 90, end: 135, spacing: 6, jitter: 0.5 }
  - tree: {}
    row: { side: right, offset: 9.0, start: 90, end: 135, spacing: 6, jitter: 1.0 }
  - pole: {}
    row: { side: right, offset: 7.8, start: 135, end: 172, spacing: 6, jitter: 0.5 }
  - tree: {}
    row: { side: left, offset: 9.0, start: 135, end: 172, spacing: 6, jitter: 1.0 }
