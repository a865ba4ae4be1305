//! Plane geometry shared by every stage: the [`Tolerance`] newtype, closed outlines
//! ([`Outline`]) and the small predicates on them.
//!
//! Owns nothing of the pipeline; every other module may use it. Lengths are millimetres.

use glam::DVec2;

/// How deep a motif body reaches past the surface it joins or leaves, mm, so the boolean
/// never meets coplanar faces. Larger than any facet's sag.
pub const OVERLAP_MM: f64 = 0.05;

/// A chordal tolerance in millimetres: the largest distance a faceted curve or surface
/// may stray from the exact one. Always finite and strictly positive.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Tolerance(f64);

impl Tolerance {
    /// The default chordal deviation, 0.01 mm: below what a resin printer resolves.
    pub const DEFAULT_MM: f64 = 0.01;
    /// The smallest tolerance accepted (below it, f32 output would not hold it).
    pub const MIN_MM: f64 = 1e-4;
    /// The largest tolerance accepted.
    pub const MAX_MM: f64 = 0.5;

    /// A tolerance of `mm`, or `None` when it is not finite or outside
    /// [`Self::MIN_MM`]..=[`Self::MAX_MM`].
    pub fn new(mm: f64) -> Option<Self> {
        (mm.is_finite() && (Self::MIN_MM..=Self::MAX_MM).contains(&mm)).then_some(Self(mm))
    }

    /// The tolerance in millimetres.
    pub fn mm(self) -> f64 {
        self.0
    }

    /// The number of equal segments that keep a circular arc of `radius` mm spanning
    /// `sweep` radians within this tolerance when the chords are inscribed.
    pub fn arc_segments(self, radius: f64, sweep: f64) -> usize {
        let sweep = sweep.abs();
        if radius <= self.0 {
            return 3.max((sweep / (std::f64::consts::PI / 2.0)).ceil() as usize);
        }
        // A chord spanning angle a sags r(1 - cos(a/2)) from its arc.
        let max_step = 2.0 * (1.0 - self.0 / radius).acos();
        ((sweep / max_step).ceil() as usize).max(1)
    }

    /// The longest straight edge whose midpoint stays within this tolerance of a surface
    /// whose smallest radius of curvature is `radius` mm (sagitta L²/8r).
    pub fn max_edge_on_curvature(self, radius: f64) -> f64 {
        (8.0 * radius * self.0).sqrt()
    }
}

impl Default for Tolerance {
    fn default() -> Self {
        Self(Self::DEFAULT_MM)
    }
}

/// A closed polygonal outline in the plane, counter-clockwise, without the first point
/// repeated at the end.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    /// The vertices, counter-clockwise.
    pub points: Vec<DVec2>,
}

impl Outline {
    /// Wraps `points`, reversing them when they run clockwise.
    pub fn new(mut points: Vec<DVec2>) -> Self {
        if signed_area(&points) < 0.0 {
            points.reverse();
        }
        Self { points }
    }

    /// The enclosed area in mm².
    pub fn area(&self) -> f64 {
        signed_area(&self.points).abs()
    }

    /// Axis-aligned bounds as (min, max).
    pub fn bounds(&self) -> (DVec2, DVec2) {
        bounds(&self.points)
    }

    /// Whether `p` lies inside the outline.
    pub fn contains(&self, p: DVec2) -> bool {
        inside_loops(p, std::slice::from_ref(&self.points))
    }

    /// The outline moved by `offset` after rotating by `angle` radians about the origin.
    pub fn placed(&self, angle: f64, offset: DVec2) -> Self {
        let rot = DVec2::from_angle(angle);
        Self {
            points: self
                .points
                .iter()
                .map(|p| rot.rotate(*p) + offset)
                .collect(),
        }
    }

    /// Whether no two non-adjacent edges meet (a simple polygon).
    pub fn is_simple(&self) -> bool {
        let p = &self.points;
        let n = p.len();
        if n < 3 {
            return false;
        }
        for i in 0..n {
            let (a, b) = (p[i], p[(i + 1) % n]);
            for j in (i + 2)..n {
                if i == 0 && j == n - 1 {
                    continue;
                }
                let (c, d) = (p[j], p[(j + 1) % n]);
                if segments_cross(a, b, c, d) {
                    return false;
                }
            }
        }
        true
    }
}

