//! The overhead camera: renders RGB frames of the scene through a calibration, the way a
//! real camera would see it (paper section 3.1: one camera over the field, colour
//! markers), with seeded imperfections: uneven lighting, sensor noise, soft edges and
//! about a hundred small spurious colour specks per frame, many in the marker colours.
//!
//! Speed comes from doing the expensive work once: every pixel's field coordinate and the
//! static scene (field, lines, walls, goals, lighting) are computed when the renderer is
//! built. The objects and specks are painted onto a kept copy of the static scene, the
//! frame is that copy plus a slice of a precomputed noise texture (one pass over the
//! image, AVX2 where the processor has it, into the renderer's own frame with
//! [`Renderer::render_frame`]), and the painted rectangles are then put back from the
//! static scene: a frame costs about one copy of the image and the few pixels under the
//! objects.
//!
//! Painting keeps every pixel's formula (a signed distance in f64, a cover, a blend in
//! f32) and spares work only where its answer is known beforehand: each 4x4 block of
//! pixels has the field box of its pixel centres, and a block wholly outside a shape by
//! more than half a pixel is skipped, one wholly inside by as much is blended at full
//! cover without the distance. Both those rows and the rows of a block on a shape's edge
//! (four covers, then one blend) are blended four pixels at once with SSE2, the same
//! operations lane by lane. The tests compare the frames with the plain per-pixel painter.

use field::{
    geometry::unit, Boundary, Calibration, CameraFrame, Markers, Palette, Profile, RobotState,
    TeamColor, Vec2, WorldState,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal, Poisson};
use serde::{Deserialize, Serialize};

/// The imperfections of the simulated camera.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CameraNoise {
    /// Brightness falls from 1 at the brightest spot to `1 - lighting_falloff` at the
    /// darkest corner.
    pub lighting_falloff: f64,
    /// Standard deviation of the per-pixel sensor noise, in 8-bit levels.
    pub sensor_sigma: f64,
    /// Mean number of spurious colour specks per frame (Poisson).
    pub specks_per_frame: f64,
    /// Share of the specks painted in a marker colour (the rest in random colours).
    pub marker_coloured_specks: f64,
}

impl Default for CameraNoise {
    fn default() -> Self {
        CameraNoise {
            lighting_falloff: 0.18,
            sensor_sigma: 4.0,
            specks_per_frame: 100.0,
            marker_coloured_specks: 0.6,
        }
    }
}

/// What the renderer drew of one object, for tests and for the truth files.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Drawn {
    /// Image position of the object's centre (robots: the team circle's), pixels.
    pub px: [f64; 2],
    pub field_mm: [f64; 2],
}

pub struct Renderer {
    calibration: Calibration,
    palette: Palette,
    markers: Markers,
    ball_radius: f64,
    noise: CameraNoise,
    /// Field coordinate (mm) of every pixel's centre, row-major; NaN where none.
    field_of_pixel: Vec<[f32; 2]>,
    /// For each `TILE` x `TILE` block of pixels (row-major, `tiles_wide` a row), the field
    /// box of its pixel centres: [min x, max x, min y, max y] (infinite when it has none).
    tiles: Vec<[f32; 4]>,
    /// For each tile, a disc holding its field box: [centre x, centre y, radius], mm.
    tile_discs: Vec<[f64; 3]>,
    /// For each tile: every one of its pixels has a field point.
    tile_complete: Vec<bool>,
    tiles_wide: usize,
    /// Brightness gain of every pixel.
    gain: Vec<f32>,
    /// The static scene, lit.
    background: Vec<u8>,
    /// Sensor noise, twice the frame's size, read from a random offset each frame.
    noise_texture: Vec<i8>,
    /// The static scene, on which each frame's objects are painted and then erased.
    canvas: Vec<u8>,
    /// Pixel rectangles painted on `canvas` this frame: [u0, u1, v0, v1], inclusive.
    painted: Vec<[usize; 4]>,
    /// The last frame made (no pixels before the first).
    frame: CameraFrame,
    rng: ChaCha8Rng,
    /// Paint orientation patches on both teams (self-play) or only on blue.
    pub patches_on_both_teams: bool,
}

