//! Drafted relief and faces followed to the tolerance: a region triangulated so that a
//! height field over it — a wall sloping at the draft from the outline to the face, or a
//! domed plate's face — is within the tolerance of linear on every triangle, split until
//! it is.

use crate::hash::{HashMap, HashSet};
use rayon::prelude::*;

use glam::DVec2;
use spade::{Point2, Triangulation};

use super::relief::{positions, pt, refined, Cdt, Shape};
use super::SolidError;

/// A drafted region's triangulation: its points, triangles (counter-clockwise) and each
/// point's height.
#[derive(Clone, Debug, Default)]
pub(crate) struct Drafted {
    /// Points on the sheet, mm.
    pub points: Vec<DVec2>,
    /// Triangles inside the region.
    pub triangles: Vec<[u32; 3]>,
    /// Each point's offset from the surface, mm.
    pub z: Vec<f64>,
}

/// The most points a drafted motif region, or a face followed to the tolerance
/// ([`triangulate_following`]), may take.
const MAX_DRAFT_POINTS: usize = 400_000;

/// A drafted region: `shape` triangulated so that the height field
/// z(p) = z₀ + (z₁ − z₀) · min(1, dist(p, boundary) / `inset`), `(z₀, z₁)` = `span` — the
/// wall sloping at the draft from the outline (at z₀) to the face `inset` mm in (at z₁) —
/// is within `tol` mm of linear on every triangle. The erosion of the shape by `inset` (round at its reflex corners) is
/// a constraint, so the flat face is exact; where the shape is narrower than twice the
/// inset (sharp points, cusps) the wall rises to a ridge, and triangles there are split
/// until the ridge is within `tol`.
pub(crate) fn drafted(
    shape: &Shape,
    inset: f64,
    span: (f64, f64),
    max_edge: f64,
    tol: f64,
) -> Result<Drafted, SolidError> {
    let (z0, z1) = span;
    use manifold_rust::cross_section::CrossSection;
    use manifold_rust::linalg::Vec2 as MVec2;
    let (mut cdt, _) = refined(shape, max_edge, false)?;
    let region = CrossSection::new(
        shape
            .iter()
            .map(|ring| ring.iter().map(|p| MVec2::new(p.x, p.y)).collect())
            .collect(),
    );
    // The face's round joins are chords of the arc where the wall meets the face, so the
    // height there sags by the rise times (1 − cos(π/n)) ≈ rise·(π/n)²/2 below the face;
    // with n segments a turn that keeps it within a quarter of the tolerance (at least
    // 32), it is within the tolerance the refinement asks of every triangle. (A chord it
    // strays from by more cannot be split, since the refinement never splits a
    // constraint: triangles along it would be split towards it without end.)
    let rise = (z1 - z0).abs();
    let turn = (std::f64::consts::PI * (2.0 * rise / (0.25 * tol)).sqrt())
        .ceil()
        .clamp(32.0, 4096.0) as i32;
    let face = region.offset_with_params(-inset, 1, 2.0, turn);
    if face.is_empty() {
        return Err(SolidError::Refused(format!(
            "a taper that draws the walls in {inset:.3} mm meets itself before the top: the motif region is nowhere wider than {:.3} mm, so it would come to a ridge below the {:.3} mm asked; use a smaller taper_deg, a lower relief or a larger motif",
            2.0 * inset,
            (z1 - z0).abs()
        )));
    }
    let fail = |e| SolidError::Internal(format!("drafting a motif region: {e:?}"));
    // The top's outline split to max_edge like the region's, so no edge added after the
    // refinement cuts a chord across the surface.
    for ring in face.to_polygons() {
        let ring: Vec<DVec2> = ring.iter().map(|p| DVec2::new(p.x, p.y)).collect();
        let mut pts: Vec<Point2<f64>> = Vec::with_capacity(ring.len());
        for (i, &a) in ring.iter().enumerate() {
            let b = ring[(i + 1) % ring.len()];
            let pieces = (a.distance(b) / max_edge).ceil().max(1.0) as usize;
            pts.extend((0..pieces).map(|k| pt(a.lerp(b, k as f64 / pieces as f64))));
        }
        cdt.add_constraint_edges(pts, true).map_err(fail)?;
    }
    let segments: Vec<(DVec2, DVec2)> = shape
        .iter()
        .flat_map(|ring| (0..ring.len()).map(move |i| (ring[i], ring[(i + 1) % ring.len()])))
        .collect();
    // Only the segments nearer than the inset change a height: each is listed in every
    // cell of that size its box, grown by the inset, covers, so a point's own cell holds
    // every segment that matters to it (none: the full height).
    let cell = |p: DVec2| ((p.x / inset).floor() as i64, (p.y / inset).floor() as i64);
    let mut near: crate::hash::HashMap<(i64, i64), Vec<usize>> = Default::default();
    for (k, &(a, b)) in segments.iter().enumerate() {
        let (lo, hi) = (cell(a.min(b) - inset), cell(a.max(b) + inset));
        for i in lo.0..=hi.0 {
            for j in lo.1..=hi.1 {
                near.entry((i, j)).or_default().push(k);
            }
        }
    }
    let dist = |p: DVec2| {
        near.get(&cell(p)).map_or(f64::INFINITY, |ks| {
            ks.iter()
                .map(|&k| crate::units::distance_to_segment(p, segments[k].0, segments[k].1))
                .fold(f64::INFINITY, f64::min)
        })
    };
    let height = |p: DVec2| z0 + (z1 - z0) * (dist(p) / inset).min(1.0);
    // The flat face needs no splitting.
    let flat = |t: [DVec2; 3], z: [f64; 3]| {
        z.iter().all(|&h| h == z1) && dist((t[0] + t[1] + t[2]) / 3.0) >= inset
    };
    follow(cdt, shape, height, tol, flat, |placed, asked| {
        format!(
            "drafting the walls of a motif region ({} outline edges, {:.1} mm²) needs more than {MAX_DRAFT_POINTS} points: {placed} placed and {asked} more asked to follow the draft within {tol} mm; use fewer or more widely spaced motifs (so fewer merge into one region) or a smaller taper_deg",
            segments.len(),
            shape.iter().map(|r| crate::geom::signed_area(r)).sum::<f64>().abs(),
        )
    })
    .map(|(drafted, _)| drafted)
}

