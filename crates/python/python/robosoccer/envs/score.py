"""``robosoccer/Score-v0``: one attacker driven by its wheel speeds against our
goalkeeper (the CMUnited goalkeeper of the paper's section 4.2) in front of the goal at +x.

Each step is one camera frame (1/30 s). Action: ``Box(-1, 1, (2,))``, the left and right
wheel speeds as fractions of the top speed. Terminated on a goal (reward +1) or when the
ball is back in the attacker's own half; truncated after ``max_episode_time``. Each step
also rewards the ball's progress towards the goal's centre, as a fraction of the field's
length.

Observation (18 numbers, normalised as rSoccer's: positions by the field's half sizes,
speeds by the top speeds, clipped to +-1.2): ball x, y, vx, vy; attacker x, y, sin and
cos of its heading, vx, vy, angular velocity; the same seven for the goalkeeper.
"""

from __future__ import annotations

from typing import Any, Optional

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from robosoccer import _robosoccer

NORM_BOUND = 1.2
OBSERVATION_LEN = 18


def observation_space(n: int = OBSERVATION_LEN) -> spaces.Box:
    return spaces.Box(-NORM_BOUND, NORM_BOUND, shape=(n,), dtype=np.float32)


def wheel_space() -> spaces.Box:
    return spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)


class ScoreEnv(gym.Env[np.ndarray, np.ndarray]):
    """Scoring against our goalkeeper.

    Args:
        field: the field profile (``robocup97``).
        max_episode_time: seconds after which an episode is truncated.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        field: str = "robocup97",
        max_episode_time: float = 15.0,
        render_mode: Optional[str] = None,
    ) -> None:
        if render_mode is not None:
            raise ValueError("Score-v0 renders nothing (render_mode must be None)")
        self._core = _robosoccer.ScoreCore(field, max_episode_time, 0)
        self.observation_space = observation_space()
        self.action_space = wheel_space()

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[dict[str, Any]] = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        return self._core.reset(seed), {}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != (2,):
            raise ValueError(f"Score-v0 takes 2 wheel speeds, not {a.shape}")
        obs, reward, terminated, truncated = self._core.step(float(a[0]), float(a[1]))
        return obs, reward, terminated, truncated, {}

    @property
    def frames(self) -> int:
        return self._core.frames()

    def world(self) -> tuple[np.ndarray, np.ndarray]:
        """The true world: ``(ball, robots)`` as :meth:`robosoccer.Match.state` gives them."""
        return self._core.state()
