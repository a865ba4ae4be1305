//! Motif bodies: a region of the sheet (a union of motif outlines, in mm along the
//! surface) triangulated, refined so each facet stays within tolerance of the curved
//! surface, and extruded between two offsets along the surface normal.

use crate::hash::HashSet;

use glam::{DVec2, DVec3};
use rayon::prelude::*;
use spade::{ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation};

use super::draft::drafted;
use super::SolidError;
use crate::mesh::Mesh;
use crate::surface::{SheetChart, Surface};

/// A connected region of the sheet: its outer loop (counter-clockwise) then its holes
/// (clockwise), in mm.
pub(crate) type Shape = Vec<Vec<DVec2>>;

/// How a motif body stands on its surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Body {
    /// Lower offset from the surface, mm.
    pub h_low: f64,
    /// Upper offset, mm.
    pub h_high: f64,
    /// Longest facet edge, mm.
    pub max_edge: f64,
    /// Offsets along the piercing direction rather than the normal.
    pub through: bool,
    /// How far the walls draw in at the top and at the bottom, mm (one of them).
    pub inset: (f64, f64),
    /// How far a drafted wall may stray from its true slope, mm.
    pub tolerance: f64,
}

/// The solid between offsets `body.h_low` and `body.h_high` mm along `surface`'s normal over each
/// of `shapes`; facets no longer than `max_edge` mm. Shapes must not overlap one another
/// (union them first); the result has one shell per shape. With `through`, the offsets
/// run along the surface's piercing direction ([`Surface::through_point`]). With an
/// inset, the walls are drafted ([`drafted`]). (The build uses [`extrude_parts`].)
#[cfg(test)]
pub(crate) fn extrude_on_surface(
    shapes: &[Shape],
    surface: &dyn Surface,
    chart: SheetChart,
    body: &Body,
) -> Result<Mesh, SolidError> {
    let mut mesh = Mesh::default();
    for p in &extrude_parts(shapes, surface, chart, body)? {
        mesh.append(p);
    }
    Ok(mesh)
}

/// As [`extrude_on_surface`], in parts that are each a valid solid to union: the shapes
/// whose walls run along the surface's own directions — its normals, or rays from its
/// [`Surface::relief_centre`] — together (one continuous field, so neighbours' walls
/// never cross), then each shape cut or raised along its own [`Rays`] alone (its field
/// is its own, and a neighbour's walls may lean across its gap).
pub(crate) fn extrude_parts(
    shapes: &[Shape],
    surface: &dyn Surface,
    chart: SheetChart,
    body: &Body,
) -> Result<Vec<Mesh>, SolidError> {
    let sharp = sharp_angle(surface, body.h_high - body.h_low);
    let parts: Vec<(bool, Mesh)> = shapes
        .par_iter()
        .map(|shape| {
            let span = (body.h_low, body.h_high);
            let way = Lift::of(shape, surface, chart, body.through, sharp, span);
            let own = way.own_rays();
            let lift = |p: DVec2, h: f64| way.point(surface, chart, p, h);
            let (points, tris) = match body.inset {
                // The draft runs the body's whole height, from the outline at the
                // buried (or, for a cutter, the raised) end to the inset face at the
                // other, so the rim never lies on the piece's face.
                (top, _) if top > 0.0 => {
                    let span = (body.h_low, body.h_high);
                    let d = drafted(shape, top, span, body.max_edge, body.tolerance)?;
                    let low = vec![body.h_low; d.points.len()];
                    let m = extrude_heights(&d.points, &d.triangles, lift, &low, &d.z);
                    return Ok((own, m));
                }
                (_, bottom) if bottom > 0.0 => {
                    let span = (body.h_high, body.h_low);
                    let d = drafted(shape, bottom, span, body.max_edge, body.tolerance)?;
                    let high = vec![body.h_high; d.points.len()];
                    let m = extrude_heights(&d.points, &d.triangles, lift, &d.z, &high);
                    return Ok((own, m));
                }
                _ => triangulate(shape, body.max_edge)?,
            };
            Ok((own, extrude(&points, &tris, lift, body.h_low, body.h_high)))
        })
        .collect::<Result<_, SolidError>>()?;
    let mut together = Mesh::default();
    let mut alone = Vec::new();
    for (own, m) in parts {
        if own {
            alone.push(m);
        } else {
            together.append(&m);
        }
    }
    let mut out = Vec::with_capacity(alone.len() + 1);
    if !together.triangles.is_empty() {
        out.push(together);
    }
    out.extend(apart(alone, 0.1));
    Ok(out)
}

