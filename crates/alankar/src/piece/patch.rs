//! A user's own surface: a NURBS patch from a control net (evaluated by `curvo`),
//! thickened into a solid — the face is the patch, the back is the patch offset the
//! wall's thickness against its normal, and four ruled walls close it. An armlet's
//! (bajuband's) panel, a curved cuff plate, a saddle.
//!
//! The patch's parameters run over [0, 1]²; its normal is S_u × S_v, so the side motifs
//! lie on is the side the control net's rows-then-columns order turns counter-clockwise.

use curvo::prelude::{KnotVector, NurbsSurface3D};
use glam::{DVec2, DVec3};
use nalgebra::Point4;

use crate::geom::gauss_legendre;
use crate::geom::Tolerance;
use crate::mesh::Mesh;
use crate::surface::{ArcMap, Domain, Surface};

use super::FACET_PHASE;

/// The most control points along either direction.
pub(super) const MAX_CONTROL: usize = 64;

/// How much of the tightest convex radius the wall may take: the back, offset further,
/// would fold over itself at 100%.
const WALL_OF_RADIUS: f64 = 0.8;

/// The arc-length map along u (`along_u`) or v at the middle of the other direction:
/// the net's parameter as a smooth function of the arc fraction, so a grid laid evenly
/// on the sheet is evenly spaced on the piece.
fn arc_map(nurbs: &NurbsSurface3D<f64>, along_u: bool) -> ArcMap {
    ArcMap::new(|t| {
        let d = if along_u {
            nurbs.rational_derivatives(t, 0.5, 1)
        } else {
            nurbs.rational_derivatives(0.5, t, 1)
        };
        v3(if along_u { &d[1][0] } else { &d[0][1] }).length()
    })
}

/// The patch's face as S(u, v) on [0, 1]², u and v the arc fractions along its middle
/// lines, with the curvature found by sampling it.
#[derive(Clone, Debug, PartialEq)]
pub struct PatchFace {
    nurbs: NurbsSurface3D<f64>,
    /// (u, v) → the net's own parameters.
    arc: (ArcMap, ArcMap),
    /// The tightest radius of normal curvature on the face, either sign, mm.
    min_radius: f64,
    /// The tightest radius where the face is convex (curving away from its normal), mm.
    min_convex_radius: f64,
    /// The largest normal curvatures along u and v, 1/mm (for faceting).
    bend: (f64, f64),
}

/// Differential geometry at one point: the area element and the curvatures.
struct Local {
    /// |S_u × S_v|.
    area: f64,
    /// Mean curvature, 1/mm (negative where the face curves away from its normal).
    mean: f64,
    /// Gaussian curvature, 1/mm².
    gauss: f64,
    /// The normal components of S_uu, S_vv (mm per unit parameter²).
    l: f64,
    n: f64,
}

fn v3(v: &nalgebra::Vector3<f64>) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

