//! The fuzz corpus and every crash input the fuzzer found (`fuzz/`, docs/robustness.md),
//! fed again to the decoders they were found for: each returns a value or a typed error
//! and never panics.
#[path = "../../../fuzz/harness/corpus.rs"]
mod corpus;

#[path = "../../../fuzz/harness/vision_toml.rs"]
mod vision_toml;

#[test]
fn vision_toml_corpus_decodes_without_panic() {
    corpus::replay("vision_toml", vision_toml::run);
}

#[path = "../../../fuzz/harness/png_image.rs"]
mod png_image;

#[test]
fn png_image_corpus_decodes_without_panic() {
    corpus::replay("png_image", png_image::run);
}

#[path = "../../../fuzz/harness/camera_image.rs"]
mod camera_image;

#[test]
fn camera_image_corpus_decodes_without_panic() {
    corpus::replay("camera_image", camera_image::run);
}