/// As [`extrude_parts`], for a region that wraps round a closed sheet, cut into two
/// halves that meet edge to edge ([`crate::sheet::wrapped_halves`], `half` being half the
/// sheet's period): the shapes that touch a cut are triangulated with the same points on
/// both sides of it (every cut edge split at both sides' points, no edge split by the
/// refinement), joined there into one triangulation of the wrapped region, and raised
/// along the surface's own directions in one body with no wall at the cuts. The other
/// shapes are extruded as [`extrude_parts`] does.
pub(crate) fn extrude_wrapped(
    halves: &[Vec<Shape>; 2],
    half: f64,
    surface: &dyn Surface,
    chart: SheetChart,
    body: &Body,
) -> Result<Vec<Mesh>, SolidError> {
    // Which cut a point lies on: 0 for x = 0, 1 for x = ±half (one line round the piece).
    let line = |p: DVec2| {
        if p.x == 0.0 {
            Some(0)
        } else if p.x.abs() == half {
            Some(1)
        } else {
            None
        }
    };
    let (cut, rest): (Vec<&Shape>, Vec<&Shape>) = halves
        .iter()
        .flatten()
        .partition(|s| s.iter().flatten().any(|p| line(*p).is_some()));
    let rest: Vec<Shape> = rest.into_iter().cloned().collect();
    let mut out = extrude_parts(&rest, surface, chart, body)?;
    if cut.is_empty() {
        return Ok(out);
    }
    // Every y either side has on each cut.
    let mut ys: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    for p in cut.iter().copied().flatten().flatten() {
        if let Some(k) = line(*p) {
            ys[k].push(p.y);
        }
    }
    for y in &mut ys {
        y.sort_by(f64::total_cmp);
        y.dedup();
    }
    let max_edge = body.max_edge;
    // A segment's points after its start, no more than max_edge apart, taken from its
    // lower end so both sides of a cut compute the same ones.
    let split = |a: DVec2, b: DVec2, out: &mut Vec<DVec2>| {
        let (lo, hi) = if a.y <= b.y { (a, b) } else { (b, a) };
        let n = (lo.distance(hi) / max_edge).ceil().max(1.0) as usize;
        let mut pts: Vec<DVec2> = (1..n)
            .map(|k| lo + (hi - lo) * (k as f64 / n as f64))
            .collect();
        if a.y > b.y {
            pts.reverse();
        }
        out.extend(pts);
        out.push(b);
    };
    let mut points: Vec<DVec2> = Vec::new();
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut on_cut: crate::hash::HashMap<(usize, u64), u32> = Default::default();
    for shape in cut {
        let rings: Shape = shape
            .iter()
            .map(|ring| {
                let mut r = Vec::with_capacity(ring.len());
                for (i, &a) in ring.iter().enumerate() {
                    let b = ring[(i + 1) % ring.len()];
                    r.push(a);
                    let along = line(a).filter(|&k| line(b) == Some(k) && a.x == b.x);
                    let Some(k) = along else {
                        split(a, b, &mut r);
                        r.pop();
                        continue;
                    };
                    // Along a cut: through every point either side has on it.
                    let (lo, hi) = (a.y.min(b.y), a.y.max(b.y));
                    let mut stops: Vec<DVec2> = ys[k]
                        .iter()
                        .filter(|&&y| y > lo && y < hi)
                        .map(|&y| DVec2::new(a.x, y))
                        .collect();
                    if a.y > b.y {
                        stops.reverse();
                    }
                    stops.push(b);
                    let mut from = a;
                    for s in stops {
                        split(from, s, &mut r);
                        from = s;
                    }
                    r.pop();
                }
                r
            })
            .collect();
        let (cdt, tris) = refined(&rings, max_edge, true)?;
        let local = positions(&cdt);
        let index: Vec<u32> = local
            .iter()
            .map(|&p| {
                let mut add = || {
                    points.push(p);
                    points.len() as u32 - 1
                };
                match line(p) {
                    Some(k) => *on_cut.entry((k, p.y.to_bits())).or_insert_with(add),
                    None => add(),
                }
            })
            .collect();
        triangles.extend(tris.iter().map(|t| t.map(|i| index[i as usize])));
    }
    // A piercing from the one apex at the region's middle (a ring's axis: every ray from
    // it lies in its point's meridian plane, so the cut walls still meet); relief along
    // the normals.
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.y), b.max(p.y))
        });
    let middle = chart.to_uv(DVec2::new(0.0, 0.5 * (lo + hi)));
    let way = match surface.through_apex(middle).filter(|_| body.through) {
        Some(o) => Lift {
            rays: Some(Rays::From(o, 1.0)),
            through: true,
            shared: true,
        },
        None => Lift::plain(body.through),
    };
    let period = 2.0 * half;
    let lift =
        |p: DVec2, h: f64| way.point(surface, chart, DVec2::new(p.x.rem_euclid(period), p.y), h);
    out.push(extrude(&points, &triangles, lift, body.h_low, body.h_high));
    Ok(out)
}