/// Outlines as one clipper region (their union, by the non-zero rule).
pub(crate) fn region(outlines: &[&[DVec2]]) -> manifold_rust::cross_section::CrossSection {
    manifold_rust::cross_section::CrossSection::new(
        outlines
            .iter()
            .map(|pts| {
                pts.iter()
                    .map(|p| manifold_rust::linalg::Vec2::new(p.x, p.y))
                    .collect()
            })
            .collect(),
    )
}

/// Signed area of a closed polygon (positive when counter-clockwise).
pub(crate) fn signed_area(points: &[DVec2]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| points[i].perp_dot(points[(i + 1) % n]))
        .sum::<f64>()
        / 2.0
}

/// Axis-aligned bounds of a point set as (min, max).
pub(crate) fn bounds(points: &[DVec2]) -> (DVec2, DVec2) {
    points.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    )
}

/// Twice the signed area of triangle abc, exactly signed (positive when
/// counter-clockwise, zero only when the points are collinear).
pub(crate) fn orient2d(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    let k = |p: DVec2| robust::Coord { x: p.x, y: p.y };
    robust::orient2d(k(a), k(b), k(c))
}

/// Whether segments ab and cd share any point.
pub(crate) fn segments_cross(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let o = orient2d;
    let (d1, d2, d3, d4) = (o(c, d, a), o(c, d, b), o(a, b, c), o(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |p: DVec2, q: DVec2, r: DVec2| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    (d1 == 0.0 && on(c, d, a))
        || (d2 == 0.0 && on(c, d, b))
        || (d3 == 0.0 && on(a, b, c))
        || (d4 == 0.0 && on(a, b, d))
}

/// The distance between segments ab and cd (zero where they share a point).
pub(crate) fn segment_distance(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> f64 {
    if segments_cross(a, b, c, d) {
        return 0.0;
    }
    let to = distance_to_segment;
    to(a, c, d)
        .min(to(b, c, d))
        .min(to(c, a, b))
        .min(to(d, a, b))
}

/// The weights of `b` and `c` at `p` in the triangle (a, b, c): p = a + w_b·(b − a) +
/// w_c·(c − a). None for a triangle of no area.
pub(crate) fn barycentric(p: DVec2, a: DVec2, b: DVec2, c: DVec2) -> Option<(f64, f64)> {
    let det = (b - a).perp_dot(c - a);
    if det == 0.0 {
        return None;
    }
    Some(((p - a).perp_dot(c - a) / det, (b - a).perp_dot(p - a) / det))
}

/// Distance from `p` to the straight segment `a`–`b`.
pub fn distance_to_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + t * ab)
}

/// Whether the region bounded by `loops` has a hairline: two edges closer than `gap` mm
/// that are not neighbours round a corner — on different loops, or on one loop but more
/// than `turn` times that distance apart along it (a slit, a neck, a pinch, or a tip or
/// notch sharper than about 1/`turn` radians). Edges are swept in order of their left
/// ends, so the cost is that of sorting them while edges are short next to the region.
pub(crate) fn has_hairline(loops: &[Vec<DVec2>], gap: f64, turn: f64) -> bool {
    struct Edge {
        ring: usize,
        index: usize,
        lo: DVec2,
        hi: DVec2,
    }
    // Each loop's length up to each of its points, and in all.
    let along: Vec<Vec<f64>> = loops
        .iter()
        .map(|ring| {
            let mut acc = vec![0.0];
            for i in 0..ring.len() {
                let next = ring[(i + 1) % ring.len()];
                acc.push(acc[i] + ring[i].distance(next));
            }
            acc
        })
        .collect();
    let mut edges: Vec<Edge> = loops
        .iter()
        .enumerate()
        .flat_map(|(ring, pts)| {
            (0..pts.len()).map(move |index| {
                let (a, b) = (pts[index], pts[(index + 1) % pts.len()]);
                Edge {
                    ring,
                    index,
                    lo: a.min(b) - DVec2::splat(0.5 * gap),
                    hi: a.max(b) + DVec2::splat(0.5 * gap),
                }
            })
        })
        .collect();
    edges.sort_by(|e, f| e.lo.x.total_cmp(&f.lo.x));
    let ends = |e: &Edge| {
        let ring = &loops[e.ring];
        (ring[e.index], ring[(e.index + 1) % ring.len()])
    };
    // How far apart along their loop edges i and j are (between their nearer ends).
    let apart = |ring: usize, i: usize, j: usize| {
        let (i, j) = (i.min(j), i.max(j));
        let acc = &along[ring];
        let total = acc[acc.len() - 1];
        let forward = acc[j] - acc[i + 1];
        let back = total - (acc[j + 1] - acc[i]);
        forward.min(back)
    };
    let mut active: Vec<usize> = Vec::new();
    for k in 0..edges.len() {
        let e = &edges[k];
        active.retain(|&m| edges[m].hi.x >= e.lo.x);
        for &m in &active {
            let f = &edges[m];
            if f.lo.y > e.hi.y || e.lo.y > f.hi.y {
                continue;
            }
            let n = loops[e.ring].len();
            let same = e.ring == f.ring;
            if same
                && (e.index == f.index
                    || (e.index + 1) % n == f.index
                    || (f.index + 1) % n == e.index)
            {
                continue;
            }
            let ((a, b), (c, d)) = (ends(e), ends(f));
            let dist = segment_distance(a, b, c, d);
            if dist < gap && (!same || apart(e.ring, e.index, f.index) > turn * dist) {
                return true;
            }
        }
        active.push(k);
    }
    false
}

/// The polygon drawn in by `by` mm, its corners rounded (its largest piece; empty where
/// nothing is left).
pub(crate) fn inset_largest(outline: &[DVec2], by: f64) -> Vec<DVec2> {
    if by <= 0.0 {
        return outline.to_vec();
    }
    offset_rings(outline, -by, 32)
        .into_iter()
        .next()
        .unwrap_or_default()
}

/// `ring` (counter-clockwise) moved out by `by` mm (in, for a negative `by`), its corners
/// rounded to `tol`: the rings of what is left, counter-clockwise, the largest first
/// (drawn in, a narrow waist may part it in two; drawn in too far, nothing is left).
pub(crate) fn offset(ring: &[DVec2], by: f64, tol: Tolerance) -> Vec<Vec<DVec2>> {
    let turn = tol
        .arc_segments(by.abs().max(0.05), std::f64::consts::TAU)
        .clamp(16, 256) as i32;
    offset_rings(ring, by, turn)
}

/// [`offset`] with a whole turn of a rounded corner in `turn` segments.
fn offset_rings(ring: &[DVec2], by: f64, turn: i32) -> Vec<Vec<DVec2>> {
    use manifold_rust::cross_section::CrossSection;
    use manifold_rust::linalg::Vec2 as MVec2;
    let region = CrossSection::new(vec![ring.iter().map(|p| MVec2::new(p.x, p.y)).collect()]);
    let mut rings: Vec<Vec<DVec2>> = region
        .offset_with_params(by, 1, 2.0, turn)
        .to_polygons()
        .into_iter()
        .map(|r| r.iter().map(|p| DVec2::new(p.x, p.y)).collect::<Vec<_>>())
        .filter(|r| signed_area(r) > 0.0)
        .collect();
    rings.sort_by(|a, b| signed_area(b).total_cmp(&signed_area(a)));
    rings
}

/// Whether `p` lies inside the region bounded by `loops` (even-odd rule).
pub(crate) fn inside_loops(p: DVec2, loops: &[Vec<DVec2>]) -> bool {
    let mut inside = false;
    for ring in loops {
        let n = ring.len();
        for i in 0..n {
            inside ^= crosses_right(p, ring[i], ring[(i + 1) % n]);
        }
    }
    inside
}

/// Whether the ray from `p` towards +x crosses the segment `a`–`b` (half-open in y, so a
/// ray through a vertex counts it once).
fn crosses_right(p: DVec2, a: DVec2, b: DVec2) -> bool {
    (a.y > p.y) != (b.y > p.y) && a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) > p.x
}

