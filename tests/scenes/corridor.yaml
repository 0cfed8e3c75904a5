# corridor: two smooth walls, longer than the lidar's range both ways, and
# nothing else: translation along the road is unobservable to the lidar.
seed: 21
road:
  width: 14
  lanes: 4
  sidewalk_width: 0
  curb_height: 0
  pieces:
    - straight: 200
ego:
  lane: 1
  run_length: 45
objects:
  - wall: { length: 340, height: 4 }
    at: { s: -120, d: 8 }
  - wall: { length: 340, height: 4 }
    at: { s: -120, d: -8 }