/// Whether a body between offsets `span` mm may reach near where `surface`'s normals
/// meet somewhere ([`FOCUS`] of its tightest radius of curvature).
pub(crate) fn near_focus(surface: &dyn Surface, span: (f64, f64)) -> bool {
    (-span.0).max(span.1) > FOCUS * surface.min_curvature_radius()
}

/// Whether any of `shapes` has a tip or notch sharper than per-point directions keep
/// apart for a body between offsets `span` mm on `surface` ([`sharp_angle`]): its walls
/// may cross where it cannot take rays of its own (joined round the piece), or where its
/// own rays do not hold it (a draft's ridge).
pub(crate) fn has_sharp_tips<'a>(
    shapes: impl IntoIterator<Item = &'a Shape>,
    surface: &dyn Surface,
    span: (f64, f64),
) -> bool {
    let sharp = sharp_angle(surface, span.1 - span.0);
    shapes.into_iter().any(|s| has_sharp_corner(s, sharp))
}

/// A tip or notch sharper than this many radians has its walls along its own [`Rays`]
/// on `surface` for a body `height` mm tall: the twist of per-point directions grows
/// with the height over the surface's radius of curvature (8× that, at most 30°).
pub(super) fn sharp_angle(surface: &dyn Surface, height: f64) -> f64 {
    (8.0 * height / surface.min_curvature_radius().max(1e-3)).min(SHARP)
}

/// How one shape's points are lifted off the surface: along the surface's own normals
/// (or piercing directions), or along the shape's own [`Rays`].
pub(super) struct Lift {
    rays: Option<Rays>,
    through: bool,
    /// The rays are the surface's own ([`Surface::relief_centre`]), shared by every shape.
    shared: bool,
}

impl Lift {
    /// The lift for `shape` between offsets `span` (see [`Rays::of`]).
    pub(super) fn of(
        shape: &Shape,
        surface: &dyn Surface,
        chart: SheetChart,
        through: bool,
        sharp: f64,
        span: (f64, f64),
    ) -> Self {
        if let Some(o) = surface.relief_centre().filter(|_| !through) {
            return Lift {
                rays: Some(Rays::From(o, 1.0)),
                through,
                shared: true,
            };
        }
        Lift {
            rays: Rays::of(shape, surface, chart, through, sharp, span),
            through,
            shared: false,
        }
    }

    /// Along the surface's own normals (or piercing directions), whatever the shape.
    fn plain(through: bool) -> Self {
        Lift {
            rays: None,
            through,
            shared: false,
        }
    }

    /// Whether the shape's walls run along rays of its own.
    pub(super) fn own_rays(&self) -> bool {
        self.rays.is_some() && !self.shared
    }

