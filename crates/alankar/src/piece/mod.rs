//! Pieces of jewellery: their sizes, their base solid and the surface motifs lie on.
//!
//! Uses `geom`, [`crate::surface`] and `solid`. For now: the bangle
//! with a flat cross-section.

use std::f64::consts::{PI, TAU};

use glam::DVec3;

use crate::geom::Tolerance;
use crate::mesh::Mesh;
use crate::surface::Cylinder;

mod jhumka;
mod patch;
mod pendant;
mod ring;
mod sizes;

pub(crate) use jhumka::revolve;
pub use jhumka::{torus, BellFace, Jhumka};
pub use patch::{Patch, PatchFace};
pub use pendant::{DomeFace, Loop, Pendant};
pub use ring::{ProfileArc, RaisedTop, Ring, RingFace, RingFaces};
pub use sizes::{ring_size_mm, RING_SIZES};

/// The relative error in volume (and so weight) the faceting of a piece's base may
/// add, beside the chordal tolerance: a jeweller prices by the gram.
pub(crate) const VOLUME_REL_TOL: f64 = 2.5e-4;

/// How far outside the nominal bore the faceted bore's flats sit, mm: the bore's
/// facets are tangent to a circle this much larger than nominal, so f32 rounding in
/// the file cannot make the bore undersized.
pub const BORE_MARGIN_MM: f64 = 1e-4;

/// Where the band's facet corners start, as a fraction of one facet step: an irrational
/// phase, so no motif laid on a regular grid has a vertex exactly on a facet edge (exact
/// coincidences make the boolean emit edges far below what f32 coordinates resolve).
pub(crate) const FACET_PHASE: f64 = 0.381_966_011_250_105;

