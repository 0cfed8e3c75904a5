# Training scene: bus platforms and signs on the right, trees left, traffic ahead in the outer lanes.
seed: 206
road: { width: 14, lanes: 4, pieces: [ { straight: 175 } ] }
ego: { lane: 1, run_length: 150 }
objects:
  - platform: {}
    at: { s: 30, d: -8.4 }
  - platform: {}
    at: { s: 90, d: -8.4 }
  - platform: {}
    at: { s: 140, d: -8.4 }
  - sign: {}
    at: { s: 60, d: -7.6 }
  - sign: {}
    at: { s: 120, d: -7.6 }
  - tree: {}
    row: { side: left, offset: 9.0, start: 4, end: 172, spacing: 6, jitter: 1.0, lateral_jitter: 0.5 }
traffic:
  - { lane: 3, start_s: 20, speed: 3.5, start_jitter: 4 }
  - { lane: 0, start_s: 45, speed: 3.0, start_jitter: 4 }
