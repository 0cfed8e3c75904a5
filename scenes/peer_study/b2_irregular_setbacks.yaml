# b2_irregular_setbacks: dense_one_side_backdrop with blocks of irregular length, gap, setback and height. A scene of the peer-odometry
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
  - building: { length: 14.3, depth: 10, height: 13.7 }
    at: { s: 2.4, d: 21.8 }
  - building: { length: 27.1, depth: 10, height: 12.8 }
    at: { s: 23.9, d: 22.1 }
  - building: { length: 17.5, depth: 10, height: 9.1 }
    at: { s: 55.8, d: 22.2 }
  - building: { length: 18.9, depth: 10, height: 7.6 }
    at: { s: 76.0, d: 20.1 }
  - building: { length: 26.5, depth: 10, height: 12.3 }
    at: { s: 100.2, d: 22.0 }
  - building: { length: 18.6, depth: 10, height: 10.7 }
    at: { s: 134.9, d: 20.8 }
  - building: { length: 17.3, depth: 10, height: 7.3 }
    at: { s: 157.7, d: 20.2 }
  - building: { length: 17.9, depth: 10, height: 10.8 }
    at: { s: 0.6, d: -22.2 }
  - building: { length: 25.9, depth: 10, height: 10.7 }
    at: { s: 25.9, d: -22.1 }
  - building: { length: 15.2, depth: 10, height: 7.0 }
    at: { s: 54.5, d: -21.6 }
  - building: { length: 17.9, depth: 10, height: 7.0 }
    at: { s: 75.1, d: -22.9 }
  - building: { length: 26.6, depth: 10, height: 11.6 }
    at: { s: 101.3, d: -22.6 }
  - building: { length: 13.4, depth: 10, height: 11.0 }
    at: { s: 130.3, d: -22.1 }
  - building: { length: 26.5, depth: 10, height: 15.9 }
    at: { s: 148.1, d: -22.8 }
