//! The learning curve as a PNG: every candidate's score by generation, the generation's
//! mean, and the base agreement's score on the same seeds.

use crate::tuner::TuneState;
use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use plotters::prelude::*;
use std::path::Path;

const WIDTH: u32 = 900;
const HEIGHT: u32 = 500;
const LEFT: i32 = 70;
const RIGHT: i32 = 30;
const TOP: i32 = 50;
const BOTTOM: i32 = 50;

const CANDIDATE: RGBColor = RGBColor(150, 150, 150);
const MEAN: RGBColor = RGBColor(31, 90, 180);
const BASE: RGBColor = RGBColor(220, 110, 20);

/// Draws the curve of `state` into the PNG at `out`.
pub fn draw(state: &TuneState, out: &Path) -> Result<(), String> {
    let mut buffer = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    let (x_range, y_range) = ranges(state);
    let labels = chart(state, &mut buffer, x_range, y_range)?;
    let font = FontRef::try_from_slice(dejavu::sans::regular()).map_err(|e| e.to_string())?;
    for (s, x, y, anchor) in labels {
        text(&mut buffer, &font, &s, x, y, anchor);
    }
    let image = image::RgbImage::from_raw(WIDTH, HEIGHT, buffer)
        .ok_or_else(|| "the picture has the wrong size".to_string())?;
    let mut png = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    engine::writers::write_atomically(out, &png).map_err(|e| e.to_string())
}

/// Generations shown, and the scores' range with a margin.
fn ranges(state: &TuneState) -> ((f64, f64), (f64, f64)) {
    let gens = state.generations.len().max(2) as f64;
    let mut scores = state
        .generations
        .iter()
        .flat_map(|g| g.scores.iter().copied().chain([g.base_score]))
        .filter(|s| s.is_finite());
    let first = scores.next().unwrap_or(0.0);
    let (lo, hi) = scores.fold((first, first), |(lo, hi), s| (lo.min(s), hi.max(s)));
    let pad = ((hi - lo) * 0.08).max(0.25);
    ((0.0, gens - 1.0), (lo - pad, hi + pad))
}

/// Where a label goes: left, centred or right of its point.
#[derive(Clone, Copy)]
enum Anchor {
    Left,
    Center,
    Right,
}

type Label = (String, i32, i32, Anchor);

