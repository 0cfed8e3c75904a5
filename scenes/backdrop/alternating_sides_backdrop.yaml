# alternating_sides_backdrop: scenes/alternating_sides.yaml with a backdrop, a row of
# buildings (20 m long, 10 m high, 5 m apart) whose faces stand 20 m
# either side of the centreline. The peer odometry's experiment of
# results/physics/README.md ("A backdrop"); not a benchmark scene.
# alternating_sides: dense poles and platforms switch sides every 40 m, with
# nothing opposite them. Tests whether an agent follows the features across
# the road, and what that costs in distance driven (DRL).
seed: 102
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
    row: { side: left, offset: 7.8, start: 4, end: 40, spacing: 5, jitter: 0.5 }
  - pole: {}
    row: { side: right, offset: 7.8, start: 44, end: 80, spacing: 5, jitter: 0.5 }
  - pole: {}
    row: { side: left, offset: 7.8, start: 84, end: 120, spacing: 5, jitter: 0.5 }
  - pole: {}
    row: { side: right, offset: 7.8, start: 124, end: 172, spacing: 5, jitter: 0.5 }
  - platform: {}
    at: { s: 20, d: 8.4 }
  - platform: {}
    at: { s: 60, d: -8.4 }
  - platform: {}
    at: { s: 100, d: 8.4 }
  - platform: {}
    at: { s: 140, d: -8.4 }
  # The backdrop: buildings 20 m long with 5 m gaps, faces 20 m from the centreline.
  - building: { length: 20, depth: 10, height: 10 }
    at: { s: 0, d: 20 }
  - building: { length: 20, depth: 10, height: 10 }
    at: { s: 25, d: 20 }
  - building: { length: 20, depth: 10, height: 10 }
    at: { s: 50, d: 20 }
  - building: { length: 20, depth: 10, height: 10 }
    at: { s: 75, d: 20 }
  - building: { length: 20, depth: 10, height: 10 }
    at: { s: 100, d: 20 }
  - building: { length: 20, depth: 10, height: 10 }
    at: { s: 125, d: 20 }
  - building: { length: 20, depth: 10, height: 10 }
    at: { s: 150, d: 20 }
  - building: { length: 20, depth: 10, height: 10 }
    at: { s: 0, d: -20 }
  - building: { length: 20, depth: 10, height: 10 }
    at: { s: 25, d: -20 }
  - building: { length: 20, depth: 10, height: 10 }
    at: { s: 50, d: -20 }
  - building: { length: 20, depth: 10, height: 10 }
    at: { s: 75, d: -20 }
  - building: { length: 20, depth: 10, height: 10 }
    at: { s: 100, d: -20 }
  - building: { length: 20, depth: 10, height: 10 }
    at: { s: 125, d: -20 }
  - building: { length: 20, depth: 10, height: 10 }
    at: { s: 150, d: -20 }
