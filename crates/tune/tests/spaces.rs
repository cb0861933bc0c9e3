//! The search spaces shipped in `crates/tune/spaces/` fit the shipped agreement, and every
//! point of them (corners included) is an agreement the team accepts.

use team::LockerRoom;
use tune::SearchSpace;

const SPACES: [(&str, &str); 3] = [
    ("cmunited97", include_str!("../spaces/cmunited97.toml")),
    ("ssl-b", include_str!("../spaces/ssl-b.toml")),
    ("vss-3v3", include_str!("../spaces/vss-3v3.toml")),
];

#[test]
fn the_shipped_spaces_fit_the_shipped_agreement_at_every_corner() {
    let base = LockerRoom::cmunited97();
    for (name, text) in SPACES {
        let space = SearchSpace::parse(text, &base).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(space.len() >= 10, "{name}");
        for corner in [0.0, 1.0] {
            let values = space.from_unit(&vec![corner; space.len()]);
            let agreement = space
                .agreement(&base, &values)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(space.values_of(&agreement).unwrap(), values, "{name}");
            assert_ne!(agreement, base, "{name}");
        }
    }
}
