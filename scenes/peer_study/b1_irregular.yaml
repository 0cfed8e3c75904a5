# b1_irregular: dense_one_side_backdrop with blocks of irregular length and gap. A scene of the peer-odometry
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
  - building: { length: 14.3, depth: 10, height: 10.0 }
    at: { s: 2.4, d: 20.0 }
  - building: { length: 21.9, depth: 10, height: 10.0 }
    at: { s: 23.9, d: 20.0 }
  - building: { length: 27.1, depth: 10, height: 10.0 }
    at: { s: 53.0, d: 20.0 }
  - building: { length: 23.2, depth: 10, height: 10.0 }
    at: { s: 86.6, d: 20.0 }
  - building: { length: 17.5, depth: 10, height: 10.0 }
    at: { s: 114.5, d: 20.0 }
  - building: { length: 24.0, depth: 10, height: 10.0 }
    at: { s: 135.6, d: 20.0 }
  - building: { length: 12.7, depth: 10, height: 10.0 }
    at: { s: 162.3, d: 20.0 }
  - building: { length: 19.7, depth: 10, height: 10.0 }
    at: { s: 0.2, d: -20.0 }
  - building: { length: 21.4, depth: 10, height: 10.0 }
    at: { s: 28.2, d: -20.0 }
  - building: { length: 26.1, depth: 10, height: 10.0 }
    at: { s: 56.2, d: -20.0 }
  - building: { length: 18.5, depth: 10, height: 10.0 }
    at: { s: 87.2, d: -20.0 }
  - building: { length: 17.1, depth: 10, height: 10.0 }
    at: { s: 109.6, d: -20.0 }
  - building: { length: 12.5, depth: 10, height: 10.0 }
    at: { s: 132.8, d: -20.0 }
  - building: { length: 19.6, depth: 10, height: 10.0 }
    at: { s: 147.9, d: -20.0 }