impl PatchFace {
    /// The patch of `control` points (rows along u, each row along v), their `weights`
    /// (all 1 when none) and `degree` (u, v). The reason when the net cannot make a patch.
    pub fn new(
        control: &[Vec<DVec3>],
        weights: Option<&[Vec<f64>]>,
        degree: (usize, usize),
    ) -> Result<Self, String> {
        let rows = control.len();
        let cols = control.first().map_or(0, Vec::len);
        if !(2..=MAX_CONTROL).contains(&rows) || !(2..=MAX_CONTROL).contains(&cols) {
            return Err(format!(
                "a net of 2 to {MAX_CONTROL} rows of 2 to {MAX_CONTROL} points; this one is {rows} × {cols}"
            ));
        }
        if control.iter().any(|r| r.len() != cols) {
            return Err(format!(
                "every row needs the same number of points ({cols})"
            ));
        }
        if control.iter().flatten().any(|p| !p.is_finite()) {
            return Err("every coordinate must be a finite number of mm".into());
        }
        let (du, dv) = degree;
        if !(1..rows).contains(&du) || !(1..cols).contains(&dv) {
            return Err(format!(
                "degree [u, v] from 1 to one less than the points along each ({} and {}); given [{du}, {dv}]",
                rows - 1,
                cols - 1
            ));
        }
        let w = |i: usize, j: usize| weights.map_or(1.0, |w| w[i][j]);
        if let Some(ws) = weights {
            if ws.len() != rows || ws.iter().any(|r| r.len() != cols) {
                return Err(format!("weights must match the net: {rows} rows of {cols}"));
            }
            if ws
                .iter()
                .flatten()
                .any(|w| !(w.is_finite() && *w > 0.0 && *w <= 1e3))
            {
                return Err("every weight must be a positive number up to 1000".into());
            }
        }
        let net = (0..rows)
            .map(|i| {
                (0..cols)
                    .map(|j| {
                        let (p, w) = (control[i][j], w(i, j));
                        Point4::new(p.x * w, p.y * w, p.z * w, w)
                    })
                    .collect()
            })
            .collect();
        let mut nurbs = NurbsSurface3D::new(
            du,
            dv,
            KnotVector::uniform(rows - du + 1, du),
            KnotVector::uniform(cols - dv + 1, dv),
            net,
        );
        nurbs.remap_knots(0.0, 1.0, 0.0, 1.0);
        let arc = (arc_map(&nurbs, true), arc_map(&nurbs, false));
        let mut face = Self {
            nurbs,
            arc,
            min_radius: f64::INFINITY,
            min_convex_radius: f64::INFINITY,
            bend: (0.0, 0.0),
        };
        // Sample the face densely enough to see every span's bending.
        let (nu, nv) = ((8 * rows).min(256), (8 * cols).min(256));
        let size = face.extent();
        for i in 0..=nu {
            for j in 0..=nv {
                let uv = DVec2::new(i as f64 / nu as f64, j as f64 / nv as f64);
                let g = face
                    .local(uv)
                    .filter(|g| g.area > 1e-9 * size * size)
                    .ok_or_else(|| {
                        format!(
                            "the patch is degenerate at (u, v) = ({:.3}, {:.3}): its partials are parallel or zero there (repeated or collinear control points)",
                            uv.x, uv.y
                        )
                    })?;
                let root = (g.mean * g.mean - g.gauss).max(0.0).sqrt();
                let (k1, k2) = (g.mean - root, g.mean + root);
                face.min_radius = face.min_radius.min(1.0 / k1.abs().max(k2.abs()));
                if k1 < 0.0 {
                    face.min_convex_radius = face.min_convex_radius.min(-1.0 / k1);
                }
                face.bend.0 = face.bend.0.max(g.l.abs());
                face.bend.1 = face.bend.1.max(g.n.abs());
            }
        }
        Ok(face)
    }

    /// The diagonal of the control net's bounding box, mm.
    fn extent(&self) -> f64 {
        let pts: Vec<DVec3> = self
            .nurbs
            .dehomogenized_control_points()
            .iter()
            .flatten()
            .map(|p| DVec3::new(p.x, p.y, p.z))
            .collect();
        let lo = pts.iter().fold(DVec3::INFINITY, |a, p| a.min(*p));
        let hi = pts.iter().fold(DVec3::NEG_INFINITY, |a, p| a.max(*p));
        (hi - lo).length()
    }

    fn local(&self, uv: DVec2) -> Option<Local> {
        let d = self.nurbs.rational_derivatives(uv.x, uv.y, 2);
        let (su, sv) = (v3(&d[1][0]), v3(&d[0][1]));
        let (suu, suv, svv) = (v3(&d[2][0]), v3(&d[1][1]), v3(&d[0][2]));
        let cross = su.cross(sv);
        let area = cross.length();
        if !(area > 0.0 && area.is_finite()) {
            return None;
        }
        let normal = cross / area;
        let (e, f, g) = (su.dot(su), su.dot(sv), sv.dot(sv));
        let (l, m, n) = (suu.dot(normal), suv.dot(normal), svv.dot(normal));
        let det = e * g - f * f;
        Some(Local {
            area,
            mean: (e * n - 2.0 * f * m + g * l) / (2.0 * det),
            gauss: (l * n - m * m) / det,
            l,
            n,
        })
    }

    /// The tightest radius where the face curves away from its normal (the side the wall
    /// is thickened towards bends the other way), mm; ∞ when it nowhere does.
    pub fn min_convex_radius(&self) -> f64 {
        self.min_convex_radius
    }

    /// The thickest wall the face takes before its back folds over itself, mm.
    pub fn max_wall_mm(&self) -> f64 {
        WALL_OF_RADIUS * self.min_convex_radius
    }
}

