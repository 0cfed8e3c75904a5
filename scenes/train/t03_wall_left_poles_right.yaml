# Training scene: a long wall with pillars on the left, sparse poles on the right.
seed: 203
road: { width: 14, lanes: 4, pieces: [ { straight: 175 } ] }
ego: { lane: 1, run_length: 150 }
objects:
  - wall: { length: 170, height: 3, pillars: { spacing: 18, width: 0.5, depth: 0.2 } }
    at: { s: 0, d: 9.5 }
  - pole: {}
    row: { side: right, offset: 7.8, start: 8, end: 172, spacing: 10, jitter: 0.8 }
