# b5_furniture: dense_one_side_backdrop with lamps, bollards, bushes and bins on the bare side. A scene of the peer-odometry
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
  - pole: { radius: 0.1, height: 8 }
    row: { side: right, offset: 7.6, start: 10, end: 170, spacing: 25, jitter: 2 }
  - pole: { radius: 0.08, height: 1.0 }
    row: { side: right, offset: 7.4, start: 3, end: 170, spacing: 13, jitter: 3 }
  - hedge: { length: 4.6, height: 1.0, depth: 0.8 }
    at: { s: 13.1, d: -9.2 }
  - building: { length: 0.6, depth: 0.6, height: 1.1 }
    at: { s: 23.1, d: -7.3 }
  - hedge: { length: 7.2, height: 1.0, depth: 0.8 }
    at: { s: 40.7, d: -9.2 }
  - building: { length: 0.6, depth: 0.6, height: 1.1 }
    at: { s: 50.7, d: -7.3 }
  - hedge: { length: 4.4, height: 1.0, depth: 0.8 }
    at: { s: 61.9, d: -9.2 }
  - building: { length: 0.6, depth: 0.6, height: 1.1 }
    at: { s: 71.9, d: -7.3 }
  - hedge: { length: 5.2, height: 1.0, depth: 0.8 }
    at: { s: 87.3, d: -9.2 }
  - building: { length: 0.6, depth: 0.6, height: 1.1 }
    at: { s: 97.3, d: -7.3 }
  - hedge: { length: 7.6, height: 1.0, depth: 0.8 }
    at: { s: 113.1, d: -9.2 }
  - building: { length: 0.6, depth: 0.6, height: 1.1 }
    at: { s: 123.1, d: -7.3 }
  - hedge: { length: 3.0, height: 1.0, depth: 0.8 }
    at: { s: 142.9, d: -9.2 }
  - building: { length: 0.6, depth: 0.6, height: 1.1 }
    at: { s: 152.9, d: -7.3 }
