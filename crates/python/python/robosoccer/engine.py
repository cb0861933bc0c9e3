"""The engine: one match frame by frame, and tournaments."""

from __future__ import annotations

import json
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np

from robosoccer import _robosoccer


class Match:
    """One match of the engine (the paper's Figure 2 loop): camera frame, perception,
    tracking, world models, brains, commands, physics, referee.

    Args:
        home: the team that plays blue and kicks off (``idle``, ``chaser``, ``cmunited``).
        away: the team that plays yellow.
        seed: everything random follows from it; the same arguments give the same match,
            bit for bit.
        field: ``robocup97``, ``ssl-b`` or ``ssl-a``.
        perception: ``truth``, ``detections`` (noisy vision through each team's tracker)
            or ``camera`` (rendered frames through colour vision; robocup97 only).
        latency: the delays of the loop, for both teams: a number is the seconds from a
            camera exposure to the world model (commands instant); a string is the CLI's
            ``--latency`` spec: ``"0"``, ``"paper"`` (the paper's hardware: 67 ms to the
            world model, 17 ms plus up to 8 ms to the wheels) or
            ``"vision=MS,command=MS,jitter=MS"``. Needs a camera feed (not ``truth``).
        duration: seconds of play; ``None`` for the profile's full match (600 s).
    """

    def __init__(
        self,
        home: str = "chaser",
        away: str = "chaser",
        seed: int = 1,
        field: str = "robocup97",
        perception: str = "detections",
        latency: Union[float, str] = 0.0,
        duration: Optional[float] = None,
    ) -> None:
        if not isinstance(latency, str):
            latency = f"{float(latency) * 1000.0!r}ms"
        self._core = _robosoccer.Match(home, away, seed, field, perception, latency, duration)

    def step(self, frames: int = 1) -> int:
        """Plays ``frames`` camera frames (1/30 s each), fewer if the match ends.

        Returns the number of frames played."""
        return self._core.step(frames)

    def run(self) -> dict[str, Any]:
        """Plays to the end and returns :meth:`report`."""
        while not self.finished:
            self._core.step(1 << 20)
        return self.report()

    @property
    def finished(self) -> bool:
        """True once the match time is over."""
        return self._core.is_finished()

    @property
    def time(self) -> float:
        """Simulated seconds played."""
        return self._core.time()

    @property
    def duration(self) -> float:
        """Seconds the match lasts."""
        return self._core.duration()

    @property
    def frames_played(self) -> int:
        return self._core.frames_played()

    @property
    def score(self) -> Tuple[int, int]:
        """Goals (home, away)."""
        return self._core.score()

    def state(self) -> Tuple[np.ndarray, np.ndarray]:
        """The true world now.

        Returns ``(ball, robots)``: ``ball`` is ``[x, y, vx, vy]`` (mm, mm/s); ``robots``
        has one row per robot, blue first, ``[team (0 blue, 1 yellow), number, x, y,
        heading, vx, vy, angular velocity]`` (mm, rad, mm/s, rad/s)."""
        return self._core.state()

    def world_model(self, team: str) -> Optional[Tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """What team ``home``/``away`` (or ``blue``/``yellow``) believed in the last frame.

        Returns ``(ball, ours, opponents)`` or ``None`` before the first frame: ``ball`` is
        ``[x, y, vx, vy]`` (NaN when the ball is not seen), each robot row is ``[number,
        x, y, heading (NaN when unknown), vx, vy, confidence]``."""
        return self._core.world_model(team)

    def report(self) -> dict[str, Any]:
        """The match report, the same dict as ``robosoccer match --json`` prints (its
        ``wall_time_s`` is this object's own stepping time)."""
        return json.loads(self._core.report_json())


def tournament(
    home: str = "cmunited",
    away: Sequence[str] = ("chaser",),
    games: int = 100,
    seed: int = 1,
    duration: Optional[float] = None,
    field: str = "robocup97",
    perception: str = "detections",
    shard: str = "0/1",
    jobs: Optional[int] = None,
) -> dict[str, Any]:
    """Plays a tournament as ``robosoccer tournament --json`` does and returns its report.

    Game ``g`` against every opponent is played with seed ``seed + g``; ``shard`` ``"I/N"``
    plays only the games with ``g % N == I``; ``jobs`` threads (default one per core)."""
    return json.loads(
        _robosoccer.tournament_json(
            home, list(away), games, seed, duration, field, perception, shard, jobs
        )
    )


def merge_tournaments(reports: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Adds up shard reports of one tournament (``robosoccer tournament merge``).

    Raises ``ValueError`` when they are not shards of one tournament or a shard repeats."""
    return json.loads(_robosoccer.merge_tournaments_json([json.dumps(r) for r in reports]))
