//! The pendant (and the tikka, the same piece worn on the forehead): a plate of any
//! outline — a unit, a circle, a drop — whose face rises in a dome, with a jump-ring bail
//! at its top. Motifs lie on the domed face.

use std::convert::Infallible;
use std::f64::consts::{PI, TAU};
use std::sync::{Arc, Mutex};

use glam::{DVec2, DVec3};
use rayon::prelude::*;

use crate::geom::{Outline, Tolerance};
use crate::mesh::Mesh;
use crate::solid::{extrude, triangulate, triangulate_following, SolidError};
use crate::surface::{Domain, Surface};

mod field;
pub(crate) use field::HeightField;

/// A plate's face triangulated: its points in the plate's plane and its triangles.
pub(crate) type FaceTriangulation = (Vec<DVec2>, Vec<[u32; 3]>);

/// A plate's face as it was triangulated: its points in the plate's plane, its triangles
/// (counter-clockwise), each point's height, and the triangulation they came from (the
/// outline a constraint, the points in their order), for a relief to add its outlines to.
pub(crate) struct Face {
    /// The points, plate mm.
    pub points: Vec<DVec2>,
    /// The triangles, by point.
    pub triangles: Vec<[u32; 3]>,
    /// Each point's height above the back, mm.
    pub heights: Vec<f64>,
    /// The triangulation, its vertex k the point k.
    pub cdt: crate::solid::Cdt,
}

/// The plate faces triangulated lately, by everything a triangulation depends on
/// ([`Pendant::face_key`]): reading a design counts its plain triangles and its build then
/// triangulates the same face (the dome followed to the tolerance, a twentieth of a
/// second on a large pillow pendant), so the second is the first's. A few are kept (a
/// studio builds at the file's tolerance and the preview's).
static FACES: Kept<Face> = Mutex::new(Vec::new());

/// The pillow faces' heights prepared lately ([`Pendant::field`]), by everything but the
/// tolerance: a build asks for its field for the triangulation, the lift, the packing and
/// the volume, and a pillow's tabulates its depth (a few hundredths of a second).
static FIELDS: Kept<HeightField> = Mutex::new(Vec::new());

/// Things made lately, by the key of everything they depend on.
type Kept<T> = Mutex<Vec<(Vec<u64>, Arc<T>)>>;

/// How many of each [`Kept`] thing is kept.
const KEPT: usize = 4;

/// What `kept` holds by `key`, or what `make` makes, kept there; `make`'s error as is.
fn kept_or<T, E>(
    kept: &Kept<T>,
    key: Vec<u64>,
    make: impl FnOnce() -> Result<T, E>,
) -> Result<Arc<T>, E> {
    let found = kept.lock().ok().and_then(|all| {
        all.iter()
            .find(|(k, _)| *k == key)
            .map(|(_, t)| Arc::clone(t))
    });
    if let Some(t) = found {
        return Ok(t);
    }
    let made = Arc::new(make()?);
    if let Ok(mut all) = kept.lock() {
        if all.len() >= KEPT {
            all.remove(0);
        }
        all.push((key, Arc::clone(&made)));
    }
    Ok(made)
}

/// A domed pendant plate.
#[derive(Clone, Debug, PartialEq)]
pub struct Pendant {
    /// The plate's outline, mm, centred on the origin, counter-clockwise; star-shaped about
    /// the origin.
    pub outline: Outline,
    /// Plate thickness at the rim, mm.
    pub thickness_mm: f64,
    /// How far the face rises above the rim at the centre, mm.
    pub dome_mm: f64,
    /// The bail's inner diameter, mm; none when 0.
    pub bail_mm: f64,
    /// The bail's wire thickness, mm.
    pub bail_wire_mm: f64,
    /// Loops at both ends (left and right: a plate or necklace segment) instead of one at
    /// the top.
    pub loops_at_ends: bool,
    /// A stud earring's post behind the plate's centre: its length, mm (0 for none).
    pub post_mm: f64,
    /// For an outline that is not star-shaped about its centre (a crescent, a bird), its
    /// deepest point and depth ([`Pendant::pole_of`]): the face then rises with the depth
    /// inside the outline instead of along rays. None for a star-shaped outline.
    pub pole: Option<(DVec2, f64)>,
}

