# traffic_mixed_buildings: buildings of different sizes and setbacks on both
# sides, gaps between them, poles in front of some; traffic in both
# directions.
seed: 107
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 175
ego:
  lane: 1
  run_length: 150
objects:
  - building: { length: 22, depth: 12, height: 12 }
    at: { s: 5, d: 11 }
  - building: { length: 15, depth: 10, height: 7 }
    at: { s: 38, d: 14 }
  - building: { length: 30, depth: 15, height: 18 }
    at: { s: 70, d: 11.5 }
  - building: { length: 18, depth: 10, height: 9 }
    at: { s: 125, d: 12 }
  - building: { length: 35, depth: 12, height: 10 }
    at: { s: 20, d: -16 }
  - building: { length: 25, depth: 12, height: 14 }
    at: { s: 100, d: -12 }
  - pole: {}
    row: { side: left, offset: 7.8, start: 30, end: 70, spacing: 6, jitter: 0.5 }
  - pole: {}
    row: { side: right, offset: 7.8, start: 130, end: 172, spacing: 6, jitter: 0.5 }
  - tree: {}
    row: { side: right, offset: 9.0, start: 55, end: 95, spacing: 7, jitter: 1.0 }
traffic:
  - { lane: 2, start_s: 0, speed: 5.0, start_jitter: 3 }
  - { lane: 3, start_s: 170, speed: 5.0, oncoming: true, start_jitter: 8 }
  - { lane: 0, start_s: 60, speed: 2.0, start_jitter: 5 }
