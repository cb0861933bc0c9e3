//! The embedded referee: the clock and the halves, goals, kick-off resets, stuck-ball and
//! out-of-play restarts (the 1997 rules of `shared/spec/world.md`), and the bookkeeping
//! a match report needs: touches, possession and passes, all from the physics contacts.

use crate::world::{Simulator, Touch};
use field::{Pose, Profile, RobotId, TeamColor, Vec2};
use serde::Serialize;

/// Something the referee saw or did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MatchEvent {
    /// Simulation time, seconds.
    pub t: f64,
    #[serde(flatten)]
    pub kind: MatchEventKind,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MatchEventKind {
    /// `team` scored. `scorer` is the robot of `team` that touched the ball last since
    /// the last restart (a deflection by a defender does not take the goal from the
    /// shooter), or `None` when no robot of `team` touched it: then `own_goal` says
    /// whether an opponent did.
    Goal {
        team: TeamColor,
        scorer: Option<u8>,
        own_goal: bool,
        /// Completed passes of `team` in a row just before the goal, with no opponent
        /// touch and no restart between (3 for the paper's "4-way passing play").
        passes_before: u32,
    },
    /// A touch by `from` followed by the next touch by its teammate `to`, with no
    /// opponent touch between, the ball having travelled at least
    /// [`MIN_PASS_DISTANCE`] (robots bumping the ball to each other are no pass).
    /// `distance_mm` is how far the ball was between the two touches began.
    Pass {
        team: TeamColor,
        from: u8,
        to: u8,
        completed: bool,
        distance_mm: f64,
    },
    /// Robots and ball were reset to the kick-off positions; `team` kicks off.
    Kickoff {
        team: TeamColor,
    },
    /// The ball had not moved for the stuck-ball time and was placed at `(x, y)`.
    StuckBall {
        x: f64,
        y: f64,
    },
    /// The ball crossed the field line outside the goals and was placed at `(x, y)`.
    BallOut {
        x: f64,
        y: f64,
    },
    HalfTime,
    /// A team decision: robot `robots[0]` now plays `positions[0]`, `robots[1]` plays
    /// `positions[1]` (the paper's position switching).
    RoleSwitch {
        team: TeamColor,
        robots: [u8; 2],
        positions: [String; 2],
    },
    /// A team decision: the formation changed, by the score and the time left.
    FormationSwitch {
        team: TeamColor,
        from: String,
        to: String,
    },
}

/// How far the ball must travel between two teammates' touches to make a pass, mm.
pub const MIN_PASS_DISTANCE: f64 = 200.0;

/// Per-team figures for the match report.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct TeamStats {
    pub goals: u32,
    pub own_goals: u32,
    pub touches: u32,
    pub passes_completed: u32,
    /// Seconds during which this team had touched the ball last.
    pub possession_s: f64,
    /// Distance covered by all of the team's robots, metres.
    pub distance_m: f64,
}

/// Kick-off positions of one team for a team attacking +x: `[receiving, kicking]`.
pub type KickoffPositions = [Vec<Pose>; 2];

pub struct Referee {
    profile: Profile,
    duration: f64,
    half: u32,
    stats: [TeamStats; 2],
    kickoff: [KickoffPositions; 2],
    last_touch: Option<Touch>,
    /// Each team's last touch since the last restart.
    last_team_touch: [Option<Touch>; 2],
    /// Completed passes in a row of each team since the last opponent touch or restart.
    passes_in_a_row: [u32; 2],
    stuck_anchor: Vec2,
    stuck_since: f64,
    last_t: f64,
    last_positions: Vec<(RobotId, Vec2)>,
    resets: u64,
}

impl Referee {
    /// A referee for a match of `duration` seconds (split evenly into the profile's
    /// halves), with each team's kick-off positions (`kickoff[team]`).
    pub fn new(profile: &Profile, duration: f64, kickoff: [KickoffPositions; 2]) -> Referee {
        Referee {
            profile: *profile,
            duration,
            half: 0,
            stats: [TeamStats::default(); 2],
            kickoff,
            last_touch: None,
            last_team_touch: [None, None],
            passes_in_a_row: [0, 0],
            stuck_anchor: Vec2::zeros(),
            stuck_since: 0.0,
            last_t: 0.0,
            last_positions: Vec::new(),
            resets: 0,
        }
    }

    /// New kick-off positions for `team` (its formation changed), from the next kick-off.
    pub fn set_kickoff(&mut self, team: TeamColor, positions: KickoffPositions) {
        self.kickoff[team.index()] = positions;
    }