impl Renderer {
    pub fn new(
        profile: &Profile,
        calibration: Calibration,
        noise: CameraNoise,
        seed: u64,
    ) -> Renderer {
        let (w, h) = (calibration.width as usize, calibration.height as usize);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut field_of_pixel = Vec::with_capacity(w * h);
        for v in 0..h {
            for u in 0..w {
                let f = calibration
                    .pixel_to_field(Vec2::new(u as f64 + 0.5, v as f64 + 0.5))
                    .map(|p| [p.x as f32, p.y as f32])
                    .unwrap_or([f32::NAN, f32::NAN]);
                field_of_pixel.push(f);
            }
        }
        // A soft, seeded lighting pattern: brightest at a random spot.
        let bright = Vec2::new(
            rng.random::<f64>() * w as f64,
            rng.random::<f64>() * h as f64,
        );
        let far = [
            Vec2::new(0.0, 0.0),
            Vec2::new(w as f64, 0.0),
            Vec2::new(0.0, h as f64),
            Vec2::new(w as f64, h as f64),
        ]
        .iter()
        .map(|c| (c - bright).norm())
        .fold(1.0, f64::max);
        let gain: Vec<f32> = (0..w * h)
            .map(|i| {
                let p = Vec2::new((i % w) as f64, (i / w) as f64);
                let r = (p - bright).norm() / far;
                (1.0 - noise.lighting_falloff * r * r) as f32
            })
            .collect();
        let tiles_wide = w.div_ceil(TILE);
        let mut tiles = vec![
            [
                f32::INFINITY,
                f32::NEG_INFINITY,
                f32::INFINITY,
                f32::NEG_INFINITY
            ];
            tiles_wide * h.div_ceil(TILE)
        ];
        let mut tile_complete = vec![true; tiles.len()];
        for (i, &[x, y]) in field_of_pixel.iter().enumerate() {
            let tile = (i / w / TILE) * tiles_wide + (i % w) / TILE;
            if x.is_nan() || y.is_nan() {
                tile_complete[tile] = false;
                continue;
            }
            let t = &mut tiles[tile];
            *t = [t[0].min(x), t[1].max(x), t[2].min(y), t[3].max(y)];
        }
        let tile_discs = tiles
            .iter()
            .map(|&b| {
                let [x0, x1, y0, y1] = b.map(f64::from);
                [
                    (x0 + x1) / 2.0,
                    (y0 + y1) / 2.0,
                    (x1 - x0).hypot(y1 - y0) / 2.0,
                ]
            })
            .collect();
        let palette = Palette::default();
        let mut background = vec![0u8; w * h * 3];
        for i in 0..w * h {
            let [x, y] = field_of_pixel[i];
            let colour = scene_colour(profile, &palette, Vec2::new(x as f64, y as f64));
            for c in 0..3 {
                background[i * 3 + c] =
                    (colour[c] as f32 * gain[i]).round().clamp(0.0, 255.0) as u8;
            }
        }
        let normal = Normal::new(0.0, noise.sensor_sigma.max(0.0))
            .unwrap_or_else(|_| Normal::new(0.0, 0.0).expect("zero is valid"));
        let noise_texture = (0..w * h * 6)
            .map(|_| normal.sample(&mut rng).round().clamp(-127.0, 127.0) as i8)
            .collect();
        Renderer {
            calibration,
            palette,
            markers: profile.markers,
            ball_radius: profile.ball.radius(),
            noise,
            field_of_pixel,
            tiles,
            tile_discs,
            tile_complete,
            tiles_wide,
            gain,
            canvas: background.clone(),
            background,
            noise_texture,
            painted: Vec::new(),
            frame: CameraFrame {
                t: 0.0,
                width: w as u32,
                height: h as u32,
                rgb: Vec::new(),
            },
            rng,
            patches_on_both_teams: true,
        }
    }

    pub fn calibration(&self) -> &Calibration {
        &self.calibration
    }

    /// Renders `state` into a new frame, and says where it drew the ball and each robot.
    pub fn render(
        &mut self,
        state: &WorldState,
    ) -> (CameraFrame, Option<Drawn>, Vec<(RobotState, Drawn)>) {
        let (frame, ball, robots) = self.render_frame(state);
        (frame.clone(), ball, robots)
    }

    /// [`Renderer::render`] into the renderer's own frame (kept until the next one), which
    /// spares the caller a frame's allocation and copy: the same frame, byte for byte.
    pub fn render_frame(
        &mut self,
        state: &WorldState,
    ) -> (&CameraFrame, Option<Drawn>, Vec<(RobotState, Drawn)>) {
        let (w, h) = (
            self.calibration.width as usize,
            self.calibration.height as usize,
        );
        let mut canvas = CameraFrame {
            t: state.t,
            width: w as u32,
            height: h as u32,
            rgb: std::mem::take(&mut self.canvas),
        };
        let mut painted = std::mem::take(&mut self.painted);
        painted.clear();
        let mut drawn_robots = Vec::new();
        for robot in &state.robots {
            self.paint_robot(&mut canvas, robot, &mut painted);
            if let Some(px) = self.calibration.field_to_pixel(robot.pose.position) {
                let p = robot.pose.position;
                drawn_robots.push((
                    *robot,
                    Drawn {
                        px: [px.x, px.y],
                        field_mm: [p.x, p.y],
                    },
                ));
            }
        }
        let ball = state.ball.position;
        let ball_colour = self.palette.ball;
        let r = self.ball_radius;
        painted.extend(self.paint(&mut canvas, Shape::Disc { centre: ball, r }, ball_colour));
        let drawn_ball = self
            .calibration
            .field_to_pixel(ball)
            .filter(|p| p.x >= 0.0 && p.y >= 0.0 && p.x < w as f64 && p.y < h as f64)
            .map(|px| Drawn {
                px: [px.x, px.y],
                field_mm: [ball.x, ball.y],
            });
        self.paint_specks(&mut canvas, &mut painted);
        self.add_sensor_noise(&canvas.rgb);
        self.frame.t = state.t;
        // Erase what was painted: the canvas is the static scene again.
        for &[u0, u1, v0, v1] in &painted {
            for v in v0..=v1 {
                let row = (v * w + u0) * 3..(v * w + u1 + 1) * 3;
                canvas.rgb[row.clone()].copy_from_slice(&self.background[row]);
            }
        }
        self.canvas = canvas.rgb;
        self.painted = painted;
        (&self.frame, drawn_ball, drawn_robots)
    }

