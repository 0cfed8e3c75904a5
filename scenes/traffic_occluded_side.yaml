# traffic_occluded_side: poles and bus stops on the left are hidden again
# and again by vehicles driving in the left lanes; trees on the right stay
# visible. Moving traffic is taken for static world by the odometry.
seed: 109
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
    row: { side: left, offset: 7.8, start: 4, end: 172, spacing: 5, jitter: 0.5 }
  - platform: {}
    row: { side: left, offset: 8.6, start: 30, end: 172, spacing: 45, jitter: 3.0 }
  - tree: {}
    row: { side: right, offset: 8.5, start: 3, end: 172, spacing: 6, jitter: 0.8, lateral_jitter: 0.5 }
traffic:
  - { lane: 3, start_s: 0, speed: 3.4, start_jitter: 2, length: 10, height: 3.0, width: 2.5 }
  - { lane: 3, start_s: 40, speed: 3.2, start_jitter: 4 }
  - { lane: 2, start_s: 180, speed: 4.0, oncoming: true, start_jitter: 10 }
  - { lane: 2, start_s: 260, speed: 4.0, oncoming: true, start_jitter: 10 }
