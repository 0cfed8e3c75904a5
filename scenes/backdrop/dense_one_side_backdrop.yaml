# dense_one_side_backdrop: scenes/dense_one_side.yaml with a backdrop, a row of
# buildings (20 m long, 10 m high, 5 m apart) whose faces stand 20 m
# either side of the centreline. The peer odometry's experiment of
# results/physics/README.md ("A backdrop"); not a benchmark scene.
# dense_one_side: dense poles and trees on the left only; the right side is
# bare sidewalk. Tests whether an agent moves toward the feature-rich side
# and how far the odometry drifts with features on one side alone.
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