    /// The last frame rendered, if any.
    pub fn last_frame(&self) -> Option<&CameraFrame> {
        (!self.frame.rgb.is_empty()).then_some(&self.frame)
    }

    fn paint_robot(
        &self,
        frame: &mut CameraFrame,
        robot: &RobotState,
        painted: &mut Vec<[usize; 4]>,
    ) {
        for (shape, colour) in self.robot_shapes(robot) {
            painted.extend(self.paint(frame, shape, colour));
        }
    }

    /// What a robot looks like from above, in painting order: the dark top, the team
    /// circle and (on our robots) the orientation patch.
    fn robot_shapes(&self, robot: &RobotState) -> impl Iterator<Item = (Shape, [u8; 3])> {
        let pose = robot.pose;
        let (hx, hy) = (robot.frame.length() / 2.0, robot.frame.width() / 2.0);
        let ahead = unit(pose.heading);
        let left = Vec2::new(-ahead.y, ahead.x);
        let centre = pose.position;
        let top = Shape::Rect {
            centre,
            ahead,
            left,
            hx,
            hy,
        };
        let team = match robot.id.team {
            TeamColor::Blue => self.palette.blue,
            TeamColor::Yellow => self.palette.yellow,
        };
        let tr = self.markers.team_circle_diameter / 2.0;
        let patch = (self.patches_on_both_teams || robot.id.team == TeamColor::Blue).then(|| {
            let r = self.markers.patch_diameter / 2.0;
            let centre = centre + ahead * self.markers.patch_offset;
            (Shape::Disc { centre, r }, self.palette.pink)
        });
        [
            (top, self.palette.robot_top),
            (Shape::Disc { centre, r: tr }, team),
        ]
        .into_iter()
        .chain(patch)
    }

    /// The pixel rectangle (u0, u1, v0, v1, inclusive; may be empty) that `shape` may
    /// touch, the shape's scale there (px/mm), or None when its centre has no pixel.
    fn extent(&self, shape: &Shape) -> Option<(i64, i64, i64, i64, f64)> {
        let (w, h) = (
            self.calibration.width as i64,
            self.calibration.height as i64,
        );
        let cal = &self.calibration;
        let centre = shape.centre();
        let scale = cal.scale_at(centre).max(1e-6);
        let c = cal.field_to_pixel(centre)?;
        // The shape lies within `radius` of its centre: that circle's pixel extent, with a
        // pixel to spare for the soft edge and the lens.
        let reach = (shape.radius() * scale * 1.05 + 1.5).ceil() as i64;
        let (u0, u1) = ((c.x as i64 - reach).max(0), (c.x as i64 + reach).min(w - 1));
        let (v0, v1) = ((c.y as i64 - reach).max(0), (c.y as i64 + reach).min(h - 1));
        Some((u0, u1, v0, v1, scale))
    }

    /// Paints `shape` (a signed distance in mm, negative inside), blending over a pixel's
    /// width at the edge; returns the rectangle of pixels it may have changed.
    ///
    /// Every pixel gets exactly the per-pixel formula of [`Renderer::paint_pixel`]; the
    /// tiles only spare the work where its answer is known: a tile whose field box lies
    /// wholly outside the shape by more than half a pixel (and a millimetre to spare for
    /// rounding) is left alone, and one wholly inside by as much is blended at full cover
    /// without evaluating the distance.
    fn paint(&self, frame: &mut CameraFrame, shape: Shape, colour: [u8; 3]) -> Option<[usize; 4]> {
        let (u0, u1, v0, v1, scale) = self.extent(&shape)?;
        if u0 > u1 || v0 > v1 {
            return None;
        }
        let w = frame.width as usize;
        let margin = 0.5 / scale + 1.0;
        // Non-finite geometry (never in a match) takes the per-pixel way everywhere.
        let tiled = margin.is_finite() && shape.is_finite();
        let (u0, u1, v0, v1) = (u0 as usize, u1 as usize, v0 as usize, v1 as usize);
        for tv in v0 / TILE..=v1 / TILE {
            for tu in u0 / TILE..=u1 / TILE {
                let full = if tiled {
                    let tile = tv * self.tiles_wide + tu;
                    // First the disc round the tile: the shape's distance changes no faster
                    // than the distance moved, so its value at the disc's centre can settle
                    // the whole tile in a few operations. (NaN, no field point, falls
                    // through to the box.)
                    let [x, y, radius] = self.tile_discs[tile];
                    let at_centre = shape.distance(Vec2::new(x, y));
                    if at_centre - radius >= margin {
                        continue;
                    }
                    if at_centre + radius <= -margin {
                        true
                    } else {
                        let [x0, x1, y0, y1] = self.tiles[tile];
                        let field_box = [x0 as f64, x1 as f64, y0 as f64, y1 as f64];
                        match shape.over_box(field_box, margin) {
                            Some(full) => full,
                            None => continue,
                        }
                    }
                } else {
                    false
                };
                let (ua, ub) = (tu * TILE, tu * TILE + TILE - 1);
                if full && ua >= u0 && ub <= u1 && self.tile_complete[tv * self.tiles_wide + tu] {
                    // Whole rows of four pixels at full cover: four at once.
                    for v in (tv * TILE).max(v0)..=(tv * TILE + TILE - 1).min(v1) {
                        let i = v * w + ua;
                        let gains = &self.gain[i..i + TILE];
                        blend4(&mut frame.rgb[i * 3..i * 3 + 12], gains, colour, &[1.0; 4]);
                    }
                    continue;
                }
                let whole_rows = ua >= u0 && ub <= u1;
                for v in (tv * TILE).max(v0)..=(tv * TILE + TILE - 1).min(v1) {
                    if whole_rows && !full {
                        // A row of four on the shape's edge: four covers, one blend (a
                        // pixel at cover 0 keeps its bytes).
                        let i = v * w + ua;
                        let covers = self.covers4(i, &shape, scale);
                        if covers != [0.0; 4] {
                            let gains = &self.gain[i..i + TILE];
                            blend4(&mut frame.rgb[i * 3..i * 3 + 12], gains, colour, &covers);
                        }
                        continue;
                    }
                    for u in ua.max(u0)..=ub.min(u1) {
                        let i = v * w + u;
                        if full {
                            if !self.field_of_pixel[i][0].is_nan() {
                                self.blend(frame, i, colour, 1.0);
                            }
                        } else {
                            self.paint_pixel(frame, i, &shape, scale, colour);
                        }
                    }
                }
            }
        }
        Some([u0, u1, v0, v1])
    }

