//! A capture of grSim's vision (Division B, 6 a side, 3 s at the start; recorded in a
//! private network namespace as docs/ssl.md says): four cameras per step, one field
//! quadrant each with overlap, one camera calibration per geometry packet, capture times
//! from grSim's own epoch (negative here). Merged, every step is one frame of the whole
//! field: all twelve robots once each and one ball.

use ssl::merge::CameraMerger;
use ssl::prost::Message;
use std::collections::BTreeSet;

#[test]
fn grsims_four_cameras_merge_into_whole_frames() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/captures/grsim-divb-6.log");
    let log = ssl::log::open(&path).unwrap();
    let mut merger = CameraMerger::new(0);
    let mut merged = Vec::new();
    let mut packets = 0;
    for record in log {
        let record = record.unwrap();
        assert_eq!(record.kind, ssl::log::types::VISION_2014);
        let packet = ssl::proto::SslWrapperPacket::decode(&record.payload[..]).unwrap();
        packets += 1;
        if let Some(d) = packet.detection {
            merged.extend(merger.push(d));
        }
    }
    assert!(packets > 100, "{packets}");
    assert_eq!(merger.cameras(), 4);
    // Four camera frames a step: a quarter as many merged frames (less the last step,
    // still open).
    assert!(
        merged.len() + 1 >= packets / 4,
        "{} of {packets}",
        merged.len()
    );
    for pair in merged.windows(2) {
        assert!(pair[1].t_capture > pair[0].t_capture);
    }
    for frame in &merged {
        for team in [&frame.robots_blue, &frame.robots_yellow] {
            let ids: BTreeSet<u32> = team.iter().filter_map(|r| r.robot_id).collect();
            assert_eq!(ids, (0..6).collect(), "t {}", frame.t_capture);
            assert_eq!(team.len(), 6, "a robot twice at t {}", frame.t_capture);
        }
        assert_eq!(frame.balls.len(), 1, "t {}", frame.t_capture);
    }
}
