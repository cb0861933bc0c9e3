//! Data association: which detection is which robot.
//!
//! The paper's scheme (section 3.2) is greedy: all pairs of a previous position and a
//! current detection within the distance a robot can move in one frame, accepted from
//! the smallest distance upwards. The optimal alternative minimises the total cost over
//! all robots at once (the Hungarian method), leaving a robot unmatched when that is
//! cheaper than any detection in its reach. Both take the cost of each pair from the
//! caller (`None` for a pair out of reach), so that a tracker can measure distances to
//! whatever it predicts.

use field::Vec2;
use pathfinding::kuhn_munkres::kuhn_munkres_min;
use pathfinding::matrix::Matrix;

/// The paper's association: for each previous position, the index of the detection it
/// is matched to, if any, greedily by distance within `max_distance`. Previous positions
/// left unmatched are the caller's to carry over (the paper assumes them stationary).
pub fn greedy_associate(
    previous: &[Vec2],
    detections: &[Vec2],
    max_distance: f64,
) -> Vec<Option<usize>> {
    greedy_assign(previous.len(), detections.len(), |i, j| {
        let d = (previous[i] - detections[j]).norm();
        (d <= max_distance).then_some(d)
    })
}

/// Greedy assignment of `tracks` to `detections`: all pairs with a cost, smallest first,
/// each accepted when both its ends are still free.
pub fn greedy_assign(
    tracks: usize,
    detections: usize,
    cost: impl Fn(usize, usize) -> Option<f64>,
) -> Vec<Option<usize>> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for i in 0..tracks {
        for j in 0..detections {
            if let Some(c) = cost(i, j) {
                pairs.push((c, i, j));
            }
        }
    }
    // Ties broken by index so that the result never depends on sort stability.
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut matched = vec![None; tracks];
    let mut taken = vec![false; detections];
    for (_, i, j) in pairs {
        if matched[i].is_none() && !taken[j] {
            matched[i] = Some(j);
            taken[j] = true;
        }
    }
    matched
}

/// The assignment of `tracks` to `detections` that minimises the total cost, where
/// leaving track `i` unmatched costs `unmatched(i)` and a pair without a cost cannot be.
pub fn optimal_assign(
    tracks: usize,
    detections: usize,
    cost: impl Fn(usize, usize) -> Option<f64>,
    unmatched: impl Fn(usize) -> f64,
) -> Vec<Option<usize>> {
    if tracks == 0 {
        return Vec::new();
    }
    let pairs: Vec<Option<f64>> = (0..tracks * detections)
        .map(|k| cost(k / detections.max(1), k % detections.max(1)))
        .collect();
    let leave: Vec<f64> = (0..tracks).map(&unmatched).collect();
    // Integer costs in thousandths; a pair out of reach costs more than leaving every
    // track unmatched.
    let milli = |c: f64| (c * 1000.0).round() as i64;
    let never = milli(leave.iter().sum::<f64>().max(1.0)) * 2 + 1;
    // Columns: the detections, then one "unmatched" column per track.
    let costs = Matrix::from_fn(tracks, detections + tracks, |(i, j)| {
        if j < detections {
            pairs[i * detections + j].map_or(never, milli)
        } else if j - detections == i {
            milli(leave[i])
        } else {
            never
        }
    });
    let (_, assignment) = kuhn_munkres_min(&costs);
    assignment
        .into_iter()
        .enumerate()
        .map(|(i, j)| (j < detections && pairs[i * detections + j].is_some()).then_some(j))
        .collect()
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
    fn optimal_assignment_beats_greedy_where_greedy_is_short_sighted() {
        // Greedy gives robot 1 the detection between them (distance 8), leaving robot 0
        // a 25 mm match; the optimum (12 + 10 = 22 < 8 + 25 = 33) swaps them.
        let previous = [Vec2::new(0.0, 0.0), Vec2::new(20.0, 0.0)];
        let detections = [
            Vec2::new(12.0, 0.0),
            Vec2::new(30.0, 0.0),
            Vec2::new(-25.0, 0.0),
        ];
        assert_eq!(
            greedy_associate(&previous, &detections, 30.0),
            vec![Some(2), Some(0)]
        );
        let euclid = |dets: &'static [Vec2]| {
            move |i: usize, j: usize| {
                let d = (previous[i] - dets[j]).norm();
                (d <= 30.0).then_some(d)
            }
        };
        const DETECTIONS: [Vec2; 3] = [
            Vec2::new(12.0, 0.0),
            Vec2::new(30.0, 0.0),
            Vec2::new(-25.0, 0.0),
        ];
        const FAR: [Vec2; 1] = [Vec2::new(500.0, 0.0)];
        assert_eq!(
            optimal_assign(2, 3, euclid(&DETECTIONS), |_| 30.0),
            vec![Some(0), Some(1)]
        );
        // Out of everyone's reach: unmatched.
        assert_eq!(
            optimal_assign(2, 1, euclid(&FAR), |_| 30.0),
            vec![None, None]
        );
        assert_eq!(
            optimal_assign(0, 3, |_, _| Some(1.0), |_| 30.0),
            Vec::<Option<usize>>::new()
        );
        assert_eq!(
            optimal_assign(2, 0, |_, _| Some(1.0), |_| 30.0),
            vec![None, None]
        );
    }

    #[test]
    fn nothing_matches_beyond_the_bound() {
        let previous = [Vec2::new(0.0, 0.0)];
        let detections = [Vec2::new(31.0, 0.0)];
        assert_eq!(greedy_associate(&previous, &detections, 30.0), vec![None]);
    }
}
