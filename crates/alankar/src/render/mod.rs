//! Pictures of solids without a GPU: a z-buffered rasteriser over a supersampled grid,
//! metal shaded by a studio environment seen in reflection, averaged down to the picture.
//!
//! Triangles are snapped to a fixed-point grid and filled by exact integer edge functions
//! with a top-left rule, so two triangles that share an edge share every sample along it
//! exactly once: no cracks, no double hits. Normals are per corner, averaged over the
//! neighbouring faces within a crease angle, so curved faces read smooth and motif walls
//! stay crisp. The lights are fixed to the camera, so every view is lit alike.

pub mod font;
mod image;
mod light;

pub use image::Image;
pub use light::Finish;
use light::{background, Kind, Studio, Tone};

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use crate::mesh::Mesh;

/// Where the camera looks from: an azimuth round the vertical (z) axis, 0 in front
/// (looking along +y), and an elevation above the horizontal, degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Degrees round z, counter-clockwise seen from above; 0 looks along +y.
    pub azimuth_deg: f64,
    /// Degrees above the horizontal; 90 looks straight down.
    pub elevation_deg: f64,
}

impl View {
    /// From the front (looking along +y, z up).
    pub const FRONT: View = View {
        azimuth_deg: 0.0,
        elevation_deg: 0.0,
    };
    /// From above (looking down z, y up in the picture).
    pub const TOP: View = View {
        azimuth_deg: 0.0,
        elevation_deg: 90.0,
    };
    /// Isometric: from front-right and above.
    pub const ISO: View = View {
        azimuth_deg: 45.0,
        elevation_deg: 35.264,
    };

    /// `front`, `top`, `iso`, `back`, `side` or `AZ,EL` in degrees.
    pub fn parse(s: &str) -> Result<View, String> {
        let named = match s.trim().to_ascii_lowercase().as_str() {
            "front" => Some(View::FRONT),
            "top" => Some(View::TOP),
            "iso" => Some(View::ISO),
            "back" => Some(View {
                azimuth_deg: 180.0,
                elevation_deg: 0.0,
            }),
            "side" => Some(View {
                azimuth_deg: 90.0,
                elevation_deg: 0.0,
            }),
            _ => None,
        };
        if let Some(v) = named {
            return Ok(v);
        }
        let bad = || {
            format!("view {s:?}: allowed: front, top, iso, back, side, or AZ,EL in degrees (elevation -90 to 90)")
        };
        let (a, e) = s.split_once(',').ok_or_else(bad)?;
        let (a, e): (f64, f64) = (
            a.trim().parse().map_err(|_| bad())?,
            e.trim().parse().map_err(|_| bad())?,
        );
        if !(a.is_finite() && e.is_finite() && (-90.0..=90.0).contains(&e)) {
            return Err(bad());
        }
        Ok(View {
            azimuth_deg: a,
            elevation_deg: e,
        })
    }

    /// The camera's right, up and back (towards the viewer) directions.
    fn basis(self) -> (DVec3, DVec3, DVec3) {
        let (a, e) = (
            self.azimuth_deg.to_radians(),
            self.elevation_deg.to_radians(),
        );
        let back = DVec3::new(-e.cos() * a.sin(), -e.cos() * a.cos(), e.sin());
        // Picture-up is +z, or +y looking straight down or up.
        let world_up = if e.cos() < 1e-6 {
            DVec3::new(a.sin(), a.cos(), 0.0) * e.signum()
        } else {
            DVec3::Z
        };
        let right = world_up.cross(back).normalize();
        let up = back.cross(right);
        (right, up, back)
    }
}

/// What to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Picture width, pixels.
    pub width: u32,
    /// Picture height, pixels.
    pub height: u32,
    /// The view.
    pub view: View,
    /// The finish.
    pub finish: Finish,
    /// Samples per pixel along each axis (2 = four samples a pixel).
    pub supersample: u32,
    /// Draw back faces too (for meshes that are not closed and oriented).
    pub two_sided: bool,
    /// Where the piece sits in the picture and how large.
    pub framing: Framing,
}

