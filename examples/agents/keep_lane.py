#!/usr/bin/env python3
"""A lane keeper for drbench's external-agent protocol (docs/agent-protocol.md).

Standard library only. Run it through drbench:

    drbench run scenes/walls_corridor.yaml --agent-cmd keep_lane="python3 examples/agents/keep_lane.py" --agents keep_lane,vc

Steering: a Stanley law on the rear axle's Frenet state (heading error plus
the cross-track term) with the road's curvature fed forward; speed: a PI loop
holding v_des. No gap keeping: it is the smallest agent that drives well.
"""
import json
import math
import sys

PROTOCOL = 1
K = 1.5  # cross-track gain (1/s)
K_SOFT = 1.0  # softening speed (m/s)
KP, KI = 0.7, 0.2  # speed loop gains
INTEGRAL_LIMIT = 5.0  # anti-windup bound of the speed integral (m)


def read():
    """The next message from drbench, or None when its output ends."""
    line = sys.stdin.buffer.readline()
    return json.loads(line) if line else None


def send(message):
    sys.stdout.write(json.dumps(message) + "\n")
    sys.stdout.flush()


def main():
    hello = read()
    if hello is None or hello["protocol"] != PROTOCOL:
        sys.exit(f"keep_lane: drbench speaks protocol {hello and hello['protocol']}, this agent {PROTOCOL}")
    send({"type": "hello", "protocol": PROTOCOL, "scan": "none", "objects": False})
    episode = read()
    dt, v_des, lane_d = episode["dt"], episode["v_des"], episode["lane_d"]
    wheelbase = episode["vehicle"]["wheelbase"]
    centerline = episode["road"]["centerline"]  # [s, x, y, z, heading, curvature] every metre
    step = centerline[1][0] - centerline[0][0] if len(centerline) > 1 else 1.0
    integral = 0.0
    while True:
        message = read()
        if message is None or message["type"] == "end":
            return
        ego = message["ego"]
        i = min(max(round(ego["s"] / step), 0), len(centerline) - 1)
        curvature = centerline[i][5]
        cross = ego["d"] - lane_d
        steer = (
            ego["heading_error"]
            + math.atan2(-K * cross, K_SOFT + ego["speed"])
            + math.atan(wheelbase * curvature)
        )
        err = v_des - ego["speed"]
        integral = min(max(integral + err * dt, -INTEGRAL_LIMIT), INTEGRAL_LIMIT)
        accel = KP * err + KI * integral
        send({"type": "control", "accel": accel, "steer": steer, "telemetry": {"cross_track_m": cross}})


if __name__ == "__main__":
    main()