/// A loop of wire on a piece, to hang it by or join it to the next part: a ring of
/// `wire_mm` round a hole of radius `hole_mm` about `centre`, square to `axis`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Loop {
    /// Its middle, mm.
    pub centre: DVec3,
    /// Its hole's axis (unit).
    pub axis: DVec3,
    /// Its hole's radius, mm.
    pub hole_mm: f64,
    /// Its wire's diameter, mm.
    pub wire_mm: f64,
}

impl Pendant {
    /// Whether every edge of the outline turns counter-clockwise about the origin: the
    /// dome is defined along rays from the centre.
    pub fn is_star_shaped(outline: &Outline) -> bool {
        let p = &outline.points;
        (0..p.len()).all(|i| p[i].perp_dot(p[(i + 1) % p.len()]) > 0.0)
    }

    /// How far straight up from `from` the outline is first met, mm.
    fn exit_up(&self, from: DVec2) -> f64 {
        let p = &self.outline.points;
        let n = p.len();
        (0..n)
            .filter_map(|i| {
                let (a, b) = (p[i] - from, p[(i + 1) % n] - from);
                // Where the edge crosses x = 0, above the start.
                if (a.x <= 0.0) == (b.x <= 0.0) {
                    return None;
                }
                let y = a.y + (b.y - a.y) * (-a.x) / (b.x - a.x);
                (y > 0.0).then_some(y)
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// The outline's radius along direction `theta`: where the ray meets the outline.
    fn radius_at(&self, theta: f64) -> f64 {
        let d = DVec2::from_angle(theta);
        let p = &self.outline.points;
        (0..p.len())
            .filter_map(|i| ray_meets(d, p[i], p[(i + 1) % p.len()]))
            .fold(f64::INFINITY, f64::min)
    }

    /// A smooth measure of how far `p` lies inside the outline, mm: with
    /// F = ∮ |p − q|⁻³ dq round the outline (in closed form on each edge), √(2/F), which
    /// is the distance near any straight stretch of outline, zero on it, and smooth
    /// everywhere inside — where the plain distance creases along the shape's spine.
    pub fn depth_at(&self, p: DVec2) -> f64 {
        HeightField::depth_of(&self.outline.points)
            .depth(p)
            .unwrap_or(0.0)
    }

    /// The deepest point inside `outline` by [`Pendant::depth_at`], and its depth: found
    /// on a 96 × 96 grid and refined by a pattern search (within 0.1% of the size).
    pub fn pole_of(outline: &Outline) -> (DVec2, f64) {
        let field = HeightField::depth_of(&outline.points);
        let (lo, hi) = outline.bounds();
        let size = hi - lo;
        let depth = |p: DVec2| field.depth_inside(p).unwrap_or(-1.0);
        let n = 96;
        // The deepest of a grid's points (their depths found in parallel), the first in
        // order where two tie.
        let grid: Vec<(DVec2, f64)> = (0..n * n)
            .into_par_iter()
            .with_min_len(n)
            .map(|c| {
                let (i, j) = (c / n, c % n);
                let p = lo
                    + size * DVec2::new((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
                (p, depth(p))
            })
            .collect();
        let mut best = (lo + 0.5 * size, -1.0);
        for (p, d) in grid {
            if d > best.1 {
                best = (p, d);
            }
        }
        let mut step = size.max_element() / n as f64;
        while step > 1e-3 * size.max_element() {
            let mut moved = false;
            for dir in [DVec2::X, DVec2::NEG_X, DVec2::Y, DVec2::NEG_Y] {
                let p = best.0 + step * dir;
                let d = depth(p);
                if d > best.1 {
                    best = (p, d);
                    moved = true;
                }
            }
            if !moved {
                step /= 2.0;
            }
        }
        best
    }

    /// The face's height above the back at `p`: the rim's thickness plus a dome — a
    /// paraboloid in the outline's own radial measure, or, for an outline that is not
    /// star-shaped, the profile s(2 − s) of its smooth depth s (as a fraction of the
    /// deepest), a pillow.
    pub fn height_at(&self, p: DVec2) -> f64 {
        self.field().height(p)
    }

    /// The face's height prepared for many queries ([`Pendant::height_at`] at each),
    /// made once for each face.
    pub(crate) fn field(&self) -> Arc<HeightField> {
        let Ok(field) = kept_or(&FIELDS, self.face_key(None), || {
            Ok::<_, Infallible>(HeightField::of(self))
        });
        field
    }

    /// The plate's bounds, mm.
    pub fn bounds(&self) -> (DVec2, DVec2) {
        self.outline.bounds()
    }

    /// The plate's volume, mm³: exact for a star-shaped outline (the rim's prism and half
    /// the dome's prism, as for a paraboloid), by quadrature of the height over a fine
    /// triangulation otherwise.
    pub fn plate_volume(&self) -> f64 {
        let area = self.outline.area();
        if self.pole.is_none() {
            return area * (self.thickness_mm + self.dome_mm / 2.0);
        }
        let (lo, hi) = self.bounds();
        let shape = vec![self.outline.points.clone()];
        let field = self.field();
        let Ok((points, tris)) = triangulate(&shape, (hi - lo).max_element() / 150.0) else {
            return f64::NAN;
        };
        // Edge-midpoint rule: exact for quadratics on each triangle.
        tris.iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| points[i as usize]);
                let mid = [(a + b) / 2.0, (b + c) / 2.0, (c + a) / 2.0];
                0.5 * (b - a).perp_dot(c - a) * mid.iter().map(|&m| field.height(m)).sum::<f64>()
                    / 3.0
            })
            .sum()
    }

    /// Where motifs may lie: the outline drawn in by `rim` mm (along rays for a
    /// star-shaped outline, by a true offset otherwise), less `lo`.
    pub fn face_domain(&self, rim: f64) -> Vec<DVec2> {
        let (lo, _) = self.bounds();
        if self.pole.is_none() {
            return self
                .outline
                .points
                .iter()
                .map(|q| {
                    let r = q.length();
                    let k = if r > rim { (r - rim) / r } else { 0.0 };
                    *q * k - lo
                })
                .collect();
        }
        use manifold_rust::cross_section::CrossSection;
        use manifold_rust::linalg::Vec2 as MVec2;
        let region = CrossSection::new(vec![self
            .outline
            .points
            .iter()
            .map(|p| MVec2::new(p.x, p.y))
            .collect()]);
        region
            .offset_with_params(-rim, 1, 2.0, 32)
            .to_polygons()
            .into_iter()
            .map(|ring| {
                ring.iter()
                    .map(|p| DVec2::new(p.x, p.y) - lo)
                    .collect::<Vec<_>>()
            })
            .max_by(|a, b| crate::geom::signed_area(a).total_cmp(&crate::geom::signed_area(b)))
            .unwrap_or_default()
    }

    /// The exact volume of a circular plate: πR²t + πR²d/2 (cylinder and paraboloid), and
    /// the bail's torus 2π²·R·r² (less the part inside the plate).
    pub fn exact_disc_volume(radius: f64, thickness: f64, dome: f64) -> f64 {
        PI * radius * radius * (thickness + dome / 2.0)
    }

    /// The domed plate, its face refined so no facet strays more than `tol` from the dome.
    pub fn plate_mesh(&self, tol: Tolerance) -> Result<Mesh, SolidError> {
        let (points, tris) = self.face_triangulation(tol)?;
        let field = self.field();
        Ok(extrude(
            &points,
            &tris,
            |p, h| DVec3::new(p.x, p.y, if h > 0.0 { field.height(p) } else { 0.0 }),
            -1.0,
            1.0,
        ))
    }

    /// The triangles [`Pendant::plate_mesh`] makes, counted without making them (a
    /// design's work estimate: its heights are most of its cost): the face and the back,
    /// and two to each edge round the outline.
    pub fn plate_triangles(&self, tol: Tolerance) -> Result<usize, SolidError> {
        let face = self.face(tol)?;
        let tris = &face.triangles;
        let directed: crate::hash::HashSet<(u32, u32)> = tris
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .collect();
        let rim = directed
            .iter()
            .filter(|&&(a, b)| !directed.contains(&(b, a)));
        Ok(2 * tris.len() + 2 * rim.count())
    }

    /// The plate's face as [`Pendant::plate_mesh`] triangulates it, in the plate's
    /// plane (counter-clockwise; each point at [`Pendant::height_at`]).
    pub fn face_triangulation(&self, tol: Tolerance) -> Result<FaceTriangulation, SolidError> {
        let face = self.face(tol)?;
        Ok((face.points.clone(), face.triangles.clone()))
    }

    /// The plate's face as [`Pendant::face_triangulation`] triangulates it, with its
    /// heights and its triangulation, made once.
    pub(crate) fn face(&self, tol: Tolerance) -> Result<Arc<Face>, SolidError> {
        kept_or(&FACES, self.face_key(Some(tol)), || {
            self.triangulate_face(tol)
        })
    }

    /// Everything the face's height, and with `tol` its triangulation at `tol`, depends
    /// on, exactly.
    fn face_key(&self, tol: Option<Tolerance>) -> Vec<u64> {
        let mut key = vec![
            tol.map_or(u64::MAX, |t| t.mm().to_bits()),
            self.thickness_mm.to_bits(),
            self.dome_mm.to_bits(),
        ];
        match self.pole {
            Some((c, depth)) => key.extend([1, c.x.to_bits(), c.y.to_bits(), depth.to_bits()]),
            None => key.push(0),
        }
        key.extend(
            self.outline
                .points
                .iter()
                .flat_map(|p| [p.x.to_bits(), p.y.to_bits()]),
        );
        key
    }

    /// The dome's curvature radius at its crown, mm: about R²/2d (R the radius of a
    /// star-shaped outline's box, or a pillow's deepest depth; d the dome), 1 m at most.
    fn crown_curvature_radius(&self) -> f64 {
        let (lo, hi) = self.bounds();
        let r = self.pole.map_or(0.5 * (hi - lo).max_element(), |(_, r)| r);
        if self.dome_mm > 0.0 {
            (r * r / (2.0 * self.dome_mm)).min(1e3)
        } else {
            1e3
        }
    }

    /// The face triangulated ([`Pendant::face`], made afresh).
    fn triangulate_face(&self, tol: Tolerance) -> Result<Face, SolidError> {
        let (lo, hi) = self.bounds();
        let span = (hi - lo).max_element();
        let max_edge = tol
            .max_edge_on_curvature(self.crown_curvature_radius())
            .min(span / 8.0);
        let shape = vec![self.outline.points.clone()];
        // The dome's height turns a crease along the ray through every corner of the
        // outline (its radial measure turns a corner there): followed to the tolerance,
        // or a motif's foot, sunk a little into the true face, floats over the facets'
        // chord across it.
        let (face, cdt) = triangulate_following(&shape, max_edge, tol.mm(), || {
            let field = self.field();
            move |p| field.height(p)
        })?;
        Ok(Face {
            points: face.points,
            triangles: face.triangles,
            heights: face.z,
            cdt,
        })
    }

    /// The loops: one at the top (its hole along x, for a chain running across the
    /// pendant), or one at each end of a plate (holes along y, for the next link); each
    /// sunk a wire's width into the plate's edge.
    pub fn loop_meshes(&self, tol: Tolerance) -> Vec<Mesh> {
        self.loops()
            .iter()
            .map(|l| {
                super::torus(
                    l.centre,
                    l.axis,
                    l.hole_mm + l.wire_mm / 2.0,
                    l.wire_mm / 2.0,
                    tol,
                )
            })
            .collect()
    }

    /// Where its loops are ([`Pendant::loop_meshes`]): what an assembly's rings pass
    /// through. A plate's two, at its right end (+x) then its left; none without a bail.
    pub fn loops(&self) -> Vec<Loop> {
        if self.bail_mm <= 0.0 {
            return Vec::new();
        }
        let hole_mm = self.bail_mm / 2.0;
        let z = self.thickness_mm / 2.0;
        let at = |centre: DVec2, axis| Loop {
            centre: DVec3::new(centre.x, centre.y, z),
            axis,
            hole_mm,
            wire_mm: self.bail_wire_mm,
        };
        if self.loops_at_ends {
            [0.0, PI]
                .iter()
                .map(|&a| {
                    let dir = DVec2::from_angle(a);
                    at(dir * (self.radius_at(a) + hole_mm), DVec3::Y)
                })
                .collect()
        } else {
            // Straight above the centre (for an outline that is not star-shaped, above
            // the centre of its largest inscribed circle): where the ray up leaves it.
            let c = self.pole.map_or(DVec2::ZERO, |(c, _)| c);
            vec![at(
                DVec2::new(c.x, c.y + self.exit_up(c) + hole_mm),
                DVec3::X,
            )]
        }
    }

    /// A stud's post's radius, mm (a 0.8 mm wire).
    pub const POST_RADIUS_MM: f64 = 0.4;

    /// Where a stud's post stands, on the sheet (mm, as [`Pendant::face_domain`]), and its
    /// radius. None without a post.
    pub fn post_on_sheet(&self) -> Option<(DVec2, f64)> {
        (self.post_mm > 0.0).then(|| {
            let c = self.pole.map_or(DVec2::ZERO, |(c, _)| c);
            (c - self.bounds().0, Self::POST_RADIUS_MM)
        })
    }

    /// A stud's post: a 0.8 mm wire standing `post_mm` behind the plate, sunk 0.3 mm into it.
    pub fn post_mesh(&self, tol: Tolerance) -> Option<Mesh> {
        if self.post_mm <= 0.0 {
            return None;
        }
        let r = Self::POST_RADIUS_MM;
        let section = [
            DVec2::new(0.0, -self.post_mm),
            DVec2::new(r, -self.post_mm),
            DVec2::new(r, 0.3),
            DVec2::new(0.0, 0.3),
        ];
        let mut post = super::revolve(&section, tol.arc_segments(r, std::f64::consts::TAU).max(12));
        // Behind the centre, or the deepest point of an outline that is not star-shaped.
        if let Some((c, _)) = self.pole {
            for v in &mut post.vertices {
                *v += c.extend(0.0);
            }
        }
        Some(post)
    }

    /// The domed face.
    pub fn surface(&self) -> DomeFace {
        let (lo, hi) = self.bounds();
        let smooth = (self.pole.is_none() && self.dome_mm > 0.0).then(|| SmoothRadius::of(self));
        DomeFace {
            pendant: self.clone(),
            field: self.field(),
            lo,
            size: hi - lo,
            smooth,
        }
    }
}

/// The outline's radius as a smooth (C¹) function of the angle: a cubic through the
/// radius at its corners' angles (and between them, no more than [`SmoothRadius::GAP`]
/// apart). A star-shaped face's height follows the polygon's own radius, which turns a
/// corner at every vertex: its normals jump across the ray through each one, and a
/// cutter's floor offset inward along them folds over itself. The face's normals are
/// taken from this radius instead, so they turn smoothly across those rays.
#[derive(Clone, Debug, PartialEq)]
struct SmoothRadius {
    /// Sample angles in [0, 2π), increasing.
    theta: Vec<f64>,
    /// The outline's radius at each.
    r: Vec<f64>,
    /// dr/dθ at each, from its two neighbours.
    slope: Vec<f64>,
}

impl SmoothRadius {
    /// The widest step between samples, radians.
    const GAP: f64 = TAU / 64.0;
    /// The narrowest: corners closer in angle than this share one sample, so the normal
    /// turns over at least this much of the angle.
    const CLOSEST: f64 = TAU / 360.0;

    fn of(pendant: &Pendant) -> Self {
        let mut corners: Vec<f64> = pendant
            .outline
            .points
            .iter()
            .map(|p| p.y.atan2(p.x).rem_euclid(TAU))
            .collect();
        corners.sort_by(f64::total_cmp);
        let mut kept: Vec<f64> = Vec::with_capacity(corners.len());
        for a in corners {
            if kept.last().is_none_or(|&b| a - b >= Self::CLOSEST) {
                kept.push(a);
            }
        }
        if kept.len() > 1 && kept[0] + TAU - kept[kept.len() - 1] < Self::CLOSEST {
            kept.pop();
        }
        let mut theta = Vec::new();
        for (i, &a) in kept.iter().enumerate() {
            let b = kept.get(i + 1).copied().unwrap_or(kept[0] + TAU);
            let steps = ((b - a) / Self::GAP).ceil().max(1.0) as usize;
            theta.extend((0..steps).map(|k| a + (b - a) * k as f64 / steps as f64));
        }
        let mut theta: Vec<f64> = theta.into_iter().map(|a| a.rem_euclid(TAU)).collect();
        theta.sort_by(f64::total_cmp);
        theta.dedup_by(|a, b| *a - *b < 1e-12);
        let r: Vec<f64> = theta.iter().map(|&a| pendant.radius_at(a)).collect();
        let n = theta.len();
        let slope = (0..n)
            .map(|i| {
                let (p, q) = ((i + n - 1) % n, (i + 1) % n);
                let h0 = (theta[i] - theta[p]).rem_euclid(TAU);
                let h1 = (theta[q] - theta[i]).rem_euclid(TAU);
                let (d0, d1) = ((r[i] - r[p]) / h0, (r[q] - r[i]) / h1);
                (d0 * h1 + d1 * h0) / (h0 + h1)
            })
            .collect();
        SmoothRadius { theta, r, slope }
    }

    /// The radius and its derivative along direction `angle`.
    fn at(&self, angle: f64) -> (f64, f64) {
        let a = angle.rem_euclid(TAU);
        let n = self.theta.len();
        // The sample at or before `a` (the last, across 2π, before the first).
        let i = self
            .theta
            .partition_point(|&t| t <= a)
            .checked_sub(1)
            .unwrap_or(n - 1);
        let j = (i + 1) % n;
        let h = (self.theta[j] - self.theta[i]).rem_euclid(TAU);
        let s = (a - self.theta[i]).rem_euclid(TAU) / h;
        let (r0, r1) = (self.r[i], self.r[j]);
        let (m0, m1) = (self.slope[i] * h, self.slope[j] * h);
        // Cubic Hermite on s ∈ [0, 1].
        let (s2, s3) = (s * s, s * s * s);
        let r = (2.0 * s3 - 3.0 * s2 + 1.0) * r0
            + (s3 - 2.0 * s2 + s) * m0
            + (-2.0 * s3 + 3.0 * s2) * r1
            + (s3 - s2) * m1;
        let dr = (6.0 * s2 - 6.0 * s) * r0
            + (3.0 * s2 - 4.0 * s + 1.0) * m0
            + (-6.0 * s2 + 6.0 * s) * r1
            + (3.0 * s2 - 2.0 * s) * m1;
        (r, dr / h)
    }
}

/// The pendant's face as S(u, v) over its bounding box: (x, y, height(x, y)).
#[derive(Clone, Debug, PartialEq)]
pub struct DomeFace {
    pendant: Pendant,
    /// Its height, prepared.
    field: Arc<HeightField>,
    lo: DVec2,
    size: DVec2,
    /// For a star-shaped dome, the radius its normals are taken from.
    smooth: Option<SmoothRadius>,
}

impl DomeFace {
    fn xy(&self, uv: DVec2) -> DVec2 {
        self.lo + uv * self.size
    }

    /// (S_u, S_v) where the height's gradient on the plate is `slope`.
    fn along(&self, slope: DVec2) -> (DVec3, DVec3) {
        let s = self.size * slope;
        (
            DVec3::new(self.size.x, 0.0, s.x),
            DVec3::new(0.0, self.size.y, s.y),
        )
    }
}

impl Surface for DomeFace {
    fn point(&self, uv: DVec2) -> DVec3 {
        let p = self.xy(uv);
        DVec3::new(p.x, p.y, self.field.height(p))
    }

    /// For a face that rises with the depth, the height and its slope from one
    /// evaluation of the depth, not one for the point and one for the normal.
    fn offset_point(&self, uv: DVec2, h: f64) -> DVec3 {
        let p = self.xy(uv);
        if self.smooth.is_none() {
            if let Some((height, slope)) = self.field.height_and_slope(p) {
                let (su, sv) = self.along(slope);
                return DVec3::new(p.x, p.y, height) + h * su.cross(sv).normalize_or_zero();
            }
        }
        self.point(uv) + h * self.normal(uv)
    }

    /// For a star-shaped dome, the normal of the dome t + d(1 − r²/R(θ)²) over the
    /// `SmoothRadius` R: within a sag's slope of the faceted face's own, and continuous.
    fn normal(&self, uv: DVec2) -> DVec3 {
        let Some(smooth) = &self.smooth else {
            let (su, sv) = self.partials(uv);
            return su.cross(sv).normalize_or_zero();
        };
        let p = self.xy(uv);
        let (r, dr) = smooth.at(p.y.atan2(p.x));
        // ∇(r²/R²) = 2p/R² − 2R′/R³ · (−y, x).
        let grad = -self.pendant.dome_mm * (2.0 * p / (r * r) - 2.0 * dr / (r * r * r) * p.perp());
        DVec3::new(-grad.x, -grad.y, 1.0).normalize()
    }

    /// For a face that rises with the depth, from the depth's gradient in closed form;
    /// by central differences for one that rises along rays.
    fn partials(&self, uv: DVec2) -> (DVec3, DVec3) {
        if let Some((_, slope)) = self.field.height_and_slope(self.xy(uv)) {
            return self.along(slope);
        }
        let h = 1e-6;
        let du =
            (self.point(uv + DVec2::new(h, 0.0)) - self.point(uv - DVec2::new(h, 0.0))) / (2.0 * h);
        let dv =
            (self.point(uv + DVec2::new(0.0, h)) - self.point(uv - DVec2::new(0.0, h))) / (2.0 * h);
        (du, dv)
    }

    fn domain(&self) -> Domain {
        Domain {
            u: (0.0, 1.0),
            v: (0.0, 1.0),
            periodic_u: false,
            periodic_v: false,
        }
    }

    fn min_curvature_radius(&self) -> f64 {
        self.pendant.crown_curvature_radius()
    }

    fn through_point(&self, uv: DVec2, h: f64) -> DVec3 {
        self.point(uv) + h * DVec3::Z
    }

    /// For a star-shaped dome, the crown's centre of curvature: the face is the graph of
    /// a height falling away from the crown, below it, so every ray up from the point
    /// meets the face once, within the dome's slope of its normal.
    fn relief_centre(&self) -> Option<DVec3> {
        self.smooth.as_ref()?;
        let top = self.pendant.thickness_mm + self.pendant.dome_mm;
        Some(DVec3::new(0.0, 0.0, top - self.min_curvature_radius()))
    }
}

#[cfg(test)]
mod tests;

/// How far along the unit direction `dir` from the origin the segment `a`–`b` is met,
/// if it is (its ends included, to a rounding).
fn ray_meets(dir: DVec2, a: DVec2, b: DVec2) -> Option<f64> {
    let e = b - a;
    let den = dir.perp_dot(e);
    if den.abs() < 1e-300 {
        return None;
    }
    // a + s·e = t·dir
    let t = a.perp_dot(e) / den;
    let s = a.perp_dot(dir) / den;
    (t > 0.0 && (-1e-12..=1.0 + 1e-12).contains(&s)).then_some(t)
}