impl PatchFace {
    /// The net's parameters of (u, v), and their derivatives.
    fn net(&self, uv: DVec2) -> (DVec2, DVec2) {
        let ((tu, du), (tv, dv)) = (self.arc.0.at(uv.x), self.arc.1.at(uv.y));
        (DVec2::new(tu, tv), DVec2::new(du, dv))
    }

    /// The point at the net's own parameters.
    fn net_point(&self, t: DVec2) -> DVec3 {
        let p = self.nurbs.point_at(t.x, t.y);
        DVec3::new(p.x, p.y, p.z)
    }

    /// The normal at the net's own parameters.
    fn net_normal(&self, t: DVec2) -> DVec3 {
        let d = self.nurbs.rational_derivatives(t.x, t.y, 1);
        v3(&d[1][0]).cross(v3(&d[0][1])).normalize_or_zero()
    }
}

impl Surface for PatchFace {
    fn point(&self, uv: DVec2) -> DVec3 {
        self.net_point(self.net(uv).0)
    }

    fn normal(&self, uv: DVec2) -> DVec3 {
        let (su, sv) = self.partials(uv);
        su.cross(sv).normalize_or_zero()
    }

    fn partials(&self, uv: DVec2) -> (DVec3, DVec3) {
        let (t, dt) = self.net(uv);
        let d = self.nurbs.rational_derivatives(t.x, t.y, 1);
        (v3(&d[1][0]) * dt.x, v3(&d[0][1]) * dt.y)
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
        self.min_radius.min(1e3)
    }
}

/// A NURBS patch thickened into a solid plate.
#[derive(Clone, Debug, PartialEq)]
pub struct Patch {
    /// The face motifs lie on.
    pub face: PatchFace,
    /// The wall, measured along the face's normal, mm.
    pub thickness_mm: f64,
}

/// Parameter stations 0, then n at an irrational phase, then 1: no motif vertex on a
/// regular grid lands on a facet row.
fn stations(n: usize) -> Vec<f64> {
    std::iter::once(0.0)
        .chain((0..n).map(|k| (k as f64 + FACET_PHASE) / n as f64))
        .chain(std::iter::once(1.0))
        .collect()
}

impl Patch {
    /// The faceting, (rows, columns) of quads: each direction's sag within a third of
    /// the tolerance, by the largest normal bending along it.
    pub fn divisions(&self, tol: Tolerance) -> (usize, usize) {
        let count = |bend: f64| {
            // A chord of parameter step Δ sags about bend·Δ²/8.
            let step = (8.0 * tol.mm() / 3.0 / bend.max(1e-12)).sqrt();
            ((1.0 / step).ceil() as usize).clamp(2, 4096)
        };
        // The back's bending grows by the wall over the convex radius.
        let grow = 1.0 / (1.0 - self.thickness_mm / self.face.min_convex_radius).max(0.2);
        (
            count(self.face.bend.0 * grow),
            count(self.face.bend.1 * grow),
        )
    }

    /// The plain piece's triangle count at `tol`.
    pub fn base_mesh_triangles(&self, tol: Tolerance) -> usize {
        let (nu, nv) = self.divisions(tol);
        let (a, b) = (nu + 1, nv + 1);
        4 * a * b + 4 * (a + b)
    }

    /// The plain piece: the face, the back offset by the wall, and the four walls.
    pub fn base_mesh(&self, tol: Tolerance) -> Mesh {
        let (nu, nv) = self.divisions(tol);
        let (us, vs) = (stations(nu), stations(nv));
        let (a, b) = (us.len(), vs.len());
        let mut vertices = Vec::with_capacity(2 * a * b);
        for back in [false, true] {
            for &u in &us {
                for &v in &vs {
                    let t = DVec2::new(u, v);
                    let h = if back { -self.thickness_mm } else { 0.0 };
                    vertices.push(self.face.net_point(t) + h * self.face.net_normal(t));
                }
            }
        }
        let at = |back: bool, i: usize, j: usize| ((back as usize) * a * b + i * b + j) as u32;
        let mut triangles = Vec::with_capacity(4 * a * b + 4 * (a + b));
        for i in 0..a - 1 {
            for j in 0..b - 1 {
                let q = |back| {
                    [
                        at(back, i, j),
                        at(back, i + 1, j),
                        at(back, i + 1, j + 1),
                        at(back, i, j + 1),
                    ]
                };
                let [p0, p1, p2, p3] = q(false);
                triangles.push([p0, p1, p2]);
                triangles.push([p0, p2, p3]);
                let [p0, p1, p2, p3] = q(true);
                triangles.push([p0, p2, p1]);
                triangles.push([p0, p3, p2]);
            }
        }
        // The rim, counter-clockwise in (u, v): each face edge p → q meets a wall quad.
        let rim: Vec<(usize, usize)> = (0..a - 1)
            .map(|i| (i, 0))
            .chain((0..b - 1).map(|j| (a - 1, j)))
            .chain((1..a).rev().map(|i| (i, b - 1)))
            .chain((1..b).rev().map(|j| (0, j)))
            .collect();
        for k in 0..rim.len() {
            let (p, q) = (rim[k], rim[(k + 1) % rim.len()]);
            let (pf, qf) = (at(false, p.0, p.1), at(false, q.0, q.1));
            let (pb, qb) = (at(true, p.0, p.1), at(true, q.0, q.1));
            triangles.push([qf, pf, pb]);
            triangles.push([qf, pb, qb]);
        }
        Mesh {
            vertices,
            triangles,
        }
    }

