//! The RoboCup Small Size League protocols (`shared/ssl-protocol`): our own protobuf
//! definitions, compiled by prost through protox, and SSL log files.
//!
//! # Layout
//!
//! - [`proto`]: every message of the vision (detection, geometry, wrapper), tracked
//!   vision, referee, grSim and simulation protocols, proto2 semantics kept (required
//!   fields always encoded, optional fields with presence).
//! - [`merge`]: one frame of the whole field from several cameras' frames.
//! - [`net`]: UDP receivers and senders, multicast or unicast.
//! - [`log`]: reading and writing SSL log files (plain or gzip, with the optional index).
//! - [`convert`]: our field profiles, detection frames and times as SSL messages and back.

pub mod convert;
pub mod log;
pub mod merge;
pub mod net;

/// The protobuf runtime the messages are built on (for `Message::encode_to_vec`).
pub use prost;

/// The generated messages, in the package `ssl` (upstream names have no package; package
/// names never appear on the wire).
pub mod proto {
    #![allow(clippy::all, missing_docs, non_camel_case_types)]
    include!(concat!(env!("OUT_DIR"), "/ssl.rs"));
}

/// The encoded descriptor set of our definitions (for reflection in tests and tools).
pub const DESCRIPTORS: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/ssl_descriptors.bin"));

/// The message type a log record of `kind` carries (full name in our package).
pub fn message_name(kind: i32) -> Option<&'static str> {
    match kind {
        log::types::REFBOX_2013 => Some("ssl.Referee"),
        log::types::VISION_2014 => Some("ssl.SSL_WrapperPacket"),
        log::types::VISION_TRACKER_2020 => Some("ssl.TrackerWrapperPacket"),
        _ => None,
    }
}

/// Decodes `payload` as the message `name` (e.g. `ssl.Referee`) into protobuf JSON with
/// the proto field names, as `MessageToDict(..., preserving_proto_field_name=True)`
/// prints it. `None` when the bytes are not such a message.
pub fn to_json(name: &str, payload: &[u8]) -> Option<serde_json::Value> {
    to_json_in(DESCRIPTORS, name, payload)
}

/// The pool of an encoded descriptor set, decoded once per set: decoding it costs far
/// more than decoding a message (a log dump converts every record).
fn descriptor_pool(descriptors: &'static [u8]) -> Option<prost_reflect::DescriptorPool> {
    use prost_reflect::DescriptorPool;
    use std::sync::{Mutex, OnceLock};
    type Pools = Mutex<Vec<(usize, DescriptorPool)>>;
    static POOLS: OnceLock<Pools> = OnceLock::new();
    let key = descriptors.as_ptr() as usize;
    let pools = POOLS.get_or_init(|| Mutex::new(Vec::new()));
    // A poisoned lock only means another thread panicked mid-push: the list is whole.
    let mut pools = pools.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, pool)) = pools.iter().find(|(k, _)| *k == key) {
        return Some(pool.clone());
    }
    let pool = DescriptorPool::decode(descriptors).ok()?;
    pools.push((key, pool.clone()));
    Some(pool)
}

/// [`to_json`] over another encoded descriptor set (the VSS crate's, for one).
pub fn to_json_in(
    descriptors: &'static [u8],
    name: &str,
    payload: &[u8],
) -> Option<serde_json::Value> {
    use prost_reflect::{DynamicMessage, SerializeOptions};
    let pool = descriptor_pool(descriptors)?;
    let descriptor = pool.get_message_by_name(name)?;
    let message = DynamicMessage::decode(descriptor, payload).ok()?;
    let options = SerializeOptions::new().use_proto_field_name(true);
    let mut serializer = serde_json::Serializer::new(Vec::new());
    message
        .serialize_with_options(&mut serializer, &options)
        .ok()?;
    serde_json::from_slice(&serializer.into_inner()).ok()
}