/// Draws axes, grid and series; returns the labels to write.
fn chart(
    state: &TuneState,
    buffer: &mut [u8],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Result<Vec<Label>, String> {
    let root = BitMapBackend::with_buffer(buffer, (WIDTH, HEIGHT)).into_drawing_area();
    let e = |r: Result<(), DrawingAreaErrorKind<<BitMapBackend as DrawingBackend>::ErrorType>>| {
        r.map_err(|e| e.to_string())
    };
    e(root.fill(&WHITE))?;
    let (w, h) = (WIDTH as i32 - LEFT - RIGHT, HEIGHT as i32 - TOP - BOTTOM);
    let px = |x: f64, y: f64| -> (i32, i32) {
        (
            LEFT + ((x - x0) / (x1 - x0) * w as f64).round() as i32,
            TOP + ((y1 - y) / (y1 - y0) * h as f64).round() as i32,
        )
    };
    let mut labels = Vec::new();
    let grid = RGBColor(225, 225, 225);
    let step = nice_step((y1 - y0) / 6.0);
    let mut y = (y0 / step).ceil() * step;
    while y <= y1 {
        let (a, b) = (px(x0, y), px(x1, y));
        if y.abs() < step / 2.0 {
            y = 0.0; // labelled "+0.0", not "-0.0"
        }
        let colour = if y == 0.0 {
            BLACK.mix(0.5)
        } else {
            grid.mix(1.0)
        };
        e(root.draw(&PathElement::new(vec![a, b], colour)))?;
        labels.push((format!("{y:+.1}"), LEFT - 8, a.1 - 7, Anchor::Right));
        y += step;
    }
    let every = ((x1 - x0) / 12.0).ceil().max(1.0) as usize;
    for g in (0..=(x1 as usize)).step_by(every) {
        let (x, bottom) = px(g as f64, y0);
        e(root.draw(&PathElement::new(vec![(x, bottom), (x, bottom + 5)], BLACK)))?;
        labels.push((format!("{}", g + 1), x, bottom + 9, Anchor::Center));
    }
    let frame = [px(x0, y0), px(x1, y0), px(x1, y1), px(x0, y1), px(x0, y0)];
    e(root.draw(&PathElement::new(frame.to_vec(), BLACK)))?;
    for (g, gen) in state.generations.iter().enumerate() {
        for s in &gen.scores {
            e(root.draw(&Circle::new(px(g as f64, *s), 3, CANDIDATE.filled())))?;
        }
    }
    let line = |values: Vec<f64>, colour: RGBColor| -> Result<(), String> {
        let points: Vec<(i32, i32)> = values
            .iter()
            .enumerate()
            .map(|(g, v)| px(g as f64, *v))
            .collect();
        e(root.draw(&PathElement::new(points.clone(), colour.stroke_width(3))))?;
        for p in points {
            e(root.draw(&Circle::new(p, 4, colour.filled())))?;
        }
        Ok(())
    };
    line(
        state
            .generations
            .iter()
            .map(|g| g.scores.iter().sum::<f64>() / g.scores.len().max(1) as f64)
            .collect(),
        MEAN,
    )?;
    line(
        state.generations.iter().map(|g| g.base_score).collect(),
        BASE,
    )?;
    // The legend, above the chart.
    let legend = [
        (CANDIDATE, "each candidate"),
        (MEAN, "the generation's mean"),
        (BASE, "the base agreement, same seeds"),
    ];
    let mut x = LEFT + 120;
    for (colour, name) in legend {
        e(root.draw(&Circle::new((x, 20), 5, colour.filled())))?;
        labels.push((name.to_string(), x + 10, 12, Anchor::Left));
        x += 200;
    }
    labels.push(("goals a game".into(), 8, 12, Anchor::Left));
    labels.push((
        format!(
            "generation (each: {} games a candidate against {})",
            state.setup.games,
            state.setup.opponents.join(", ")
        ),
        LEFT + w / 2,
        HEIGHT as i32 - 22,
        Anchor::Center,
    ));
    root.present().map_err(|e| e.to_string())?;
    Ok(labels)
}

/// 1, 2 or 5 times a power of ten, at least `raw`.
fn nice_step(raw: f64) -> f64 {
    let power = 10f64.powf(raw.max(1e-9).log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * power)
}

/// Writes `s` in black, 14 px, its top at `y`.
fn text(buffer: &mut [u8], font: &FontRef, s: &str, x: i32, y: i32, anchor: Anchor) {
    let scaled = font.as_scaled(PxScale::from(14.0));
    let glyphs: Vec<_> = s.chars().map(|c| scaled.scaled_glyph(c)).collect();
    let width: f32 = glyphs.iter().map(|g| scaled.h_advance(g.id)).sum();
    let mut pen = match anchor {
        Anchor::Left => x as f32,
        Anchor::Center => x as f32 - width / 2.0,
        Anchor::Right => x as f32 - width,
    };
    let baseline = y as f32 + scaled.ascent();
    for mut glyph in glyphs {
        let advance = scaled.h_advance(glyph.id);
        glyph.position = ab_glyph::point(pen, baseline);
        pen += advance;
        let Some(outline) = font.outline_glyph(glyph) else {
            continue;
        };
        let bounds = outline.px_bounds();
        outline.draw(|gx, gy, coverage| {
            let (px, py) = (
                bounds.min.x as i32 + gx as i32,
                bounds.min.y as i32 + gy as i32,
            );
            if px < 0 || py < 0 || px >= WIDTH as i32 || py >= HEIGHT as i32 {
                return;
            }
            let i = ((py as u32 * WIDTH + px as u32) * 3) as usize;
            for c in &mut buffer[i..i + 3] {
                *c = (*c as f32 * (1.0 - coverage.min(1.0))) as u8;
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_one_two_or_five_times_a_power_of_ten() {
        assert_eq!(nice_step(0.3), 0.5);
        assert_eq!(nice_step(1.2), 2.0);
        assert_eq!(nice_step(0.07), 0.1);
    }
}
