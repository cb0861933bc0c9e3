//! Our definitions against the golden vectors of shared/vss-protocol (copied into
//! `tests/vectors`): every vector decodes to its JSON, through reflection over our
//! descriptors and through the generated types, and re-encodes to the same bytes; random
//! datagrams never panic the decoders.

use prost::Message;
use serde_json::Value;
use std::path::PathBuf;

fn vector(name: &str) -> Vec<u8> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/vectors")
        .join(name);
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Whether a JSON value is what proto3 JSON omits: a zero (bitwise, so not -0.0), false,
/// an empty list, the first enum value.
fn is_default(v: &Value, first_enum: &[&str]) -> bool {
    match v {
        Value::Number(n) => n.as_f64().is_some_and(|x| x.to_bits() == 0),
        Value::Bool(b) => !b,
        Value::Array(a) => a.is_empty(),
        Value::String(s) => first_enum.contains(&s.as_str()),
        _ => false,
    }
}

/// The decoded JSON (every field printed) against the vector's (defaults omitted): each
/// printed field is in the vector or is a default; numbers equal bit for bit, so the sign
/// of a zero counts.
fn same(decoded: &Value, expected: &Value, at: &str) {
    const FIRST_ENUMS: [&str; 4] = ["FREE_KICK", "BLUE", "NO_QUADRANT", "NO_HALF"];
    match (decoded, expected) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert_eq!(x.to_bits(), y.to_bits(), "{at}: {x} != {y}");
        }
        (Value::Object(x), Value::Object(y)) => {
            for k in y.keys() {
                assert!(x.contains_key(k), "{at}.{k}: not decoded");
            }
            for (k, v) in x {
                match y.get(k) {
                    Some(w) => same(v, w, &format!("{at}.{k}")),
                    None => assert!(
                        is_default(v, &FIRST_ENUMS),
                        "{at}.{k}: {v} not in the vector"
                    ),
                }
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}: length");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                same(p, q, &format!("{at}[{i}]"));
            }
        }
        _ => assert_eq!(decoded, expected, "{at}"),
    }
}

/// `payload` decoded by reflection over our descriptors, every field printed.
fn reflected(name: &str, payload: &[u8]) -> Value {
    use prost_reflect::{DescriptorPool, DynamicMessage, SerializeOptions};
    let pool = DescriptorPool::decode(vss::DESCRIPTORS).unwrap();
    let descriptor = pool
        .get_message_by_name(name)
        .expect("our definitions have it");
    let message = DynamicMessage::decode(descriptor, payload).expect("decodes");
    let options = SerializeOptions::new()
        .use_proto_field_name(true)
        .skip_default_fields(false);
    let mut serializer = serde_json::Serializer::new(Vec::new());
    message
        .serialize_with_options(&mut serializer, &options)
        .unwrap();
    serde_json::from_slice(&serializer.into_inner()).unwrap()
}

/// Checks one vector against the message type `M` and returns it decoded.
fn check<M: Message + Default>(name: &str) -> M {
    let bytes = vector(&format!("{name}.bin"));
    let expected: Value = serde_json::from_slice(&vector(&format!("{name}.json"))).unwrap();
    let full_name = expected["message"].as_str().unwrap();
    same(&reflected(full_name, &bytes), &expected["fields"], name);
    assert!(vss::to_json(full_name, &bytes).is_some(), "{name}: to_json");
    let typed = M::decode(&bytes[..]).unwrap();
    assert_eq!(typed.encode_to_vec(), bytes, "{name}: re-encoded bytes");
    typed
}

#[test]
fn firasim_environment_vectors() {
    let env: vss::Environment = check("firasim_environment_3v3");
    assert_eq!((env.step, env.goals_blue, env.goals_yellow), (123456, 2, 1));
    let frame = env.frame.unwrap();
    assert_eq!((frame.robots_blue.len(), frame.robots_yellow.len()), (3, 3));
    assert!(frame.robots_blue[0].vy.is_sign_negative());
    let field = env.field.unwrap();
    assert_eq!(
        (field.length, field.width, field.penalty_point),
        (1.5, 1.3, 0.375)
    );
    let env: vss::Environment = check("firasim_environment_5v5_nofield");
    assert!(env.field.is_none());
    assert_eq!(env.frame.unwrap().robots_blue.len(), 5);
}

#[test]
fn firasim_packet_vectors() {
    let packet: vss::Packet = check("firasim_packet_commands");
    let commands = packet.cmd.unwrap().robot_commands;
    assert_eq!(commands.len(), 3);
    assert!(commands[2].yellowteam);
    assert_eq!(commands[2].wheel_right, -35.5);
    let packet: vss::Packet = check("firasim_packet_replacement");
    let replace = packet.replace.unwrap();
    assert_eq!(replace.ball.unwrap().vy, -0.5);
    assert_eq!(replace.robots[1].position.unwrap().orientation, 180.0);
    assert!(replace.robots.iter().all(|r| r.turnon));
}

#[test]
fn vssref_vectors() {
    let kickoff: vss::VssRefCommand = check("vssref_command_kickoff");
    assert_eq!(kickoff.foul(), vss::Foul::Kickoff);
    assert_eq!(kickoff.teamcolor(), vss::Color::Yellow);
    assert_eq!(kickoff.game_half(), vss::Half::SecondHalf);
    let free_ball: vss::VssRefCommand = check("vssref_command_free_ball");
    assert_eq!(free_ball.foul_quadrant(), vss::Quadrant::Quadrant3);
    let penalty: vss::VssRefCommand = check("vssref_command_penalty_blue");
    assert_eq!(
        (penalty.foul(), penalty.teamcolor()),
        (vss::Foul::PenaltyKick, vss::Color::Blue)
    );
    let game_on: vss::VssRefCommand = check("vssref_command_game_on");
    assert_eq!(game_on.foul(), vss::Foul::GameOn);
    let placement: vss::VssRefPlacement = check("vssref_placement_blue");
    let world = placement.world.unwrap();
    assert_eq!(world.team_color(), vss::Color::Blue);
    assert_eq!(world.robots[2].orientation, 45.0);
}

#[test]
fn the_vectors_are_the_shared_ones() {
    // Each listed file's bytes hash to what SHA256SUMS says: the copy was not edited.
    use sha2::{Digest, Sha256};
    let sums = String::from_utf8(vector("SHA256SUMS")).unwrap();
    let mut checked = 0;
    for line in sums.lines() {
        let mut parts = line.split_whitespace();
        let (Some(sum), Some(name)) = (parts.next(), parts.next()) else {
            continue;
        };
        let digest = Sha256::digest(vector(name.trim_start_matches('*')));
        let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
        assert_eq!(hex, sum, "{name}");
        checked += 1;
    }
    assert!(checked >= 9, "{checked} files listed");
}

proptest::proptest! {
    #[test]
    fn random_datagrams_never_panic_the_decoders(bytes in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..300)) {
        if let Ok(env) = vss::Environment::decode(&bytes[..]) {
            // Whatever decodes, encodes, and decodes to the same message.
            let again = vss::Environment::decode(&env.encode_to_vec()[..]).unwrap();
            proptest::prop_assert_eq!(format!("{env:?}"), format!("{again:?}"));
        }
        let _ = vss::Packet::decode(&bytes[..]);
        let _ = vss::VssRefCommand::decode(&bytes[..]);
        let _ = vss::VssRefPlacement::decode(&bytes[..]);
        let _ = vss::to_json("fira_message.sim_to_ref.Environment", &bytes);
    }
}
