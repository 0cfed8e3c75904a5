# poles_sparse_vs_trees_backdrop: scenes/poles_sparse_vs_trees.yaml with a backdrop, a row of
# buildings (20 m long, 10 m high, 5 m apart) whose faces stand 20 m
# either side of the centreline. The peer odometry's experiment of
# results/physics/README.md ("A backdrop"); not a benchmark scene.
# poles_sparse_vs_trees: a sparse row of poles and two bus stops on the left
# against dense trees with porous canopies on the right. Many canopy returns
# look like sharp edges to LOAM, yet they do not repeat from scan to scan:
# an edge count prefers the trees, the drift may not.
seed: 103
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
    row: { side: left, offset: 7.8, start: 6, end: 172, spacing: 12, jitter: 0.8 }
  - platform: {}
    at: { s: 45, d: 8.4 }
  - platform: {}
    at: { s: 115, d: 8.4 }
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
