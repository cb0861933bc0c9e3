//! The static geometry of a field profile: walls, corner pieces and open goal boxes.

use field::{Boundary, Field};
use rapier2d::prelude::*;

/// Wall thickness, mm. Thick enough that nothing tunnels through at these speeds.
const WALL_THICKNESS: f64 = 100.0;

/// A solid axis-aligned box between two corners, in mm.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WallBox {
    pub min: [f64; 2],
    pub max: [f64; 2],
}

/// The boxes and triangles (in mm) that make up the arena of `field`.
pub(crate) fn arena_shapes(field: &Field) -> (Vec<WallBox>, Vec<[[f64; 2]; 3]>) {
    let hl = field.half_length();
    let hw = field.half_width();
    let gw = field.goal_width / 2.0;
    let gd = field.goal_depth;
    let t = WALL_THICKNESS;
    let mut boxes = Vec::new();
    let mut triangles = Vec::new();
    let encl = field.enclosure_half_extents();
    // Side walls, and for walled fields the end walls on both sides of each goal mouth.
    boxes.push(WallBox {
        min: [-encl.x - t - gd, encl.y],
        max: [encl.x + t + gd, encl.y + t],
    });
    boxes.push(WallBox {
        min: [-encl.x - t - gd, -encl.y - t],
        max: [encl.x + t + gd, -encl.y],
    });
    for sign in [-1.0, 1.0] {
        match field.boundary {
            Boundary::Walls { corner } => {
                // End wall from the post to the side wall, on each side of the goal.
                for ysign in [-1.0f64, 1.0] {
                    let (y0, y1) = (ysign * gw, ysign * (hw + t));
                    boxes.push(span_box(sign * hl, sign * (hl + t + gd), y0, y1));
                    // Corner piece: a right triangle with two legs of `corner` mm.
                    if corner > 0.0 {
                        let c = [sign * hl, ysign * hw];
                        let a = [sign * (hl - corner), ysign * hw];
                        let b = [sign * hl, ysign * (hw - corner)];
                        // Counter-clockwise winding, whatever the quadrant.
                        triangles.push(if sign * ysign > 0.0 {
                            [c, b, a]
                        } else {
                            [c, a, b]
                        });
                    }
                }
            }
            Boundary::RunOff { margin } => {
                boxes.push(span_box(
                    sign * (hl + margin),
                    sign * (hl + margin + t),
                    -encl.y - t,
                    encl.y + t,
                ));
            }
        }
        // The goal: two side walls and a back wall behind the goal line.
        for ysign in [-1.0f64, 1.0] {
            boxes.push(span_box(
                sign * hl,
                sign * (hl + gd + t),
                ysign * gw,
                ysign * (gw + t / 2.0),
            ));
        }
        boxes.push(span_box(
            sign * (hl + gd),
            sign * (hl + gd + t),
            -gw - t / 2.0,
            gw + t / 2.0,
        ));
    }
    (boxes, triangles)
}

fn span_box(x0: f64, x1: f64, y0: f64, y1: f64) -> WallBox {
    WallBox {
        min: [x0.min(x1), y0.min(y1)],
        max: [x0.max(x1), y0.max(y1)],
    }
}

/// Adds the arena of `field` to `world` as fixed colliders; lengths are scaled by
/// `scale` (mm -> physics units).
pub(crate) fn build(world: &mut PhysicsWorld, field: &Field, scale: f64, restitution: f64) {
    let (boxes, triangles) = arena_shapes(field);
    let body = world.bodies.insert(RigidBodyBuilder::fixed());
    for b in boxes {
        let hx = (b.max[0] - b.min[0]) / 2.0 * scale;
        let hy = (b.max[1] - b.min[1]) / 2.0 * scale;
        let cx = (b.max[0] + b.min[0]) / 2.0 * scale;
        let cy = (b.max[1] + b.min[1]) / 2.0 * scale;
        let collider = ColliderBuilder::cuboid(hx as Real, hy as Real)
            .translation(Vector::new(cx as Real, cy as Real))
            .restitution(restitution as Real)
            .friction(0.2);
        world
            .colliders
            .insert_with_parent(collider, body, &mut world.bodies);
    }
    for t in triangles {
        let p = |i: usize| Vector::new((t[i][0] * scale) as Real, (t[i][1] * scale) as Real);
        let collider = ColliderBuilder::triangle(p(0), p(1), p(2))
            .restitution(restitution as Real)
            .friction(0.2);
        world
            .colliders
            .insert_with_parent(collider, body, &mut world.bodies);
    }
}
