"""A PettingZoo ``ParallelEnv`` of a whole match.

Every robot of one side (``controlled="home"`` or ``"away"``) is an agent against a
built-in team, or every robot of both sides (``"both"``, self-play). The embedded referee
runs the match (goals, kick-offs, halves, stuck and out balls); perception is the truth.
Agents are named ``blue_0`` ... ``yellow_4``. Each step is one camera frame (1/30 s);
the match ends (every agent truncated) when its ``duration`` is over.

Actions, ``mode="wheels"``: ``Box(-1, 1, (2,))``, the left and right wheel speeds as
fractions of the top speed. ``mode="macro"``: a ``Dict`` of ``kind`` (``Discrete(5)``:
0 go to point, 1 collect the ball towards the target, 2 intercept it towards the target,
3 pass to a teammate, 4 shoot at the goal attacked), ``target`` (``Box(-1, 1, (2,))``, a
point normalised by the field's half sizes in the agent's own view) and ``teammate``
(``Discrete(robots - 1)``, the teammate of a pass in number order).

Observation of each agent, in its team's view (attacking +x), normalised as rSoccer's:
ball x, y, vx, vy; its own x, y, sin and cos of its heading, vx, vy, angular velocity;
the same seven for each teammate in number order, then for each opponent in number order
(positions by the field's half sizes, speeds by the top speeds, clipped to +-1.2).
Reward: +1 for each goal its team scores, -1 for each conceded.
"""

from __future__ import annotations

from typing import Any, Dict, Optional

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from robosoccer import _robosoccer
from robosoccer.envs.score import observation_space, wheel_space

MACRO_ACTIONS = ("go_to_point", "collect", "intercept", "pass", "shoot")


class SoccerParallelEnv(ParallelEnv):
    """A whole match for many agents.

    Args:
        home, away: the teams (``idle``, ``chaser``, ``cmunited``): the built-in team of a
            side the agents do not control, and the frames and kick-off spots of a side
            they do.
        controlled: ``home``, ``away`` or ``both``.
        mode: ``wheels`` or ``macro``.
        field: the field profile.
        duration: match length, seconds.
    """

    metadata = {"name": "robosoccer_soccer_v0", "render_modes": [], "is_parallelizable": True}

    def __init__(
        self,
        home: str = "chaser",
        away: str = "chaser",
        controlled: str = "home",
        mode: str = "wheels",
        field: str = "robocup97",
        duration: float = 60.0,
        render_mode: Optional[str] = None,
    ) -> None:
        if render_mode is not None:
            raise ValueError("the soccer environment renders nothing (render_mode must be None)")
        self.mode = mode
        self._core = _robosoccer.SoccerCore(home, away, controlled, mode, field, duration, 0)
        self.possible_agents = list(self._core.agents())
        self.agents = list(self.possible_agents)
        n = self._core.observation_len()
        team_size = sum(1 for a in self.possible_agents if a.startswith(self.possible_agents[0].split("_")[0]))
        self._observation_space = observation_space(n)
        if mode == "macro":
            self._action_space: spaces.Space = spaces.Dict(
                {
                    "kind": spaces.Discrete(len(MACRO_ACTIONS)),
                    "target": spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32),
                    "teammate": spaces.Discrete(max(team_size - 1, 1)),
                }
            )
        else:
            self._action_space = wheel_space()

    def observation_space(self, agent: str) -> spaces.Space:
        return self._observation_space

    def action_space(self, agent: str) -> spaces.Space:
        return self._action_space

    def _split(self, obs: np.ndarray) -> Dict[str, np.ndarray]:
        return {a: obs[i] for i, a in enumerate(self.possible_agents)}

    def reset(
        self, seed: Optional[int] = None, options: Optional[dict[str, Any]] = None
    ) -> tuple[Dict[str, np.ndarray], Dict[str, dict]]:
        obs = self._core.reset(seed)
        self.agents = list(self.possible_agents)
        return self._split(obs), {a: {} for a in self.agents}

    def _row(self, action: Any) -> list[float]:
        if self.mode == "macro":
            target = np.asarray(action["target"], dtype=np.float64).reshape(2)
            return [float(action["kind"]), float(target[0]), float(target[1]), float(action["teammate"])]
        a = np.asarray(action, dtype=np.float64).reshape(2)
        return [float(a[0]), float(a[1])]

    def step(self, actions: Dict[str, Any]):
        if not self.agents:
            raise RuntimeError("the match is over: reset the environment before stepping it")
        idle = [0.0, 0.0, 0.0, 0.0] if self.mode == "macro" else [0.0, 0.0]
        if self.mode == "macro":
            idle = [0.0, 0.0, 0.0, 0.0]
        rows = [self._row(actions[a]) if a in actions else idle for a in self.possible_agents]
        obs, rewards, over = self._core.step(np.asarray(rows, dtype=np.float64))
        observations = self._split(obs)
        agents = self.agents
        reward = {a: rewards[i] for i, a in enumerate(self.possible_agents) if a in agents}
        terminations = {a: False for a in agents}
        truncations = {a: over for a in agents}
        infos = {a: {} for a in agents}
        observations = {a: observations[a] for a in agents}
        if over:
            self.agents = []
        return observations, reward, terminations, truncations, infos

    @property
    def score(self) -> tuple[int, int]:
        """Goals (home, away)."""
        return self._core.score()

    def state(self) -> np.ndarray:
        """The true world as one flat vector: ball (x, y, vx, vy) then each robot's row of
        :meth:`robosoccer.Match.state`, in mm, rad, mm/s."""
        ball, robots = self._core.state()
        return np.concatenate([ball, robots.reshape(-1)])
