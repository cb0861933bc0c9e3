//! Scenario: the row classifier's fast paths (AVX2, SSSE3, picked at run time) give the
//! colour table's code for every pixel of rendered frames, the same as the portable
//! pixel-by-pixel path.

use field::{Calibration, FieldProfile};
use rand::SeedableRng;
use sim::{CameraNoise, Renderer};
use vision::{ColorTable, VisionConfig};

#[test]
fn every_path_classifies_rendered_frames_as_the_table_does() {
    let profile = FieldProfile::Robocup97.profile();
    let config = VisionConfig::default();
    let table = ColorTable::new(&config.color_boxes());
    let calibration = Calibration::default();
    let mut renderer = Renderer::new(&profile, calibration, CameraNoise::default(), 21);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
    let w = calibration.width as usize;
    let mut coloured = 0usize;
    for k in 0..20 {
        let state = sim::scenes::random_scene(&profile, &mut rng, k as f64 / 30.0);
        let (frame, _, _) = renderer.render(&state);
        for (v, row) in frame.rgb.chunks_exact(w * 3).enumerate() {
            let want: Vec<u8> = row
                .chunks_exact(3)
                .map(|p| table.code(p[0], p[1], p[2]))
                .collect();
            let any = want.iter().any(|&c| c != 0);
            let mut codes = vec![7u8; w];
            assert_eq!(
                table.classify_row(row, &mut codes),
                any,
                "frame {k} row {v}"
            );
            assert_eq!(codes, want, "frame {k} row {v}");
            let mut codes = vec![7u8; w];
            assert_eq!(table.classify_row_portable(row, &mut codes), any);
            assert_eq!(codes, want, "frame {k} row {v}");
            let mut codes = vec![7u8; w];
            if let Some(found) = table.classify_row_ssse3(row, &mut codes) {
                assert_eq!(found, any);
                assert_eq!(codes, want, "frame {k} row {v}");
            }
            coloured += want.iter().filter(|&&c| c != 0).count();
        }
    }
    // The frames hold markers and specks: the classifier had something to find.
    assert!(coloured > 20 * 1000, "{coloured}");
}
