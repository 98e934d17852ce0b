#!/usr/bin/env python3
"""Habitat's RandomAgent as an external agent: uniform over STOP and the three moves.

    beyond eval --pipeline external --agent-cmd "python3 python/examples/random_agent.py" \
                --episodes episodes/demo/set0 --out runs/py-random
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from beyond_agent import RandomAgent, main  # noqa: E402


class RandomPythonAgent(RandomAgent):
    name = "random_agent"


if __name__ == "__main__":
    main(RandomPythonAgent())