/// `shape` triangulated so that `height` is within `tol` mm of linear on every triangle:
/// `cdt` (a triangulation of the shape, perhaps with more points and constraints) split
/// at the centroid of every triangle where the linear interpolation strays from `height`
/// by more than half `tol` at its centroid or an edge's middle — never on an outline —
/// until none does; with the triangulation it ends with (its points in the same order).
/// `done` says a triangle needs no test; past [`MAX_DRAFT_POINTS`], refused with
/// `too_many(placed, asked)`.
pub(super) fn follow(
    mut cdt: Cdt,
    shape: &Shape,
    height: impl Fn(DVec2) -> f64 + Sync,
    tol: f64,
    done: impl Fn([DVec2; 3], [f64; 3]) -> bool + Sync,
    too_many: impl Fn(usize, usize) -> String,
) -> Result<(Drafted, Cdt), SolidError> {
    let fail = |e| SolidError::Internal(format!("refining a triangulation: {e:?}"));
    let region_test = crate::geom::Inside::new(shape);
    let mut z: Vec<f64> = Vec::new();
    // Triangles already found within the tolerance: an insertion changes only the
    // triangles round it, so each pass tests only the new ones.
    let mut good: HashSet<[u32; 3]> = HashSet::default();
    // The height at each edge's middle found so far, by its corners (an edge between two
    // points always has the same middle, so a triangle keeps its neighbours').
    let mut middles: HashMap<(u32, u32), f64> = HashMap::default();
    // Each constraint edge judged once, outline or not (a constraint keeps its two
    // vertices as points are inserted).
    let mut judged: Vec<Option<bool>> = Vec::new();
    // The heights at the points inserted last pass, found when their triangles were
    // tested.
    let mut inserted: Vec<f64> = Vec::new();
    loop {
        let points = positions(&cdt);
        z.append(&mut inserted);
        let fresh: Vec<f64> = points[z.len()..].par_iter().map(|&p| height(p)).collect();
        z.extend(fresh);
        let inside = inside_faces(&cdt, &region_test, &mut judged);
        let faces: Vec<[u32; 3]> = cdt
            .inner_faces()
            .filter(|f| inside[f.fix().index()])
            .map(|f| f.vertices().map(|v| v.fix().index() as u32))
            .collect();
        let key = |t: &[u32; 3]| {
            let mut k = *t;
            k.sort_unstable();
            k
        };
        let untested: Vec<&[u32; 3]> = faces.iter().filter(|t| !good.contains(&key(t))).collect();
        // The middles of the untested triangles' edges not yet measured, measured (in
        // parallel: the heights are most of the work).
        let mut unmeasured: Vec<(u32, u32)> = untested
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .map(|(a, b)| (a.min(b), a.max(b)))
            .filter(|e| !middles.contains_key(e))
            .collect();
        unmeasured.sort_unstable();
        unmeasured.dedup();
        let measured: Vec<f64> = unmeasured
            .par_iter()
            .with_min_len(64)
            .map(|&(a, b)| height((points[a as usize] + points[b as usize]) / 2.0))
            .collect();
        middles.extend(unmeasured.into_iter().zip(measured));
        // Each new triangle tested, in order, so the splits are the same however many
        // threads run: its split point and the height there where it strays.
        let middles = &middles;
        let tests: Vec<Tested> = untested
            .par_iter()
            .with_min_len(64)
            .map(|t| {
                let [a, b, c] = t.map(|i| points[i as usize]);
                let [za, zb, zc] = t.map(|i| z[i as usize]);
                if done([a, b, c], [za, zb, zc]) {
                    return (key(t), None);
                }
                let centroid = (a + b + c) / 3.0;
                let at_centroid = height(centroid);
                let middle = |u: u32, v: u32| middles[&(u.min(v), u.max(v))];
                let err = [
                    (at_centroid, (za + zb + zc) / 3.0),
                    (middle(t[0], t[1]), (za + zb) / 2.0),
                    (middle(t[1], t[2]), (zb + zc) / 2.0),
                    (middle(t[2], t[0]), (zc + za) / 2.0),
                ]
                .iter()
                .map(|&(h, lin)| (h - lin).abs())
                .fold(0.0, f64::max);
                // Half the tolerance at the samples keeps the whole triangle within it.
                (key(t), (err > 0.5 * tol).then_some((centroid, at_centroid)))
            })
            .collect();
        let mut splits: Vec<(DVec2, f64, [u32; 3])> = Vec::new();
        for (key, split) in tests {
            match split {
                Some((q, h)) => splits.push((q, h, key)),
                None => {
                    good.insert(key);
                }
            }
        }
        if splits.is_empty() {
            let drafted = Drafted {
                points,
                triangles: faces,
                z,
            };
            return Ok((drafted, cdt));
        }
        if points.len() + splits.len() > MAX_DRAFT_POINTS {
            return Err(SolidError::Refused(too_many(points.len(), splits.len())));
        }
        // A split that lands on a point already there (a sliver's centroid, which
        // rounds onto its middle corner) cannot refine its triangle: it is kept as it is.
        for (q, h, key) in splits {
            let before = cdt.num_vertices();
            if cdt.insert(pt(q)).map_err(fail)?.index() < before {
                good.insert(key);
            } else {
                inserted.push(h);
            }
        }
    }
}

