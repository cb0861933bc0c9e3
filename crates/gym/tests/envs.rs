//! The environments as a learner sees them: seeded episodes repeat, rewards add up to
//! what the task says, batches step as their members would alone.

use gym::batch::Outputs;
use gym::keepaway::evaluate;
use gym::{
    ActionMode, Batch, Controlled, Env, EnvError, Keepaway, KeepawayConfig, KeeperPolicy, Score,
    ScoreConfig, Soccer, SoccerConfig,
};

fn keepaway_episode(seed: u64, policy: KeeperPolicy) -> (Vec<f32>, f64, f64) {
    let mut env = Keepaway::new(KeepawayConfig::default(), seed).unwrap();
    let mut trace = Vec::new();
    let mut obs = vec![0.0; env.observation_len()];
    let mut total = 0.0;
    while !env.is_over() {
        env.observe(&mut obs);
        trace.extend_from_slice(&obs);
        let a = env.policy_action(policy);
        total += env.step(&[a as f64]).unwrap().reward;
    }
    (trace, total, env.hold_time())
}

#[test]
fn keepaway_episodes_repeat_per_seed_and_rewards_sum_to_the_hold_time() {
    let (a, total, held) = keepaway_episode(3, KeeperPolicy::HandCoded);
    let (b, _, _) = keepaway_episode(3, KeeperPolicy::HandCoded);
    let (c, _, _) = keepaway_episode(4, KeeperPolicy::HandCoded);
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert!((total - held).abs() < 1e-9, "{total} vs {held}");
    assert!(held > 0.0 && held <= KeepawayConfig::default().max_episode_time + 1e-9);
    assert_eq!(a.len() % 13, 0);
    // Whatever the start's jitter, the first decision is the episode's start.
    for seed in 0..40 {
        let (_, total, held) = keepaway_episode(seed, KeeperPolicy::Random);
        assert!(
            (total - held).abs() < 1e-9,
            "seed {seed}: {total} vs {held}"
        );
    }
}

#[test]
fn keepaway_refuses_bad_actions_and_steps_after_the_end() {
    let mut env = Keepaway::new(KeepawayConfig::default(), 1).unwrap();
    assert!(matches!(env.step(&[3.0]), Err(EnvError::BadAction(..))));
    assert!(matches!(env.step(&[0.5]), Err(EnvError::BadAction(..))));
    assert!(matches!(
        env.step(&[f64::NAN]),
        Err(EnvError::BadAction(..))
    ));
    while !env.is_over() {
        env.step(&[0.0]).unwrap();
    }
    assert_eq!(env.step(&[0.0]), Err(EnvError::EpisodeOver));
    let bad = KeepawayConfig {
        region: 1e9,
        ..KeepawayConfig::default()
    };
    assert!(Keepaway::new(bad, 1).is_err());
}

#[test]
fn passing_keeps_the_ball_longer_than_holding_it() {
    // The benchmark's sanity check: a keeper that never passes loses the ball as soon as
    // the takers arrive; the hand-coded keepers pass away from them.
    // 200 episodes: the gap is a tenth of a second or two, the spread of one episode
    // about a second.
    let config = KeepawayConfig::default();
    let hold = evaluate(&config, KeeperPolicy::AlwaysHold, 200, 500).unwrap();
    let hand = evaluate(&config, KeeperPolicy::HandCoded, 200, 500).unwrap();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!(
        mean(&hand) > mean(&hold) + 0.05,
        "{} vs {}",
        mean(&hand),
        mean(&hold)
    );
}

#[test]
fn score_ends_with_a_goal_or_a_clearance_or_the_time_limit() {
    let mut env = Score::new(ScoreConfig::default(), 9).unwrap();
    let mut steps = 0;
    let mut last = Default::default();
    while steps < 1000 {
        last = env.step(&[1.0, 1.0]).unwrap();
        steps += 1;
        if last.terminated || last.truncated {
            break;
        }
    }
    assert!(last.terminated || last.truncated);
    assert!(steps <= 15 * 30);
    assert!(matches!(env.step(&[1.0, 1.0]), Err(EnvError::EpisodeOver)));
    assert!(matches!(
        env.step(&[1.0]),
        Err(EnvError::ActionLength(1, 2))
    ));
}

