import json
import subprocess

import numpy as np
import pytest

import robosoccer


def test_match_report_equals_the_cli_json(robosoccer_cli):
    game = robosoccer.Match(home="cmunited", away="chaser", seed=7, duration=20.0)
    report = game.run()
    cli = subprocess.run(
        [robosoccer_cli, "match", "--home", "cmunited", "--away", "chaser", "--seed", "7",
         "--duration", "20", "--json"],
        check=True, capture_output=True, text=True,
    )
    expected = json.loads(cli.stdout)
    for r in (report, expected):
        r.pop("wall_time_s")
    assert report == expected
    assert report["sim_time_s"] >= 20.0


def test_state_and_world_models_are_arrays():
    game = robosoccer.Match(seed=3, duration=5.0, perception="detections")
    assert game.world_model("home") is None
    assert game.step(30) == 30
    ball, robots = game.state()
    assert ball.shape == (4,) and robots.shape == (10, 8)
    assert set(robots[:, 0]) == {0.0, 1.0}
    model = game.world_model("away")
    assert model is not None
    mball, ours, theirs = model
    assert mball.shape == (4,) and ours.shape[1] == 7 and theirs.shape[1] == 7
    # The tracker's ball is near the true one.
    assert np.hypot(*(mball[:2] - ball[:2])) < 100.0


def test_same_seed_same_match():
    a = robosoccer.Match(seed=11, duration=10.0, perception="truth").run()
    b = robosoccer.Match(seed=11, duration=10.0, perception="truth").run()
    for r in (a, b):
        r.pop("wall_time_s")
    assert a == b


def test_bad_arguments_raise_value_errors():
    with pytest.raises(ValueError, match="unknown team"):
        robosoccer.Match(home="nobody")
    with pytest.raises(ValueError, match="field profile"):
        robosoccer.Match(field="moon")
    with pytest.raises(ValueError, match="latency"):
        robosoccer.Match(latency=-0.1)
    with pytest.raises(ValueError, match="latency"):
        robosoccer.Match(latency="radio=5")
    with pytest.raises(ValueError, match="truth"):
        robosoccer.Match(latency="paper", perception="truth")


def test_latency_changes_the_match_and_a_number_is_its_vision_delay():
    def robots_after_one_second(latency):
        # 1 s into a 4 s match: half time (which lines everyone up again) is at 2 s.
        game = robosoccer.Match(home="cmunited", seed=3, latency=latency, duration=4.0)
        game.step(30)
        assert game.time == pytest.approx(1.0)
        return game.state()[1]

    late = robots_after_one_second(0.1)
    assert np.array_equal(late, robots_after_one_second("vision=100ms"))
    assert not np.array_equal(late, robots_after_one_second(0.0))


def test_tournament_shards_merge_to_the_whole():
    whole = robosoccer.tournament(home="cmunited", away=["chaser"], games=4, duration=10.0, jobs=1)
    shards = [
        robosoccer.tournament(home="cmunited", away=["chaser"], games=4, duration=10.0, shard=f"{i}/2", jobs=1)
        for i in range(2)
    ]
    merged = robosoccer.merge_tournaments(shards)
    assert merged["results"] == whole["results"]
    assert sorted(merged["shards"]) == ["0/2", "1/2"]
    with pytest.raises(ValueError, match="already"):
        robosoccer.merge_tournaments([shards[0], shards[0]])
