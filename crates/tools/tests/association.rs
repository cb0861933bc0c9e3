//! Identity keeping over whole matches in `detections` mode (5 % missed detections,
//! about 100 spurious detections per frame), against the simulator's truth.

use engine::MatchConfig;
use tools::bench;
use tracking::Association;

#[test]
fn the_default_association_keeps_identities_where_the_papers_greedy_one_loses_them() {
    let base = MatchConfig {
        seed: 1,
        ..MatchConfig::default()
    };
    let results = bench::association(
        &base,
        &[
            Association::Greedy,
            Association::Gated,
            Association::Optimal,
        ],
        &[0.05],
    )
    .expect("a valid match");
    for r in &results {
        eprintln!(
            "{}: {} swaps, {:.2} % of robot-frames off",
            r.association,
            r.swaps,
            100.0 * r.wrong_robot_share
        );
    }
    let (greedy, gated, optimal) = (&results[0], &results[1], &results[2]);
    // The paper warns that its greedy scheme loses robots when detections are missed:
    // it does, most of the match.
    assert!(
        greedy.wrong_robot_share > 0.5,
        "{}",
        greedy.wrong_robot_share
    );
    assert!(greedy.swaps >= 20, "{}", greedy.swaps);
    // The filtered ones keep nearly every robot nearly all the time.
    for r in [gated, optimal] {
        assert!(r.swaps <= 4, "{}: {}", r.association, r.swaps);
        assert!(
            r.wrong_robot_share < 0.01,
            "{}: {}",
            r.association,
            r.wrong_robot_share
        );
    }
}
