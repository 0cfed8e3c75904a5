# b8_facades: dense_one_side_backdrop with storeys of windows and balconies on every face (the default façade). A scene of the peer-odometry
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
  - building: { length: 20.0, depth: 10, height: 10.0, facade: {} }
    at: { s: 0.0, d: 20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0, facade: {} }
    at: { s: 25.0, d: 20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0, facade: {} }
    at: { s: 50.0, d: 20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0, facade: {} }
    at: { s: 75.0, d: 20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0, facade: {} }
    at: { s: 100.0, d: 20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0, facade: {} }
    at: { s: 125.0, d: 20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0, facade: {} }
    at: { s: 150.0, d: 20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0, facade: {} }
    at: { s: 0.0, d: -20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0, facade: {} }
    at: { s: 25.0, d: -20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0, facade: {} }
    at: { s: 50.0, d: -20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0, facade: {} }
    at: { s: 75.0, d: -20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0, facade: {} }
    at: { s: 100.0, d: -20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0, facade: {} }
    at: { s: 125.0, d: -20.0 }
  - building: { length: 20.0, depth: 10, height: 10.0, facade: {} }
    at: { s: 150.0, d: -20.0 }