    /// Sheet point `p` (mm) lifted `h` mm off `surface`.
    pub(super) fn point(
        &self,
        surface: &dyn Surface,
        chart: SheetChart,
        p: DVec2,
        h: f64,
    ) -> DVec3 {
        let uv = chart.to_uv(p);
        match (&self.rays, self.through) {
            (None, true) => surface.through_point(uv, h),
            (None, false) => surface.offset_point(uv, h),
            (Some(r), through) => {
                let q = surface.point(uv);
                let own = if through {
                    (surface.through_point(uv, 1.0) - q).normalize_or(DVec3::Z)
                } else {
                    surface.normal(uv)
                };
                r.point(q, own, h)
            }
        }
    }
}

/// `bodies` gathered into as few meshes as keep every two bodies in one mesh more than
/// `gap` mm apart by their boxes: such bodies cannot touch, so each mesh is still a valid
/// solid, and the kernel unions a handful of meshes rather than one per shape.
fn apart(bodies: Vec<Mesh>, gap: f64) -> Vec<Mesh> {
    type Box3 = (DVec3, DVec3);
    let mut groups: Vec<(Mesh, Vec<Box3>)> = Vec::new();
    for body in bodies {
        let Some((lo, hi)) = body.bounds() else {
            continue;
        };
        let (lo, hi) = (lo - DVec3::splat(gap), hi + DVec3::splat(gap));
        let clear = |boxes: &[Box3]| {
            boxes
                .iter()
                .all(|(a, b)| hi.cmplt(*a).any() || lo.cmpgt(*b).any())
        };
        match groups.iter_mut().find(|(_, boxes)| clear(boxes)) {
            Some((mesh, boxes)) => {
                mesh.append(&body);
                boxes.push((lo, hi));
            }
            None => groups.push((body, vec![(lo, hi)])),
        }
    }
    groups.into_iter().map(|(m, _)| m).collect()
}

/// Where one shape's walls run when per-point directions could let them cross: along
/// rays from one point (`sign` −1 when the point lies outside, above a hollow face), or
/// along one direction. Two rays from a point, or two parallel lines, span a plane, so
/// every wall facet lies flat; per-point directions twist each facet a little, enough for
/// the two sides of a sharp tip to cross.
enum Rays {
    From(DVec3, f64),
    Along(DVec3),
}

/// How wide a shape may be for its own [`Rays`] from its centre of mean curvature, as its
/// half-diagonal over that centre's distance; wider shapes take rays from the surface's
/// axis ([`Surface::axis_point`]) where it has one.
const WIDE: f64 = 0.1;

/// How deep a body may reach towards where its surface's normals meet, as a share of
/// that distance (the radius of curvature), before its walls run parallel ([`Rays`]):
/// normals that nearly meet inside the body would bring its walls together, and cross.
const FOCUS: f64 = 0.5;

/// A tip or notch sharper than this (radians) has its shape's walls along [`Rays`], or
/// less where the surface bends gently for the body's height ([`extrude_parts`]).
const SHARP: f64 = 30.0 * std::f64::consts::PI / 180.0;

