# b6_all: dense_one_side_backdrop with irregular blocks, setbacks, parked cars and furniture. A scene of the peer-odometry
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
