//! Compiles our .proto files with protox (no system protoc) and prost. The messages made
//! only of numbers are written by hand in `src/scalar.rs` (see there why) and mapped in
//! with `extern_path`; the descriptor set is kept for the JSON comparisons of the tests.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let files = [
        "proto/fira_common.proto",
        "proto/fira_sim_to_ref.proto",
        "proto/vssref_common.proto",
        "proto/vssref_command.proto",
        "proto/vssref_placement.proto",
    ];
    for f in &files {
        println!("cargo:rerun-if-changed={f}");
    }
    let descriptors = protox::compile(files, ["proto"])?;
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR")?);
    std::fs::write(
        out.join("vss_descriptors.bin"),
        prost::Message::encode_to_vec(&descriptors),
    )?;
    prost_build::Config::new()
        .extern_path(".fira_message.Ball", "crate::scalar::Ball")
        .extern_path(".fira_message.Robot", "crate::scalar::Robot")
        .extern_path(".fira_message.Field", "crate::scalar::Field")
        .extern_path(".fira_message.sim_to_ref.Command", "crate::scalar::Command")
        .extern_path(
            ".fira_message.sim_to_ref.BallReplacement",
            "crate::scalar::BallReplacement",
        )
        .extern_path(".VSSRef.Robot", "crate::scalar::RefRobot")
        .include_file("vss_include.rs")
        .compile_fds(descriptors)?;
    Ok(())
}
