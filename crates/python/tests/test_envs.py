import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test

import robosoccer
from robosoccer.envs.keepaway import baseline


@pytest.mark.parametrize("env_id", ["robosoccer/Keepaway-v0", "robosoccer/Score-v0"])
def test_gymnasium_env_checker(env_id):
    env = gym.make(env_id)
    check_env(env.unwrapped)
    env.close()


@pytest.mark.parametrize("env_id", ["robosoccer/Keepaway-v0", "robosoccer/Score-v0"])
def test_same_seed_same_episode(env_id):
    def episode(seed):
        env = gym.make(env_id)
        env.action_space.seed(seed)
        obs, _ = env.reset(seed=seed)
        trace = [obs]
        for _ in range(200):
            obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
            trace.append(np.append(obs, reward))
            if terminated or truncated:
                break
        return np.concatenate(trace)

    a, b, c = episode(5), episode(5), episode(6)
    assert np.array_equal(a, b)
    assert a.shape != c.shape or not np.array_equal(a, c)


def test_keepaway_rewards_add_up_to_the_hold_time():
    env = robosoccer.KeepawayEnv()
    obs, _ = env.reset(seed=2)
    assert obs.shape == (13,)
    total, done = 0.0, False
    while not done:
        _, reward, terminated, truncated, info = env.step(env.policy_action("hand-coded"))
        total += reward
        done = terminated or truncated
    assert total == pytest.approx(info["hold_time"])
    assert 0.0 < total <= 60.0
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)
    with pytest.raises(ValueError):
        env.reset(seed=2)
        env.step(7)


def test_keepaway_baselines_hold_for_a_while():
    hand = baseline("hand-coded", episodes=8, seed=100)
    rand = baseline("random", episodes=8, seed=100)
    assert hand.shape == (8,) and rand.shape == (8,)
    assert (hand > 0).all() and (rand > 0).all()
    assert np.array_equal(hand, baseline("hand-coded", episodes=8, seed=100))


@pytest.mark.parametrize("mode", ["wheels", "macro"])
def test_pettingzoo_parallel_api(mode):
    env = robosoccer.SoccerParallelEnv(mode=mode, duration=5.0)
    parallel_api_test(env, num_cycles=200)


def test_soccer_self_play_has_every_robot_as_an_agent():
    env = robosoccer.SoccerParallelEnv(controlled="both", mode="macro", duration=3.0)
    obs, _ = env.reset(seed=1)
    assert len(obs) == 10 and obs["blue_0"].shape == (74,)
    steps = 0
    while env.agents:
        shoot = {a: {"kind": 4, "target": np.zeros(2), "teammate": 0} for a in env.agents}
        env.step(shoot)
        steps += 1
    assert steps == 90


def test_vector_env_matches_single_envs_and_autoresets():
    n = 4
    venv = robosoccer.VectorEnv("score", n, threads=2, max_episode_time=1.0)
    obs, _ = venv.reset(seed=10)
    singles = [robosoccer.ScoreEnv(max_episode_time=1.0) for _ in range(n)]
    single_obs = np.stack([e.reset(seed=10 + i)[0] for i, e in enumerate(singles)])
    assert np.array_equal(obs, single_obs)
    action = np.tile([0.5, 0.6], (n, 1))
    ended = np.zeros(n, dtype=bool)
    for _ in range(40):
        obs, rewards, terminated, truncated, _ = venv.step(action)
        ended |= terminated | truncated
    assert ended.all()
    assert obs.shape == (n, 18) and rewards.shape == (n,)


def test_vector_env_from_make_vec():
    venv = gym.make_vec("robosoccer/Keepaway-v0", num_envs=3, vectorization_mode="vector_entry_point")
    obs, _ = venv.reset(seed=0)
    assert obs.shape == (3, 13)
    obs, rewards, terminated, truncated, _ = venv.step(np.zeros(3, dtype=np.int64))
    assert (rewards > 0).all()