    /// The soft-edged shape at pixel `i`: the one formula every painted pixel follows.
    #[inline]
    fn paint_pixel(
        &self,
        frame: &mut CameraFrame,
        i: usize,
        shape: &Shape,
        scale: f64,
        colour: [u8; 3],
    ) {
        let [x, y] = self.field_of_pixel[i];
        if x.is_nan() {
            return;
        }
        let d_px = shape.distance(Vec2::new(x as f64, y as f64)) * scale;
        let cover = (0.5 - d_px).clamp(0.0, 1.0) as f32;
        if cover <= 0.0 {
            return;
        }
        self.blend(frame, i, colour, cover);
    }

    /// [`Renderer::paint_pixel`]'s cover at the four pixels from `i` (0 where a pixel has
    /// no field point), one shape's formula for all four so that it can vectorise. (It
    /// spells out [`Shape::distance`] per shape, the same operations: calling that instead
    /// costs 18 % more painting instructions, 518 M against 440 M over a 20 s camera match.)
    #[inline]
    fn covers4(&self, i: usize, shape: &Shape, scale: f64) -> [f32; 4] {
        let points: &[[f32; 2]; 4] = match self.field_of_pixel[i..i + TILE].try_into() {
            Ok(points) => points,
            Err(_) => return [0.0; 4],
        };
        let cover = |d: f64| (0.5 - d * scale).clamp(0.0, 1.0) as f32;
        let mut covers = [0.0; 4];
        match *shape {
            Shape::Disc { centre, r } => {
                for (cover_j, &[x, y]) in covers.iter_mut().zip(points) {
                    let d = Vec2::new(x as f64, y as f64) - centre;
                    *cover_j = cover(d.norm() - r);
                }
            }
            Shape::Rect {
                centre,
                ahead,
                left,
                hx,
                hy,
            } => {
                for (cover_j, &[x, y]) in covers.iter_mut().zip(points) {
                    let d = Vec2::new(x as f64, y as f64) - centre;
                    *cover_j = cover((d.dot(&ahead).abs() - hx).max(d.dot(&left).abs() - hy));
                }
            }
        }
        for (cover_j, &[x, _]) in covers.iter_mut().zip(points) {
            if x.is_nan() {
                *cover_j = 0.0;
            }
        }
        covers
    }

    #[inline]
    fn blend(&self, frame: &mut CameraFrame, i: usize, colour: [u8; 3], cover: f32) {
        blend1(
            &mut frame.rgb[i * 3..i * 3 + 3],
            self.gain[i],
            colour,
            cover,
        );
    }

    fn paint_specks(&mut self, frame: &mut CameraFrame, painted: &mut Vec<[usize; 4]>) {
        let (w, h) = (frame.width as usize, frame.height as usize);
        let count = Poisson::new(self.noise.specks_per_frame.max(1e-9))
            .map(|p| p.sample(&mut self.rng) as usize)
            .unwrap_or(0);
        let markers = [
            self.palette.ball,
            self.palette.blue,
            self.palette.yellow,
            self.palette.pink,
        ];
        for _ in 0..count {
            let colour = if self.rng.random::<f64>() < self.noise.marker_coloured_specks {
                markers[self.rng.random_range(0..markers.len())]
            } else {
                [self.rng.random(), self.rng.random(), self.rng.random()]
            };
            // One to six pixels: far smaller than any marker.
            let (sw, sh) = (
                self.rng.random_range(1..=3usize),
                self.rng.random_range(1..=2usize),
            );
            let (u0, v0) = (self.rng.random_range(0..w), self.rng.random_range(0..h));
            painted.push([u0, (u0 + sw).min(w) - 1, v0, (v0 + sh).min(h) - 1]);
            for v in v0..(v0 + sh).min(h) {
                for u in u0..(u0 + sw).min(w) {
                    let i = v * w + u;
                    let g = self.gain[i];
                    for (px, c) in frame.rgb[i * 3..i * 3 + 3].iter_mut().zip(colour) {
                        *px = (c as f32 * g).round().clamp(0.0, 255.0) as u8;
                    }
                }
            }
        }
    }

