#!/usr/bin/env python3
"""Forward with turns: walk straight, turn away from what is close in front, STOP near the target.

A reactive explorer on the depth and semantic images:
  - the target is seen (its semantic ids, EpisodeInfo.target_labels, cover part of the image) and
    is close (the lower quartile of its depth under STOP_DEPTH metres): STOP;
  - it is seen but not close: turn towards it when it is off-centre, else forward;
  - something is close in the middle of the image, or the last forward step moved the agent less
    than half a step (the GPS says): turn, a few steps, to a side drawn from the episode's seed;
  - else forward.

    beyond eval --pipeline external --agent-cmd "python3 python/examples/forward_turns.py" \
                --episodes episodes/demo/set0 --out runs/py-forward-turns
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import numpy as np  # noqa: E402

from beyond_agent import (  # noqa: E402
    MOVE_FORWARD,
    STOP,
    TURN_LEFT,
    TURN_RIGHT,
    Agent,
    main,
)

BLOCKED_DEPTH = 0.75  # m: closer than this in the middle of the image is in the way
STOP_DEPTH = 0.9  # m: the target this close (its pixels' lower quartile of depth) is reached
MIN_TARGET_PIXELS = 0.002  # fraction of the image the target must cover to count as seen
TURN_STEPS = (2, 6)  # a turn away from an obstacle lasts this many steps (drawn)


class ForwardTurnsAgent(Agent):
    sensors = ("depth", "semantic")
    name = "forward_turns"

    def __init__(self):
        self.rng = np.random.default_rng(0)
        self.turning = 0
        self.turn = TURN_LEFT
        self.last_gps = None
        self.last_action = None

    def reset(self):
        self.rng = np.random.default_rng(self.episode.seed)
        self.turning = 0
        self.last_gps = None
        self.last_action = None

    def start_turn(self):
        self.turn = TURN_LEFT if self.rng.random() < 0.5 else TURN_RIGHT
        self.turning = int(self.rng.integers(TURN_STEPS[0], TURN_STEPS[1] + 1))

    def choose(self, observations):
        depth = self.episode.depth_in_metres(observations["depth"][:, :, 0])
        h, w = depth.shape
        gps = observations["gps"]
        step = float(self.episode.actions.get("forward_step_size", 0.25))
        stuck = (
            self.last_action == MOVE_FORWARD
            and self.last_gps is not None
            and float(np.hypot(*(gps - self.last_gps))) < 0.5 * step
        )
        self.last_gps = gps.copy()

        targets = self.episode.target_labels
        if targets:
            mask = np.isin(observations["semantic"], targets)
            if mask.mean() >= MIN_TARGET_PIXELS:
                if float(np.percentile(depth[mask], 25)) < STOP_DEPTH:
                    return STOP
                # A turn moves the image by turn_angle / hfov (30 / 79 of it at the 2020
                # settings): the middle band is wider than that, so turns do not oscillate.
                column = float(np.nonzero(mask)[1].mean()) / w
                if column < 0.2:
                    return TURN_LEFT
                if column > 0.8:
                    return TURN_RIGHT
                if not stuck:
                    return MOVE_FORWARD

        if self.turning > 0:
            self.turning -= 1
            return self.turn
        middle = depth[h // 4 : 3 * h // 4, w // 3 : 2 * w // 3]
        if stuck or float(middle.min()) < BLOCKED_DEPTH:
            self.start_turn()
            self.turning -= 1
            return self.turn
        return MOVE_FORWARD

    def act(self, observations):
        self.last_action = self.choose(observations)
        return self.last_action


if __name__ == "__main__":
    main(ForwardTurnsAgent())
