"""A batched engine: N keepaway or scoring environments stepped together in Rust threads
(rayon), numpy arrays in and out, no Python call per environment.

An environment whose episode ended is reset by the next ``step`` (Gymnasium's
``AutoresetMode.NEXT_STEP``): that step returns its first observation, a zero reward, no
end flags, and ignores its action.
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv as _GymVectorEnv
from gymnasium.vector.utils import batch_space
from gymnasium import spaces

from robosoccer import _robosoccer
from robosoccer.envs import keepaway, score


class VectorEnv(_GymVectorEnv):
    """``num_envs`` environments of one kind in Rust threads.

    Args:
        kind: ``keepaway`` or ``score``.
        num_envs: how many.
        threads: worker threads (default one per core).
        **kwargs: the environment's own arguments (``field``, ``max_episode_time``, and
            ``keepers``, ``takers``, ``region`` for keepaway).
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        kind: str = "keepaway",
        num_envs: int = 8,
        threads: Optional[int] = None,
        render_mode: Optional[str] = None,
        **kwargs: Any,
    ) -> None:
        if render_mode is not None:
            raise ValueError("robosoccer vector environments render nothing")
        keepers = int(kwargs.pop("keepers", 3))
        takers = int(kwargs.pop("takers", 2))
        region = float(kwargs.pop("region", 2500.0))
        field = kwargs.pop("field", None)
        max_time = kwargs.pop("max_episode_time", None)
        if kwargs:
            raise TypeError(f"unknown arguments {sorted(kwargs)}")
        self.kind = kind
        self._core = _robosoccer.VectorCore(
            kind, num_envs, 0, threads, field, max_time, keepers, takers, region
        )
        self.num_envs = num_envs
        if kind == "keepaway":
            self.single_observation_space = keepaway.observation_space(keepers, takers)
            self.single_action_space = spaces.Discrete(keepers)
        else:
            self.single_observation_space = score.observation_space()
            self.single_action_space = score.wheel_space()
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[dict[str, Any]] = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Resets every environment, environment i with ``seed + i``."""
        super().reset(seed=seed)
        return self._core.reset(seed), {}

    def step(self, actions: Any):
        a = np.asarray(actions, dtype=np.float64)
        obs, rewards, terminated, truncated = self._core.step(a)
        return obs, rewards, terminated, truncated, {}

    @property
    def frames(self) -> int:
        """Camera frames (1/30 s) simulated by all environments together."""
        return self._core.frames()


class KeepawayVectorEnv(VectorEnv):
    """``VectorEnv`` of ``robosoccer/Keepaway-v0`` (``gymnasium.make_vec``)."""

    def __init__(self, num_envs: int = 8, **kwargs: Any) -> None:
        super().__init__("keepaway", num_envs, **kwargs)


class ScoreVectorEnv(VectorEnv):
    """``VectorEnv`` of ``robosoccer/Score-v0`` (``gymnasium.make_vec``)."""

    def __init__(self, num_envs: int = 8, **kwargs: Any) -> None:
        super().__init__("score", num_envs, **kwargs)
