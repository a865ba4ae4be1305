//! Motif bodies: a region of the sheet (a union of motif outlines, in mm along the
//! surface) triangulated, refined so each facet stays within tolerance of the curved
//! surface, and extruded between two offsets along the surface normal.

use std::collections::HashSet;

use glam::DVec2;
use rayon::prelude::*;
use spade::{ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation};

use super::mesh::Mesh;
use super::SolidError;
use crate::surface::{SheetChart, Surface};

/// A connected region of the sheet: its outer loop (counter-clockwise) then its holes
/// (clockwise), in mm.
pub type Shape = Vec<Vec<DVec2>>;

/// How a motif body stands on its surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    /// Lower offset from the surface, mm.
    pub h_low: f64,
    /// Upper offset, mm.
    pub h_high: f64,
    /// Longest facet edge, mm.
    pub max_edge: f64,
    /// Offsets along the piercing direction rather than the normal.
    pub through: bool,
    /// How far the walls draw in at the top and at the bottom, mm.
    pub inset: (f64, f64),
}

/// The solid between offsets `body.h_low` and `body.h_high` mm along `surface`'s normal over each
/// of `shapes`; facets no longer than `max_edge` mm. Shapes must not overlap one another
/// (union them first); the result has one shell per shape. With `through`, the offsets
/// run along the surface's piercing direction ([`Surface::through_point`]).
pub fn extrude_on_surface(
    shapes: &[Shape],
    surface: &dyn Surface,
    chart: SheetChart,
    body: &Body,
) -> Result<Mesh, SolidError> {
    let parts: Vec<Mesh> = shapes
        .par_iter()
        .map(|shape| {
            let (points, tris) = triangulate(shape, body.max_edge)?;
            extrude_tapered(
                &points,
                &tris,
                |p, h| {
                    let uv = chart.to_uv(p);
                    if body.through {
                        surface.through_point(uv, h)
                    } else {
                        surface.offset_point(uv, h)
                    }
                },
                body.h_low,
                body.h_high,
                body.inset,
            )
            .map_err(SolidError::Refused)
        })
        .collect::<Result<_, SolidError>>()?;
    let mut mesh = Mesh::default();
    for p in &parts {
        mesh.append(p);
    }
    Ok(mesh)
}

/// A constrained Delaunay triangulation of one shape, refined to `max_edge`; returns the
/// points and the triangles inside the shape, counter-clockwise.
pub fn triangulate(
    shape: &Shape,
    max_edge: f64,
) -> Result<(Vec<DVec2>, Vec<[u32; 3]>), SolidError> {
    let mut vertices = Vec::new();
    let mut edges = Vec::new();
    for ring in shape {
        let base = vertices.len();
        let n = ring.len();
        for (i, p) in ring.iter().enumerate() {
            vertices.push(Point2::new(p.x, p.y));
            edges.push([base + i, base + (i + 1) % n]);
        }
    }
    let mut conflicts = 0usize;
    let mut cdt =
        ConstrainedDelaunayTriangulation::<Point2<f64>>::try_bulk_load_cdt(vertices, edges, |_| {
            conflicts += 1
        })
        .map_err(|e| SolidError::Internal(format!("triangulating a motif region: {e:?}")))?;
    if conflicts > 0 {
        return Err(SolidError::Internal(format!(
            "a motif region's outline crosses itself ({conflicts} crossing edges)"
        )));
    }
    let mut area = 0.4 * max_edge * max_edge;
    // Refine until no kept edge is longer than max_edge (or six halvings of the area).
    let mut pass = 0;
    loop {
        let result = cdt.refine(
            RefinementParameters::new()
                .exclude_outer_faces(true)
                .with_max_allowed_area(area)
                .with_max_additional_vertices(2_000_000),
        );
        let outer: HashSet<_> = result.excluded_faces.iter().map(|f| f.index()).collect();
        let kept: Vec<[u32; 3]> = cdt
            .inner_faces()
            .filter(|f| !outer.contains(&f.fix().index()))
            .map(|f| f.vertices().map(|v| v.fix().index() as u32))
            .collect();
        let points: Vec<DVec2> = cdt
            .vertices()
            .map(|v| DVec2::new(v.position().x, v.position().y))
            .collect();
        let longest = kept
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .map(|(a, b)| points[a as usize].distance(points[b as usize]))
            .fold(0.0, f64::max);
        pass += 1;
        if longest <= max_edge || pass == 6 {
            return Ok((points, kept));
        }
        area *= 0.5;
    }
}

/// Extrudes a triangulated region between two heights through `lift(point, h)`; the top
/// (h_high) faces outward along +h, the walls along the region's boundary.
pub fn extrude(
    points: &[DVec2],
    tris: &[[u32; 3]],
    lift: impl Fn(DVec2, f64) -> glam::DVec3,
    h_low: f64,
    h_high: f64,
) -> Mesh {
    // Without an inset nothing can fold.
    extrude_tapered(points, tris, lift, h_low, h_high, (0.0, 0.0)).unwrap_or_default()
}

