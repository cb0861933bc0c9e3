//! Compiles our .proto files with protox (no system protoc) and prost; the descriptor set
//! is kept for the tests that compare messages with the golden vectors' JSON.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let files = [
        "proto/ssl_common.proto",
        "proto/ssl_vision.proto",
        "proto/ssl_tracked.proto",
        "proto/ssl_referee.proto",
        "proto/grsim.proto",
        "proto/ssl_simulation.proto",
    ];
    for f in &files {
        println!("cargo:rerun-if-changed={f}");
    }
    let descriptors = protox::compile(files, ["proto"])?;
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR")?);
    std::fs::write(
        out.join("ssl_descriptors.bin"),
        prost::Message::encode_to_vec(&descriptors),
    )?;
    prost_build::Config::new().compile_fds(descriptors)?;
    Ok(())
}
