//! Active modes (paper section 4.2): the robot closest to the ball is *active* (it goes
//! for the ball and passes or shoots), the intended receiver of a pass is *auxiliary* (it
//! intercepts the moving ball towards the goal), every other robot is *inactive* (it goes
//! to its position and faces the ball). The goalkeeper keeps to its own behaviour.
//!
//! All brains compute the same modes from the same world model and the same rule (the
//! locker-room agreement), so they agree without talking. A margin of hysteresis keeps
//! the active robot active until another is clearly closer, so modes do not chatter when
//! two robots are nearly as close.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    Active,
    Auxiliary,
    Inactive,
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::Active => "active",
            Mode::Auxiliary => "auxiliary",
            Mode::Inactive => "inactive",
        }
    }
}

/// The modes of one frame, and what they remember for the next.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Modes {
    active: Option<usize>,
}

impl Modes {
    /// Modes for robots whose distances to the ball are `distances` (robot order; `None`
    /// for robots not in play, like the goalkeeper), with `receiver` the intended
    /// receiver of a pass, if any. Another robot takes over as active only when it is
    /// closer by more than `hysteresis` (mm).
    pub fn update(
        &mut self,
        distances: &[Option<f64>],
        receiver: Option<usize>,
        hysteresis: f64,
    ) -> Vec<Mode> {
        let closest = distances
            .iter()
            .enumerate()
            .filter_map(|(i, d)| d.map(|d| (i, d)))
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        let keep = self
            .active
            .and_then(|a| distances.get(a).copied().flatten().map(|d| (a, d)));
        self.active = match (keep, closest) {
            (Some((a, da)), Some((c, dc))) if c != a && dc + hysteresis >= da => Some(a),
            (_, Some((c, _))) => Some(c),
            _ => None,
        };
        (0..distances.len())
            .map(|i| {
                if Some(i) == self.active {
                    Mode::Active
                } else if Some(i) == receiver && distances[i].is_some() {
                    Mode::Auxiliary
                } else {
                    Mode::Inactive
                }
            })
            .collect()
    }

    pub fn active(&self) -> Option<usize> {
        self.active
    }

    /// Makes `robot` the active one, remembered for the next [`Modes::update`]: the
    /// receiver of a pass in flight takes over the ball from its passer.
    pub fn hand_over(&mut self, robot: usize) {
        self.active = Some(robot);
    }

    /// The modes of `count` robots while a pass to `receiver` is in flight: the receiver
    /// auxiliary, meeting the ball, every other robot inactive (the passer back to its
    /// position); the receiver stays active for the next [`Modes::update`].
    pub fn receiving(&mut self, count: usize, receiver: usize) -> Vec<Mode> {
        self.active = Some(receiver);
        (0..count)
            .map(|i| {
                if i == receiver {
                    Mode::Auxiliary
                } else {
                    Mode::Inactive
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Mode::*;

    #[test]
    fn the_closest_is_active_the_receiver_auxiliary_the_rest_inactive() {
        let mut m = Modes::default();
        let modes = m.update(
            &[None, Some(400.0), Some(150.0), Some(900.0), Some(600.0)],
            Some(4),
            50.0,
        );
        assert_eq!(modes, [Inactive, Inactive, Active, Inactive, Auxiliary]);
    }

    #[test]
    fn a_robot_nearly_as_close_does_not_take_over_until_clearly_closer() {
        let mut m = Modes::default();
        m.update(&[None, Some(300.0), Some(320.0)], None, 50.0);
        assert_eq!(m.active(), Some(1));
        // Robot 2 a little closer now: within the hysteresis, robot 1 stays active.
        m.update(&[None, Some(300.0), Some(280.0)], None, 50.0);
        assert_eq!(m.active(), Some(1));
        // Clearly closer: it takes over.
        m.update(&[None, Some(300.0), Some(240.0)], None, 50.0);
        assert_eq!(m.active(), Some(2));
        // The active robot leaves play: the closest other takes over.
        m.update(&[None, Some(500.0), None], None, 50.0);
        assert_eq!(m.active(), Some(1));
    }

    #[test]
    fn while_a_pass_is_in_flight_only_the_receiver_plays_and_then_keeps_the_ball() {
        let mut m = Modes::default();
        m.update(&[None, Some(100.0), Some(900.0)], Some(2), 50.0);
        assert_eq!(m.active(), Some(1));
        assert_eq!(m.receiving(3, 2), [Inactive, Inactive, Auxiliary]);
        // The ball has reached the receiver: the passer, a little nearer, does not take
        // it back within the hysteresis.
        let modes = m.update(&[None, Some(280.0), Some(300.0)], None, 50.0);
        assert_eq!(modes, [Inactive, Inactive, Active]);
    }
}