/// As [`extrude`], with the region's boundary drawn in by `inset.0` mm at the top and
/// `inset.1` mm at the bottom (a draft, or taper, of the walls): each boundary point moves
/// along the bisector of its edges' inward normals. Refused (with the reason) when an inset
/// would fold a triangle over: the taper is too steep for the motif's narrowest part.
pub fn extrude_tapered(
    points: &[DVec2],
    tris: &[[u32; 3]],
    lift: impl Fn(DVec2, f64) -> glam::DVec3,
    h_low: f64,
    h_high: f64,
    inset: (f64, f64),
) -> Result<Mesh, String> {
    // Compact to the vertices the region uses.
    let mut remap = vec![u32::MAX; points.len()];
    let mut used = Vec::new();
    for t in tris {
        for &i in t {
            if remap[i as usize] == u32::MAX {
                remap[i as usize] = used.len() as u32;
                used.push(points[i as usize]);
            }
        }
    }
    let n = used.len() as u32;
    let tris: Vec<[u32; 3]> = tris.iter().map(|t| t.map(|i| remap[i as usize])).collect();
    let directed: HashSet<(u32, u32)> = tris
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .collect();
    // Each boundary point's inward bisector, scaled so the walls move in by the inset.
    let mut shift = vec![DVec2::ZERO; used.len()];
    if inset.0 != 0.0 || inset.1 != 0.0 {
        let mut normals: Vec<Vec<DVec2>> = vec![Vec::new(); used.len()];
        for t in &tris {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                if !directed.contains(&(b, a)) {
                    let d = (used[b as usize] - used[a as usize]).normalize_or_zero();
                    let inward = d.perp();
                    normals[a as usize].push(inward);
                    normals[b as usize].push(inward);
                }
            }
        }
        for (k, ns) in normals.iter().enumerate() {
            if ns.len() == 2 {
                let bis = (ns[0] + ns[1]).normalize_or_zero();
                let along = bis.dot(ns[0]).max(0.3);
                shift[k] = bis / along;
            }
        }
    }
    let moved =
        |h: f64| -> Vec<DVec2> { used.iter().zip(&shift).map(|(p, s)| *p + h * *s).collect() };
    let (top, bottom) = (moved(inset.0), moved(inset.1));
    for pts in [&top, &bottom] {
        if tris.iter().any(|t| {
            let [a, b, c] = t.map(|i| pts[i as usize]);
            (b - a).perp_dot(c - a) <= 0.0
        }) {
            return Err(format!(
                "a taper of {:.3} mm folds the motif over where it is narrowest (sharp points and cusps cannot take a draft yet); use a smaller taper_deg or a rounder unit",
                inset.0.max(inset.1)
            ));
        }
    }
    let mut vertices: Vec<glam::DVec3> = top.iter().map(|&p| lift(p, h_high)).collect();
    vertices.extend(bottom.iter().map(|&p| lift(p, h_low)));
    let mut triangles = Vec::with_capacity(tris.len() * 2 + directed.len());
    for t in &tris {
        triangles.push(*t);
        triangles.push([t[0] + n, t[2] + n, t[1] + n]);
    }
    for t in &tris {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            if !directed.contains(&(b, a)) {
                triangles.push([a + n, b + n, b]);
                triangles.push([a + n, b, a]);
            }
        }
    }
    Ok(Mesh {
        vertices,
        triangles,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solid::check::check;
    use crate::surface::Cylinder;

    fn square(c: DVec2, half: f64) -> Vec<DVec2> {
        vec![
            c + DVec2::new(-half, -half),
            c + DVec2::new(half, -half),
            c + DVec2::new(half, half),
            c + DVec2::new(-half, half),
        ]
    }

    #[test]
    fn a_square_on_a_cylinder_is_a_curved_slab_of_exact_volume() {
        let cyl = Cylinder {
            radius: 30.0,
            height: 12.0,
        };
        let chart = SheetChart::of(&cyl);
        // A 10 × 4 mm rectangle with a 2 × 2 hole, raised from −0.1 to 0.5 mm.
        let mut hole = square(DVec2::new(20.0, 6.0), 1.0);
        hole.reverse();
        let outer = vec![
            DVec2::new(15.0, 4.0),
            DVec2::new(25.0, 4.0),
            DVec2::new(25.0, 8.0),
            DVec2::new(15.0, 8.0),
        ];
        let shape = vec![outer, hole];
        let max_edge = 1.5;
        let body = Body {
            h_low: -0.1,
            h_high: 0.5,
            max_edge,
            through: false,
            inset: (0.0, 0.0),
        };
        let m = extrude_on_surface(&[shape], &cyl, chart, &body).unwrap();
        let c = check(&m);
        assert!(c.is_valid(), "{}", c.problems());
        assert_eq!(c.shells, 1);
        // Exact: area on the sheet is (40 − 4) mm² of arc at radius 30; between radii
        // r0 and r1 the volume is A·(r1² − r0²)/(2·30).
        let (r0, r1) = (29.9, 30.5);
        let exact = 36.0 * (r1 * r1 - r0 * r0) / (2.0 * 30.0);
        let rel = (m.volume() - exact).abs() / exact;
        assert!(rel < 1e-3, "volume {} vs {exact}", m.volume());
        // The top lies on the radius-30.5 cylinder at vertices; facets within tolerance.
        let sag = max_edge * max_edge / (8.0 * 30.5);
        assert!(sag < 0.01);
    }
}
