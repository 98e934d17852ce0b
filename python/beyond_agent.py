"""Write an agent for ``beyond eval --pipeline external`` in Python (numpy only).

The evaluator starts your script once per eval worker and speaks the protocol of
docs/agent-protocol.md over its stdin and stdout. This module does the protocol: subclass
:class:`Agent` (the shape of ``habitat.Agent``: ``reset()`` and ``act(observations)``), say which
sensors it wants, and call :func:`run`::

    from beyond_agent import Agent, run

    class MyAgent(Agent):
        sensors = ("rgb", "depth")

        def reset(self):
            self.steps = 0

        def act(self, observations):
            self.steps += 1
            return "MOVE_FORWARD" if self.steps < 10 else "STOP"

    if __name__ == "__main__":
        run(MyAgent())

and ``beyond eval --pipeline external --agent-cmd "python3 my_agent.py" ...``.

Observations follow Habitat's names and conventions: ``rgb`` (H x W x 3 uint8), ``depth``
(H x W x 1 float32, in metres or normalised to [0, 1] as the sensor preset says), ``semantic``
(H x W int32 label ids, -1 none; names in ``self.episode.semantic_labels``), ``gps`` (2 float32:
[-z, x] in the start frame), ``compass`` (1 float32: heading change since the start, radians,
> 0 turned left), ``objectgoal`` (1 int64: the target's id in the dataset's category map;
ObjectNav) and ``pointgoal_with_gps_compass`` (2 float32: [distance, angle] to the goal, angle
> 0 to the left; PointNav). Only the images named in ``sensors`` are rendered and sent.

An action is a name ("STOP", "MOVE_FORWARD", "TURN_LEFT", "TURN_RIGHT", "LOOK_UP",
"LOOK_DOWN"; any case), a Habitat id (0-5), or a dict {"action": name or id}.

While :func:`run` runs, ``print()`` and anything else written to stdout goes to stderr: stdout
belongs to the protocol.
"""

import json
import os
import sys
import traceback

import numpy as np

PROTOCOL = 1

STOP, MOVE_FORWARD, TURN_LEFT, TURN_RIGHT, LOOK_UP, LOOK_DOWN = range(6)
ACTIONS = ("STOP", "MOVE_FORWARD", "TURN_LEFT", "TURN_RIGHT", "LOOK_UP", "LOOK_DOWN")
IMAGE_SENSORS = ("rgb", "depth", "semantic")

__all__ = [
    "Agent",
    "RandomAgent",
    "EpisodeInfo",
    "ProtocolError",
    "run",
    "main",
    "ACTIONS",
    "STOP",
    "MOVE_FORWARD",
    "TURN_LEFT",
    "TURN_RIGHT",
    "LOOK_UP",
    "LOOK_DOWN",
]


class ProtocolError(Exception):
    """The evaluator sent something this client does not understand."""


class EpisodeInfo:
    """What the evaluator says at the start of an episode (the reset message).

    Attributes: ``task`` ("objectnav" or "pointnav"), ``object_category`` (the target's name; ""
    on PointNav), ``objectgoal`` (its id in the dataset's category map; -1 when none),
    ``success_distance`` (m), ``seed`` (the episode's own seed), ``sensor`` (dict: width,
    height, hfov_deg, min_depth, max_depth, normalize_depth, sensor_height, ...), ``actions``
    (dict: forward_step_size, turn_angle, ...), ``semantic_labels`` (the names of the semantic
    ids), ``target_labels`` (the semantic ids that count as the target).
    """

    def __init__(self, message):
        self.task = message.get("task", "objectnav")
        self.object_category = message.get("object_category", "")
        self.objectgoal = int(message.get("objectgoal", -1))
        self.success_distance = float(message.get("success_distance", 0.1))
        self.seed = int(message.get("seed", 0))
        self.sensor = dict(message.get("sensor", {}))
        self.actions = dict(message.get("actions", {}))
        self.semantic_labels = list(message.get("semantic_labels", []))
        self.target_labels = [int(i) for i in message.get("target_labels", [])]
        self.message = message

    def depth_in_metres(self, depth):
        """``depth`` (an observation) in metres, whether or not the sensor normalises it."""
        if not self.sensor.get("normalize_depth", False):
            return depth
        lo = float(self.sensor.get("min_depth", 0.0))
        hi = float(self.sensor.get("max_depth", 1.0))
        return lo + depth * (hi - lo)


class Agent:
    """The shape of ``habitat.Agent``: ``reset()`` at the start of each episode, then
    ``act(observations)`` once per step until the episode ends (STOP, or the step limit).

    Class attributes: ``sensors``, the images it wants ("rgb", "depth", "semantic"; the vector
    observations come always); ``name``, how reports call the run ("external:<name>"; default:
    the script's file name).

    ``self.episode`` (an :class:`EpisodeInfo`) is set before each ``reset()``.
    """

    sensors = ()
    name = None
    episode = None

    def reset(self):
        """A new episode starts (``self.episode`` says which)."""

    def act(self, observations):
        """The action for ``observations`` (a dict of numpy arrays)."""
        raise NotImplementedError


class RandomAgent(Agent):
    """Habitat's RandomAgent: uniform over STOP and the three moves, seeded per episode."""

    sensors = ()
    name = "random"

    def __init__(self):
        self.rng = np.random.default_rng(0)

    def reset(self):
        self.rng = np.random.default_rng(self.episode.seed)

    def act(self, observations):
        return int(self.rng.integers(0, 4))


