//! Our definitions against the golden vectors of shared/ssl-protocol (copied into
//! `tests/vectors`): every vector decodes to its JSON and re-encodes to the same bytes,
//! and the sample logs read back their records, the indexed one through its index.

use prost::Message;
use serde_json::Value;
use ssl::proto;
use std::path::PathBuf;

fn vector(name: &str) -> Vec<u8> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/vectors")
        .join(name);
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// JSON values equal, numbers to float precision (the vectors print f32 fields in their
/// shortest form, reflection prints them as f64).
fn same(a: &Value, b: &Value, at: &str) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= 1e-6 * x.abs().max(y.abs()).max(1.0),
                "{at}: {x} != {y}"
            );
        }
        (Value::Object(x), Value::Object(y)) => {
            let mut kx: Vec<&String> = x.keys().collect();
            let mut ky: Vec<&String> = y.keys().collect();
            kx.sort();
            ky.sort();
            assert_eq!(kx, ky, "{at}: fields");
            for k in kx {
                same(&x[k], &y[k], &format!("{at}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}: length");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                same(p, q, &format!("{at}[{i}]"));
            }
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

fn check<M: Message + Default>(name: &str, full_name: &str) {
    let bytes = vector(&format!("{name}.bin"));
    let expected: Value = serde_json::from_slice(&vector(&format!("{name}.json"))).unwrap();
    // Decoded by reflection over our descriptors, printed as the vectors were.
    let decoded = ssl::to_json(&format!("ssl.{full_name}"), &bytes).expect("decodes");
    same(&decoded, &expected, name);
    // The generated type decodes it and encodes the same bytes.
    let typed = M::decode(&bytes[..]).unwrap();
    assert_eq!(typed.encode_to_vec(), bytes, "{name}: re-encoded bytes");
}

#[test]
fn vision_vectors() {
    check::<proto::SslWrapperPacket>("vision_detection", "SSL_WrapperPacket");
    check::<proto::SslWrapperPacket>("vision_geometry", "SSL_WrapperPacket");
    check::<proto::SslWrapperPacket>("vision_detection_geometry", "SSL_WrapperPacket");
    check::<proto::TrackerWrapperPacket>("tracker_wrapper", "TrackerWrapperPacket");
}

#[test]
fn referee_vectors() {
    check::<proto::Referee>("referee_force_start", "Referee");
    check::<proto::Referee>("referee_ball_placement", "Referee");
    let referee = proto::Referee::decode(&vector("referee_force_start.bin")[..]).unwrap();
    assert_eq!(referee.command(), proto::referee::Command::ForceStart);
}

#[test]
fn simulator_vectors() {
    check::<proto::GrSimPacket>("grsim_commands", "grSim_Packet");
    check::<proto::GrSimPacket>("grsim_replacement", "grSim_Packet");
    check::<proto::RobotControl>("sim_robot_control", "RobotControl");
    check::<proto::RobotControlResponse>("sim_robot_control_response", "RobotControlResponse");
    check::<proto::SimulatorCommand>("sim_simulator_command", "SimulatorCommand");
    check::<proto::SimulatorResponse>("sim_simulator_response", "SimulatorResponse");
}

fn expected_records(name: &str) -> Vec<(u64, i64, i32, Vec<u8>)> {
    let description: Value = serde_json::from_slice(&vector(name)).unwrap();
    description["records"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["offset"].as_u64().unwrap(),
                r["timestamp_ns"].as_i64().unwrap(),
                r["type"].as_i64().unwrap() as i32,
                vector(r["payload"].as_str().unwrap()),
            )
        })
        .collect()
}

#[test]
fn the_sample_logs_read_back_their_records() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/vectors/sample.log");
    let records: Vec<ssl::log::Record> =
        ssl::log::open(&path).unwrap().map(|r| r.unwrap()).collect();
    let expected = expected_records("sample.log.json");
    assert_eq!(records.len(), expected.len());
    for (r, (offset, t, kind, payload)) in records.iter().zip(&expected) {
        assert_eq!((r.offset, r.timestamp_ns, r.kind), (*offset, *t, *kind));
        assert_eq!(&r.payload, payload);
    }
    // The indexed one: the same records, then the index, which points at them.
    let bytes = vector("sample_indexed.log");
    let index = ssl::log::read_index(&bytes).expect("an index");
    let description: Value = serde_json::from_slice(&vector("sample_indexed.log.json")).unwrap();
    let offsets: Vec<u64> = description["index"]["message_offsets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o.as_u64().unwrap())
        .collect();
    assert_eq!(index, offsets);
    let records: Vec<ssl::log::Record> = ssl::log::LogReader::new(&bytes[..])
        .unwrap()
        .map(|r| r.unwrap())
        .collect();
    for (o, r) in offsets.iter().zip(&records) {
        assert_eq!(*o, r.offset);
    }
    assert_eq!(records.last().unwrap().kind, ssl::log::types::INDEX_2021);
    // Written again by our writer, the log is the same file, byte for byte.
    let mut writer = ssl::log::LogWriter::new(Vec::new()).unwrap();
    for r in &records[..records.len() - 1] {
        writer.record(r.timestamp_ns, r.kind, &r.payload).unwrap();
    }
    assert_eq!(writer.finish_indexed().unwrap(), bytes);
}

#[test]
fn a_gzip_log_reads_like_the_plain_one() {
    use std::io::Write;
    let plain = vector("sample.log");
    let path =
        std::env::temp_dir().join(format!("robosoccer-sample-{}.log.gz", std::process::id()));
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    gz.write_all(&plain).unwrap();
    std::fs::write(&path, gz.finish().unwrap()).unwrap();
    let records: Vec<ssl::log::Record> = ssl::log::open(&path)
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(records.len(), expected_records("sample.log.json").len());
    assert_eq!(records[2].payload, vector("referee_force_start.bin"));
    let _ = std::fs::remove_file(path);
}

proptest::proptest! {
    #[test]
    fn random_datagrams_never_panic_the_decoders(bytes in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..300)) {
        let _ = proto::SslWrapperPacket::decode(&bytes[..]);
        let _ = proto::TrackerWrapperPacket::decode(&bytes[..]);
        let _ = proto::Referee::decode(&bytes[..]);
        let _ = proto::GrSimPacket::decode(&bytes[..]);
        let _ = proto::RobotControl::decode(&bytes[..]);
        let _ = proto::SimulatorCommand::decode(&bytes[..]);
        let _ = ssl::to_json("ssl.SSL_WrapperPacket", &bytes);
    }
}
