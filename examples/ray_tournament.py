"""A tournament's shards as Ray tasks, merged as ``robosoccer tournament merge`` does.

    python examples/ray_tournament.py --home cmunited --away chaser,idle --games 20 --shards 4

Each task plays the games ``g`` with ``g % shards == i`` (``robosoccer.tournament`` with
``shard="i/N"``, one thread per task: Ray spreads the tasks); the reports carry sums, so
``robosoccer.merge_tournaments`` adds them up exactly, and the result equals the
tournament played in one process. Without a running cluster ``ray.init()`` starts a local
one; set ``RAY_ADDRESS`` to use another.
"""

from __future__ import annotations

import argparse
import json
from typing import Any, Optional

import ray

import robosoccer


@ray.remote(num_cpus=1)
def play_shard(
    home: str, away: list[str], games: int, seed: int, duration: Optional[float], shard: str
) -> dict[str, Any]:
    return robosoccer.tournament(
        home=home, away=away, games=games, seed=seed, duration=duration, shard=shard, jobs=1
    )


def run(
    home: str, away: list[str], games: int, seed: int, duration: Optional[float], shards: int
) -> dict[str, Any]:
    """Plays the tournament as ``shards`` Ray tasks and merges their reports."""
    futures = [
        play_shard.remote(home, away, games, seed, duration, f"{i}/{shards}") for i in range(shards)
    ]
    return robosoccer.merge_tournaments(ray.get(futures))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--home", default="cmunited")
    parser.add_argument("--away", default="chaser", help="opponents, comma-separated")
    parser.add_argument("--games", type=int, default=20, help="games per opponent")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--duration", type=float, default=None, help="seconds per match")
    parser.add_argument("--shards", type=int, default=4)
    parser.add_argument("--num-cpus", type=int, default=None, help="CPUs of a local Ray")
    args = parser.parse_args()
    ray.init(num_cpus=args.num_cpus, include_dashboard=False)
    report = run(args.home, args.away.split(","), args.games, args.seed, args.duration, args.shards)
    print(json.dumps(report))


if __name__ == "__main__":
    main()