def _action_of(action):
    """The answer's value for an action given as a name, an id or {"action": ...}."""
    if isinstance(action, dict):
        if "action" not in action:
            raise ValueError("an action dict needs the key 'action': %r" % (action,))
        return _action_of(action["action"])
    if isinstance(action, (bool, np.bool_)):
        raise ValueError("not an action: %r" % (action,))
    if isinstance(action, (int, np.integer)):
        if not 0 <= int(action) < len(ACTIONS):
            raise ValueError("action id %d is not in 0-%d" % (int(action), len(ACTIONS) - 1))
        return int(action)
    if isinstance(action, str):
        if action.upper() not in ACTIONS:
            expected = ", ".join(ACTIONS)
            raise ValueError("unknown action %r (expected one of %s)" % (action, expected))
        return action.upper()
    raise ValueError("not an action: %r" % (action,))


class _Connection:
    """The two pipes: JSON header lines, raw arrays after a step's header."""

    def __init__(self, reader, writer):
        self.reader = reader
        self.writer = writer

    def receive(self):
        line = self.reader.readline()
        if not line:
            return None
        try:
            message = json.loads(line)
        except ValueError:
            raise ProtocolError("not a JSON line: %r" % line[:80])
        if not isinstance(message, dict):
            raise ProtocolError("not a JSON object: %r" % line[:80])
        return message

    def send(self, message):
        self.writer.write(json.dumps(message, separators=(",", ":")).encode() + b"\n")
        self.writer.flush()

    def read_exact(self, n):
        """The next ``n`` bytes, as a fresh (writable) uint8 array."""
        buf = np.empty(n, dtype=np.uint8)
        view = memoryview(buf)
        got = 0
        while got < n:
            k = self.reader.readinto(view[got:])
            if not k:
                raise ProtocolError("the input ended inside an array (%d of %d bytes)" % (got, n))
            got += k
        return buf

    def observations(self, message):
        # One read (and one allocation) for all the step's arrays, each a view of it: a fresh
        # buffer per step, so arrays an agent keeps are never overwritten.
        entries = message.get("arrays", [])
        data = self.read_exact(sum(int(e["nbytes"]) for e in entries))
        obs = {}
        offset = 0
        for e in entries:
            n = int(e["nbytes"])
            shape = [int(s) for s in e["shape"]]
            obs[e["name"]] = data[offset : offset + n].view(np.dtype(e["dtype"])).reshape(shape)
            offset += n
        for key in ("gps", "compass", "pointgoal_with_gps_compass"):
            if key in message:
                obs[key] = np.asarray(message[key], dtype=np.float32)
        if "objectgoal" in message:
            obs["objectgoal"] = np.asarray(message["objectgoal"], dtype=np.int64)
        return obs


def _protocol_streams():
    """The protocol's stdin/stdout, with fd 1 and sys.stdout sent to stderr from now on."""
    reader = sys.stdin.buffer
    writer = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    return reader, writer


def _error_message(exc):
    return "%s: %s" % (type(exc).__name__, exc)


def run(agent, reader=None, writer=None):
    """Serves ``agent`` until the evaluator closes the connection; returns the exit status.

    ``reader``/``writer``: binary streams (default: stdin and a private copy of stdout, with
    stdout itself sent to stderr). An exception in ``reset()`` or ``act()`` is printed to stderr
    and reported to the evaluator, which marks the episode invalid and restarts the agent.
    """
    if reader is None or writer is None:
        reader, writer = _protocol_streams()
    try:
        return _serve(agent, _Connection(reader, writer))
    except (BrokenPipeError, ConnectionResetError):
        return 0  # the evaluator is gone (killed, or it killed us): nothing left to say


def _serve(agent, conn):
    name = agent.name or os.path.splitext(os.path.basename(sys.argv[0] or "agent"))[0]
    for sensor in agent.sensors:
        if sensor not in IMAGE_SENSORS:
            raise ValueError("unknown sensor %r (expected %s)" % (sensor, ", ".join(IMAGE_SENSORS)))
    while True:
        message = conn.receive()
        if message is None:
            return 0
        kind = message.get("type")
        if kind == "hello":
            if message.get("protocol") != PROTOCOL:
                raise ProtocolError("the evaluator speaks protocol %r, this client %d"
                                    % (message.get("protocol"), PROTOCOL))
            conn.send({"type": "hello", "protocol": PROTOCOL, "name": name,
                       "sensors": list(agent.sensors)})
        elif kind == "reset":
            agent.episode = EpisodeInfo(message)
            try:
                agent.reset()
            except Exception as exc:  # the evaluator restarts us
                traceback.print_exc()
                conn.send({"type": "error", "message": "reset: " + _error_message(exc)})
                continue
            conn.send({"type": "ready"})
        elif kind == "step":
            observations = conn.observations(message)
            try:
                action = _action_of(agent.act(observations))
            except Exception as exc:
                traceback.print_exc()
                conn.send({"type": "error", "message": "act: " + _error_message(exc)})
                continue
            conn.send({"action": action})
        elif kind == "close":
            return 0
        else:
            raise ProtocolError("unknown message type %r" % (kind,))


def main(agent):
    """``sys.exit(run(agent))``: the usual last line of an agent script."""
    sys.exit(run(agent))