/// Where the piece sits in the picture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Framing {
    /// Its box, as seen, fitted to the picture with a margin.
    Fit,
    /// At a fixed scale, its box's centre moved by `pan_mm` (right and up in the picture):
    /// the same scale from every side, so a ruler drawn beside it holds as it turns.
    Scale {
        /// Picture pixels per millimetre.
        px_per_mm: f64,
        /// The shift of the box's centre, mm.
        pan_mm: [f64; 2],
    },
}

impl Framing {
    /// The scale at which a box of `diagonal_mm` fits a picture `side` pixels square from
    /// any side, with the margin [`Framing::Fit`] leaves.
    pub fn any_side(diagonal_mm: f64, side: u32) -> f64 {
        0.9 * side as f64 / diagonal_mm.max(1e-9)
    }
}

impl Options {
    /// A square picture of `size` pixels, iso view, 22k gold, four samples a pixel.
    pub fn square(size: u32) -> Self {
        Options {
            width: size,
            height: size,
            view: View::ISO,
            finish: Finish::Gold(22),
            supersample: 2,
            two_sided: false,
            framing: Framing::Fit,
        }
    }
}

/// The largest picture side, pixels.
pub const MAX_SIDE: u32 = 8192;

/// Why a picture could not be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    /// Nothing to draw.
    #[error("the mesh has no triangles to draw")]
    Empty,
    /// A size out of range.
    #[error("picture size {0} × {1}: each side must be 16 to {MAX_SIDE} pixels")]
    Size(u32, u32),
    /// Supersampling out of range.
    #[error("supersample {0}: allowed 1 to 4")]
    Supersample(u32),
    /// A vertex that is not a finite number.
    #[error("the mesh has a vertex that is not a finite number")]
    NotFinite,
    /// A fixed scale that is not a positive number, or a pan that is not finite.
    #[error("a picture's scale must be a positive number of pixels per mm and its pan finite")]
    Framing,
}

/// Sub-sample precision of the fixed-point grid: 1/256 of a sample.
const SUB: f64 = 256.0;
/// No triangle at a sample (a sample holds its triangle's index + 1, so the buffers
/// start zeroed: the allocator hands out zero pages, faulted in by the bands that use them).
const NONE: u32 = 0;

/// Draws `mesh`.
pub fn render(mesh: &Mesh, o: &Options) -> Result<Image, RenderError> {
    drawn(mesh, &[o.finish], None, o)
}

/// Draws several bodies together, each in its own finish (the metal in `o`'s, say, and
/// each stone in its gem's): they hide one another as they stand.
pub fn render_bodies(bodies: &[(&Mesh, Finish)], o: &Options) -> Result<Image, RenderError> {
    let mut all = Mesh::default();
    let mut body_of = Vec::new();
    for (k, (m, _)) in bodies.iter().enumerate() {
        all.append(m);
        body_of.extend(std::iter::repeat_n(k as u16, m.triangles.len()));
    }
    let finishes: Vec<Finish> = bodies.iter().map(|b| b.1).collect();
    drawn(&all, &finishes, Some(&body_of), o)
}

