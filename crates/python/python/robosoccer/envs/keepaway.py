"""``robosoccer/Keepaway-v0``: the Stone-Sutton-Kuhlmann keepaway benchmark at our robots'
scale (Stone, Sutton and Kuhlmann, "Reinforcement Learning for RoboCup Soccer Keepaway",
Adaptive Behavior 13(3), 2005).

Keepers (blue) keep the ball from takers (yellow) inside a square region centred on the
field. An episode ends (terminated) when a taker touches the ball or the ball leaves the
region; it is cut off (truncated) after ``max_episode_time``. Only the keeper with the
ball decides (a semi-Markov decision process): one step runs the world from one decision
to the next, and its reward is the simulated time that passed, so an episode's return is
the time the ball was held.

Actions (``Discrete(keepers)``): 0 holds the ball for 0.1 s; ``i`` passes to the i-th
nearest teammate. Both are built on the paper's skills (a pass is ball collection towards
the teammate until the ball rolls towards it at 85 % of the top speed, when the passer
brakes and lets it go: our robots have no kicker; holding is collection at walking pace
away from the nearest taker). The other keepers and the takers play the benchmark's fixed policies.

Observation: the benchmark's state variables, metres and radians (13 for 3 keepers and 2
takers), with K1 the keeper deciding, the others sorted by distance to K1, C the centre:
``dist(K1..Kn, C)``, ``dist(T1..Tm, C)``, ``dist(K1, K2..Kn)``, ``dist(K1, T1..Tm)``,
``min_j dist(K2..Kn, Tj)``, ``min_j ang(K2..Kn, K1, Tj)``.
"""

from __future__ import annotations

from typing import Any, Optional

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from robosoccer import _robosoccer

#: The benchmark's fixed keeper policies shipped as baselines.
POLICIES = ("random", "always-hold", "hand-coded")


def observation_space(keepers: int, takers: int) -> spaces.Box:
    """The Box of keepaway observations: distances (m) up to 30, angles up to pi."""
    n = 4 * keepers + 2 * takers - 3
    high = np.full(n, 30.0, dtype=np.float32)
    high[n - (keepers - 1) :] = np.float32(np.pi)
    return spaces.Box(low=np.zeros(n, dtype=np.float32), high=high, dtype=np.float32)


class KeepawayEnv(gym.Env[np.ndarray, np.int64]):
    """Keepaway as a Gymnasium environment.

    Args:
        keepers: 2 to 6 (the benchmark's 3 by default).
        takers: 1 to 6 (2).
        region: side of the square region, mm.
        field: the field profile it is played on (``ssl-b``).
        max_episode_time: seconds after which an episode is truncated.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        keepers: int = 3,
        takers: int = 2,
        region: float = 2500.0,
        field: str = "ssl-b",
        max_episode_time: float = 60.0,
        render_mode: Optional[str] = None,
    ) -> None:
        if render_mode is not None:
            raise ValueError("Keepaway-v0 renders nothing (render_mode must be None)")
        self.keepers, self.takers, self.region = keepers, takers, region
        self._core = _robosoccer.KeepawayCore(keepers, takers, region, field, max_episode_time, 0)
        self.observation_space = observation_space(keepers, takers)
        self.action_space = spaces.Discrete(keepers)
        self._over = True

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[dict[str, Any]] = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        obs = self._core.reset(seed)
        self._over = False
        return obs, {"hold_time": 0.0}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated = self._core.step(int(action))
        return obs, reward, terminated, truncated, {"hold_time": self._core.hold_time()}

    def policy_action(self, policy: str) -> int:
        """The action the benchmark's ``random``, ``always-hold`` or ``hand-coded`` keeper
        would take now."""
        return self._core.policy_action(policy)

    @property
    def hold_time(self) -> float:
        """Seconds the ball has been held this episode."""
        return self._core.hold_time()

    @property
    def frames(self) -> int:
        """Camera frames (1/30 s) simulated since the environment was made."""
        return self._core.frames()

    def world(self) -> tuple[np.ndarray, np.ndarray]:
        """The true world: ``(ball, robots)`` as :meth:`robosoccer.Match.state` gives them."""
        return self._core.state()


def baseline(
    policy: str,
    episodes: int = 100,
    seed: int = 0,
    keepers: int = 3,
    takers: int = 2,
    region: float = 2500.0,
    field: str = "ssl-b",
    max_episode_time: float = 60.0,
) -> np.ndarray:
    """Hold times (s) of ``episodes`` episodes of a fixed keeper policy (``random``,
    ``always-hold``, ``hand-coded``), episode e seeded with ``seed + e``, played in Rust
    threads."""
    return np.asarray(
        _robosoccer.keepaway_baseline(
            policy, episodes, seed, keepers, takers, region, field, max_episode_time
        )
    )
