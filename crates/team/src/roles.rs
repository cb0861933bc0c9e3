//! Role assignment and switching (paper section 4.2): each robot plays one position of
//! the formation; "robots A and B switch positions when robot A chases the ball into the
//! region of robot B. Then robot A continues chasing the ball, and robot B moves to the
//! position vacated by A." Every robot can play every position but the goalkeeper's
//! (special frame, special software): robot 0 keeps it.

use crate::formation::{LockerRoom, PositionClass};
use field::Vec2;

/// Which position each robot plays, in robot order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Roles {
    pub formation: String,
    pub positions: Vec<String>,
}

impl Roles {
    /// The formation's positions in robot order.
    pub fn of_formation(agreement: &LockerRoom, formation: &str) -> Option<Roles> {
        Some(Roles {
            formation: formation.to_string(),
            positions: agreement.formations.get(formation)?.positions.clone(),
        })
    }

    /// The active robot `chaser` (at `at`, attacking +x) has run into another field
    /// player's region: the two swap positions. Returns the robot it swapped with.
    pub fn switch_on_chase(
        &mut self,
        agreement: &LockerRoom,
        chaser: usize,
        at: Vec2,
    ) -> Option<usize> {
        let own = agreement.positions.get(self.positions.get(chaser)?)?;
        if own.class == PositionClass::Goalkeeper || own.contains(at) {
            return None;
        }
        let other = self.positions.iter().enumerate().find_map(|(i, name)| {
            let p = agreement.positions.get(name)?;
            (i != chaser && p.class != PositionClass::Goalkeeper && p.contains(at)).then_some(i)
        })?;
        self.positions.swap(chaser, other);
        Some(other)
    }

    /// Changes to `formation`, keeping as many robots as possible on the positions they
    /// play (positions are shared between formations), the others in formation order.
    pub fn change_formation(&mut self, agreement: &LockerRoom, formation: &str) -> bool {
        let Some(next) = agreement.formations.get(formation) else {
            return false;
        };
        if self.formation == formation {
            return false;
        }
        let mut assigned: Vec<Option<String>> = self
            .positions
            .iter()
            .map(|p| next.positions.contains(p).then(|| p.clone()))
            .collect();
        let mut free: Vec<&String> = next
            .positions
            .iter()
            .filter(|p| !assigned.contains(&Some((*p).clone())))
            .collect();
        for slot in assigned.iter_mut().filter(|s| s.is_none()) {
            if let Some(p) = free.first().copied() {
                *slot = Some(p.clone());
                free.remove(0);
            }
        }
        self.positions = assigned
            .into_iter()
            .map(|p| p.unwrap_or_default())
            .collect();
        self.formation = formation.to_string();
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chaser_running_into_a_teammates_region_swaps_positions() {
        let a = LockerRoom::cmunited97();
        let mut roles = Roles::of_formation(&a, "balanced").unwrap();
        // The midfielder (robot 2) chases the ball deep into the left forward's region.
        let swapped = roles.switch_on_chase(&a, 2, Vec2::new(1000.0, 500.0));
        assert_eq!(swapped, Some(3));
        assert_eq!(roles.positions[2], "left-forward");
        assert_eq!(roles.positions[3], "midfielder");
        // Inside its own region: no swap. The goalkeeper never swaps.
        assert_eq!(roles.switch_on_chase(&a, 2, Vec2::new(900.0, 400.0)), None);
        assert_eq!(roles.switch_on_chase(&a, 0, Vec2::new(-800.0, 0.0)), None);
        // Nobody swaps into the goalkeeper's region.
        assert_eq!(roles.switch_on_chase(&a, 1, Vec2::new(-1300.0, 0.0)), None);
    }

    #[test]
    fn a_formation_change_keeps_the_shared_positions() {
        let a = LockerRoom::cmunited97();
        let mut roles = Roles::of_formation(&a, "balanced").unwrap();
        assert!(roles.change_formation(&a, "defensive"));
        assert_eq!(
            roles.positions,
            [
                "goalkeeper",
                "left-defender",
                "right-defender",
                "left-forward",
                "right-forward"
            ]
        );
        assert!(!roles.change_formation(&a, "defensive"));
        assert!(!roles.change_formation(&a, "nonexistent"));
    }
}
