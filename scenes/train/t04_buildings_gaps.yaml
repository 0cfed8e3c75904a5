# Training scene: buildings with gaps on the left, trees and a platform on the right.
seed: 204
road: { width: 14, lanes: 4, pieces: [ { straight: 175 } ] }
ego: { lane: 1, run_length: 150 }
objects:
  - building: { length: 25, depth: 12, height: 10 }
    at: { s: 10, d: 12 }
  - building: { length: 18, depth: 10, height: 15 }
    at: { s: 60, d: 13 }
  - building: { length: 30, depth: 14, height: 8 }
    at: { s: 115, d: 11.5 }
  - tree: {}
    row: { side: right, offset: 9.0, start: 4, end: 172, spacing: 7, jitter: 1.0, lateral_jitter: 0.5 }
  - platform: {}
    at: { s: 75, d: -8.4 }