    pub fn duration(&self) -> f64 {
        self.duration
    }

    pub fn half_duration(&self) -> f64 {
        self.duration / self.profile.rules.halves.max(1) as f64
    }

    /// Goals scored by `team`.
    pub fn score(&self, team: TeamColor) -> u32 {
        self.stats[team.index()].goals
    }

    pub fn stats(&self, team: TeamColor) -> &TeamStats {
        &self.stats[team.index()]
    }

    /// The end of the x axis (+1 or -1) whose goal `team` attacks now: blue attacks +x in
    /// the first half, and the teams swap at each half time.
    pub fn attack_sign(&self, team: TeamColor) -> f64 {
        let blue = if self.half.is_multiple_of(2) {
            1.0
        } else {
            -1.0
        };
        match team {
            TeamColor::Blue => blue,
            TeamColor::Yellow => -blue,
        }
    }

    /// How many times robots or ball have been placed by the referee: a tracker that
    /// sees this change knows the start positions anew.
    pub fn resets(&self) -> u64 {
        self.resets
    }

    pub fn is_finished(&self, t: f64) -> bool {
        t >= self.duration - 1e-9
    }

    /// The first kick-off: blue (home) kicks off.
    pub fn start(&mut self, sim: &mut Simulator) -> Vec<MatchEvent> {
        vec![self.kick_off(sim, TeamColor::Blue)]
    }

    /// Looks at the world after a camera frame and acts on it.
    pub fn update(&mut self, sim: &mut Simulator) -> Vec<MatchEvent> {
        let mut events = Vec::new();
        let t = sim.time();
        let state = sim.state();
        self.account_motion(&state);
        if let Some(last) = &self.last_touch {
            self.stats[last.robot.team.index()].possession_s += t - self.last_t;
        }
        self.last_t = t;
        for touch in sim.take_touches() {
            self.record_touch(touch, &mut events);
        }
        if self.is_finished(t) {
            return events;
        }
        let halves = self.profile.rules.halves.max(1);
        let next_half = ((t + 1e-9) / self.half_duration()).floor() as u32;
        if next_half > self.half && next_half < halves {
            self.half = next_half;
            events.push(MatchEvent {
                t,
                kind: MatchEventKind::HalfTime,
            });
            // The team that did not kick off the previous half kicks off this one.
            let kicker = if self.half.is_multiple_of(2) {
                TeamColor::Blue
            } else {
                TeamColor::Yellow
            };
            events.push(self.kick_off(sim, kicker));
            return events;
        }

        let field = self.profile.field;
        let r = self.profile.ball.radius();
        let ball = state.ball.position;
        if ball.x.abs() > field.half_length() + r && ball.y.abs() < field.goal_width / 2.0 {
            let end = ball.x.signum();
            let team = TeamColor::BOTH
                .into_iter()
                .find(|&c| self.attack_sign(c) == end)
                .unwrap_or(TeamColor::Blue);
            let (scorer, own_goal) = match &self.last_team_touch[team.index()] {
                Some(touch) => (Some(touch.robot.number), false),
                None => (
                    None,
                    self.last_team_touch[team.opponent().index()].is_some(),
                ),
            };
            self.stats[team.index()].goals += 1;
            if own_goal {
                self.stats[team.opponent().index()].own_goals += 1;
            }
            events.push(MatchEvent {
                t,
                kind: MatchEventKind::Goal {
                    team,
                    scorer,
                    own_goal,
                    passes_before: self.passes_in_a_row[team.index()],
                },
            });
            events.push(self.kick_off(sim, team.opponent()));
            return events;
        }

        let outside =
            ball.x.abs() > field.half_length() + r || ball.y.abs() > field.half_width() + r;
        let in_goal_mouth =
            ball.x.abs() > field.half_length() - r && ball.y.abs() < field.goal_width / 2.0;
        // On SSL fields this is out of play; walls keep the ball in, so on a walled field
        // it means the ball got through one, and it is put back the same way.
        let out = outside && !in_goal_mouth;
        if out {
            let inset = 100.0_f64.min(field.half_width() / 2.0);
            let p = Vec2::new(
                ball.x
                    .clamp(-field.half_length() + inset, field.half_length() - inset),
                ball.y
                    .clamp(-field.half_width() + inset, field.half_width() - inset),
            );
            let p = self.free_spot(&state, p, Vec2::new(1.0, 0.0));
            self.place_ball(sim, p, t);
            events.push(MatchEvent {
                t,
                kind: MatchEventKind::BallOut { x: p.x, y: p.y },
            });
            return events;
        }

        if (ball - self.stuck_anchor).norm() > self.profile.rules.stuck_ball_distance {
            self.stuck_anchor = ball;
            self.stuck_since = t;
        } else if t - self.stuck_since >= self.profile.rules.stuck_ball_time {
            let p = self.free_spot(&state, Vec2::new(0.0, ball.y), Vec2::new(0.0, 1.0));
            self.place_ball(sim, p, t);
            events.push(MatchEvent {
                t,
                kind: MatchEventKind::StuckBall { x: p.x, y: p.y },
            });
        }
        events
    }

