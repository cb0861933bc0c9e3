//! Figures of the skills, as the paper's Figures 3 to 5 draw them: the field, the
//! robot's trace, the ball's, the target and the obstacles (`robosoccer plot`).

use crate::scenario::{trace, Trace, Traced};
use field::{FieldProfile, Vec2};
use plotters::prelude::*;
use std::path::Path;

#[derive(Debug, thiserror::Error)]
#[error("{path}: cannot draw: {reason}")]
pub struct FigureError {
    pub path: String,
    pub reason: String,
}

/// Runs one trial of `kind` and draws it into the PNG at `out`.
pub fn plot(kind: Traced, seed: u64, out: &Path) -> Result<Trace, FigureError> {
    let t = trace(kind, seed);
    draw(&t, out).map_err(|reason| FigureError {
        path: out.display().to_string(),
        reason,
    })?;
    Ok(t)
}

fn draw(t: &Trace, out: &Path) -> Result<(), String> {
    let f = FieldProfile::Robocup97.profile().field;
    let (hl, hw) = (f.half_length(), f.half_width());
    let scale = 0.3; // pixels per mm
    let margin = 250.0;
    let (w, h) = (
        ((f.length + 2.0 * margin) * scale) as u32,
        ((f.width + 2.0 * margin) * scale) as u32,
    );
    let root = BitMapBackend::new(out, (w, h)).into_drawing_area();
    root.fill(&RGBColor(38, 118, 52))
        .map_err(|e| e.to_string())?;
    let area = root.apply_coord_spec(Cartesian2d::<
        plotters::coord::types::RangedCoordf64,
        plotters::coord::types::RangedCoordf64,
    >::new(
        -hl - margin..hl + margin,
        hw + margin..-hw - margin,
        (0..w as i32, 0..h as i32),
    ));
    let e = |r: Result<(), DrawingAreaErrorKind<<BitMapBackend as DrawingBackend>::ErrorType>>| {
        r.map_err(|e| e.to_string())
    };
    let white = RGBColor(232, 232, 226);
    let line = |a: (f64, f64), b: (f64, f64)| PathElement::new(vec![a, b], white.stroke_width(2));
    // The field: outline, centre line and circle, goals.
    for (a, b) in [
        ((-hl, -hw), (hl, -hw)),
        ((hl, -hw), (hl, hw)),
        ((hl, hw), (-hl, hw)),
        ((-hl, hw), (-hl, -hw)),
        ((0.0, -hw), (0.0, hw)),
    ] {
        e(area.draw(&line(a, b)))?;
    }
    e(area.draw(&Circle::new(
        (0.0, 0.0),
        (f.center_circle_radius * scale) as i32,
        white.stroke_width(2),
    )))?;
    for sign in [-1.0, 1.0] {
        let (x0, x1, g) = (sign * hl, sign * (hl + f.goal_depth), f.goal_width / 2.0);
        e(area.draw(&PathElement::new(
            vec![(x0, -g), (x1, -g), (x1, g), (x0, g)],
            white.stroke_width(2),
        )))?;
    }
    let path = |points: &[Vec2]| points.iter().map(|p| (p.x, p.y)).collect::<Vec<_>>();
    // Other robots: their paths and where they ended.
    for other in &t.others {
        e(area.draw(&PathElement::new(
            path(other),
            RGBColor(230, 210, 40).stroke_width(2),
        )))?;
        if let Some(p) = other.last() {
            e(area.draw(&Circle::new(
                (p.x, p.y),
                (85.0 * scale) as i32,
                RGBColor(230, 210, 40).stroke_width(2),
            )))?;
        }
    }
    // Intermediate targets, the ball's path, the robot's.
    for a in t.aims.iter().step_by(3) {
        e(area.draw(&Circle::new(
            (a.x, a.y),
            2,
            RGBColor(255, 255, 255).filled(),
        )))?;
    }
    e(area.draw(&PathElement::new(
        path(&t.ball),
        RGBColor(248, 118, 18).stroke_width(3),
    )))?;
    e(area.draw(&PathElement::new(
        path(&t.robot),
        RGBColor(40, 80, 220).stroke_width(3),
    )))?;
    if let Some(p) = t.robot.first() {
        e(area.draw(&Circle::new(
            (p.x, p.y),
            (60.0 * scale) as i32,
            RGBColor(40, 80, 220).filled(),
        )))?;
    }
    if let Some(p) = t.robot.last() {
        e(area.draw(&Circle::new(
            (p.x, p.y),
            (60.0 * scale) as i32,
            RGBColor(40, 80, 220).stroke_width(2),
        )))?;
    }
    if let Some(target) = t.target {
        let d = 60.0;
        for (a, b) in [
            ((target.x - d, target.y - d), (target.x + d, target.y + d)),
            ((target.x - d, target.y + d), (target.x + d, target.y - d)),
        ] {
            e(area.draw(&PathElement::new(
                vec![a, b],
                RGBColor(255, 40, 40).stroke_width(3),
            )))?;
        }
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}