    /// Makes `self.frame` the painted `image` plus sensor noise: one pass that reads the
    /// image and a slice of the noise texture from a random offset, and writes the frame.
    fn add_sensor_noise(&mut self, image: &[u8]) {
        let n = image.len();
        let offset = self.rng.random_range(0..=(self.noise_texture.len() - n));
        let noise = &self.noise_texture[offset..offset + n];
        let out = &mut self.frame.rgb;
        out.clear();
        out.reserve(n);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2 (checked just above).
            unsafe { add_noise_avx2(image, noise, out) };
            return;
        }
        add_noise(image, noise, out);
    }

    /// A fresh generator state, for a renderer that must replay.
    pub fn reseed(&mut self, seed: u64) {
        self.rng = ChaCha8Rng::seed_from_u64(seed);
    }
}

/// Appends `image + noise` to `out`, saturating at 0 and 255.
#[inline(always)]
fn add_noise(image: &[u8], noise: &[i8], out: &mut Vec<u8>) {
    // Saturating u8 + i8 as a signed saturating add around 128, which vectorises:
    // clamp(p + z, 0, 255) = clamp((p - 128) + z, -128, 127) + 128.
    out.extend(
        image
            .iter()
            .zip(noise)
            .map(|(&p, &z)| (((p ^ 0x80) as i8).saturating_add(z) as u8) ^ 0x80),
    );
}

/// [`add_noise`] compiled for AVX2 (32 bytes a step instead of SSE2's 16): the same
/// scalar code, so the same bytes.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn add_noise_avx2(image: &[u8], noise: &[i8], out: &mut Vec<u8>) {
    add_noise(image, noise, out);
}

/// Blends `colour`, lit by `gain`, over one RGB pixel at `cover` (0 to 1).
#[inline]
fn blend1(px: &mut [u8], gain: f32, colour: [u8; 3], cover: f32) {
    for (px, c) in px.iter_mut().zip(colour) {
        let (old, new) = (*px as f32, c as f32 * gain);
        // (The float-to-int cast saturates at 0 and 255.)
        *px = (old + (new - old) * cover + 0.5) as u8;
    }
}

/// [`blend1`] on four consecutive pixels (`px`: 12 bytes, `gains` and `covers`: 4).
#[inline]
fn blend4(px: &mut [u8], gains: &[f32], colour: [u8; 3], covers: &[f32; 4]) {
    #[cfg(target_arch = "x86_64")]
    if let (Ok(px), Ok(gains)) = (px.try_into(), gains.try_into()) {
        sse2::blend4(px, gains, colour, covers);
        return;
    }
    blend4_portable(px, gains, colour, covers);
}

fn blend4_portable(px: &mut [u8], gains: &[f32], colour: [u8; 3], covers: &[f32; 4]) {
    for ((px, &g), &cover) in px.chunks_exact_mut(3).zip(gains).zip(covers) {
        blend1(px, g, colour, cover);
    }
}

/// SSE2 is part of x86_64 itself: no run-time detection needed.
#[cfg(target_arch = "x86_64")]
mod sse2 {
    use std::arch::x86_64::*;

    /// [`super::blend1`] on four pixels, lane by lane the same IEEE operations in the same
    /// order (no fused multiply-add), and the cast's saturation as max (NaN to 0), min and
    /// truncation: the same bytes.
    #[inline]
    pub(super) fn blend4(px: &mut [u8; 12], gains: &[f32; 4], colour: [u8; 3], covers: &[f32; 4]) {
        let [r, g, b] = colour.map(|c| c as f32);
        let lo = u64::from_le_bytes([px[0], px[1], px[2], px[3], px[4], px[5], px[6], px[7]]);
        let hi = u32::from_le_bytes([px[8], px[9], px[10], px[11]]);
        // SAFETY: SSE2 is always present on x86_64; the loads and stores go through
        // plain integers and arrays.
        let out = unsafe {
            let bytes = _mm_set_epi64x(hi as i64, lo as i64);
            let zero = _mm_setzero_si128();
            let (w0, w1) = (
                _mm_unpacklo_epi8(bytes, zero),
                _mm_unpackhi_epi8(bytes, zero),
            );
            let old = [
                _mm_cvtepi32_ps(_mm_unpacklo_epi16(w0, zero)),
                _mm_cvtepi32_ps(_mm_unpackhi_epi16(w0, zero)),
                _mm_cvtepi32_ps(_mm_unpacklo_epi16(w1, zero)),
            ];
            let (gain, cover) = (_mm_loadu_ps(gains.as_ptr()), _mm_loadu_ps(covers.as_ptr()));
            // Lane j of group k is byte 4k + j: pixel (4k + j) / 3, channel (4k + j) % 3.
            let lanes = [
                (
                    _mm_shuffle_ps::<0b01_00_00_00>(gain, gain),
                    _mm_shuffle_ps::<0b01_00_00_00>(cover, cover),
                    _mm_setr_ps(r, g, b, r),
                ),
                (
                    _mm_shuffle_ps::<0b10_10_01_01>(gain, gain),
                    _mm_shuffle_ps::<0b10_10_01_01>(cover, cover),
                    _mm_setr_ps(g, b, r, g),
                ),
                (
                    _mm_shuffle_ps::<0b11_11_11_10>(gain, gain),
                    _mm_shuffle_ps::<0b11_11_11_10>(cover, cover),
                    _mm_setr_ps(b, r, g, b),
                ),
            ];
            let half = _mm_set1_ps(0.5);
            let (floor, ceiling) = (_mm_setzero_ps(), _mm_set1_ps(255.0));
            let mut ints = [zero; 3];
            for (k, &(gain, cover, colour)) in lanes.iter().enumerate() {
                let new = _mm_mul_ps(colour, gain);
                let v = _mm_add_ps(
                    _mm_add_ps(old[k], _mm_mul_ps(_mm_sub_ps(new, old[k]), cover)),
                    half,
                );
                // max(v, 0) gives 0 for NaN (the second operand), as the cast does.
                ints[k] = _mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(v, floor), ceiling));
            }
            let words = _mm_packs_epi32(ints[0], ints[1]);
            let packed = _mm_packus_epi16(words, _mm_packs_epi32(ints[2], zero));
            let mut out = [0u8; 16];
            _mm_storeu_si128(out.as_mut_ptr() as *mut __m128i, packed);
            out
        };
        px.copy_from_slice(&out[..12]);
    }
}

