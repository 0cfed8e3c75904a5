# short_curve: left and right bends, for the lane-keeping test.
seed: 12
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 15
    - arc: { radius: 30, angle_deg: 70 }
    - straight: 10
    - arc: { radius: 40, angle_deg: -60 }
    - straight: 20
ego:
  lane: 1
  run_length: 110
objects:
  - wall: { length: 40, pillars: { spacing: 5 } }
    at: { s: 10, d: 10.5 }