/// The triangles of a grid of `n` × `m` vertices closed on itself both ways (vertex
/// (i, j) at index i·m + j): a torus, or a section revolved round the axis.
pub(crate) fn closed_grid_triangles(n: usize, m: usize) -> Vec<[u32; 3]> {
    let at = |i: usize, j: usize| ((i % n) * m + j % m) as u32;
    let mut triangles = Vec::with_capacity(2 * n * m);
    for i in 0..n {
        for j in 0..m {
            triangles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            triangles.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    triangles
}

/// The area of a regular `n`-gon over that of the circle through its corners,
/// n·sin(2π/n) / 2π: a faceted round face or bore takes this share of the circle's area
/// (its corners pushed out by 1/√ of it, it keeps the circle's area).
pub(crate) fn ngon_area_ratio(n: usize) -> f64 {
    n as f64 * (TAU / n as f64).sin() / TAU
}

/// The inner diameter in mm of an Indian bangle size "a-b": a + b/16 inches.
///
/// ```
/// assert!((alankar::piece::bangle_size_mm("2-6").unwrap() - 60.325).abs() < 1e-9);
/// ```
pub fn bangle_size_mm(size: &str) -> Option<f64> {
    let (a, b) = size.trim().split_once('-')?;
    let (a, b): (u32, u32) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
    if !(1..=3).contains(&a) || b > 15 {
        return None;
    }
    Some((a as f64 + b as f64 / 16.0) * 25.4)
}

/// The Indian bangle sizes accepted, for error messages.
pub const BANGLE_SIZES: &str =
    "\"a-b\" with a = 1..3 and b = 0..15 sixteenths of an inch, e.g. \"2-6\" (60.3 mm)";

/// A bangle: a straight band with a flat (rectangular) cross-section.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Bangle {
    /// Nominal inner diameter, mm; the faceted bore is never smaller.
    pub inner_diameter_mm: f64,
    /// Width along the wrist (z), mm.
    pub width_mm: f64,
    /// Wall thickness (radial), mm.
    pub thickness_mm: f64,
}

impl Bangle {
    /// Nominal inner radius, mm.
    pub fn inner_radius(&self) -> f64 {
        self.inner_diameter_mm / 2.0
    }

    /// Outer radius, mm.
    pub fn outer_radius(&self) -> f64 {
        self.inner_radius() + self.thickness_mm
    }

    /// The outer face, on which motifs lie.
    pub fn surface(&self) -> Cylinder {
        Cylinder {
            radius: self.outer_radius(),
            height: self.width_mm,
        }
    }

    /// The exact volume of the plain band, mm³.
    pub fn exact_volume(&self) -> f64 {
        let (r, rr) = (self.inner_radius(), self.outer_radius());
        PI * (rr * rr - r * r) * self.width_mm
    }

    /// The number of facets around: enough that the outer face (inscribed) and the bore
    /// (circumscribed about the nominal circle) stay within `tol`, and the volume within
    /// `VOLUME_REL_TOL`; a multiple of 4 so the band is symmetric about both axes.
    pub fn segments(&self, tol: Tolerance) -> usize {
        let (r, rr) = (self.inner_radius() + BORE_MARGIN_MM, self.outer_radius());
        let chordal = tol.arc_segments(rr, TAU).max({
            // Circumscribed: the corners stand r(1/cos(π/n) − 1) proud.
            let step = 2.0 * (r / (r + tol.mm())).acos();
            (TAU / step).ceil() as usize
        });
        let exact = PI * (rr * rr - self.inner_radius().powi(2));
        let area = |n: f64| 0.5 * n * rr * rr * (TAU / n).sin() - n * r * r * (PI / n).tan();
        let mut n = chordal.div_ceil(4) * 4;
        while ((area(n as f64) - exact) / exact).abs() > VOLUME_REL_TOL && n < 1 << 16 {
            n += 4;
        }
        n
    }

    /// The plain band's triangle count at `tol`, without building it.
    pub fn base_mesh_triangles(&self, tol: Tolerance) -> usize {
        8 * self.segments(tol)
    }

    /// The radius of the corners of a bore of `n` facets whose flats stand just clear of
    /// the nominal bore.
    pub fn bore_corner_radius(&self, n: usize) -> f64 {
        (self.inner_radius() + BORE_MARGIN_MM) / (PI / n as f64).cos()
    }

    /// The faceting of the band built on its face (`solid::band_relief`): the
    /// face in as few facets as the tolerance allows, its polygon enclosing the true
    /// face's area (its corners about a third of a sag outside, its flats two thirds
    /// inside, every point within the tolerance), so the weight is true without the many
    /// facets [`Bangle::segments`] needs; the bore, whose corners must stand clear of the
    /// nominal bore, in a whole multiple of the face's facets, enough to keep the weight
    /// within `VOLUME_REL_TOL`.
    pub fn face_band(&self, tol: Tolerance) -> crate::solid::Band {
        let (r, rr) = (self.inner_radius(), self.outer_radius());
        let area_scale = |n: usize| 1.0 / ngon_area_ratio(n).sqrt();
        let mut n = tol.arc_segments(rr, TAU).div_ceil(4) * 4;
        while n < 1 << 16 {
            let rf = rr * area_scale(n);
            if rf - rr <= tol.mm() && rr - rf * (PI / n as f64).cos() <= tol.mm() {
                break;
            }
            n += 4;
        }
        let section = PI * (rr * rr - r * r);
        let mut m = 1;
        while m * n < 1 << 16 {
            let nb = m * n;
            let rc = self.bore_corner_radius(nb);
            let excess = ngon_area_ratio(nb) * PI * rc * rc - PI * r * r;
            if excess <= VOLUME_REL_TOL * section && rc - r <= tol.mm() {
                break;
            }
            m += 1;
        }
        crate::solid::Band {
            face_corner_radius: rr * area_scale(n),
            bore_corner_radius: self.bore_corner_radius(m * n),
            segments: n,
            bore_segments: m * n,
            width_mm: self.width_mm,
        }
    }

    /// The plain band as a closed mesh, its axis along z from z = 0 to z = width.
    pub fn base_mesh(&self, tol: Tolerance) -> Mesh {
        let n = self.segments(tol);
        let (rr, w) = (self.outer_radius(), self.width_mm);
        let r_corner = self.bore_corner_radius(n);
        let ring = |radius: f64, z: f64| {
            (0..n).map(move |i| {
                let (s, c) = (TAU * (i as f64 + FACET_PHASE) / n as f64).sin_cos();
                DVec3::new(radius * c, radius * s, z)
            })
        };
        // Bore corners sit between the outer ones so each flat faces an outer vertex.
        let bore = |z: f64| {
            (0..n).map(move |i| {
                let (s, c) = (TAU * (i as f64 + 0.5 + FACET_PHASE) / n as f64).sin_cos();
                DVec3::new(r_corner * c, r_corner * s, z)
            })
        };
        let vertices: Vec<DVec3> = ring(rr, 0.0)
            .chain(ring(rr, w))
            .chain(bore(0.0))
            .chain(bore(w))
            .collect();
        let n32 = n as u32;
        let (ob, ot, ib, it) = (0, n32, 2 * n32, 3 * n32);
        let mut triangles = Vec::with_capacity(8 * n);
        for i in 0..n32 {
            let j = (i + 1) % n32;
            triangles.push([ob + i, ob + j, ot + j]);
            triangles.push([ob + i, ot + j, ot + i]);
            triangles.push([ib + i, it + j, ib + j]);
            triangles.push([ib + i, it + i, it + j]);
            triangles.push([ot + i, ot + j, it + j]);
            triangles.push([ot + i, it + j, it + i]);
            triangles.push([ob + i, ib + j, ob + j]);
            triangles.push([ob + i, ib + i, ib + j]);
        }
        Mesh {
            vertices,
            triangles,
        }
    }
}

/// Any piece the tool makes.
#[derive(Clone, Debug, PartialEq)]
pub enum Piece {
    /// A bangle or kada: a straight band.
    Bangle(Bangle),
    /// A finger ring: a comfort-fit band.
    Ring(Ring),
    /// A bangle or kada with a comfort, D-shape or round section: a shaped band.
    ShapedBangle(Ring),
    /// A pendant or tikka: a domed plate with a bail.
    Pendant(Pendant),
    /// An earring drop: a jhumka bell with its loop.
    Jhumka(Jhumka),
    /// A user's NURBS patch, thickened.
    Patch(Patch),
}

/// The decorated face of a piece.
#[derive(Clone, Debug, PartialEq)]
pub enum PieceSurface {
    /// A bangle's outer cylinder.
    Band(Cylinder),
    /// A ring's doubly curved outer face.
    Ring(RingFace),
    /// A pendant's domed face.
    Dome(DomeFace),
    /// A jhumka's bell.
    Bell(BellFace),
    /// A NURBS patch.
    Patch(PatchFace),
}

impl crate::surface::Surface for PieceSurface {
    fn point(&self, uv: glam::DVec2) -> DVec3 {
        match self {
            PieceSurface::Band(s) => s.point(uv),
            PieceSurface::Ring(s) => s.point(uv),
            PieceSurface::Dome(s) => s.point(uv),
            PieceSurface::Bell(s) => s.point(uv),
            PieceSurface::Patch(s) => s.point(uv),
        }
    }
    fn normal(&self, uv: glam::DVec2) -> DVec3 {
        match self {
            PieceSurface::Band(s) => s.normal(uv),
            PieceSurface::Ring(s) => s.normal(uv),
            PieceSurface::Dome(s) => s.normal(uv),
            PieceSurface::Bell(s) => s.normal(uv),
            PieceSurface::Patch(s) => s.normal(uv),
        }
    }
    fn partials(&self, uv: glam::DVec2) -> (DVec3, DVec3) {
        match self {
            PieceSurface::Band(s) => s.partials(uv),
            PieceSurface::Ring(s) => s.partials(uv),
            PieceSurface::Dome(s) => s.partials(uv),
            PieceSurface::Bell(s) => s.partials(uv),
            PieceSurface::Patch(s) => s.partials(uv),
        }
    }
    fn domain(&self) -> crate::surface::Domain {
        match self {
            PieceSurface::Band(s) => s.domain(),
            PieceSurface::Ring(s) => s.domain(),
            PieceSurface::Dome(s) => s.domain(),
            PieceSurface::Bell(s) => s.domain(),
            PieceSurface::Patch(s) => s.domain(),
        }
    }
    fn min_curvature_radius(&self) -> f64 {
        match self {
            PieceSurface::Band(s) => s.min_curvature_radius(),
            PieceSurface::Ring(s) => s.min_curvature_radius(),
            PieceSurface::Dome(s) => s.min_curvature_radius(),
            PieceSurface::Bell(s) => s.min_curvature_radius(),
            PieceSurface::Patch(s) => s.min_curvature_radius(),
        }
    }
    fn through_point(&self, uv: glam::DVec2, h: f64) -> DVec3 {
        match self {
            PieceSurface::Band(s) => s.through_point(uv, h),
            PieceSurface::Ring(s) => s.through_point(uv, h),
            PieceSurface::Dome(s) => s.through_point(uv, h),
            PieceSurface::Bell(s) => s.through_point(uv, h),
            PieceSurface::Patch(s) => s.through_point(uv, h),
        }
    }
    fn through_apex(&self, uv: glam::DVec2) -> Option<DVec3> {
        match self {
            PieceSurface::Band(s) => s.through_apex(uv),
            PieceSurface::Ring(s) => s.through_apex(uv),
            PieceSurface::Dome(s) => s.through_apex(uv),
            PieceSurface::Bell(s) => s.through_apex(uv),
            PieceSurface::Patch(s) => s.through_apex(uv),
        }
    }
    fn axis_point(&self, uv: glam::DVec2) -> Option<DVec3> {
        match self {
            PieceSurface::Band(s) => s.axis_point(uv),
            PieceSurface::Ring(s) => s.axis_point(uv),
            PieceSurface::Dome(s) => s.axis_point(uv),
            PieceSurface::Bell(s) => s.axis_point(uv),
            PieceSurface::Patch(s) => s.axis_point(uv),
        }
    }
    fn relief_centre(&self) -> Option<DVec3> {
        match self {
            PieceSurface::Band(s) => s.relief_centre(),
            PieceSurface::Ring(s) => s.relief_centre(),
            PieceSurface::Dome(s) => s.relief_centre(),
            PieceSurface::Bell(s) => s.relief_centre(),
            PieceSurface::Patch(s) => s.relief_centre(),
        }
    }
}

impl Piece {
    /// `"bangle"` or `"ring"`.
    pub fn kind(&self) -> &'static str {
        match self {
            Piece::Bangle(_) | Piece::ShapedBangle(_) => "bangle",
            Piece::Ring(_) => "ring",
            Piece::Pendant(p) if p.loops_at_ends => "plate",
            Piece::Pendant(p) if p.post_mm > 0.0 => "earring",
            Piece::Pendant(_) => "pendant",
            Piece::Jhumka(j) if j.loop_mm > 0.0 => "earring",
            Piece::Jhumka(_) => "revolved",
            Piece::Patch(_) => "nurbs",
        }
    }

    /// The bangle, when the piece is one.
    pub fn bangle(&self) -> Option<&Bangle> {
        match self {
            Piece::Bangle(b) => Some(b),
            _ => None,
        }
    }

    /// The ring, when the piece is one.
    pub fn ring(&self) -> Option<&Ring> {
        match self {
            Piece::Ring(r) | Piece::ShapedBangle(r) => Some(r),
            _ => None,
        }
    }

    /// The face motifs lie on.
    pub fn surface(&self) -> PieceSurface {
        match self {
            Piece::Bangle(b) => PieceSurface::Band(b.surface()),
            Piece::Ring(r) | Piece::ShapedBangle(r) => PieceSurface::Ring(r.surface()),
            Piece::Pendant(p) => PieceSurface::Dome(p.surface()),
            Piece::Jhumka(j) => PieceSurface::Bell(j.surface()),
            Piece::Patch(p) => PieceSurface::Patch(p.face.clone()),
        }
    }

    /// The plain piece, as the solids to union (a pendant's plate and its bail).
    pub fn base_meshes(&self, tol: Tolerance) -> Result<Vec<Mesh>, crate::solid::SolidError> {
        Ok(match self {
            Piece::Bangle(b) => vec![b.base_mesh(tol)],
            Piece::Ring(r) | Piece::ShapedBangle(r) => vec![r.base_mesh(tol)],
            Piece::Pendant(p) => {
                let mut v = vec![p.plate_mesh(tol)?];
                v.extend(p.loop_meshes(tol));
                v.extend(p.post_mesh(tol));
                v
            }
            Piece::Jhumka(j) => {
                let bell = j.bell_mesh(tol).ok_or_else(|| {
                    crate::solid::SolidError::Internal("the bell's wall folds over itself".into())
                })?;
                let mut v = vec![bell];
                v.extend(j.loop_mesh(tol));
                v
            }
            Piece::Patch(p) => vec![p.base_mesh(tol)],
        })
    }

    /// The plain piece as one mesh (for pieces that are one solid to start with).
    pub fn base_mesh(&self, tol: Tolerance) -> Mesh {
        let mut m = Mesh::default();
        for part in self.base_meshes(tol).unwrap_or_default() {
            m.append(&part);
        }
        m
    }

    /// The rim, mm, kept clear of motifs inside a pendant's outline or a patch's edges.
    pub const RIM_MM: f64 = 0.3;

    /// The rim round the face where motifs may lie, mm: [`Piece::RIM_MM`] on a piece with
    /// an outline or edges all round (a grid's cells fill what is inside it), none on a
    /// band (its edges are the sheet's).
    pub fn rim_mm(&self) -> f64 {
        match self {
            Piece::Pendant(_) | Piece::Patch(_) => Self::RIM_MM,
            _ => 0.0,
        }
    }

    /// Where motifs may lie on the sheet, when that is not the whole sheet: a pendant's
    /// outline or a patch's sheet (less a rim), in sheet millimetres.
    pub fn sheet_domain(&self) -> Option<Vec<glam::DVec2>> {
        self.sheet_outline_within(Self::RIM_MM)
    }

    /// The face's own outline on the sheet, mm, counter-clockwise: a pendant's, tikka's,
    /// plate's or stud's outline, or a patch's sheet; none for a piece that closes on
    /// itself (a band, a ring, a jhumka: its sheet's edges are its rims).
    pub fn sheet_outline(&self) -> Option<Vec<glam::DVec2>> {
        self.sheet_outline_within(0.0)
    }

    fn sheet_outline_within(&self, rim: f64) -> Option<Vec<glam::DVec2>> {
        match self {
            Piece::Pendant(p) => Some(p.face_domain(rim)),
            Piece::Patch(_) => {
                // The whole sheet, less the same rim: a patch has edges all round.
                let c = crate::surface::SheetChart::of(&self.surface());
                let (lo, hi) = (rim, glam::DVec2::new(c.mm_per_u - rim, c.mm_per_v - rim));
                Some(vec![
                    glam::DVec2::splat(lo),
                    glam::DVec2::new(hi.x, lo),
                    hi,
                    glam::DVec2::new(lo, hi.y),
                ])
            }
            _ => None,
        }
    }

    /// The plain piece's triangles.
    pub fn base_mesh_triangles(&self, tol: Tolerance) -> usize {
        match self {
            Piece::Bangle(b) => b.base_mesh_triangles(tol),
            Piece::Ring(r) | Piece::ShapedBangle(r) => r.base_mesh_triangles(tol),
            Piece::Patch(p) => p.base_mesh_triangles(tol),
            Piece::Pendant(p) => {
                let loops = p.loop_meshes(tol).into_iter().chain(p.post_mesh(tol));
                p.plate_triangles(tol).unwrap_or(0)
                    + loops.map(|m| m.triangles.len()).sum::<usize>()
            }
            Piece::Jhumka(_) => self.base_mesh(tol).triangles.len(),
        }
    }

    /// The plain piece's exact volume, mm³.
    pub fn exact_volume(&self) -> f64 {
        match self {
            Piece::Bangle(b) => b.exact_volume(),
            Piece::Ring(r) | Piece::ShapedBangle(r) => r.exact_volume(),
            Piece::Pendant(p) => p.plate_volume(),
            Piece::Jhumka(j) => j
                .section(Tolerance::default())
                .map_or(0.0, |s| Jhumka::volume_of(&s)),
            Piece::Patch(p) => p.exact_volume(),
        }
    }

    /// Nominal inner diameter, mm.
    pub fn inner_diameter_mm(&self) -> f64 {
        match self {
            Piece::Bangle(b) => b.inner_diameter_mm,
            Piece::Ring(r) | Piece::ShapedBangle(r) => r.inner_diameter_mm,
            Piece::Pendant(_) | Piece::Jhumka(_) | Piece::Patch(_) => 0.0,
        }
    }

    /// The thinnest wall of the plain piece, mm.
    pub fn wall_mm(&self) -> f64 {
        match self {
            Piece::Bangle(b) => b.thickness_mm,
            Piece::Pendant(p) => p.thickness_mm,
            Piece::Jhumka(j) => j.thickness_mm,
            Piece::Patch(p) => p.thickness_mm,
            Piece::Ring(r) | Piece::ShapedBangle(r) => {
                if r.edge_mm > 0.0 {
                    r.edge_mm.min(r.thickness_mm - r.comfort_mm)
                } else {
                    r.thickness_mm - r.comfort_mm
                }
            }
        }
    }

    /// How deep a piercing cutter reaches below the face to pass through the wall, mm.
    pub fn pierce_depth_mm(&self) -> f64 {
        match self {
            Piece::Bangle(b) => b.thickness_mm,
            // Drilled towards the axis, through the wall at mid-width and well past the
            // bore wherever the dome and the comfort curve bring them closer.
            Piece::Ring(r) | Piece::ShapedBangle(r) => {
                r.thickness_mm + r.top.rise_mm + r.comfort_mm + 0.3
            }
            Piece::Pendant(p) => p.thickness_mm + p.dome_mm + 0.1,
            Piece::Jhumka(j) => j.thickness_mm + 0.1,
            Piece::Patch(p) => p.thickness_mm + 0.1,
        }
    }
}