impl Rays {
    /// The rays for `shape` between offsets `span`: a piercing from the apex its surface
    /// gives, if any; a body that reaches near where the normals at its centre meet
    /// ([`FOCUS`]: a cut through a bell's top, thick for its bend) along the direction
    /// there, as a drill goes; a shape with a sharp tip or notch from the centre of its
    /// surface's mean curvature at the shape's centre (along the normal there on a flat
    /// face); otherwise none.
    fn of(
        shape: &Shape,
        surface: &dyn Surface,
        chart: SheetChart,
        through: bool,
        sharp: f64,
        span: (f64, f64),
    ) -> Option<Self> {
        let (lo, hi) = shape
            .first()?
            .iter()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(a, b), p| {
                (a.min(*p), b.max(*p))
            });
        let centre = 0.5 * (lo + hi);
        let uv = chart.to_uv(centre);
        if let Some(o) = surface.through_apex(uv).filter(|_| through) {
            return Some(Rays::From(o, 1.0));
        }
        let (p, n) = (surface.point(uv), surface.normal(uv));
        // Normal curvature along each sheet axis, by a 0.1 mm step: positive where the
        // normals spread outward (a convex face).
        let bend = |step: DVec2| {
            let q = chart.to_uv(centre + step);
            let d = surface.point(q) - p;
            (surface.normal(q) - n).dot(d) / d.length_squared().max(1e-18)
        };
        let (across, along) = (bend(DVec2::new(0.1, 0.0)), bend(DVec2::new(0.0, 0.1)));
        // Normals meet inside a convex face (below it) and outside a hollow one.
        let (inward, outward) = ((-span.0).max(0.0), span.1.max(0.0));
        if inward * across.max(along) > FOCUS || outward * -across.min(along) > FOCUS {
            let d = if through {
                (surface.through_point(uv, 1.0) - p).normalize_or(n)
            } else {
                n
            };
            return Some(Rays::Along(d));
        }
        if !has_sharp_corner(shape, sharp) {
            return None;
        }
        let mean = 0.5 * (across + along);
        // A shape wide for that centre's distance (a union of motifs far round a band)
        // would lean far off the normals at its ends: from the axis, where there is one.
        if 0.5 * (hi - lo).length() * mean.abs() > WIDE {
            if let Some(o) = surface.axis_point(uv) {
                return Some(Rays::From(o, 1.0));
            }
        }
        Some(if mean.abs() < 1e-4 {
            Rays::Along(n)
        } else {
            Rays::From(p - n / mean, mean.signum())
        })
    }

    /// The point `h` mm from S(u, v) along this ray, the distance stretched by how far
    /// the ray leans from `own`, the direction `h` is measured along there (the normal,
    /// or the piercing direction), so the body reaches as far as a straight one would.
    fn point(&self, p: DVec3, own: DVec3, h: f64) -> DVec3 {
        let ray = match self {
            Rays::From(o, sign) => ((p - *o) * *sign).normalize_or(own),
            Rays::Along(d) => *d,
        };
        p + h / ray.dot(own).max(0.5) * ray
    }
}

/// Whether any loop of `shape` turns back sharper than `sharp` radians at a corner (a
/// tip, or a notch between two lobes).
fn has_sharp_corner(shape: &Shape, sharp: f64) -> bool {
    shape.iter().any(|ring| {
        let n = ring.len();
        (0..n).any(|i| {
            let (a, b, c) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
            (a - b).angle_to(c - b).abs() < sharp
        })
    })
}

/// A constrained Delaunay triangulation of one shape, refined to `max_edge`; returns the
/// points and the triangles inside the shape, counter-clockwise.
pub(crate) fn triangulate(
    shape: &Shape,
    max_edge: f64,
) -> Result<(Vec<DVec2>, Vec<[u32; 3]>), SolidError> {
    let (cdt, kept) = refined(shape, max_edge, false)?;
    Ok((positions(&cdt), kept))
}

/// A constrained Delaunay triangulation of points in a plane.
pub(crate) type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

/// A point for the triangulation: coordinates below what it accepts (1e-43) are zero.
pub(super) fn pt(p: DVec2) -> Point2<f64> {
    let snap = |x: f64| if x.abs() < 1e-30 { 0.0 } else { x };
    Point2::new(snap(p.x), snap(p.y))
}

pub(super) fn positions(cdt: &Cdt) -> Vec<DVec2> {
    cdt.vertices()
        .map(|v| DVec2::new(v.position().x, v.position().y))
        .collect()
}

