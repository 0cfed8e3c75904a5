#!/usr/bin/env python3
"""An agent that uses the lidar, for drbench's external-agent protocol
(docs/agent-protocol.md). Standard library only.

It asks for the sweep in the binary format, counts the returns within 15 m
that stand above the ground on each side, and drives 1 m toward the side with
more of them (a crude stand-in for "drive near the structure the odometry
needs"), re-deciding once a second with hysteresis. Steering and speed are
keep_lane.py's laws.

    drbench run scenes/walls_corridor.yaml --agent-cmd scan_side="python3 examples/agents/scan_side.py" --agents scan_side
"""
import array
import json
import math
import sys

PROTOCOL = 1
NEAR_M = 15.0  # returns within this horizontal range count
ABOVE_GROUND_M = 0.3  # ... and at least this high above the road
SHIFT_M = 1.0  # how far toward the busier side to drive
MARGIN_M = 0.5  # kept from the curb beyond half the car's width
HYSTERESIS = 1.2  # the other side must have this many times more returns
K, K_SOFT, KP, KI = 1.5, 1.0, 0.7, 0.2


def read():
    line = sys.stdin.buffer.readline()
    return json.loads(line) if line else None


def send(message):
    sys.stdout.write(json.dumps(message) + "\n")
    sys.stdout.flush()


def read_scan(header):
    """The binary sweep after an observation: ranges, then points (x, y, z), as little-endian f32."""
    data = sys.stdin.buffer.read(header["bytes"])
    values = array.array("f")
    values.frombytes(data)
    if sys.byteorder == "big":
        values.byteswap()
    n = header["rings"] * header["columns"]
    return values[:n], values[n:]


def side_counts(ranges, points, mount_height):
    left = right = 0
    for i, r in enumerate(ranges):
        if r <= 0.0:
            continue
        x, y, z = points[3 * i], points[3 * i + 1], points[3 * i + 2]
        if math.hypot(x, y) > NEAR_M or z < ABOVE_GROUND_M - mount_height:
            continue
        if y > 0.0:
            left += 1
        else:
            right += 1
    return left, right


def main():
    hello = read()
    if hello is None or hello["protocol"] != PROTOCOL:
        sys.exit(f"scan_side: drbench speaks protocol {hello and hello['protocol']}, this agent {PROTOCOL}")
    send({"type": "hello", "protocol": PROTOCOL, "scan": "binary"})
    episode = read()
    dt, v_des, lane_d = episode["dt"], episode["v_des"], episode["lane_d"]
    vehicle, road = episode["vehicle"], episode["road"]
    mount_height = episode["sensor"]["mount_height"]
    reach = road["width"] / 2 - vehicle["width"] / 2 - MARGIN_M
    centerline = road["centerline"]
    step = centerline[1][0] - centerline[0][0] if len(centerline) > 1 else 1.0
    decide_every = max(1, round(1.0 / dt))
    side, integral = 0, 0.0
    while True:
        message = read()
        if message is None or message["type"] == "end":
            return
        ranges, points = read_scan(message["scan"])
        left, right = side_counts(ranges, points, mount_height)
        if message["frame"] % decide_every == 0:
            if left > HYSTERESIS * right:
                side = 1
            elif right > HYSTERESIS * left:
                side = -1
        target = min(max(lane_d + side * SHIFT_M, -reach), reach)
        ego = message["ego"]
        i = min(max(round(ego["s"] / step), 0), len(centerline) - 1)
        cross = ego["d"] - target
        steer = (
            ego["heading_error"]
            + math.atan2(-K * cross, K_SOFT + ego["speed"])
            + math.atan(vehicle["wheelbase"] * centerline[i][5])
        )
        err = v_des - ego["speed"]
        integral = min(max(integral + err * dt, -5.0), 5.0)
        send({
            "type": "control",
            "accel": KP * err + KI * integral,
            "steer": steer,
            "telemetry": {"returns_left": left, "returns_right": right, "target_d_m": target},
        })


if __name__ == "__main__":
    main()