/// The diameter of the largest cylinder about the z axis that fits the bore of `mesh`:
/// what a bangle mandrel measures. Twice the least distance from the axis to any
/// triangle seen from above.
pub fn measured_inner_diameter(mesh: &Mesh) -> f64 {
    let dist = |a, b| crate::units::distance_to_segment(glam::DVec2::ZERO, a, b);
    (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = mesh.corners(t).map(|p| p.truncate());
            dist(a, b).min(dist(b, c)).min(dist(c, a))
        })
        .fold(f64::INFINITY, f64::min)
        * 2.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::check;

    fn band() -> Bangle {
        Bangle {
            inner_diameter_mm: bangle_size_mm("2-6").unwrap(),
            width_mm: 12.0,
            thickness_mm: 1.6,
        }
    }

    #[test]
    fn bangle_sizes_follow_sixteenths_of_an_inch() {
        for (s, mm) in [
            ("2-2", 54.0),
            ("2-4", 57.2),
            ("2-6", 60.3),
            ("2-8", 63.5),
            ("2-10", 66.7),
            ("2-12", 69.9),
            ("2-14", 73.0),
            ("3-0", 76.2),
        ] {
            assert!((bangle_size_mm(s).unwrap() - mm).abs() < 0.06, "{s}");
        }
        for bad in ["2", "2-16", "4-0", "x-2", "-2-6", ""] {
            assert!(bangle_size_mm(bad).is_none(), "{bad}");
        }
    }

    #[test]
    fn plain_band_volume_and_bore_are_exact_enough() {
        let b = band();
        let m = b.base_mesh(Tolerance::default());
        let c = check(&m.as_written());
        assert!(c.is_valid(), "{}", c.problems());
        let rel = (m.volume() - b.exact_volume()).abs() / b.exact_volume();
        assert!(rel < 1e-3, "volume off by {rel}");
        let d = measured_inner_diameter(&m.as_written());
        assert!(d >= 60.325, "bore {d} undersized");
        assert!(d <= 60.325 + 0.02, "bore {d} oversized");
        // No bore corner stands more than the tolerance beyond nominal.
        let far = m
            .vertices
            .iter()
            .map(|p| p.truncate().length())
            .filter(|r| *r < 31.0)
            .fold(0.0, f64::max);
        assert!(
            far - b.inner_radius() <= 0.01 + BORE_MARGIN_MM + 1e-9,
            "{far}"
        );
        assert_eq!(b.segments(Tolerance::default()) % 4, 0);
        assert_eq!(
            b.base_mesh_triangles(Tolerance::default()),
            m.triangles.len()
        );
    }
}