/// Draws `mesh`, triangle `t` in `finishes[body_of[t]]` (all in the first without
/// `body_of`).
fn drawn(
    mesh: &Mesh,
    finishes: &[Finish],
    body_of: Option<&[u16]>,
    o: &Options,
) -> Result<Image, RenderError> {
    checked(mesh, o)?;
    let s = o.supersample as usize;
    let (sw, sh) = (o.width as usize * s, o.height as usize * s);
    let (right, up, back) = o.view.basis();
    let (screen, scale) = projected(mesh, o, sw, sh)?;
    let body = |t: usize| body_of.map_or(0, |b| b[t] as usize);
    let crease: Vec<f64> = finishes
        .iter()
        .map(|f| f.crease_deg().to_radians().cos())
        .collect();
    let normals = corner_normals(mesh, right, up, back, |t| crease[body(t)]);
    let looks: Vec<(Vec3, Kind)> = finishes.iter().map(|f| f.base()).collect();
    let (counts, binned) = binned(mesh, &screen, sh, o.two_sided);
    let (depth, ids) = rasterised(mesh, &screen, &counts, &binned, sw, sh);
    let samples = Samples {
        mesh,
        screen: &screen,
        normals: &normals,
        depth: &depth,
        ids: &ids,
        sw,
        sh,
        two_sided: o.two_sided,
        probes: probes(scale),
        looks: &looks,
        look: body_of.unwrap_or(&[]),
    };
    Ok(Image {
        width: o.width,
        height: o.height,
        rgba: samples.shaded(o),
    })
}

/// Whether `o` can draw `mesh`: the picture's size and supersampling in range, something
/// to draw, every vertex finite.
fn checked(mesh: &Mesh, o: &Options) -> Result<(), RenderError> {
    if !(16..=MAX_SIDE).contains(&o.width) || !(16..=MAX_SIDE).contains(&o.height) {
        return Err(RenderError::Size(o.width, o.height));
    }
    if !(1..=4).contains(&o.supersample) {
        return Err(RenderError::Supersample(o.supersample));
    }
    if mesh.triangles.is_empty() {
        return Err(RenderError::Empty);
    }
    if mesh.vertices.iter().any(|p| !p.is_finite()) {
        return Err(RenderError::NotFinite);
    }
    Ok(())
}

/// Each vertex on the `sw` × `sh` sample grid as seen from `o`'s view: fixed-point x
/// right and y down, and its depth (larger is nearer); with the samples per mm.
#[allow(clippy::type_complexity)]
fn projected(
    mesh: &Mesh,
    o: &Options,
    sw: usize,
    sh: usize,
) -> Result<(Vec<(i64, i64, f32)>, f64), RenderError> {
    let s = o.supersample as usize;
    let (right, up, back) = o.view.basis();
    // The camera: the mesh's projected box fitted to the picture with a margin.
    let (lo, hi) = mesh.bounds().ok_or(RenderError::Empty)?;
    let centre = 0.5 * (lo + hi);
    let cam: Vec<DVec3> = mesh
        .vertices
        .par_iter()
        .map(|p| {
            let d = *p - centre;
            DVec3::new(d.dot(right), d.dot(up), d.dot(back))
        })
        .collect();
    let (clo, chi) = cam.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(l, h), p| (l.min(*p), h.max(*p)),
    );
    let span = (chi - clo).truncate().max(glam::DVec2::splat(1e-9));
    let (scale, mid) = match o.framing {
        Framing::Fit => (
            0.9 * (sw as f64 / span.x).min(sh as f64 / span.y),
            0.5 * (clo + chi),
        ),
        Framing::Scale { px_per_mm, pan_mm } => {
            if !(px_per_mm.is_finite() && px_per_mm > 0.0 && pan_mm.iter().all(|x| x.is_finite())) {
                return Err(RenderError::Framing);
            }
            let mid = DVec3::new(-pan_mm[0], -pan_mm[1], 0.5 * (clo.z + chi.z));
            (px_per_mm * s as f64, mid)
        }
    };
    // Fixed-point sample coordinates (x right, y down) and depth (larger is nearer).
    let screen: Vec<(i64, i64, f32)> = cam
        .par_iter()
        .map(|p| {
            let x = (p.x - mid.x) * scale + 0.5 * sw as f64;
            let y = 0.5 * sh as f64 - (p.y - mid.y) * scale;
            (
                (x * SUB).round() as i64,
                (y * SUB).round() as i64,
                ((p.z - clo.z) * scale) as f32,
            )
        })
        .collect();
    Ok((screen, scale))
}

/// Rows of samples a task rasterises at once.
const BAND: usize = 16;

