# poles_platforms_dense_vs_trees_backdrop: scenes/poles_platforms_dense_vs_trees.yaml with a backdrop, a row of
# buildings (20 m long, 10 m high, 5 m apart) whose faces stand 20 m
# either side of the centreline. The peer odometry's experiment of
# results/physics/README.md ("A backdrop"); not a benchmark scene.
# poles_platforms_dense_vs_trees: dense poles and bus stops on the left
# against dense trees on the right: solid, repeatable structure on one side,
# porous canopies on the other.
seed: 104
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
    row: { side: left, offset: 7.8, start: 4, end: 172, spacing: 4, jitter: 0.4 }
  - platform: {}
    row: { side: left, offset: 8.6, start: 25, end: 172, spacing: 35, jitter: 2.0 }
  - sign: {}
    row: { side: left, offset: 7.5, start: 12, end: 172, spacing: 30, jitter: 3.0 }
  - tree: { foliage_density: 0.9 }
    row: { side: right, offset: 8.5, start: 3, end: 172, spacing: 5, jitter: 0.8, lateral_jitter: 0.5 }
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
