"""robosoccer from Python: CMUnited-97-style small-size robot soccer.

A Rust core (the engine, the learning environments and their batches) behind a thin,
typed Python skin, as py-polars is built:

- :class:`Match` plays one match of the engine frame by frame, with the world state and
  each team's world model as numpy arrays and :meth:`Match.report` the same dict as
  ``robosoccer match --json``; :func:`tournament` plays a tournament (or a shard of it)
  and :func:`merge_tournaments` adds shards up as ``robosoccer tournament merge`` does.
- Gymnasium environments registered on import: ``robosoccer/Keepaway-v0`` (the
  Stone-Sutton-Kuhlmann keepaway benchmark) and ``robosoccer/Score-v0`` (one attacker's
  wheel speeds against our goalkeeper); :class:`VectorEnv` steps N of either in Rust
  threads.
- :class:`SoccerParallelEnv`, a PettingZoo ``ParallelEnv`` of a whole match.

See docs/python.md in the repository for the spaces, the baselines and the figures.
"""

from __future__ import annotations

from robosoccer._robosoccer import __version__
from robosoccer.engine import Match, merge_tournaments, tournament
from robosoccer.envs.keepaway import KeepawayEnv
from robosoccer.envs.score import ScoreEnv
from robosoccer.envs.soccer import SoccerParallelEnv
from robosoccer.vector import VectorEnv

__all__ = [
    "__version__",
    "Match",
    "tournament",
    "merge_tournaments",
    "KeepawayEnv",
    "ScoreEnv",
    "SoccerParallelEnv",
    "VectorEnv",
]


def _register() -> None:
    from gymnasium.envs.registration import register, registry

    for env_id, entry, vector in (
        ("robosoccer/Keepaway-v0", "robosoccer.envs.keepaway:KeepawayEnv", "robosoccer.vector:KeepawayVectorEnv"),
        ("robosoccer/Score-v0", "robosoccer.envs.score:ScoreEnv", "robosoccer.vector:ScoreVectorEnv"),
    ):
        if env_id not in registry:
            register(id=env_id, entry_point=entry, vector_entry_point=vector)


_register()
