//! Multi-camera merging: ssl-vision sends one detection frame per camera, each with its
//! own camera id and capture time; a team wants one frame of the whole field.
//!
//! Which cameras there are is learnt from the stream itself (the camera ids heard in the
//! last [`CAMERA_MEMORY`] seconds of capture time): the geometry cannot say, since
//! simulators such as grSim send each camera's calibration in a packet of its own, one
//! calibration per packet. Frames are collected until every camera has reported once (or
//! one reports again: a camera went silent), then merged: all detections together, the
//! latest capture time. Cameras overlap: a robot or the ball near a boundary is seen by
//! two cameras (in grSim the ball near the centre by all four), so detections of one
//! object by different cameras are merged into one, weighted by their confidence.

use crate::proto::{SslDetectionBall, SslDetectionFrame, SslDetectionRobot};
use std::collections::BTreeMap;

/// A camera unheard for this long (capture time, s) is no longer waited for.
pub const CAMERA_MEMORY: f64 = 0.5;

/// Two detections of one robot by different cameras lie closer than this, mm (the same
/// robot number; without numbers, closer than a robot's radius).
const SAME_ROBOT_WITH_ID: f32 = 200.0;
const SAME_ROBOT_WITHOUT_ID: f32 = 90.0;
/// Two detections of the ball by different cameras lie closer than this, mm.
const SAME_BALL: f32 = 100.0;

#[derive(Debug, Clone, Default)]
pub struct CameraMerger {
    /// Cameras expected at least (say, from a log's list of camera ids).
    expected: usize,
    /// The last capture time heard from each camera.
    heard: BTreeMap<u32, f64>,
    pending: BTreeMap<u32, SslDetectionFrame>,
    /// A camera first heard in this cycle: the cycle ends when a camera repeats (the
    /// count of cameras is not known yet).
    learning: bool,
}

impl CameraMerger {
    /// A merger expecting at least `cameras` cameras (0 or 1: learn them all from the
    /// stream).
    pub fn new(cameras: usize) -> CameraMerger {
        CameraMerger {
            expected: cameras,
            heard: BTreeMap::new(),
            pending: BTreeMap::new(),
            learning: false,
        }
    }

    /// The cameras heard from recently.
    pub fn cameras(&self) -> usize {
        self.heard.len().max(self.expected).max(1)
    }

    /// Takes one camera's frame; returns a merged frame when a cycle of the cameras is
    /// complete.
    pub fn push(&mut self, frame: SslDetectionFrame) -> Option<SslDetectionFrame> {
        let mut out = None;
        if self.pending.contains_key(&frame.camera_id) {
            if self.learning && self.pending.len() == 1 {
                // One camera, learnt from its second frame: its first is one frame stale
                // now, and keeping it would hold every later frame back by one.
                self.pending.clear();
                self.learning = false;
            } else {
                // A camera reports again before the others: the cycle is over without them.
                out = self.flush();
            }
        }
        let now = frame.t_capture;
        if self.heard.insert(frame.camera_id, now).is_none() && self.heard.len() > self.expected {
            self.learning = true;
        }
        // Forget cameras gone silent (a long jump backwards, a restarted simulator,
        // starts the list again).
        self.heard.retain(|_, t| (now - *t).abs() <= CAMERA_MEMORY);
        self.pending.insert(frame.camera_id, frame);
        if out.is_none() && !self.learning && self.pending.len() >= self.cameras() {
            out = self.flush();
        }
        out
    }

    fn flush(&mut self) -> Option<SslDetectionFrame> {
        self.learning = false;
        let frames = std::mem::take(&mut self.pending);
        let mut merged: Option<SslDetectionFrame> = None;
        let mut balls = Merging::default();
        let mut blue = Merging::default();
        let mut yellow = Merging::default();
        for (camera, f) in frames {
            for b in &f.balls {
                balls.add(camera, b, |m| same_ball(m, b));
            }
            for r in &f.robots_blue {
                blue.add(camera, r, |m| same_robot(m, r));
            }
            for r in &f.robots_yellow {
                yellow.add(camera, r, |m| same_robot(m, r));
            }
            match &mut merged {
                None => merged = Some(f),
                Some(m) => {
                    m.t_capture = m.t_capture.max(f.t_capture);
                    m.t_sent = m.t_sent.max(f.t_sent);
                    m.frame_number = m.frame_number.max(f.frame_number);
                }
            }
        }
        let mut merged = merged?;
        merged.balls = balls.finish();
        merged.robots_blue = blue.finish();
        merged.robots_yellow = yellow.finish();
        Some(merged)
    }
}