#[test]
fn score_starts_every_episode_with_the_attacker_behind_the_ball() {
    let mut env = Score::new(ScoreConfig::default(), 0).unwrap();
    for seed in 0..2000 {
        env.reset(Some(seed));
        let state = env.state();
        let attacker = state
            .robots
            .iter()
            .find(|r| r.id.team == field::TeamColor::Blue);
        let x = attacker.map(|r| r.pose.position.x).unwrap();
        assert!(x < state.ball.position.x, "seed {seed}");
    }
}

#[test]
fn a_batch_steps_as_its_members_alone_and_resets_them() {
    let config = ScoreConfig {
        max_episode_time: 0.5,
        ..ScoreConfig::default()
    };
    let n = 3;
    let mut batch = Batch::new(
        (0..n)
            .map(|i| Score::new(config.clone(), i as u64))
            .collect::<Result<Vec<_>, _>>()
            .unwrap(),
    )
    .unwrap();
    let mut singles: Vec<Score> = (0..n)
        .map(|i| Score::new(config.clone(), i as u64).unwrap())
        .collect();
    let len = batch.observation_len();
    let mut obs = vec![0.0; n * len];
    batch.reset(Some(20), &mut obs);
    for (i, s) in singles.iter_mut().enumerate() {
        s.reset(Some(20 + i as u64));
    }
    let actions: Vec<f64> = (0..n).flat_map(|i| [0.3 * i as f64, 0.5]).collect();
    let (mut rewards, mut term, mut trunc) = (vec![0.0; n], vec![false; n], vec![false; n]);
    let mut single_obs = vec![0.0; len];
    for frame in 0..15 {
        batch
            .step(
                &actions,
                Outputs {
                    observations: &mut obs,
                    rewards: &mut rewards,
                    terminated: &mut term,
                    truncated: &mut trunc,
                },
            )
            .unwrap();
        if frame == 14 {
            // 0.5 s = 15 frames: every episode has ended by the 15th step.
            assert!(trunc.iter().zip(&term).all(|(a, b)| *a || *b));
        }
        for (i, s) in singles.iter_mut().enumerate() {
            let step = s.step(&actions[2 * i..2 * i + 2]).unwrap();
            s.observe(&mut single_obs);
            assert_eq!(&obs[i * len..(i + 1) * len], &single_obs[..]);
            assert_eq!(rewards[i], step.reward);
        }
    }
    // The next step resets the ended environments: zero reward, no end flags.
    batch
        .step(
            &actions,
            Outputs {
                observations: &mut obs,
                rewards: &mut rewards,
                terminated: &mut term,
                truncated: &mut trunc,
            },
        )
        .unwrap();
    assert!(rewards.iter().all(|r| *r == 0.0));
    assert!(!term.iter().any(|t| *t) && !trunc.iter().any(|t| *t));
}

#[test]
fn soccer_agents_play_a_match_with_macro_actions() {
    let config = SoccerConfig {
        controlled: Controlled::Home,
        mode: ActionMode::Macro,
        duration: 2.0,
        ..SoccerConfig::default()
    };
    let mut env = Soccer::new(config, 4).unwrap();
    let n = env.agents().len();
    assert_eq!(n, 5);
    let mut obs = vec![0.0; n * env.observation_len()];
    let shoot: Vec<f64> = (0..n).flat_map(|_| [4.0, 0.0, 0.0, 0.0]).collect();
    let mut frames = 0;
    let start = env.state().ball.position;
    while !env.is_over() {
        let (rewards, _) = env.step(&shoot).unwrap();
        assert_eq!(rewards.len(), n);
        frames += 1;
    }
    env.observe(&mut obs);
    assert_eq!(frames, 60);
    assert!(obs.iter().all(|v| v.abs() <= 1.2));
    assert_ne!(env.state().ball.position, start, "nobody moved the ball");
    let bad: Vec<f64> = (0..n).flat_map(|_| [9.0, 0.0, 0.0, 0.0]).collect();
    env.reset(Some(1));
    assert!(matches!(env.step(&bad), Err(EnvError::BadAction(..))));
}