/// The triangles facing the camera binned into bands of [`BAND`] rows: each band's
/// triangles are `binned[counts[band]..counts[band + 1]]`.
fn binned(
    mesh: &Mesh,
    screen: &[(i64, i64, f32)],
    sh: usize,
    two_sided: bool,
) -> (Vec<u32>, Vec<u32>) {
    let bands = sh.div_ceil(BAND);
    let spans: Vec<Option<(u32, u32)>> = mesh
        .triangles
        .par_iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| screen[i as usize]);
            let area = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
            // Counter-clockwise from outside is clockwise on a y-down screen: negative.
            if area == 0 || (area > 0 && !two_sided) {
                return None;
            }
            let y0 = a.1.min(b.1).min(c.1);
            let y1 = a.1.max(b.1).max(c.1);
            let r0 = (((y0 as f64 / SUB) - 0.5).ceil().max(0.0)) as usize;
            let r1 = (((y1 as f64 / SUB) - 0.5).floor()) as i64;
            if r1 < 0 || r0 >= sh || (r1 as usize) < r0 {
                return None;
            }
            let r1 = (r1 as usize).min(sh - 1);
            Some(((r0 / BAND) as u32, (r1 / BAND) as u32))
        })
        .collect();
    let mut counts = vec![0u32; bands + 1];
    for (b0, b1) in spans.iter().flatten() {
        for b in *b0..=*b1 {
            counts[b as usize + 1] += 1;
        }
    }
    for b in 0..bands {
        counts[b + 1] += counts[b];
    }
    let mut fill = counts.clone();
    let mut binned = vec![0u32; counts[bands] as usize];
    for (t, span) in spans.iter().enumerate() {
        if let Some((b0, b1)) = span {
            for b in *b0..=*b1 {
                binned[fill[b as usize] as usize] = t as u32;
                fill[b as usize] += 1;
            }
        }
    }
    (counts, binned)
}

/// The depth and the triangle (its index + 1, or [`NONE`]) nearest at each sample;
/// each band of rows rasterised by a task of its own.
fn rasterised(
    mesh: &Mesh,
    screen: &[(i64, i64, f32)],
    counts: &[u32],
    binned: &[u32],
    sw: usize,
    sh: usize,
) -> (Vec<f32>, Vec<u32>) {
    let mut depth = vec![0.0f32; sw * sh];
    let mut ids = vec![NONE; sw * sh];
    depth
        .par_chunks_mut(BAND * sw)
        .zip(ids.par_chunks_mut(BAND * sw))
        .enumerate()
        .for_each(|(band, (depth, ids))| {
            let row0 = band * BAND;
            let rows = depth.len() / sw;
            for &t in &binned[counts[band] as usize..counts[band + 1] as usize] {
                let tri = mesh.triangles[t as usize];
                let [a, mut b, mut c] = tri.map(|i| screen[i as usize]);
                let area = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
                if area > 0 {
                    std::mem::swap(&mut b, &mut c);
                }
                raster(a, b, c, row0, rows, sw, |x, y, z| {
                    let k = y * sw + x;
                    if ids[k] == NONE || z > depth[k] {
                        depth[k] = z;
                        ids[k] = t + 1;
                    }
                });
            }
        });
    (depth, ids)
}

/// The rasterised samples, to shade.
struct Samples<'a> {
    mesh: &'a Mesh,
    screen: &'a [(i64, i64, f32)],
    normals: &'a [Vec3],
    depth: &'a [f32],
    ids: &'a [u32],
    sw: usize,
    sh: usize,
    two_sided: bool,
    /// The occlusion's probes (see [`probes`]).
    probes: Vec<Vec<(isize, isize, f32)>>,
    /// Each body's colour and kind of surface.
    looks: &'a [(Vec3, Kind)],
    /// Each triangle's body (empty: all the first).
    look: &'a [u16],
}

