//! Conversions at the SSL boundary: our field profiles, detection frames and times as SSL
//! messages and back (the paper's vision output, Section 3, in the league's wire format).

use crate::log::{types, LogError, LogReader};
use crate::proto;
use field::{DetectionFrame, TeamColor};
use prost::Message;

/// The Unix time that simulation time 0 is written as (the vectors' epoch).
pub const EPOCH_S: f64 = 1_700_000_000.0;

/// The field as SSL geometry (mm).
pub fn geometry(profile: &field::Profile) -> proto::SslGeometryData {
    let f = profile.field;
    let line = |name: &str, x1: f64, y1: f64, x2: f64, y2: f64| proto::SslFieldLineSegment {
        name: name.to_string(),
        p1: proto::Vector2f {
            x: x1 as f32,
            y: y1 as f32,
        },
        p2: proto::Vector2f {
            x: x2 as f32,
            y: y2 as f32,
        },
        thickness: f.line_width as f32,
        r#type: None,
    };
    let (hl, hw) = (f.half_length(), f.half_width());
    proto::SslGeometryData {
        field: proto::SslGeometryFieldSize {
            field_length: f.length.round() as i32,
            field_width: f.width.round() as i32,
            goal_width: f.goal_width.round() as i32,
            goal_depth: f.goal_depth.round() as i32,
            boundary_width: 0,
            field_lines: vec![
                line("TopTouchLine", -hl, hw, hl, hw),
                line("BottomTouchLine", -hl, -hw, hl, -hw),
                line("LeftGoalLine", -hl, -hw, -hl, hw),
                line("RightGoalLine", hl, -hw, hl, hw),
                line("HalfwayLine", 0.0, -hw, 0.0, hw),
            ],
            field_arcs: vec![proto::SslFieldCircularArc {
                name: "CenterCircle".into(),
                center: proto::Vector2f { x: 0.0, y: 0.0 },
                radius: f.center_circle_radius as f32,
                a1: 0.0,
                a2: std::f32::consts::TAU,
                thickness: f.line_width as f32,
                r#type: None,
            }],
            penalty_area_depth: Some(f.goal_area_depth.round() as i32),
            penalty_area_width: Some(f.goal_area_width.round() as i32),
            center_circle_radius: Some(f.center_circle_radius.round() as i32),
            line_thickness: Some(f.line_width.round() as i32),
            ball_radius: Some(profile.ball.radius() as f32),
            ..Default::default()
        },
        calib: Vec::new(),
        models: None,
    }
}

/// The field profile whose size an SSL geometry gives, if any: the one whose length is
/// nearest, within 2 % (simulators differ by centimetres: the ER-Force simulator's
/// Division A field is 12040 mm long).
pub fn profile_of(geometry: &proto::SslGeometryData) -> Option<field::FieldProfile> {
    let length = geometry.field.field_length as f64;
    field::FieldProfile::ALL
        .into_iter()
        .map(|p| {
            let ours = p.profile().field.length;
            (p, (ours - length).abs() / ours)
        })
        .filter(|&(_, off)| off <= 0.02)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(p, _)| p)
}

/// One frame of detections as an SSL detection frame of camera 0.
pub fn detection(frame: &DetectionFrame, frame_number: u32) -> proto::SslDetectionFrame {
    let robot = |r: &field::RobotDetection| proto::SslDetectionRobot {
        confidence: 1.0,
        robot_id: r.id.map(u32::from),
        x: r.x as f32,
        y: r.y as f32,
        orientation: r.orientation_rad.map(|o| o as f32),
        pixel_x: 0.0,
        pixel_y: 0.0,
        height: None,
    };
    proto::SslDetectionFrame {
        frame_number,
        t_capture: EPOCH_S + frame.t,
        t_sent: EPOCH_S + frame.t,
        t_capture_camera: None,
        camera_id: 0,
        balls: frame
            .balls
            .iter()
            .map(|b| proto::SslDetectionBall {
                confidence: 1.0,
                area: None,
                x: b.x as f32,
                y: b.y as f32,
                z: None,
                pixel_x: 0.0,
                pixel_y: 0.0,
            })
            .collect(),
        robots_yellow: frame
            .robots
            .iter()
            .filter(|r| r.team == TeamColor::Yellow)
            .map(robot)
            .collect(),
        robots_blue: frame
            .robots
            .iter()
            .filter(|r| r.team == TeamColor::Blue)
            .map(robot)
            .collect(),
    }
}