/// The shape's triangulation refined to `max_edge`, and its triangles inside the shape.
pub(super) fn refined(
    shape: &Shape,
    max_edge: f64,
    keep_outline: bool,
) -> Result<(Cdt, Vec<[u32; 3]>), SolidError> {
    let mut vertices = Vec::new();
    let mut edges = Vec::new();
    for ring in shape {
        let base = vertices.len();
        let n = ring.len();
        for (i, p) in ring.iter().enumerate() {
            vertices.push(pt(*p));
            edges.push([base + i, base + (i + 1) % n]);
        }
    }
    let mut conflicts = 0usize;
    let mut cdt = Cdt::try_bulk_load_cdt(vertices, edges, |_| conflicts += 1)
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
        let mut params = RefinementParameters::new()
            .exclude_outer_faces(true)
            .with_max_allowed_area(area)
            .with_max_additional_vertices(2_000_000);
        if keep_outline {
            params = params.keep_constraint_edges();
        }
        let result = cdt.refine(params);
        let outer: HashSet<_> = result.excluded_faces.iter().map(|f| f.index()).collect();
        let kept: Vec<[u32; 3]> = cdt
            .inner_faces()
            .filter(|f| !outer.contains(&f.fix().index()))
            .map(|f| f.vertices().map(|v| v.fix().index() as u32))
            .collect();
        let points = positions(&cdt);
        let longest = kept
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .map(|(a, b)| points[a as usize].distance(points[b as usize]))
            .fold(0.0, f64::max);
        pass += 1;
        if longest <= max_edge || pass == 6 {
            return Ok((cdt, kept));
        }
        area *= 0.5;
    }
}

/// Extrudes a triangulated region between two heights through `lift(point, h)`; the top
/// (h_high) faces outward along +h, the walls along the region's boundary.
pub(crate) fn extrude(
    points: &[DVec2],
    tris: &[[u32; 3]],
    lift: impl Fn(DVec2, f64) -> glam::DVec3,
    h_low: f64,
    h_high: f64,
) -> Mesh {
    let (low, high) = (vec![h_low; points.len()], vec![h_high; points.len()]);
    extrude_heights(points, tris, lift, &low, &high)
}

/// As [`extrude`], with a height of its own at each point for the bottom (`low`) and
/// the top (`high`): a drafted wall's height field. The walls join the boundary's
/// bottom and top points; where the two heights are equal (a drafted wall's foot) the
/// top and bottom share the point and meet in an edge.
pub(crate) fn extrude_heights(
    points: &[DVec2],
    tris: &[[u32; 3]],
    lift: impl Fn(DVec2, f64) -> glam::DVec3,
    low: &[f64],
    high: &[f64],
) -> Mesh {
    // Compact to the vertices the region uses.
    let mut remap = vec![u32::MAX; points.len()];
    let mut used = Vec::new();
    for t in tris {
        for &i in t {
            if remap[i as usize] == u32::MAX {
                remap[i as usize] = used.len() as u32;
                used.push(i as usize);
            }
        }
    }
    let tris: Vec<[u32; 3]> = tris.iter().map(|t| t.map(|i| remap[i as usize])).collect();
    let directed: HashSet<(u32, u32)> = tris
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .collect();
    let mut vertices: Vec<glam::DVec3> = used.iter().map(|&i| lift(points[i], high[i])).collect();
    // Each point's bottom vertex: its own, or the top's where the heights meet (to a
    // nanometre: a point the refinement put on the outline is a rounding off it, and a
    // wall that low is only degenerate triangles).
    let mut below = vec![0u32; used.len()];
    for (k, &i) in used.iter().enumerate() {
        below[k] = if (low[i] - high[i]).abs() <= 1e-9 {
            k as u32
        } else {
            vertices.push(lift(points[i], low[i]));
            vertices.len() as u32 - 1
        };
    }
    let mut triangles = Vec::with_capacity(tris.len() * 2 + directed.len());
    for t in &tris {
        triangles.push(*t);
        triangles.push([
            below[t[0] as usize],
            below[t[2] as usize],
            below[t[1] as usize],
        ]);
    }
    let mut wall = |t: [u32; 3]| {
        if t[0] != t[1] && t[1] != t[2] && t[2] != t[0] {
            triangles.push(t);
        }
    };
    for t in &tris {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            if !directed.contains(&(b, a)) {
                let (la, lb) = (below[a as usize], below[b as usize]);
                wall([la, lb, b]);
                wall([la, b, a]);
            }
        }
    }
    Mesh {
        vertices,
        triangles,
    }
}

#[cfg(test)]
mod tests;
