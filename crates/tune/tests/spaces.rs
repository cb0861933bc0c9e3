//! The search spaces shipped in `crates/tune/spaces/` fit the shipped agreement, and every
//! point of them (corners included) is an agreement the team accepts.

use team::LockerRoom;
use tune::SearchSpace;

#[test]
fn the_shipped_space_fits_the_shipped_agreement_at_every_corner() {
    let text = include_str!("../spaces/cmunited97.toml");
    let base = LockerRoom::cmunited97();
    let space = SearchSpace::parse(text, &base).unwrap();
    assert!(space.len() >= 10);
    for corner in [0.0, 1.0] {
        let values = space.from_unit(&vec![corner; space.len()]);
        let agreement = space.agreement(&base, &values).unwrap();
        assert_eq!(space.values_of(&agreement).unwrap(), values);
        assert_ne!(agreement, base);
    }
}
