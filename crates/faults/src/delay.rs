//! A delay line: items go in with the time they are due, and come out once that time
//! has come, in the order they fall due (the same due time: the order they went in).
//! Late camera frames (`jitter`, `latency-spike`) travel through one.

use std::collections::VecDeque;

#[derive(Debug, Clone)]
pub struct DelayLine<T> {
    /// (due time, item), sorted by due time.
    queue: VecDeque<(f64, T)>,
}

impl<T> Default for DelayLine<T> {
    fn default() -> Self {
        DelayLine::new()
    }
}

impl<T> DelayLine<T> {
    pub fn new() -> DelayLine<T> {
        DelayLine {
            queue: VecDeque::new(),
        }
    }

    /// Puts `item` on the line, due at `due`.
    pub fn push(&mut self, due: f64, item: T) {
        let at = self.queue.partition_point(|(d, _)| *d <= due);
        self.queue.insert(at, (due, item));
    }

    /// Takes every item due by `now`.
    pub fn arrived(&mut self, now: f64) -> Vec<T> {
        let n = self.queue.partition_point(|(d, _)| *d <= now);
        self.queue.drain(..n).map(|(_, item)| item).collect()
    }

    /// Items still on their way.
    pub fn len(&self) -> usize {
        self.queue.len()
    }

    pub fn is_empty(&self) -> bool {
        self.queue.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn items_come_out_when_due_in_due_order() {
        let mut line = DelayLine::new();
        line.push(0.3, "c");
        line.push(0.1, "a");
        line.push(0.3, "d");
        line.push(0.2, "b");
        assert!(line.arrived(0.05).is_empty());
        assert_eq!(line.arrived(0.2), vec!["a", "b"]);
        assert_eq!(line.len(), 2);
        assert_eq!(line.arrived(1.0), vec!["c", "d"]);
        assert!(line.is_empty());
    }
}