    fn account_motion(&mut self, state: &field::WorldState) {
        for robot in &state.robots {
            let p = robot.pose.position;
            if let Some(entry) = self
                .last_positions
                .iter_mut()
                .find(|(id, _)| *id == robot.id)
            {
                self.stats[robot.id.team.index()].distance_m += (p - entry.1).norm() / 1000.0;
                entry.1 = p;
            } else {
                self.last_positions.push((robot.id, p));
            }
        }
    }

    fn record_touch(&mut self, touch: Touch, events: &mut Vec<MatchEvent>) {
        let team = touch.robot.team;
        self.stats[team.index()].touches += 1;
        if let Some(last) = &self.last_touch {
            if last.robot.team != team {
                self.passes_in_a_row = [0, 0];
            }
            if last.robot.team == team
                && last.robot != touch.robot
                && (touch.ball - last.ball).norm() >= MIN_PASS_DISTANCE
            {
                self.passes_in_a_row[team.index()] += 1;
                self.stats[team.index()].passes_completed += 1;
                events.push(MatchEvent {
                    t: touch.t,
                    kind: MatchEventKind::Pass {
                        team,
                        from: last.robot.number,
                        to: touch.robot.number,
                        completed: true,
                        distance_mm: (touch.ball - last.ball).norm(),
                    },
                });
            }
        }
        self.last_touch = Some(touch);
        self.last_team_touch[team.index()] = Some(touch);
    }

    /// The nearest point to `start` along `axis` (both ways) where the ball would touch
    /// no robot.
    fn free_spot(&self, state: &field::WorldState, start: Vec2, axis: Vec2) -> Vec2 {
        let r = self.profile.ball.radius();
        let limit = if axis.y != 0.0 {
            self.profile.field.half_width() - r - 20.0
        } else {
            self.profile.field.half_length() - r - 20.0
        };
        let free = |p: Vec2| {
            state.robots.iter().all(|robot| {
                (robot.pose.position - p).norm() > robot.frame.bounding_radius() + r + 10.0
            })
        };
        let step = 10.0;
        let start_along = start.dot(&axis);
        let base = start - axis * start_along;
        for k in 0..=(2.0 * limit / step) as i64 {
            for sign in [1.0, -1.0] {
                let along = (start_along + sign * k as f64 * step).clamp(-limit, limit);
                let p = base + axis * along;
                if free(p) {
                    return p;
                }
            }
        }
        base + axis * start_along.clamp(-limit, limit)
    }

    fn place_ball(&mut self, sim: &mut Simulator, p: Vec2, t: f64) {
        sim.place_ball(p, Vec2::zeros());
        self.stuck_anchor = p;
        self.stuck_since = t;
        self.last_touch = None;
        self.last_team_touch = [None, None];
        self.passes_in_a_row = [0, 0];
        self.resets += 1;
    }

    fn kick_off(&mut self, sim: &mut Simulator, kicker: TeamColor) -> MatchEvent {
        let t = sim.time();
        for team in TeamColor::BOTH {
            let kicking = usize::from(team == kicker);
            let sign = self.attack_sign(team);
            let poses = self.kickoff[team.index()][kicking].clone();
            let ids: Vec<RobotId> = sim.robot_ids().filter(|id| id.team == team).collect();
            for (id, pose) in ids.into_iter().zip(poses) {
                let pose = if sign > 0.0 { pose } else { pose.mirrored() };
                // Ids come from the simulator itself, so placing cannot fail.
                let _ = sim.place_robot(id, pose);
            }
        }
        self.place_ball(sim, Vec2::zeros(), t);
        // Placing the robots is not a touch.
        sim.take_touches();
        MatchEvent {
            t,
            kind: MatchEventKind::Kickoff { team: kicker },
        }
    }
}