/// Offsets of the occlusion's probes at `scale` samples per mm, reaching about half a
/// millimetre: eight directions at two distances, the directions turned half a step on
/// alternate pixels (so the pattern does not band).
fn probes(scale: f64) -> Vec<Vec<(isize, isize, f32)>> {
    let reach = (0.5 * scale).clamp(4.0, 48.0);
    (0..2)
        .map(|turn| {
            (0..8)
                .flat_map(|k| {
                    let angle = (k as f64 + 0.5 * turn as f64) * std::f64::consts::FRAC_PI_4;
                    [0.35 * reach, reach].map(|r| {
                        let (dx, dy) = ((r * angle.cos()).round(), (r * angle.sin()).round());
                        (dx as isize, dy as isize, r as f32)
                    })
                })
                .collect()
        })
        .collect()
}

impl Samples<'_> {
    /// The shaded normal at sample (x, y), interpolated from its triangle's corners;
    /// `None` where no triangle is.
    fn normal_at(&self, x: usize, y: usize) -> Option<Vec3> {
        let t = self.ids[y * self.sw + x];
        if t == NONE {
            return None;
        }
        let t = t - 1;
        let tri = self.mesh.triangles[t as usize];
        let p = |i: u32| {
            let q = self.screen[i as usize];
            (q.0 as f64 / SUB, q.1 as f64 / SUB)
        };
        let (a, b, c) = (p(tri[0]), p(tri[1]), p(tri[2]));
        let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
        let det = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
        let wb = ((px - a.0) * (c.1 - a.1) - (py - a.1) * (c.0 - a.0)) / det;
        let wc = ((b.0 - a.0) * (py - a.1) - (b.1 - a.1) * (px - a.0)) / det;
        let wa = 1.0 - wb - wc;
        let k = t as usize * 3;
        let normals = self.normals;
        let n = (normals[k] * wa as f32 + normals[k + 1] * wb as f32 + normals[k + 2] * wc as f32)
            .normalize_or_zero();
        Some(if n.z < 0.0 && self.two_sided { -n } else { n })
    }

    /// Ambient occlusion from the depth buffer at sample (x, y) of normal `n`: how far
    /// the surface round it rises above its own tangent plane, within about half a
    /// millimetre (so the ground beside a raised motif and the floor of an engraving
    /// darken, and flat or curved faces do not).
    fn occlusion(&self, x: usize, y: usize, n: Vec3) -> f32 {
        let (sw, sh) = (self.sw, self.sh);
        let d0 = self.depth[y * sw + x];
        let nz = n.z.max(0.25);
        let mut occ = 0.0f32;
        let mut count = 0.0f32;
        for &(dx, dy, r) in &self.probes[(x ^ y) & 1] {
            let (qx, qy) = (x as isize + dx, y as isize + dy);
            if qx < 0 || qy < 0 || qx >= sw as isize || qy >= sh as isize {
                continue;
            }
            count += 1.0;
            let q = qy as usize * sw + qx as usize;
            if self.ids[q] == NONE {
                continue;
            }
            let expected = -(n.x * dx as f32 - n.y * dy as f32) / nz;
            let excess = self.depth[q] - d0 - expected;
            if excess > 0.04 * r && excess < 3.0 * r {
                occ += (excess / r).min(1.0);
            }
        }
        if count > 0.0 {
            1.0 - 0.8 * (occ / count).min(1.0)
        } else {
            1.0
        }
    }

    /// The picture's pixels: each sample shaded in `o`'s finish under the studio's
    /// lights, each pixel the average of its samples, toned.
    fn shaded(&self, o: &Options) -> Vec<u8> {
        let looks = |t: u32| self.looks[self.look.get(t as usize - 1).map_or(0, |&b| b as usize)];
        let studio = Studio::new();
        let tone = Tone::new();
        let s = o.supersample as usize;
        let (sw, sh) = (self.sw, self.sh);
        let (w, h) = (o.width as usize, o.height as usize);
        let mut rgba = vec![0u8; w * h * 4];
        rgba.par_chunks_mut(w * 4)
            .enumerate()
            .for_each(|(py, row)| {
                for px in 0..w {
                    let (x0, y0) = (px * s, py * s);
                    // One shade per triangle a pixel's samples hit (most pixels: one); the
                    // first sample's normal serves its occlusion and its shade.
                    let mut sum = Vec3::ZERO;
                    let mut seen: [(u32, Vec3); 16] = [(NONE, Vec3::ZERO); 16];
                    let mut kinds = 0;
                    let first = self.normal_at(x0, y0);
                    let ao = first.map_or(1.0, |n| self.occlusion(x0, y0, n));
                    if let Some(n) = first {
                        let t = self.ids[y0 * sw + x0];
                        let (f0, kind) = looks(t);
                        seen[0] = (t, studio.shade(n, f0, kind) * ao);
                        kinds = 1;
                    }
                    for dy in 0..s {
                        for dx in 0..s {
                            let (x, y) = (x0 + dx, y0 + dy);
                            let t = self.ids[y * sw + x];
                            if t == NONE {
                                sum += background(y as f32 / sh as f32);
                                continue;
                            }
                            match seen[..kinds].iter().find(|(u, _)| *u == t) {
                                Some((_, c)) => sum += *c,
                                None => {
                                    let (f0, kind) = looks(t);
                                    let c = self
                                        .normal_at(x, y)
                                        .map_or(Vec3::ZERO, |n| studio.shade(n, f0, kind) * ao);
                                    seen[kinds] = (t, c);
                                    kinds += 1;
                                    sum += c;
                                }
                            }
                        }
                    }
                    let c = tone.map(sum / (s * s) as f32);
                    row[px * 4..px * 4 + 4].copy_from_slice(&[c[0], c[1], c[2], 255]);
                }
            });
        rgba
    }
}

