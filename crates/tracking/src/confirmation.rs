//! Track confirmation: a new object (a ball, a robot found again) is believed only once
//! it has been seen in consecutive frames on a consistent course. Spurious detections
//! fall anew each frame, so they almost never line up three times.

use field::Vec2;

/// A chain of sightings that may be an object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    pub position: Vec2,
    /// Mean velocity over the chain, from its first sighting to its newest.
    pub velocity: Vec2,
    /// The chain's first sighting and its time.
    pub first: Vec2,
    pub first_t: f64,
    /// Time of the newest sighting.
    pub t: f64,
    /// Consecutive frames seen.
    pub count: u32,
}

/// The candidates of one object being looked for.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Confirmation {
    candidates: Vec<Candidate>,
}

impl Confirmation {
    pub fn clear(&mut self) {
        self.candidates.clear();
    }

    /// Whether no chain is being followed.
    pub fn is_empty(&self) -> bool {
        self.candidates.is_empty()
    }

    /// Extends the chains with this frame's `sightings`: a sighting within `tolerance`
    /// of where a chain's motion leads continues it (a chain of one sighting, whose motion
    /// is unknown, reaches as far as `max_speed` allows); any other starts a chain; chains
    /// not continued end. Returns the chains seen in `frames` frames or more, longest
    /// first, and then starts afresh if there were any.
    pub fn feed(
        &mut self,
        sightings: impl Iterator<Item = Vec2>,
        t: f64,
        max_speed: f64,
        tolerance: f64,
        frames: u32,
    ) -> Vec<Candidate> {
        let mut next = Vec::new();
        for p in sightings {
            let continued = self
                .candidates
                .iter()
                .filter(|c| t > c.t)
                .map(|c| (c, (p - (c.position + c.velocity * (t - c.t))).norm(), c))
                .filter(|(_, miss, c)| {
                    let allowed = if c.count == 1 {
                        max_speed * (t - c.t)
                    } else {
                        tolerance
                    };
                    *miss <= allowed
                })
                .map(|(c, miss, _)| (c, miss))
                // The longest chain it continues, then the nearest: a sighting of an
                // object standing still fits the chain started last frame as well as
                // the one it has kept for many, and must grow the long one.
                .max_by(|a, b| a.0.count.cmp(&b.0.count).then(b.1.total_cmp(&a.1)));
            if let Some((c, _)) = continued {
                next.push(Candidate {
                    position: p,
                    velocity: (p - c.first) / (t - c.first_t),
                    first: c.first,
                    first_t: c.first_t,
                    t,
                    count: c.count + 1,
                });
            }
            // Every sighting also starts a chain of its own: the object may have changed
            // course just before it.
            next.push(Candidate {
                position: p,
                velocity: Vec2::zeros(),
                first: p,
                first_t: t,
                t,
                count: 1,
            });
        }
        let mut found: Vec<Candidate> =
            next.iter().filter(|c| c.count >= frames).copied().collect();
        found.sort_by_key(|c| std::cmp::Reverse(c.count));
        self.candidates = if found.is_empty() { next } else { Vec::new() };
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_steady_course_is_confirmed_and_scattered_points_are_not() {
        let mut c = Confirmation::default();
        let v = Vec2::new(900.0, 0.0);
        let mut found = Vec::new();
        for k in 0..3 {
            let t = k as f64 / 30.0;
            // The object, and one far-away speck that lands somewhere new each frame.
            let speck = Vec2::new(-500.0 + 300.0 * k as f64, 400.0 * (k % 2) as f64);
            found = c.feed([v * t, speck].into_iter(), t, 1000.0, 20.0, 3);
        }
        let found = found
            .first()
            .expect("three consecutive sightings on a line");
        assert!((found.position - v * (2.0 / 30.0)).norm() < 1e-9);
        assert!((found.velocity - v).norm() < 1e-6);
    }

    #[test]
    fn an_object_standing_still_is_confirmed_too() {
        // Its sightings fit the chain started a frame ago as well as the long one (the
        // bug that kept a ball at rest in a corner unfound for seconds).
        let mut c = Confirmation::default();
        let mut found = Vec::new();
        for k in 0..3 {
            let p = Vec2::new(-1348.0 + (k % 2) as f64, 604.0);
            found = c.feed([p].into_iter(), k as f64 / 30.0, 3000.0, 25.0, 3);
        }
        assert_eq!(found.len(), 1, "three sightings in one place");
        assert!(found[0].velocity.norm() < 30.0, "{:?}", found[0]);
    }
}