/// [`inside_loops`] prepared for many queries on one region of many segments: each
/// segment is listed in the horizontal strips its y-range covers, so a query crosses only
/// its own strip's segments. The same answer as [`inside_loops`] at every point.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Inside {
    low: f64,
    step: f64,
    strips: Vec<Vec<(DVec2, DVec2)>>,
}

impl Inside {
    /// Prepares `loops` for [`Inside::contains`].
    pub(crate) fn new(loops: &[Vec<DVec2>]) -> Self {
        let segments: Vec<(DVec2, DVec2)> = loops
            .iter()
            .flat_map(|ring| (0..ring.len()).map(move |i| (ring[i], ring[(i + 1) % ring.len()])))
            .collect();
        let (low, high) = segments
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), s| {
                (l.min(s.0.y), h.max(s.0.y))
            });
        // About four segments a strip, but no more strips than keep the lists within five
        // entries a segment (tall segments are listed in every strip they span); one strip
        // for an empty or flat region.
        let rise: f64 = segments.iter().map(|(a, b)| (a.y - b.y).abs()).sum();
        let by_rise = 4.0 * segments.len() as f64 * (high - low) / rise.max(f64::MIN_POSITIVE);
        let count = ((segments.len() / 4) as f64)
            .min(by_rise)
            .clamp(1.0, 65_536.0) as usize;
        let step = if high > low {
            (high - low) / count as f64
        } else {
            1.0
        };
        let mut strips = vec![Vec::new(); count];
        let strip = |y: f64| (((y - low) / step).floor().max(0.0) as usize).min(count - 1);
        for &(a, b) in &segments {
            for list in &mut strips[strip(a.y.min(b.y))..=strip(a.y.max(b.y))] {
                list.push((a, b));
            }
        }
        Inside { low, step, strips }
    }

    /// Whether `p` lies inside the region (even-odd rule).
    pub(crate) fn contains(&self, p: DVec2) -> bool {
        let at = (p.y - self.low) / self.step;
        // Below the strips (or NaN) no segment spans p.y; above, the last strip answers.
        if at.is_nan() || at < 0.0 {
            return false;
        }
        let list = &self.strips[(at.floor() as usize).min(self.strips.len() - 1)];
        list.iter()
            .fold(false, |inside, &(a, b)| inside ^ crosses_right(p, a, b))
    }

    /// Whether `p` lies within `tol` of the region's boundary: only the segments of the
    /// strips that the rows `tol` above and below it cross are measured.
    pub(crate) fn near(&self, p: DVec2, tol: f64) -> bool {
        let strip = |y: f64| ((y - self.low) / self.step).floor().max(0.0) as usize;
        let (from, to) = (
            strip(p.y - tol),
            strip(p.y + tol).min(self.strips.len() - 1),
        );
        if p.y.is_nan() || from > to {
            return false;
        }
        self.strips[from..=to]
            .iter()
            .flatten()
            .any(|&(a, b)| distance_to_segment(p, a, b) <= tol)
    }
}