/// Fills the samples of the triangle (a, b, c) — fixed point, clockwise on the y-down
/// screen — that fall in rows `row0..row0 + rows`, calling `hit(x, y − row0, depth)`.
/// A sample on an edge belongs to the triangle only if the edge is a top or left one,
/// so triangles sharing an edge share its samples exactly once.
fn raster(
    a: (i64, i64, f32),
    b: (i64, i64, f32),
    c: (i64, i64, f32),
    row0: usize,
    rows: usize,
    width: usize,
    mut hit: impl FnMut(usize, usize, f32),
) {
    let s = SUB as i64;
    let half = s / 2;
    let xmin = a.0.min(b.0).min(c.0);
    let xmax = a.0.max(b.0).max(c.0);
    let ymin = a.1.min(b.1).min(c.1);
    let ymax = a.1.max(b.1).max(c.1);
    // Sample centres at (k + ½) in sample units.
    let first = |v: i64| (v - half + s - 1).div_euclid(s);
    let last = |v: i64| (v - half).div_euclid(s);
    let x0 = first(xmin).max(0);
    let x1 = last(xmax).min(width as i64 - 1);
    let y0 = first(ymin).max(row0 as i64);
    let y1 = last(ymax).min((row0 + rows) as i64 - 1);
    if x0 > x1 || y0 > y1 {
        return;
    }
    // Edge function of p against edge (p0 → p1): positive inside for a clockwise
    // triangle on a y-down screen.
    let edge = |p0: (i64, i64, f32), p1: (i64, i64, f32)| {
        let (dx, dy) = (p1.0 - p0.0, p1.1 - p0.1);
        // Top edge: horizontal, going right; left edge: going up (y decreasing).
        let top_left = (dy == 0 && dx > 0) || dy < 0;
        (p0, dx, dy, if top_left { 0 } else { -1 })
    };
    let edges = [edge(b, c), edge(c, a), edge(a, b)];
    let area = ((b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)) as f64;
    let (za, zb, zc) = (a.2 as f64 / -area, b.2 as f64 / -area, c.2 as f64 / -area);
    // Each edge function (inside ≥ 0) at the row's first sample, and its step along x:
    // exact integers, so the samples a triangle takes do not depend on where it starts.
    let px0 = x0 * s + half;
    let step = edges.map(|(_, _, dy, _)| dy * s);
    for y in y0..=y1 {
        let py = y * s + half;
        let mut w = edges.map(|(p0, dx, dy, _)| dy * (px0 - p0.0) - dx * (py - p0.1));
        // A triangle is convex: once a row has left it, the rest of the row is outside.
        let mut entered = false;
        for x in x0..=x1 {
            if (0..3).all(|k| w[k] + edges[k].3 >= 0) {
                entered = true;
                let z = w[0] as f64 * za + w[1] as f64 * zb + w[2] as f64 * zc;
                hit(x as usize, (y as usize) - row0, z as f32);
            } else if entered {
                break;
            }
            for k in 0..3 {
                w[k] += step[k];
            }
        }
    }
}

