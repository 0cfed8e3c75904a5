# b4_parked: dense_one_side_backdrop with cars parked at both curbs. A scene of the peer-odometry
# experiment (scripts/peer_study_scenes.py), not a benchmark scene.
seed: 101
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
    row: { side: left, offset: 7.8, start: 4, end: 172, spacing: 6, jitter: 0.6 }
  - tree: {}
    row: { side: left, offset: 10.5, start: 7, end: 172, spacing: 8, jitter: 1.0, lateral_jitter: 0.4 }
  - sign: {}
    at: { s: 61, d: 7.6 }
  - building: { length: 20.0, depth: 10, height: 10.0 }
    at: { s: 0.0, d: 20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0 }
    at: { s: 25.0, d: 20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0 }
    at: { s: 50.0, d: 20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0 }
    at: { s: 75.0, d: 20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0 }
    at: { s: 100.0, d: 20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0 }
    at: { s: 125.0, d: 20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0 }
    at: { s: 150.0, d: 20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0 }
    at: { s: 0.0, d: -20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0 }
    at: { s: 25.0, d: -20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0 }
    at: { s: 50.0, d: -20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0 }
    at: { s: 75.0, d: -20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0 }
    at: { s: 100.0, d: -20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0 }
    at: { s: 125.0, d: -20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0 }
    at: { s: 150.0, d: -20.0 }
traffic:
  - { d: 6.0, start_s: 3.0, speed: 0 }
  - { d: 6.0, start_s: 9.0, speed: 0 }
  - { d: 6.0, start_s: 15.2, speed: 0 }
  - { d: 6.0, start_s: 21.1, speed: 0 }
  - { d: 6.0, start_s: 27.3, speed: 0 }
  - { d: 6.0, start_s: 32.6, speed: 0 }
  - { d: 6.0, start_s: 38.3, speed: 0 }
  - { d: 6.0, start_s: 44.2, speed: 0 }
  - { d: 6.0, start_s: 50.3, speed: 0 }
  - { d: 6.0, start_s: 66.5, speed: 0 }
  - { d: 6.0, start_s: 72.9, speed: 0 }
  - { d: 6.0, start_s: 79.3, speed: 0 }
  - { d: 6.0, start_s: 85.2, speed: 0 }
  - { d: 6.0, start_s: 101.9, speed: 0 }
  - { d: 6.0, start_s: 116.5, speed: 0 }
  - { d: 6.0, start_s: 121.9, speed: 0 }
  - { d: 6.0, start_s: 138.2, speed: 0 }
  - { d: 6.0, start_s: 144.4, speed: 0 }
  - { d: 6.0, start_s: 150.0, speed: 0 }
  - { d: 6.0, start_s: 156.3, speed: 0 }
  - { d: 6.0, start_s: 162.2, speed: 0 }
  - { d: -6.0, start_s: 5.4, speed: 0 }
  - { d: -6.0, start_s: 11.5, speed: 0 }
  - { d: -6.0, start_s: 16.8, speed: 0 }
  - { d: -6.0, start_s: 37.8, speed: 0 }
  - { d: -6.0, start_s: 43.7, speed: 0 }
  - { d: -6.0, start_s: 49.6, speed: 0 }
  - { d: -6.0, start_s: 55.8, speed: 0 }
  - { d: -6.0, start_s: 68.4, speed: 0 }
  - { d: -6.0, start_s: 74.2, speed: 0 }
  - { d: -6.0, start_s: 80.4, speed: 0 }
  - { d: -6.0, start_s: 86.6, speed: 0 }
  - { d: -6.0, start_s: 92.9, speed: 0 }
  - { d: -6.0, start_s: 98.3, speed: 0 }
  - { d: -6.0, start_s: 103.8, speed: 0 }
  - { d: -6.0, start_s: 110.0, speed: 0 }
  - { d: -6.0, start_s: 116.4, speed: 0 }
  - { d: -6.0, start_s: 122.5, speed: 0 }
  - { d: -6.0, start_s: 128.5, speed: 0 }
  - { d: -6.0, start_s: 134.0, speed: 0 }
  - { d: -6.0, start_s: 140.3, speed: 0 }
  - { d: -6.0, start_s: 160.3, speed: 0 }
  - { d: -6.0, start_s: 166.3, speed: 0 }