/// Pixels a side of the blocks whose field boxes let `paint` skip work.
const TILE: usize = 4;

/// A shape the renderer paints, by its signed distance in mm (negative inside).
#[derive(Debug, Clone, Copy)]
enum Shape {
    Disc {
        centre: Vec2,
        r: f64,
    },
    /// A robot's top: half extents `hx` along `ahead` and `hy` along `left` (unit vectors).
    Rect {
        centre: Vec2,
        ahead: Vec2,
        left: Vec2,
        hx: f64,
        hy: f64,
    },
}

impl Shape {
    fn centre(&self) -> Vec2 {
        match *self {
            Shape::Disc { centre, .. } | Shape::Rect { centre, .. } => centre,
        }
    }

    /// The radius about the centre that holds the whole shape.
    fn radius(&self) -> f64 {
        match *self {
            Shape::Disc { r, .. } => r,
            Shape::Rect { hx, hy, .. } => hx.hypot(hy),
        }
    }

    #[inline]
    fn distance(&self, p: Vec2) -> f64 {
        match *self {
            Shape::Disc { centre, r } => (p - centre).norm() - r,
            Shape::Rect {
                centre,
                ahead,
                left,
                hx,
                hy,
            } => {
                let d = p - centre;
                let (x, y) = (d.dot(&ahead).abs() - hx, d.dot(&left).abs() - hy);
                x.max(y)
            }
        }
    }

    fn is_finite(&self) -> bool {
        let c = self.centre();
        let finite = |v: &[f64]| v.iter().all(|v| v.is_finite());
        match *self {
            Shape::Disc { r, .. } => finite(&[c.x, c.y, r]),
            Shape::Rect {
                ahead,
                left,
                hx,
                hy,
                ..
            } => finite(&[c.x, c.y, ahead.x, ahead.y, left.x, left.y, hx, hy]),
        }
    }

    /// What the shape does to every pixel whose field point lies in `b` ([min x, max x,
    /// min y, max y], mm): None when the distance is at least `margin` at all of them,
    /// Some(true) when it is at most `-margin` at all of them, Some(false) otherwise.
    fn over_box(&self, b: [f64; 4], margin: f64) -> Option<bool> {
        let [x0, x1, y0, y1] = b;
        if !(x0 <= x1 && y0 <= y1) {
            // No pixel here has a field point: the painter skips each of them anyway.
            return None;
        }
        if !b.iter().all(|v| v.is_finite()) {
            return Some(false);
        }
        let c = self.centre();
        let (dx0, dx1, dy0, dy1) = (x0 - c.x, x1 - c.x, y0 - c.y, y1 - c.y);
        match *self {
            Shape::Disc { r, .. } => {
                // Squared distances to the box's nearest and farthest points.
                let (nx, ny) = (dx0.max(-dx1).max(0.0), dy0.max(-dy1).max(0.0));
                let (fx, fy) = (dx0.abs().max(dx1.abs()), dy0.abs().max(dy1.abs()));
                let (outer, inner) = (r + margin, r - margin);
                if nx * nx + ny * ny >= outer * outer {
                    return None;
                }
                Some(inner >= 0.0 && fx * fx + fy * fy <= inner * inner)
            }
            Shape::Rect {
                ahead,
                left,
                hx,
                hy,
                ..
            } => {
                // Along each of the robot's axes, every point of the box lies between the
                // projections of its corners (the projection is linear).
                let along = |axis: Vec2| {
                    [(dx0, dy0), (dx1, dy0), (dx0, dy1), (dx1, dy1)]
                        .iter()
                        .map(|&(x, y)| x * axis.x + y * axis.y)
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                            (lo.min(p), hi.max(p))
                        })
                };
                let ((a0, a1), (l0, l1)) = (along(ahead), along(left));
                let (ox, oy) = (hx + margin, hy + margin);
                if a0 >= ox || a1 <= -ox || l0 >= oy || l1 <= -oy {
                    return None;
                }
                let (ix, iy) = (hx - margin, hy - margin);
                Some(a0 >= -ix && a1 <= ix && l0 >= -iy && l1 <= iy)
            }
        }
    }
}

