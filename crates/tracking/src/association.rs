//! The paper's data association (section 3.2): greedy matching of the previous frame's
//! positions to the current detections, smallest distance first, within the distance a
//! robot can move in one frame.

use field::Vec2;

/// For each previous position, the index of the detection it is matched to, if any.
///
/// All pairs closer than `max_distance` are considered from the smallest distance
/// upwards; each pair whose two ends are both still free is accepted. Previous positions
/// left unmatched are the caller's to carry over (the paper assumes them stationary).
pub fn greedy_associate(
    previous: &[Vec2],
    detections: &[Vec2],
    max_distance: f64,
) -> Vec<Option<usize>> {
    greedy_associate_within(previous, detections, |_| max_distance)
}

/// [`greedy_associate`] with a bound of its own for each previous position.
pub fn greedy_associate_within(
    previous: &[Vec2],
    detections: &[Vec2],
    max_distance: impl Fn(usize) -> f64,
) -> Vec<Option<usize>> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (i, p) in previous.iter().enumerate() {
        let bound2 = max_distance(i).powi(2);
        for (j, d) in detections.iter().enumerate() {
            // Squared distances order pairs the same way, without the square roots.
            let distance2 = (p - d).norm_squared();
            if distance2 <= bound2 {
                pairs.push((distance2, i, j));
            }
        }
    }
    // Ties broken by index so that the result never depends on sort stability.
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut matched = vec![None; previous.len()];
    let mut taken = vec![false; detections.len()];
    for (_, i, j) in pairs {
        if matched[i].is_none() && !taken[j] {
            matched[i] = Some(j);
            taken[j] = true;
        }
    }
    matched
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smallest_distance_pairs_win() {
        let previous = [Vec2::new(0.0, 0.0), Vec2::new(20.0, 0.0)];
        // Detection 0 is 12 from robot 0 and 8 from robot 1: robot 1 takes it first,
        // then robot 0 takes the only other detection within reach.
        let detections = [
            Vec2::new(28.0, 0.0),
            Vec2::new(-5.0, 0.0),
            Vec2::new(12.0, 0.0),
        ];
        assert_eq!(
            greedy_associate(&previous, &detections, 30.0),
            vec![Some(1), Some(0)]
        );
    }

    #[test]
    fn nothing_matches_beyond_the_bound() {
        let previous = [Vec2::new(0.0, 0.0)];
        let detections = [Vec2::new(31.0, 0.0)];
        assert_eq!(greedy_associate(&previous, &detections, 30.0), vec![None]);
    }
}