    /// The exact volume of the thickened patch, mm³: ∫∫ (t + t²H + t³K/3) dA over the
    /// face (the offset's area element (1 + s·k₁)(1 + s·k₂) integrated through the wall).
    pub fn exact_volume(&self) -> f64 {
        let t = self.thickness_mm;
        self.face
            .integrate(|g| t + t * t * g.mean + t * t * t * g.gauss / 3.0)
    }
}

impl PatchFace {
    /// The face's area, mm².
    pub fn area(&self) -> f64 {
        self.integrate(|_| 1.0)
    }

    /// ∫∫ f dA over the face, by 12-point Gauss–Legendre quadrature in each knot span
    /// (the face is polynomial, or rational, within a span).
    fn integrate(&self, f: impl Fn(&Local) -> f64) -> f64 {
        let spans = |knots: &KnotVector<f64>| {
            let mut k = knots.to_vec();
            k.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
            k
        };
        let (ku, kv) = (spans(self.nurbs.u_knots()), spans(self.nurbs.v_knots()));
        let rule = gauss_legendre(12);
        let mut total = 0.0;
        for su in ku.windows(2) {
            for sv in kv.windows(2) {
                let (hu, hv) = (su[1] - su[0], sv[1] - sv[0]);
                for &(x, wx) in &rule {
                    for &(y, wy) in &rule {
                        let uv = DVec2::new(su[0] + hu * x, sv[0] + hv * y);
                        if let Some(g) = self.local(uv) {
                            total += wx * wy * hu * hv * g.area * f(&g);
                        }
                    }
                }
            }
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_1_SQRT_2, PI};

    use super::*;
    use crate::check::check;

    /// A quarter of a cylinder of radius `r` about z, `len` long: the exact rational
    /// quadratic arc (weights 1, √½, 1) swept linearly along z.
    fn quarter_cylinder(r: f64, len: f64) -> (Vec<Vec<DVec3>>, Vec<Vec<f64>>) {
        let arc = [
            DVec3::new(r, 0.0, 0.0),
            DVec3::new(r, r, 0.0),
            DVec3::new(0.0, r, 0.0),
        ];
        let rows = arc
            .iter()
            .map(|p| vec![*p, *p + DVec3::new(0.0, 0.0, len)])
            .collect();
        let w = vec![vec![1.0, 1.0], vec![FRAC_1_SQRT_2; 2], vec![1.0, 1.0]];
        (rows, w)
    }

    #[test]
    fn the_rational_net_is_an_exact_cylinder_and_its_shell_has_its_closed_form_volume() {
        let (net, w) = quarter_cylinder(20.0, 15.0);
        let face = PatchFace::new(&net, Some(&w), (2, 1)).expect("a patch");
        for i in 0..=10 {
            for j in 0..=4 {
                let uv = DVec2::new(i as f64 / 10.0, j as f64 / 4.0);
                let p = face.point(uv);
                assert!((p.truncate().length() - 20.0).abs() < 1e-9, "{p}");
                // Outward: S_u runs round the arc, S_v up the axis.
                let n = face.normal(uv);
                assert!((n - p.truncate().normalize().extend(0.0)).length() < 1e-9);
            }
        }
        assert!((face.min_convex_radius() - 20.0).abs() < 1e-6);
        let patch = Patch {
            face,
            thickness_mm: 1.5,
        };
        // A quarter annulus swept 15 mm: (π/4)(R² − r²)·L.
        let closed = PI / 4.0 * (20.0f64.powi(2) - 18.5f64.powi(2)) * 15.0;
        let exact = patch.exact_volume();
        assert!(
            (exact - closed).abs() < 1e-9 * closed,
            "{exact} vs {closed}"
        );
        assert!((patch.face.area() - PI / 2.0 * 20.0 * 15.0).abs() < 1e-8);
        let tol = Tolerance::default();
        let m = patch.base_mesh(tol);
        let c = check(&m.as_written());
        assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
        assert_eq!(m.triangles.len(), patch.base_mesh_triangles(tol));
        let rel = (m.volume() - closed) / closed;
        assert!(rel.abs() < 2e-3, "faceted volume off by {rel}");
        // The facets stay within the tolerance of the cylinder: the face's triangle
        // centroids sit no deeper than tol inside it.
        let sag = (0..m.triangles.len())
            .map(|t| m.corners(t))
            .filter(|c| {
                c.iter()
                    .all(|p| (p.truncate().length() - 20.0).abs() < 1e-6)
            })
            .map(|c| 20.0 - ((c[0] + c[1] + c[2]) / 3.0).truncate().length())
            .fold(0.0, f64::max);
        assert!(sag > 0.0 && sag <= tol.mm(), "sag {sag}");
    }

    #[test]
    fn a_flat_net_is_a_plate_and_a_saddle_is_a_valid_solid() {
        let flat: Vec<Vec<DVec3>> = (0..4)
            .map(|i| {
                (0..3)
                    .map(|j| DVec3::new(10.0 * i as f64, 8.0 * j as f64, 0.0))
                    .collect()
            })
            .collect();
        let p = Patch {
            face: PatchFace::new(&flat, None, (3, 2)).expect("flat"),
            thickness_mm: 1.2,
        };
        assert!((p.exact_volume() - 30.0 * 16.0 * 1.2).abs() < 1e-9);
        assert!((p.base_mesh(Tolerance::default()).volume() - 576.0).abs() < 1e-9);
        let saddle: Vec<Vec<DVec3>> = (0..4)
            .map(|i| {
                (0..4)
                    .map(|j| {
                        let (x, y) = (10.0 * i as f64 - 15.0, 8.0 * j as f64 - 12.0);
                        DVec3::new(x, y, (x * x - y * y) / 60.0)
                    })
                    .collect()
            })
            .collect();
        let p = Patch {
            face: PatchFace::new(&saddle, None, (3, 3)).expect("saddle"),
            thickness_mm: 1.0,
        };
        let m = p.base_mesh(Tolerance::default());
        let c = check(&m.as_written());
        assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
        let rel = (m.volume() - p.exact_volume()) / p.exact_volume();
        assert!(rel.abs() < 2e-3, "{rel}");
    }

    #[test]
    fn bad_nets_are_refused_with_the_reason() {
        let row = |n: usize| {
            (0..n)
                .map(|j| DVec3::new(j as f64, 0.0, 0.0))
                .collect::<Vec<_>>()
        };
        assert!(PatchFace::new(&[row(3)], None, (1, 1))
            .unwrap_err()
            .contains("2 to 64 rows"));
        let ragged = vec![row(3), row(2)];
        assert!(PatchFace::new(&ragged, None, (1, 1))
            .unwrap_err()
            .contains("same number"));
        // Two identical rows: no area.
        let same = vec![row(3), row(3)];
        assert!(PatchFace::new(&same, None, (1, 1))
            .unwrap_err()
            .contains("degenerate"));
        let ok = vec![row(3), row(3).into_iter().map(|p| p + DVec3::Y).collect()];
        assert!(PatchFace::new(&ok, None, (2, 2))
            .unwrap_err()
            .contains("degree"));
        let w = vec![vec![1.0, -1.0, 1.0], vec![1.0; 3]];
        assert!(PatchFace::new(&ok, Some(&w), (1, 2))
            .unwrap_err()
            .contains("positive"));
        let mut nan = ok.clone();
        nan[0][0].x = f64::NAN;
        assert!(PatchFace::new(&nan, None, (1, 1))
            .unwrap_err()
            .contains("finite"));
    }
}
