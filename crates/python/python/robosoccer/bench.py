"""Steps per second of the environments from Python: ``python -m robosoccer.bench``.

Times one ``Score-v0`` (one camera frame, 1/30 s, per step) through ``gymnasium.make``
and bare, one ``Keepaway-v0`` (in camera frames per second, as one keepaway step runs
from one decision to the next), and the vector environment over N environments on one
thread and on every core; as a reference measured in the same run, Gymnasium's
``CartPole-v1`` (pure Python, the cheapest classic environment) and, if ``rsoccer-gym`` is
installed, its ``VSS-v0``. Speed varies with the machine and its load: compare figures
of one run (the ``x_cartpole`` ratios).
"""

from __future__ import annotations

import argparse
import json
import os
import time
from typing import Any, Callable

import numpy as np


def _timed(run: Callable[[], int], seconds: float) -> float:
    """Calls ``run`` (which returns the steps it made) until ``seconds`` passed; steps/s."""
    steps, start = 0, time.perf_counter()
    while True:
        steps += run()
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return steps / elapsed


def bench_score(seconds: float, wrapped: bool) -> float:
    import gymnasium as gym

    from robosoccer.envs.score import ScoreEnv

    env: Any = gym.make("robosoccer/Score-v0") if wrapped else ScoreEnv()
    env.reset(seed=1)
    action = np.array([0.8, 0.9], dtype=np.float32)

    def run() -> int:
        for _ in range(1000):
            _, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                env.reset()
        return 1000

    return _timed(run, seconds)


def bench_keepaway(seconds: float) -> float:
    from robosoccer.envs.keepaway import KeepawayEnv

    env = KeepawayEnv()
    env.reset(seed=1)
    rng = np.random.default_rng(1)

    def run() -> int:
        before = env.frames
        for _ in range(100):
            _, _, terminated, truncated, _ = env.step(int(rng.integers(3)))
            if terminated or truncated:
                env.reset()
        return env.frames - before

    return _timed(run, seconds)


def bench_vector(kind: str, num_envs: int, seconds: float, threads: int | None) -> float:
    from robosoccer.vector import VectorEnv

    env = VectorEnv(kind, num_envs, threads=threads)
    env.reset(seed=1)
    if kind == "score":
        actions = np.tile(np.array([0.8, 0.9]), (num_envs, 1))
    else:
        actions = np.zeros(num_envs)

    def run() -> int:
        before = env.frames
        for _ in range(20):
            env.step(actions)
        return env.frames - before

    return _timed(run, seconds)


def bench_cartpole(seconds: float) -> float:
    import gymnasium as gym

    env = gym.make("CartPole-v1")
    env.reset(seed=1)

    def run() -> int:
        for i in range(1000):
            _, _, terminated, truncated, _ = env.step(i % 2)
            if terminated or truncated:
                env.reset()
        return 1000

    return _timed(run, seconds)


def bench_rsoccer(seconds: float) -> float | None:
    try:
        import gym as old_gym  # rsoccer-gym is built on the old gym API
        import rsoccer_gym  # noqa: F401
    except Exception:
        return None
    env = old_gym.make("VSS-v0")
    env.reset()
    action = env.action_space.sample()

    def run() -> int:
        for _ in range(200):
            out = env.step(action)
            if out[2]:
                env.reset()
        return 200

    return _timed(run, seconds)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m robosoccer.bench", description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=3.0, help="time per figure")
    parser.add_argument("--envs", type=int, default=64, help="environments in the vector env")
    parser.add_argument("--threads", type=int, default=None, help="vector env threads (default: cores)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args(argv)
    cores = os.cpu_count() or 1
    threads = args.threads or cores
    figures: dict[str, Any] = {
        "cores": cores,
        "cartpole_steps_per_s": bench_cartpole(args.seconds),
        "score_steps_per_s": bench_score(args.seconds, wrapped=False),
        "score_gym_make_steps_per_s": bench_score(args.seconds, wrapped=True),
        "keepaway_frames_per_s": bench_keepaway(args.seconds),
        "vector_envs": args.envs,
        "vector_threads": threads,
        "vector_score_steps_per_s_1_thread": bench_vector("score", args.envs, args.seconds, 1),
        "vector_score_steps_per_s": bench_vector("score", args.envs, args.seconds, threads),
        "vector_keepaway_frames_per_s": bench_vector("keepaway", args.envs, args.seconds, threads),
        "rsoccer_vss_steps_per_s": bench_rsoccer(args.seconds),
    }
    reference = figures["cartpole_steps_per_s"]
    for name in ("score_steps_per_s", "keepaway_frames_per_s", "vector_score_steps_per_s"):
        figures[name.replace("_per_s", "_x_cartpole")] = figures[name] / reference
    if args.json:
        print(json.dumps(figures))
        return
    for name, value in figures.items():
        if isinstance(value, float):
            shown = f"{value:12.2f}" if "_x_" in name else f"{value:12.0f}"
            print(f"{name:36} {shown}")
        else:
            print(f"{name:36} {value}")
    if figures["rsoccer_vss_steps_per_s"] is None:
        print("rsoccer-gym is not installed: no VSS-v0 figure")


if __name__ == "__main__":
    main()