fn same_ball(a: &SslDetectionBall, b: &SslDetectionBall) -> bool {
    (a.x - b.x).hypot(a.y - b.y) < SAME_BALL
}

fn same_robot(a: &SslDetectionRobot, b: &SslDetectionRobot) -> bool {
    let distance = (a.x - b.x).hypot(a.y - b.y);
    match (a.robot_id, b.robot_id) {
        (Some(i), Some(j)) => i == j && distance < SAME_ROBOT_WITH_ID,
        (None, None) => distance < SAME_ROBOT_WITHOUT_ID,
        _ => false,
    }
}

/// A detection that several cameras may report.
trait Detection: Clone {
    fn confidence(&self) -> f32;
    /// Adds `other` into `self`, whose summed confidence so far is `weight`.
    fn blend(&mut self, weight: f32, other: &Self);
}

/// The weight of a detection: its confidence (a zero one still counts a little).
fn weight_of(confidence: f32) -> f32 {
    if confidence.is_finite() && confidence > 0.0 {
        confidence
    } else {
        1e-3
    }
}

fn mean(a: f32, wa: f32, b: f32, wb: f32) -> f32 {
    (a * wa + b * wb) / (wa + wb)
}

impl Detection for SslDetectionBall {
    fn confidence(&self) -> f32 {
        self.confidence
    }
    fn blend(&mut self, weight: f32, other: &Self) {
        let w = weight_of(other.confidence);
        self.x = mean(self.x, weight, other.x, w);
        self.y = mean(self.y, weight, other.y, w);
        if let (Some(z), Some(oz)) = (self.z, other.z) {
            self.z = Some(mean(z, weight, oz, w));
        }
        self.confidence = self.confidence.max(other.confidence);
    }
}

impl Detection for SslDetectionRobot {
    fn confidence(&self) -> f32 {
        self.confidence
    }
    fn blend(&mut self, weight: f32, other: &Self) {
        let w = weight_of(other.confidence);
        self.x = mean(self.x, weight, other.x, w);
        self.y = mean(self.y, weight, other.y, w);
        // Headings are averaged as directions (never across the +-pi seam by numbers).
        self.orientation = match (self.orientation, other.orientation) {
            (Some(a), Some(b)) => {
                let (s, c) = (
                    a.sin() * weight + b.sin() * w,
                    a.cos() * weight + b.cos() * w,
                );
                Some(s.atan2(c))
            }
            (a, b) => a.or(b),
        };
        self.confidence = self.confidence.max(other.confidence);
    }
}

/// The detections of one kind in a cycle: each with the cameras that saw it and its
/// summed weight.
struct Merging<D> {
    found: Vec<(D, Vec<u32>, f32)>,
}

impl<D> Default for Merging<D> {
    fn default() -> Self {
        Merging { found: Vec::new() }
    }
}

impl<D: Detection> Merging<D> {
    /// One camera's detection: merged into the nearest-listed detection of the same
    /// object by another camera, or a new one (two detections from one camera are two
    /// objects, as that camera saw them).
    fn add(&mut self, camera: u32, d: &D, same: impl Fn(&D) -> bool) {
        let existing = self
            .found
            .iter_mut()
            .find(|(m, cameras, _)| !cameras.contains(&camera) && same(m));
        match existing {
            Some((m, cameras, weight)) => {
                m.blend(*weight, d);
                *weight += weight_of(d.confidence());
                cameras.push(camera);
            }
            None => self
                .found
                .push((d.clone(), vec![camera], weight_of(d.confidence()))),
        }
    }