/// A triangle tested by [`follow`]: its corners in order, and where it strays from the
/// height the point it is split at and the height there.
type Tested = ([u32; 3], Option<(DVec2, f64)>);

/// Which faces of `cdt` (by index) lie inside its region (`region`, the shape it
/// triangulates): found by the triangulation's own edges, not by a point test (a sliver
/// along the outline, its centre a hair from it, is judged by its neighbours): from the
/// hull, every crossing of one of the outline's constraint edges goes in or out.
/// `judged` keeps, by edge index, which constraint edges were found on the outline, for
/// the next call on the same triangulation with more points.
fn inside_faces(
    cdt: &Cdt,
    region: &crate::geom::Inside,
    judged: &mut Vec<Option<bool>>,
) -> Vec<bool> {
    judged.resize(cdt.num_undirected_edges(), None);
    for e in cdt.undirected_edges() {
        let k = e.fix().index();
        if judged[k].is_none() && cdt.is_constraint_edge(e.fix()) {
            let [a, b] = e.positions();
            let mid = DVec2::new(0.5 * (a.x + b.x), 0.5 * (a.y + b.y));
            judged[k] = Some(region.near(mid, 1e-9));
        }
    }
    parity_fill(cdt, |k| judged[k] == Some(true))
}

/// Which of `cdt`'s faces (by index) are inside the outline made of the edges (by
/// undirected index) `outline` names: from the hull, every crossing of one goes in or out.
pub(super) fn parity_fill(cdt: &Cdt, outline: impl Fn(usize) -> bool) -> Vec<bool> {
    let mut inside = vec![false; cdt.num_all_faces()];
    let mut seen = vec![false; cdt.num_all_faces()];
    let mut stack: Vec<(
        spade::handles::FixedFaceHandle<spade::handles::InnerTag>,
        bool,
    )> = Vec::new();
    for e in cdt.convex_hull() {
        // The hull's edges, the inner face on their left: inside where an outline edge
        // lies on the hull.
        let on = outline(e.as_undirected().fix().index());
        for f in [e.face(), e.rev().face()]
            .iter()
            .filter_map(|f| f.as_inner())
        {
            stack.push((f.fix(), on));
        }
    }
    while let Some((f, is_in)) = stack.pop() {
        if seen[f.index()] {
            continue;
        }
        seen[f.index()] = true;
        inside[f.index()] = is_in;
        for e in cdt.face(f).adjacent_edges() {
            if let Some(g) = e.rev().face().as_inner() {
                if !seen[g.fix().index()] {
                    let crossing = outline(e.as_undirected().fix().index());
                    stack.push((g.fix(), is_in != crossing));
                }
            }
        }
    }
    inside
}

/// `shape` triangulated to `max_edge` and then until `height` is within `tol` mm of
/// linear on every triangle ([`follow`]): for a face whose height turns a crease that
/// edges on the curvature alone would cut across. Its points, triangles and each point's
/// height, and the triangulation (its outline a constraint, its points in their order).
/// The height is made (`height`, a table of a pillow's depth) while the shape is first
/// triangulated, which needs only its outline.
pub(crate) fn triangulate_following<H: Fn(DVec2) -> f64 + Sync + Send>(
    shape: &Shape,
    max_edge: f64,
    tol: f64,
    height: impl FnOnce() -> H + Send,
) -> Result<(Drafted, Cdt), SolidError> {
    let (triangulated, height) = rayon::join(|| refined(shape, max_edge, false), height);
    let (cdt, _) = triangulated?;
    follow(
        cdt,
        shape,
        height,
        tol,
        |_, _| false,
        |placed, asked| {
            format!("the face needs more than {MAX_DRAFT_POINTS} points to follow its dome within {tol} mm ({placed} placed, {asked} more asked); use a coarser build.tolerance_mm or a lower dome_mm")
        },
    )
}