/// Gauss–Legendre nodes and weights on [0, 1], `n` of them (Newton on P_n).
pub(crate) fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let k = k as f64;
                    (p0, p1) = (p1, ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k);
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / dp;
                x -= step;
                if step.abs() < 1e-15 {
                    break;
                }
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            (0.5 * (1.0 - x), 0.5 * w)
        })
        .collect()
}

/// A coordinate (mod `period`) that none of the `(low, high)` extents covers: the middle
/// of the widest gap between them round the period, or `None`.
pub(crate) fn periodic_gap(
    extents: impl IntoIterator<Item = (f64, f64)>,
    period: f64,
) -> Option<f64> {
    widest_periodic_gap(extents, period)
        .filter(|(g, _)| *g > 1e-6)
        .map(|(_, at)| at)
}

/// The widest gap round the period between the `(low, high)` extents: its width and its
/// middle (mod `period`); `None` where there are none, or one covers the period.
pub(crate) fn widest_periodic_gap(
    extents: impl IntoIterator<Item = (f64, f64)>,
    period: f64,
) -> Option<(f64, f64)> {
    let mut spans: Vec<(f64, f64)> = Vec::new();
    for (lo, hi) in extents {
        if hi - lo >= period {
            return None;
        }
        let a = lo.rem_euclid(period);
        let b = a + (hi - lo);
        if b > period {
            spans.push((a, period));
            spans.push((0.0, b - period));
        } else {
            spans.push((a, b));
        }
    }
    spans.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut best: Option<(f64, f64)> = None;
    let mut reach = 0.0f64;
    let mut first = None;
    for &(a, b) in &spans {
        if first.is_none() {
            first = Some(a);
        } else if a > reach && best.is_none_or(|(g, _)| a - reach > g) {
            best = Some((a - reach, 0.5 * (a + reach)));
        }
        reach = reach.max(b);
    }
    let first = first?;
    // The gap that wraps from the last span's end round to the first span's start.
    let wrap = first + period - reach;
    if wrap > 0.0 && best.is_none_or(|(g, _)| wrap > g) {
        best = Some((wrap, (0.5 * (reach + first + period)).rem_euclid(period)));
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_segments_hold_the_tolerance() {
        let tol = Tolerance::default();
        for r in [0.5, 3.0, 30.0] {
            let n = tol.arc_segments(r, std::f64::consts::TAU);
            let sag = r * (1.0 - (std::f64::consts::PI / n as f64).cos());
            assert!(sag <= tol.mm() + 1e-12, "r {r}: {n} segments sag {sag}");
            let fewer = r * (1.0 - (std::f64::consts::PI / (n - 1) as f64).cos());
            assert!(fewer > tol.mm(), "r {r}: {n} is not the fewest");
        }
    }

    #[test]
    fn a_hairline_is_a_near_approach_that_is_not_a_corner() {
        let circle = |c: DVec2, r: f64, n: usize| -> Vec<DVec2> {
            (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    c + r * DVec2::new(a.cos(), a.sin())
                })
                .collect()
        };
        // A tip of `deg` degrees, its sides 3 mm long in ten edges each.
        let tip = |deg: f64| -> Vec<DVec2> {
            let h = (0.5 * deg).to_radians();
            let side = |s: f64, k: usize| 0.3 * k as f64 * DVec2::new(-h.cos(), s * h.sin());
            let mut pts: Vec<DVec2> = (0..=10).map(|k| side(-1.0, k)).collect();
            pts.extend((1..=10).rev().map(|k| side(1.0, k)));
            pts
        };
        // Two discs 1 µm apart, then 0.1 mm apart, with a 0.02 mm gap allowed.
        let c1 = circle(DVec2::ZERO, 1.0, 200);
        let near = vec![c1.clone(), circle(DVec2::new(2.001, 0.0), 1.0, 200)];
        let far = vec![c1.clone(), circle(DVec2::new(2.1, 0.0), 1.0, 200)];
        assert!(has_hairline(&near, 0.02, 50.0));
        assert!(!has_hairline(&far, 0.02, 50.0));
        // A finely faceted disc, with one edge 6 µm long among its 0.03 mm ones: no hairline.
        let mut fine = circle(DVec2::ZERO, 1.0, 200);
        fine.insert(1, fine[0].lerp(fine[1], 0.0002));
        assert!(!has_hairline(&[fine], 0.02, 50.0));
        // A 36° tip is a corner; a 0.5° one (sharper than 1/50 rad) is a hairline.
        assert!(!has_hairline(&[tip(36.0)], 0.02, 50.0));
        assert!(has_hairline(&[tip(0.5)], 0.02, 50.0));
        // A slit into a square, 1 µm wide.
        let slit = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(1.0005, 2.0),
            DVec2::new(1.0005, 0.5),
            DVec2::new(0.9995, 0.5),
            DVec2::new(0.9995, 2.0),
            DVec2::new(0.0, 2.0),
        ];
        assert!(has_hairline(&[slit], 0.02, 50.0));
    }

    #[test]
    fn the_prepared_inside_test_answers_as_the_plain_one() {
        let ring = |c: DVec2, r: f64, n: usize, wobble: f64| -> Vec<DVec2> {
            (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    c + r * (1.0 + wobble * (7.0 * a).sin()) * DVec2::new(a.cos(), a.sin())
                })
                .collect()
        };
        // A wavy disc with two holes, and a comb of 40 teeth each spanning the full height
        // (tall segments in every strip).
        let mut hole = ring(DVec2::new(-0.8, 0.3), 0.5, 90, 0.1);
        hole.reverse();
        let mut hole2 = ring(DVec2::new(0.9, -0.4), 0.4, 60, 0.0);
        hole2.reverse();
        let disc = vec![ring(DVec2::ZERO, 2.0, 700, 0.2), hole, hole2];
        let mut comb = vec![DVec2::new(0.0, -1.0)];
        for k in 0..40 {
            let x = k as f64 * 0.1;
            comb.extend([
                DVec2::new(x + 0.05, -1.0),
                DVec2::new(x + 0.05, 3.0),
                DVec2::new(x + 0.1, 3.0),
                DVec2::new(x + 0.1, -1.0),
            ]);
        }
        comb.push(DVec2::new(4.0, -2.0));
        comb.push(DVec2::new(0.0, -2.0));
        let comb = vec![comb];
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for loops in [&disc, &comb] {
            let fast = Inside::new(loops);
            let (lo, hi) = bounds(&loops.concat());
            let mut inside = 0;
            // Random points over a box wider than the region, and every vertex's height.
            let mut queries: Vec<DVec2> = (0..20_000)
                .map(|_| lo - 0.5 + (hi - lo + 1.0) * DVec2::new(next(), next()))
                .collect();
            queries.extend(loops.iter().flatten().map(|v| DVec2::new(v.x - 0.01, v.y)));
            queries.push(DVec2::new(0.0, f64::NAN));
            // Points just off the boundary, either side, at each segment's middle.
            let near_every = |tol: f64| -> Vec<DVec2> {
                loops
                    .iter()
                    .flat_map(|ring| {
                        (0..ring.len()).flat_map(move |i| {
                            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                            let off = (b - a).perp().normalize_or_zero() * tol;
                            [0.5 * (a + b) + off, 0.5 * (a + b) - off]
                        })
                    })
                    .collect()
            };
            queries.extend(near_every(0.5e-9));
            queries.extend(near_every(3e-3));
            let mut near = 0;
            for q in queries {
                assert_eq!(fast.contains(q), inside_loops(q, loops), "at {q}");
                inside += inside_loops(q, loops) as usize;
                // Within 1e-9 of the boundary by every segment, and by the strips.
                for tol in [1e-9, 1e-2] {
                    let plain = (0..loops.len()).any(|r| {
                        let ring = &loops[r];
                        (0..ring.len()).any(|i| {
                            distance_to_segment(q, ring[i], ring[(i + 1) % ring.len()]) <= tol
                        })
                    });
                    assert_eq!(fast.near(q, tol), plain, "at {q}, within {tol}");
                    near += (plain && tol < 1e-6) as usize;
                }
            }
            // Every point put 0.5e-9 off a segment's middle is found near it.
            let segments: usize = loops.iter().map(Vec::len).sum();
            assert!(near >= 2 * segments, "only {near} points near the boundary");
            assert!(inside > 2000, "only {inside} points inside");
        }
    }

    #[test]
    fn tolerance_rejects_nonsense() {
        assert!(Tolerance::new(0.0).is_none());
        assert!(Tolerance::new(f64::NAN).is_none());
        assert!(Tolerance::new(-0.01).is_none());
        assert!(Tolerance::new(0.01).is_some());
    }

    #[test]
    fn square_area_orientation_and_simplicity() {
        let sq = Outline::new(vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(2.0, 0.0),
        ]);
        assert!(signed_area(&sq.points) > 0.0);
        assert_eq!(sq.area(), 4.0);
        assert!(sq.is_simple());
        let bow = Outline::new(vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(0.0, 2.0),
        ]);
        assert!(!bow.is_simple());
        assert!(inside_loops(
            DVec2::new(1.0, 1.0),
            std::slice::from_ref(&sq.points)
        ));
        assert!(!inside_loops(DVec2::new(3.0, 1.0), &[sq.points]));
    }
}
