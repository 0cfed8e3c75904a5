# short_poles: a short straight with poles and trees and one car, for tests.
seed: 11
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 60
ego:
  lane: 1
  run_length: 30
objects:
  - pole: {}
    row: { side: left, offset: 7.8, start: 2, end: 58, spacing: 6, jitter: 0.5 }
  - tree: {}
    row: { side: right, offset: 9.0, start: 2, end: 58, spacing: 7, jitter: 0.5 }
traffic:
  - { lane: 2, start_s: 5, speed: 4.0, start_jitter: 2 }
