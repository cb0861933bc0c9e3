"""Trains keepaway keepers with stable-baselines3's PPO on the CPU and draws the learning
curve against the benchmark's random and hand-coded keepers.

    OMP_NUM_THREADS=1 python examples/keepaway_ppo.py --timesteps 200000 --out docs/keepaway-ppo.png

One timestep is one decision of the keeper with the ball (a semi-Markov step). Every
``--eval-every`` timesteps the current policy (deterministic) plays ``--eval-episodes``
episodes on evaluation seeds (1 000 000 + e, never trained on) and its mean hold time is
recorded; the baselines play the same seeds. At the end the trained keepers and the
baselines play ``--final-episodes`` evaluation episodes for the comparison with 95 %
intervals. The curve goes to ``--out`` (PNG), the figures next to it as JSON and the
model as a stable-baselines3 zip.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env

from robosoccer.envs.keepaway import KeepawayEnv, baseline

EVAL_SEED = 1_000_000


def evaluate(model: PPO, episodes: int) -> float:
    """Mean hold time (s) of the policy on the evaluation seeds."""
    return float(np.mean(hold_times(model, episodes)))


def interval(held: np.ndarray) -> tuple[float, float]:
    """Mean and the half-width of its 95 % interval."""
    return float(np.mean(held)), float(1.96 * np.std(held, ddof=1) / np.sqrt(len(held)))


def hold_times(model: PPO, episodes: int) -> np.ndarray:
    """Hold times (s) of the policy (deterministic) on the evaluation seeds."""
    env = KeepawayEnv()
    held = []
    for e in range(episodes):
        obs, _ = env.reset(seed=EVAL_SEED + e)
        done = False
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, _, terminated, truncated, info = env.step(int(action))
            done = terminated or truncated
        held.append(info["hold_time"])
    return np.asarray(held)


class Curve(BaseCallback):
    def __init__(self, every: int, episodes: int) -> None:
        super().__init__()
        self.every, self.episodes = every, episodes
        self.points: list[tuple[int, float, float]] = []
        self.started = time.time()
        self.next = 0

    def _on_step(self) -> bool:
        if self.num_timesteps >= self.next:
            self.next += self.every
            held = evaluate(self.model, self.episodes)
            elapsed = time.time() - self.started
            self.points.append((self.num_timesteps, held, elapsed))
            print(f"{self.num_timesteps:8d} steps  {held:6.2f} s held  {elapsed:7.0f} s", flush=True)
        return True


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--timesteps", type=int, default=200_000)
    parser.add_argument("--envs", type=int, default=8)
    parser.add_argument("--eval-every", type=int, default=10_000)
    parser.add_argument("--eval-episodes", type=int, default=50)
    parser.add_argument("--final-episodes", type=int, default=500,
                        help="episodes of the final comparison (with 95 %% intervals)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=1, help="torch threads")
    parser.add_argument("--out", type=Path, default=Path("docs/keepaway-ppo.png"))
    args = parser.parse_args()
    torch.set_num_threads(args.threads)

    baselines = {
        p: float(np.mean(baseline(p, episodes=args.eval_episodes, seed=EVAL_SEED)))
        for p in ("random", "always-hold", "hand-coded")
    }
    print("baselines (mean hold time, s):", baselines, flush=True)

    env = make_vec_env(KeepawayEnv, n_envs=args.envs, seed=args.seed)
    model = PPO(
        "MlpPolicy", env, n_steps=512, batch_size=256, gamma=0.99, learning_rate=3e-4,
        ent_coef=0.01, seed=args.seed, device="cpu", verbose=0,
    )
    curve = Curve(args.eval_every, args.eval_episodes)
    started = time.time()
    model.learn(total_timesteps=args.timesteps, callback=curve)
    wall = time.time() - started
    final = evaluate(model, args.eval_episodes)
    curve.points.append((model.num_timesteps, final, time.time() - curve.started))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    model.save(args.out.with_suffix(".zip"))

    # The final comparison on more evaluation seeds than the curve's points use.
    n = args.final_episodes
    compared = {"ppo": interval(hold_times(model, n))}
    for p in ("random", "always-hold", "hand-coded"):
        compared[p] = interval(baseline(p, episodes=n, seed=EVAL_SEED))
    for name, (mean, half) in compared.items():
        print(f"{name:12} {mean:5.2f} s +- {half:.2f} (95 %, {n} episodes)", flush=True)

    result = {
        "timesteps": args.timesteps,
        "envs": args.envs,
        "seed": args.seed,
        "eval_episodes": args.eval_episodes,
        "eval_seed": EVAL_SEED,
        "wall_time_s": wall,
        "baselines_mean_hold_s": baselines,
        "curve": [{"timesteps": t, "mean_hold_s": h, "wall_s": w} for t, h, w in curve.points],
        "final_mean_hold_s": final,
        "final_comparison": {
            "episodes": n,
            "mean_hold_s_and_95_half_width": compared,
        },
    }
    args.out.with_suffix(".json").write_text(json.dumps(result, indent=1))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    steps = [p[0] for p in curve.points]
    ax.plot(steps, [p[1] for p in curve.points], marker="o", label="PPO keepers")
    styles = {"random": ":", "always-hold": "-.", "hand-coded": "--"}
    for name, held in baselines.items():
        ax.axhline(held, linestyle=styles[name], color="grey", label=f"{name} ({held:.1f} s)")
    ax.set_xlabel("training decisions (keeper with the ball)")
    ax.set_ylabel(f"mean hold time, s ({args.eval_episodes} evaluation episodes)")
    ax.set_title("Keepaway 3 v 2 (robosoccer/Keepaway-v0)")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out} in {wall:.0f} s; final mean hold {final:.2f} s", flush=True)


if __name__ == "__main__":
    main()
