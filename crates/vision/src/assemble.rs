//! From regions to objects. First the paper's size filter: "colour patches of size not
//! matching the ones on the robots are discarded", which removes the salt-and-pepper
//! specks. Then a ball is an orange region of ball size, a robot a team-coloured region of
//! team-circle size, and a robot's heading points from its team circle to the pink patch
//! that lies next to it (each patch belongs to the nearest circle at the patch's offset).

use crate::color::ColorClass;
use crate::config::VisionConfig;
use crate::segment::Region;
use field::{DetectionFrame, TeamColor, Vec2};
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BallSighting {
    pub px: [f64; 2],
    pub field_mm: [f64; 2],
    pub area_px: u32,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RobotSighting {
    pub team: TeamColor,
    pub px: [f64; 2],
    pub field_mm: [f64; 2],
    /// From the pink patch, where the robot carries one.
    pub orientation_rad: Option<f64>,
    pub area_px: u32,
}

/// What vision found in one frame.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Sightings {
    pub balls: Vec<BallSighting>,
    pub robots: Vec<RobotSighting>,
    /// Regions discarded by the size filter (and patches next to no team circle).
    pub rejected_regions: usize,
}

impl Sightings {
    /// As the tracker takes them.
    pub fn detection_frame(&self, t: f64) -> DetectionFrame {
        DetectionFrame {
            t,
            balls: self
                .balls
                .iter()
                .map(|b| field::BallDetection {
                    x: b.field_mm[0],
                    y: b.field_mm[1],
                })
                .collect(),
            robots: self
                .robots
                .iter()
                .map(|r| field::RobotDetection {
                    team: r.team,
                    x: r.field_mm[0],
                    y: r.field_mm[1],
                    orientation_rad: r.orientation_rad,
                    // One team circle and one patch: no robot's number to read.
                    id: None,
                })
                .collect(),
        }
    }
}

fn within(area: u32, [lo, hi]: [u32; 2]) -> bool {
    (lo..=hi).contains(&area)
}

/// Assembles the objects of one frame from its regions.
pub fn assemble(regions: Vec<Region>, config: &VisionConfig) -> Sightings {
    let cal = &config.camera;
    let to_field = |c: [f64; 2]| cal.pixel_to_field(Vec2::new(c[0], c[1]));
    let sizes = &config.sizes;
    let mut out = Sightings::default();
    let mut circles: Vec<(TeamColor, Region, Vec2)> = Vec::new();
    let mut patches: Vec<Vec2> = Vec::new();
    for region in regions {
        let (range, kind) = match region.class {
            ColorClass::Ball => (sizes.ball_area_px, region.class),
            ColorClass::Blue | ColorClass::Yellow => (sizes.team_area_px, region.class),
            ColorClass::Pink => (sizes.patch_area_px, region.class),
        };
        let field = to_field(region.centroid);
        let Some(field) = field.filter(|_| within(region.area, range)) else {
            out.rejected_regions += 1;
            continue;
        };
        match kind {
            ColorClass::Ball => out.balls.push(BallSighting {
                px: region.centroid,
                field_mm: [field.x, field.y],
                area_px: region.area,
            }),
            ColorClass::Blue => circles.push((TeamColor::Blue, region, field)),
            ColorClass::Yellow => circles.push((TeamColor::Yellow, region, field)),
            ColorClass::Pink => patches.push(field),
        }
    }
    // Each patch to the nearest team circle whose centre lies about one patch offset away.
    let offset = config.markers.patch_offset;
    let mut patch_of: Vec<Option<Vec2>> = vec![None; circles.len()];
    for patch in patches {
        let nearest = circles
            .iter()
            .enumerate()
            .map(|(i, (_, _, c))| (i, (patch - c).norm()))
            .filter(|(_, d)| *d > 0.5 * offset && *d < 1.6 * offset)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match nearest {
            Some((i, d)) if patch_of[i].is_none_or(|old| (old - circles[i].2).norm() > d) => {
                patch_of[i] = Some(patch)
            }
            _ => out.rejected_regions += 1,
        }
    }
    for ((team, region, centre), patch) in circles.into_iter().zip(patch_of) {
        out.robots.push(RobotSighting {
            team,
            px: region.centroid,
            field_mm: [centre.x, centre.y],
            orientation_rad: patch.map(|p| (p.y - centre.y).atan2(p.x - centre.x)),
            area_px: region.area,
        });
    }
    out
}
