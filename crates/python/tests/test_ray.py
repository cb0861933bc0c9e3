import importlib.util
import sys
from pathlib import Path

import pytest

import robosoccer

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


@pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="ray is not installed")
def test_ray_shards_merge_to_the_tournament():
    import ray

    sys.path.insert(0, str(EXAMPLES))
    try:
        import ray_tournament
    finally:
        sys.path.pop(0)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        merged = ray_tournament.run("cmunited", ["chaser"], games=4, seed=3, duration=5.0, shards=2)
    finally:
        ray.shutdown()
    whole = robosoccer.tournament(home="cmunited", away=["chaser"], games=4, seed=3, duration=5.0, jobs=1)
    assert merged["results"] == whole["results"]
    assert sorted(merged["shards"]) == ["0/2", "1/2"]
