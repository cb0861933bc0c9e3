//! Multi-camera merging: ssl-vision sends one detection frame per camera, each with its
//! own camera id and capture time; a team wants one frame of the whole field. Frames are
//! collected until every camera has reported once (or one reports again), then merged:
//! all detections together, the latest capture time.

use crate::proto::SslDetectionFrame;
use std::collections::BTreeMap;

#[derive(Debug, Clone, Default)]
pub struct CameraMerger {
    cameras: usize,
    pending: BTreeMap<u32, SslDetectionFrame>,
}

impl CameraMerger {
    /// A merger for `cameras` cameras (at least one; the geometry's calibrations say how
    /// many there are).
    pub fn new(cameras: usize) -> CameraMerger {
        CameraMerger {
            cameras: cameras.max(1),
            pending: BTreeMap::new(),
        }
    }

    pub fn set_cameras(&mut self, cameras: usize) {
        self.cameras = cameras.max(1);
    }

    /// Takes one camera's frame; returns a merged frame when a cycle of the cameras is
    /// complete.
    pub fn push(&mut self, frame: SslDetectionFrame) -> Option<SslDetectionFrame> {
        let mut out = None;
        if self.pending.contains_key(&frame.camera_id) {
            // A camera reports again before the others: the cycle is over without them.
            out = self.flush();
        }
        self.pending.insert(frame.camera_id, frame);
        if out.is_none() && self.pending.len() >= self.cameras {
            out = self.flush();
        }
        out
    }

    fn flush(&mut self) -> Option<SslDetectionFrame> {
        let frames = std::mem::take(&mut self.pending);
        let mut merged: Option<SslDetectionFrame> = None;
        for (_, f) in frames {
            match &mut merged {
                None => merged = Some(f),
                Some(m) => {
                    m.t_capture = m.t_capture.max(f.t_capture);
                    m.t_sent = m.t_sent.max(f.t_sent);
                    m.frame_number = m.frame_number.max(f.frame_number);
                    m.balls.extend(f.balls);
                    m.robots_blue.extend(f.robots_blue);
                    m.robots_yellow.extend(f.robots_yellow);
                }
            }
        }
        merged
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::proto::SslDetectionBall;

    fn frame(camera_id: u32, t: f64, x: f32) -> SslDetectionFrame {
        SslDetectionFrame {
            frame_number: 1,
            t_capture: t,
            t_sent: t,
            t_capture_camera: None,
            camera_id,
            balls: vec![SslDetectionBall {
                confidence: 1.0,
                area: None,
                x,
                y: 0.0,
                z: None,
                pixel_x: 0.0,
                pixel_y: 0.0,
            }],
            robots_yellow: Vec::new(),
            robots_blue: Vec::new(),
        }
    }

    #[test]
    fn two_cameras_make_one_frame_and_a_silent_camera_does_not_stall() {
        let mut m = CameraMerger::new(2);
        assert!(m.push(frame(0, 1.0, -100.0)).is_none());
        let merged = m.push(frame(1, 1.002, 100.0)).unwrap();
        assert_eq!(merged.balls.len(), 2);
        assert_eq!(merged.t_capture, 1.002);
        // Camera 1 goes silent: camera 0's frames still come through, one cycle late.
        assert!(m.push(frame(0, 1.033, -90.0)).is_none());
        let alone = m.push(frame(0, 1.066, -80.0)).unwrap();
        assert_eq!((alone.balls.len(), alone.t_capture), (1, 1.033));
        // One camera: every frame at once.
        let mut single = CameraMerger::new(1);
        assert!(single.push(frame(0, 2.0, 0.0)).is_some());
    }
}