    fn finish(self) -> Vec<D> {
        self.found.into_iter().map(|(d, _, _)| d).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ball(x: f32, y: f32) -> SslDetectionBall {
        SslDetectionBall {
            confidence: 1.0,
            area: None,
            x,
            y,
            z: None,
            pixel_x: 0.0,
            pixel_y: 0.0,
        }
    }

    fn robot(id: u32, x: f32, y: f32, orientation: f32) -> SslDetectionRobot {
        SslDetectionRobot {
            confidence: 1.0,
            robot_id: Some(id),
            x,
            y,
            orientation: Some(orientation),
            pixel_x: 0.0,
            pixel_y: 0.0,
            height: None,
        }
    }

    fn frame(camera_id: u32, t: f64, x: f32) -> SslDetectionFrame {
        SslDetectionFrame {
            frame_number: 1,
            t_capture: t,
            t_sent: t,
            t_capture_camera: None,
            camera_id,
            balls: vec![ball(x, 0.0)],
            robots_yellow: Vec::new(),
            robots_blue: Vec::new(),
        }
    }

    #[test]
    fn two_cameras_make_one_frame_and_a_silent_camera_does_not_stall() {
        let mut m = CameraMerger::new(2);
        assert!(m.push(frame(0, 1.0, -300.0)).is_none());
        let merged = m.push(frame(1, 1.002, 300.0)).unwrap();
        assert_eq!(merged.balls.len(), 2);
        assert_eq!(merged.t_capture, 1.002);
        // Camera 1 goes silent: camera 0's frames still come through, one cycle late.
        assert!(m.push(frame(0, 1.033, -290.0)).is_none());
        let alone = m.push(frame(0, 1.066, -280.0)).unwrap();
        assert_eq!((alone.balls.len(), alone.t_capture), (1, 1.033));
        // One camera: every frame at once.
        let mut single = CameraMerger::new(1);
        assert!(single.push(frame(0, 2.0, 0.0)).is_some());
    }

    /// Our `sim --serve` and the ER-Force simulator's 2023B geometry: one camera, learnt
    /// from its second frame, after which every frame comes through at once (none held
    /// back a frame behind).
    #[test]
    fn one_camera_learnt_from_the_stream_is_not_held_back() {
        let mut m = CameraMerger::new(0);
        assert!(m.push(frame(0, 1.0, 0.0)).is_none());
        for step in 1..5 {
            let t = 1.0 + step as f64 / 30.0;
            let out = m.push(frame(0, t, 0.0)).map(|f| f.t_capture);
            assert_eq!(out, Some(t), "step {step}");
        }
        assert_eq!(m.cameras(), 1);
    }

    /// grSim, Division B: four cameras, one per quadrant, each step's four frames with
    /// one capture time; its geometry lists one calibration a packet, so the cameras are
    /// learnt from the stream. After the first cycle, every frame covers the whole field.
    #[test]
    fn the_cameras_are_learnt_from_the_stream() {
        let mut m = CameraMerger::new(0);
        let quadrant = [
            (1000.0, 1000.0),
            (1000.0, -1000.0),
            (-1000.0, -1000.0),
            (-1000.0, 1000.0),
        ];
        let mut merged = Vec::new();
        for step in 0..5 {
            for (camera, (x, y)) in quadrant.iter().enumerate() {
                let mut f = frame(camera as u32, -3.0 + step as f64 / 60.0, 0.0);
                f.balls.clear();
                f.robots_blue.push(robot(camera as u32, *x, *y, 0.0));
                merged.extend(m.push(f));
            }
        }
        assert_eq!(m.cameras(), 4);
        let whole: Vec<usize> = merged.iter().map(|f| f.robots_blue.len()).collect();
        // The first step waits for a camera to repeat; then each step is whole at once
        // (five steps, five whole frames).
        assert_eq!(whole, vec![4; 5]);
        // A camera that stops is no longer waited for once CAMERA_MEMORY has passed.
        let mut t = 0.0;
        while t < 2.0 * CAMERA_MEMORY {
            t += 1.0 / 60.0;
            for camera in 0..3 {
                m.push(frame(camera, t, 0.0));
            }
        }
        assert_eq!(m.cameras(), 3);
    }

    #[test]
    fn what_two_cameras_see_in_their_overlap_is_one_object() {
        let mut m = CameraMerger::new(2);
        let mut a = frame(0, 1.0, 10.0);
        let mut b = frame(1, 1.0, 14.0);
        a.robots_blue.push(robot(3, 100.0, 0.0, 3.1));
        b.robots_blue.push(robot(3, 104.0, 2.0, -3.1));
        // Another robot next to robot 3, and two robots one camera sees close together.
        b.robots_blue.push(robot(4, 150.0, 0.0, 0.0));
        a.robots_yellow.push(robot(1, -500.0, 0.0, 0.0));
        a.robots_yellow.push(robot(2, -450.0, 0.0, 0.0));
        assert!(m.push(a).is_none());
        let merged = m.push(b).unwrap();
        assert_eq!(merged.balls.len(), 1);
        assert!((merged.balls[0].x - 12.0).abs() < 1e-3);
        assert_eq!(merged.robots_blue.len(), 2);
        let three = &merged.robots_blue[0];
        assert_eq!(three.robot_id, Some(3));
        assert!((three.x - 102.0).abs() < 1e-3 && (three.y - 1.0).abs() < 1e-3);
        // 3.1 and -3.1 rad average to pi, not to 0.
        assert!(three.orientation.unwrap().abs() > 3.1);
        assert_eq!(merged.robots_yellow.len(), 2);
    }
}