/// The colour of the static scene at field point `p`: field, lines, walls, goals.
fn scene_colour(profile: &Profile, palette: &Palette, p: Vec2) -> [u8; 3] {
    let f = &profile.field;
    if !p.x.is_finite() || !p.y.is_finite() {
        return palette.surround;
    }
    let (hl, hw) = (f.half_length(), f.half_width());
    let lw = f.line_width / 2.0;
    let in_goal =
        p.x.abs() > hl && p.x.abs() <= hl + f.goal_depth && p.y.abs() < f.goal_width / 2.0;
    if in_goal {
        // The goal's floor, and its frame.
        return if p.x.abs() > hl + f.goal_depth - 20.0 || p.y.abs() > f.goal_width / 2.0 - 20.0 {
            palette.walls
        } else {
            palette.field
        };
    }
    let encl = f.enclosure_half_extents();
    let wall = 30.0;
    if p.x.abs() > encl.x + wall || p.y.abs() > encl.y + wall {
        return palette.surround;
    }
    if p.x.abs() > encl.x || p.y.abs() > encl.y {
        return palette.walls;
    }
    if let Boundary::Walls { corner } = f.boundary {
        // The corner pieces.
        if p.x.abs() + p.y.abs() > hl + hw - corner {
            return palette.walls;
        }
    }
    let on_line = (p.x.abs() - hl).abs() < lw && p.y.abs() <= hw
        || (p.y.abs() - hw).abs() < lw && p.x.abs() <= hl
        || p.x.abs() < lw && p.y.abs() <= hw
        || (p.norm() - f.center_circle_radius).abs() < lw
        || {
            // The goal areas.
            let (d, gw) = (f.goal_area_depth, f.goal_area_width / 2.0);
            let ax = hl - p.x.abs();
            ((ax - d).abs() < lw && p.y.abs() <= gw)
                || ((p.y.abs() - gw).abs() < lw && (0.0..=d).contains(&ax))
        };
    if on_line {
        palette.lines
    } else {
        palette.field
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    /// The renderer's original painter, kept as the reference: the distance at every
    /// pixel of the shape's square, through closures.
    fn plain_paint(
        r: &Renderer,
        frame: &mut CameraFrame,
        centre: Vec2,
        radius: f64,
        distance: impl Fn(Vec2) -> f64,
        colour: [u8; 3],
    ) {
        let (w, h) = (frame.width as i64, frame.height as i64);
        let cal = &r.calibration;
        let scale = cal.scale_at(centre).max(1e-6);
        let Some(c) = cal.field_to_pixel(centre) else {
            return;
        };
        let reach = (radius * scale * 1.05 + 1.5).ceil() as i64;
        let (u0, u1) = ((c.x as i64 - reach).max(0), (c.x as i64 + reach).min(w - 1));
        let (v0, v1) = ((c.y as i64 - reach).max(0), (c.y as i64 + reach).min(h - 1));
        for v in v0..=v1 {
            for u in u0..=u1 {
                let i = (v * w + u) as usize;
                let [x, y] = r.field_of_pixel[i];
                if x.is_nan() {
                    continue;
                }
                let d_px = distance(Vec2::new(x as f64, y as f64)) * scale;
                let cover = (0.5 - d_px).clamp(0.0, 1.0) as f32;
                if cover <= 0.0 {
                    continue;
                }
                let g = r.gain[i];
                for (px, c) in frame.rgb[i * 3..i * 3 + 3].iter_mut().zip(colour) {
                    let (old, new) = (*px as f32, c as f32 * g);
                    *px = (old + (new - old) * cover + 0.5) as u8;
                }
            }
        }
    }

    fn plain_paint_robot(r: &Renderer, frame: &mut CameraFrame, robot: &RobotState) {
        let pose = robot.pose;
        let (hx, hy) = (robot.frame.length() / 2.0, robot.frame.width() / 2.0);
        let ahead = unit(pose.heading);
        let left = Vec2::new(-ahead.y, ahead.x);
        let c = pose.position;
        let top = move |p: Vec2| {
            let d = p - c;
            let (x, y) = (d.dot(&ahead).abs() - hx, d.dot(&left).abs() - hy);
            x.max(y)
        };
        plain_paint(r, frame, c, hx.hypot(hy), top, r.palette.robot_top);
        let team = match robot.id.team {
            TeamColor::Blue => r.palette.blue,
            TeamColor::Yellow => r.palette.yellow,
        };
        let tr = r.markers.team_circle_diameter / 2.0;
        plain_paint(r, frame, c, tr, move |p| (p - c).norm() - tr, team);
        if r.patches_on_both_teams || robot.id.team == TeamColor::Blue {
            let patch = c + ahead * r.markers.patch_offset;
            let pr = r.markers.patch_diameter / 2.0;
            let pink = r.palette.pink;
            plain_paint(r, frame, patch, pr, move |p| (p - patch).norm() - pr, pink);
        }
    }

    #[test]
    fn frames_are_the_static_scene_painted_and_noised_with_nothing_left_behind() {
        let profile = FieldProfile::Robocup97.profile();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut renderer =
            Renderer::new(&profile, Calibration::default(), CameraNoise::default(), 9);
        for k in 0..5 {
            let state = crate::scenes::random_scene(&profile, &mut rng, k as f64 / 30.0);
            let mut reference_rng = renderer.rng.clone();
            let frame = renderer.render(&state).0;
            assert!(renderer.canvas == renderer.background, "frame {k}");
            // The plain way: paint on a fresh copy of the scene, add the noise in place.
            let mut plain = CameraFrame {
                rgb: renderer.background.clone(),
                ..frame.clone()
            };
            let mut sink = Vec::new();
            for robot in &state.robots {
                plain_paint_robot(&renderer, &mut plain, robot);
            }
            let (ball, r) = (state.ball.position, renderer.ball_radius);
            let colour = renderer.palette.ball;
            plain_paint(
                &renderer,
                &mut plain,
                ball,
                r,
                |p| (p - ball).norm() - r,
                colour,
            );
            std::mem::swap(&mut renderer.rng, &mut reference_rng);
            renderer.paint_specks(&mut plain, &mut sink);
            let n = plain.rgb.len();
            let offset = renderer
                .rng
                .random_range(0..=(renderer.noise_texture.len() - n));
            for (px, z) in plain.rgb.iter_mut().zip(&renderer.noise_texture[offset..]) {
                *px = px.saturating_add_signed(*z);
            }
            std::mem::swap(&mut renderer.rng, &mut reference_rng);
            assert!(plain == frame, "frame {k}");
            assert!(Some(&frame) == renderer.last_frame());
            assert!(frame.rgb != renderer.background);
        }
    }

    #[test]
    fn the_tiled_painter_matches_the_per_pixel_formula_everywhere() {
        let profile = FieldProfile::Robocup97.profile();
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        // The default camera, and a turned, tilted, distorted one.
        let mut turned = Calibration::default().perturbed(0.3, 1.4, 2e-4);
        turned.k1 = -0.15;
        for calibration in [Calibration::default(), turned] {
            let renderer = Renderer::new(&profile, calibration, CameraNoise::default(), 5);
            let (w, h) = (calibration.width, calibration.height);
            let blank = CameraFrame {
                t: 0.0,
                width: w,
                height: h,
                rgb: renderer.background.clone(),
            };
            let (mut fast, mut plain) = (blank.clone(), blank.clone());
            for k in 0..400 {
                // Anywhere over the image and beyond its edges, any heading and size.
                let at = Vec2::new(
                    rng.random_range(-1900.0..1900.0),
                    rng.random_range(-1300.0..1300.0),
                );
                let heading = rng.random_range(-4.0..4.0);
                let colour = [rng.random(), rng.random(), rng.random()];
                let (ahead, r) = (unit(heading), rng.random_range(0.5..120.0));
                let left = Vec2::new(-ahead.y, ahead.x);
                let (hx, hy) = (rng.random_range(1.0..90.0), rng.random_range(1.0..90.0));
                if k % 2 == 0 {
                    let disc = |p: Vec2| (p - at).norm() - r;
                    plain_paint(&renderer, &mut plain, at, r, disc, colour);
                    renderer.paint(&mut fast, Shape::Disc { centre: at, r }, colour);
                } else {
                    let top = |p: Vec2| {
                        let d = p - at;
                        let (x, y) = (d.dot(&ahead).abs() - hx, d.dot(&left).abs() - hy);
                        x.max(y)
                    };
                    plain_paint(&renderer, &mut plain, at, hx.hypot(hy), top, colour);
                    let shape = Shape::Rect {
                        centre: at,
                        ahead,
                        left,
                        hx,
                        hy,
                    };
                    renderer.paint(&mut fast, shape, colour);
                }
                assert!(fast == plain, "shape {k}");
            }
            assert!(fast != blank);
        }
    }

    #[test]
    fn four_pixels_at_once_blend_as_one_at_a_time() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let mut changed = 0;
        for k in 0..20000 {
            let px: [u8; 12] = std::array::from_fn(|_| rng.random());
            // Lit and over-lit gains (to reach the saturation), edge and full covers.
            let gains: [f32; 4] = std::array::from_fn(|_| rng.random_range(0.0..1.3));
            let colour = [rng.random(), rng.random(), rng.random()];
            let covers: [f32; 4] = std::array::from_fn(|j| match (k + j) % 5 {
                0 => 1.0,
                1 => rng.random_range(0.0..1e-3),
                2 => 0.0,
                _ => rng.random_range(0.0..1.0),
            });
            let (mut fast, mut plain) = (px, px);
            blend4(&mut fast, &gains, colour, &covers);
            blend4_portable(&mut plain, &gains, colour, &covers);
            assert_eq!(fast, plain, "{px:?} {gains:?} {colour:?} {covers:?}");
            changed += usize::from(fast != px);
        }
        assert!(changed > 10000, "{changed}");
    }
}