/// An SSL detection frame as ours, at time `t`.
pub fn detection_frame_of(d: &proto::SslDetectionFrame, t: f64) -> DetectionFrame {
    let robot = |team: field::TeamColor| {
        move |r: &proto::SslDetectionRobot| field::RobotDetection {
            team,
            x: r.x as f64,
            y: r.y as f64,
            orientation_rad: r.orientation.map(|o| o as f64),
            id: r.robot_id.and_then(|i| u8::try_from(i).ok()),
        }
    };
    let mut robots: Vec<field::RobotDetection> = d
        .robots_blue
        .iter()
        .map(robot(field::TeamColor::Blue))
        .collect();
    robots.extend(d.robots_yellow.iter().map(robot(field::TeamColor::Yellow)));
    DetectionFrame {
        t,
        balls: d
            .balls
            .iter()
            .map(|b| field::BallDetection {
                x: b.x as f64,
                y: b.y as f64,
            })
            .collect(),
        robots,
    }
}

/// The detection frames of an SSL log's vision records, numbered by record (1 = the
/// first record); other records are passed over.
pub fn log_frames<R: std::io::Read>(
    log: LogReader<R>,
) -> impl Iterator<Item = std::io::Result<(usize, Result<DetectionFrame, String>)>> {
    log.enumerate().filter_map(|(index, record)| {
        let record = match record {
            Ok(record) => record,
            Err(LogError::Io(e)) => return Some(Err(e)),
            Err(e) => return Some(Ok((index + 1, Err(e.to_string())))),
        };
        if record.kind != types::VISION_2014 {
            return None;
        }
        let frame = proto::SslWrapperPacket::decode(&record.payload[..])
            .map_err(|e| format!("not an SSL_WrapperPacket: {e}"))
            .and_then(|packet| packet.detection.ok_or_else(|| "no detection".to_string()));
        match frame {
            // Geometry-only packets are no frames.
            Err(reason) if reason == "no detection" => None,
            Err(reason) => Some(Ok((index + 1, Err(reason)))),
            Ok(d) => Some(Ok((index + 1, Ok(detection_frame_of(&d, d.t_capture))))),
        }
    })
}

/// The field an SSL geometry describes.
pub fn field_of(f: &proto::SslGeometryFieldSize) -> field::Field {
    field::Field {
        length: f.field_length as f64,
        width: f.field_width as f64,
        goal_width: f.goal_width as f64,
        goal_depth: f.goal_depth as f64,
        boundary: field::Boundary::RunOff {
            margin: f.boundary_width as f64,
        },
        center_circle_radius: f.center_circle_radius.unwrap_or(500) as f64,
        line_width: f.line_thickness.unwrap_or(10) as f64,
        goal_area_depth: f.penalty_area_depth.unwrap_or(0) as f64,
        goal_area_width: f.penalty_area_width.unwrap_or(0) as f64,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_geometry_names_the_profile_of_nearly_its_length() {
        for p in field::FieldProfile::ALL {
            assert_eq!(profile_of(&geometry(&p.profile())), Some(p), "{p}");
        }
        let mut erforce = geometry(&field::FieldProfile::SslA.profile());
        erforce.field.field_length = 12040;
        erforce.field.field_width = 9020;
        assert_eq!(profile_of(&erforce), Some(field::FieldProfile::SslA));
        erforce.field.field_length = 10500;
        assert_eq!(profile_of(&erforce), None);
    }
}