/// Per-corner unit normals in camera space (right, up, back), three a triangle: the
/// area-weighted mean of the faces round the corner's vertex within the crease angle.
fn corner_normals(
    mesh: &Mesh,
    right: DVec3,
    up: DVec3,
    back: DVec3,
    crease_cos: impl Fn(usize) -> f64 + Sync,
) -> Vec<Vec3> {
    let faces: Vec<(DVec3, f64)> = mesh
        .triangles
        .par_iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
            let n = (b - a).cross(c - a);
            let len = n.length();
            (if len > 0.0 { n / len } else { DVec3::ZERO }, len)
        })
        .collect();
    let nv = mesh.vertices.len();
    let mut start = vec![0u32; nv + 1];
    for t in &mesh.triangles {
        for &v in t {
            start[v as usize + 1] += 1;
        }
    }
    for v in 0..nv {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut around = vec![0u32; start[nv] as usize];
    for (k, t) in mesh.triangles.iter().enumerate() {
        for &v in t {
            around[fill[v as usize] as usize] = k as u32;
            fill[v as usize] += 1;
        }
    }
    let to_cam = |n: DVec3| Vec3::new(n.dot(right) as f32, n.dot(up) as f32, n.dot(back) as f32);
    let mut out = vec![Vec3::ZERO; mesh.triangles.len() * 3];
    out.par_chunks_mut(3).enumerate().for_each(|(t, corners)| {
        let own = faces[t].0;
        let cos_crease = crease_cos(t);
        for (k, &v) in mesh.triangles[t].iter().enumerate() {
            let v = v as usize;
            let mut sum = DVec3::ZERO;
            for &f in &around[start[v] as usize..start[v + 1] as usize] {
                let (n, w) = faces[f as usize];
                if n.dot(own) >= cos_crease {
                    sum += n * w;
                }
            }
            let n = if sum.length_squared() > 0.0 {
                sum.normalize()
            } else {
                own
            };
            corners[k] = to_cam(n);
        }
    });
    out
}

/// A contact sheet of the mesh turned round its vertical axis: `frames` views at equal
/// steps of azimuth from `elevation_deg`, in a grid of cells `cell` pixels square.
pub fn turntable(
    mesh: &Mesh,
    finish: Finish,
    frames: u32,
    elevation_deg: f64,
    cell: u32,
) -> Result<Image, RenderError> {
    let frames = frames.clamp(1, 72);
    let cols = (frames as f64).sqrt().ceil() as u32;
    let rows = frames.div_ceil(cols);
    let mut sheet = Image::filled(cols * cell, rows * cell, [255, 255, 255]);
    for k in 0..frames {
        let o = Options {
            view: View {
                azimuth_deg: 360.0 * k as f64 / frames as f64,
                elevation_deg,
            },
            finish,
            ..Options::square(cell)
        };
        let pic = render(mesh, &o)?;
        sheet.paste(&pic, (k % cols) * cell, (k / cols) * cell);
    }
    Ok(sheet)
}

#[cfg(test)]
mod tests;
