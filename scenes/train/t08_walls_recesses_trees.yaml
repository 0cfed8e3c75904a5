# Training scene: a wall with recesses on the right, porous trees on the left, a slow car.
seed: 208
road: { width: 14, lanes: 4, pieces: [ { straight: 175 } ] }
ego: { lane: 1, run_length: 150 }
objects:
  - wall: { length: 170, height: 5, recesses: { spacing: 30, width: 4.0, depth: 0.8 } }
    at: { s: 0, d: -10.0 }
  - tree: { foliage_density: 1.1 }
    row: { side: left, offset: 8.8, start: 3, end: 172, spacing: 5, jitter: 1.0, lateral_jitter: 0.5 }
traffic:
  - { lane: 2, start_s: 25, speed: 4.0, start_jitter: 5 }