#[cfg(test)]
mod section_tests {
    use super::*;

    fn shaped(edge: f64, comfort: f64, width: f64, thickness: f64) -> Ring {
        Ring {
            inner_diameter_mm: bangle_size_mm("2-8").unwrap_or(63.5),
            width_mm: width,
            thickness_mm: thickness,
            edge_mm: edge,
            comfort_mm: comfort,
            top: RaisedTop::default(),
        }
    }

    #[test]
    fn shaped_bangles_have_their_closed_form_volumes_and_a_true_bore() {
        let tol = Tolerance::default();
        // Round: a torus of tube radius t/2 about R + t/2: 2π²·(R + t/2)·(t/2)².
        let round = shaped(3.0, 3.0, 6.0, 6.0);
        let torus = 2.0 * PI * PI * (round.inner_radius() + 3.0) * 9.0;
        assert!((round.exact_volume() - torus).abs() < 1e-9 * torus);
        for (name, r) in [
            ("round", round),
            ("comfort", shaped(1.3, 0.33, 8.0, 2.2)),
            ("d", shaped(1.3, 0.0, 8.0, 2.2)),
        ] {
            let m = r.base_mesh(tol);
            let c = crate::check::check(&m.as_written());
            assert!(c.is_valid() && c.shells == 1, "{name}: {}", c.problems());
            let rel = (m.volume() - r.exact_volume()) / r.exact_volume();
            assert!(rel.abs() < 2e-3, "{name}: volume off by {rel}");
            let d = measured_inner_diameter(&m.as_written());
            assert!(
                d >= r.inner_diameter_mm && d <= r.inner_diameter_mm + 0.02,
                "{name}: bore {d}"
            );
        }
    }

    #[test]
    fn every_indian_bangle_size_measures_at_least_its_nominal_bore() {
        for a in 1..=3u32 {
            for b in 0..16u32 {
                let size = format!("{a}-{b}");
                let d = bangle_size_mm(&size).unwrap_or(f64::NAN);
                let band = Bangle {
                    inner_diameter_mm: d,
                    width_mm: 8.0,
                    thickness_mm: 1.5,
                };
                let m = band.base_mesh(Tolerance::default()).as_written();
                let bore = measured_inner_diameter(&m);
                assert!(bore >= d && bore <= d + 0.02, "{size}: bore {bore} for {d}");
            }
        }
    }
}
