//! SSL datagrams as they arrive over UDP: vision wrapper, referee, tracked vision,
//! grSim and simulation-control messages, and the reflection-based JSON dump.
use ssl::prost::Message;
use ssl::proto;

/// One input, as the fuzzer and the corpus test feed it: panics only where a decoder
/// breaks (a panic inside it, or a property asserted here).
pub fn run(data: &[u8]) {
    let _ = proto::SslWrapperPacket::decode(data);
    let _ = proto::Referee::decode(data);
    let _ = proto::TrackerWrapperPacket::decode(data);
    // What sim --serve reads: grSim commands, simulator control, robot control.
    let _ = proto::GrSimPacket::decode(data);
    let _ = proto::SimulatorCommand::decode(data);
    let _ = proto::RobotControl::decode(data);
    for name in [
        "ssl.SSL_WrapperPacket",
        "ssl.Referee",
        "ssl.TrackerWrapperPacket",
    ] {
        let _ = ssl::to_json(name, data);
    }
}
