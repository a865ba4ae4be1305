//! A pendant's face height prepared for many queries: the dome's triangulation, its
//! lift, the packing and the normals ask it at tens of thousands of points, and the plain
//! [`Pendant::height_at`] walks the whole outline at each (for a pillow, the depth's
//! integral round every edge, with two square roots an edge). A pillow's depth is
//! tabulated once on a grid with its slopes and read back by bicubic Hermite
//! interpolation away from the outline, where it is smooth; near the outline it is
//! computed afresh at each point.

use glam::DVec2;
use rayon::prelude::*;

use crate::geom::{distance_to_segment, Inside};

use super::Pendant;

/// [`Pendant::height_at`] with what every query needs computed once: the same heights,
/// to rounding, and for a pillow face its gradient in closed form.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct HeightField {
    thickness: f64,
    dome: f64,
    how: Rise,
}

/// How the face rises from its rim.
#[derive(Clone, Debug, PartialEq)]
enum Rise {
    /// Along rays from the centre of a star-shaped outline: its corners in order of angle
    /// from the one at the smallest, each with its angle, for a binary search.
    Rays { corners: Vec<(f64, DVec2)> },
    /// With the depth inside an outline that is not star-shaped ([`Pendant::depth_at`]):
    /// its edges, the region for the inside test, and the deepest point's depth.
    Depth {
        edges: Box<Edges>,
        inside: Inside,
        deepest: f64,
        table: Option<Table>,
    },
}

impl HeightField {
    /// The field of `pendant`'s face.
    pub(crate) fn of(pendant: &Pendant) -> Self {
        let q = &pendant.outline.points;
        let how = match pendant.pole {
            Some((_, deepest)) => depth_rise(q, deepest, true),
            None => {
                let first = (0..q.len())
                    .min_by(|&a, &b| angle(q[a]).total_cmp(&angle(q[b])))
                    .unwrap_or(0);
                Rise::Rays {
                    corners: (0..q.len())
                        .map(|k| q[(first + k) % q.len()])
                        .map(|c| (angle(c), c))
                        .collect(),
                }
            }
        };
        HeightField {
            thickness: pendant.thickness_mm,
            dome: pendant.dome_mm,
            how,
        }
    }

    /// The depth alone inside `outline` ([`Pendant::depth_at`]), its height the depth
    /// itself: for finding the deepest point.
    pub(crate) fn depth_of(outline: &[DVec2]) -> Self {
        HeightField {
            thickness: 0.0,
            dome: 0.0,
            how: depth_rise(outline, 1.0, false),
        }
    }

    /// The face's height at `p`, mm: [`Pendant::height_at`].
    pub(crate) fn height(&self, p: DVec2) -> f64 {
        // A flat face (no dome) is its thickness everywhere, whatever the depth.
        if self.dome == 0.0 {
            return self.thickness;
        }
        match &self.how {
            Rise::Depth {
                edges,
                inside,
                deepest,
                table,
            } => {
                let d = match table.as_ref().and_then(|t| t.at(p, false)) {
                    Some((d, _)) => d,
                    // Flat outside the outline (the face's chart is measured at the
                    // bounding box's middle, which a crescent leaves outside).
                    None if !inside.contains(p) => return self.thickness,
                    None => depth(edges, p, false).0,
                };
                let s = (d / deepest).min(1.0);
                self.thickness + self.dome * s * (2.0 - s)
            }
            Rise::Rays { corners } => {
                let r = p.length();
                if r == 0.0 {
                    return self.thickness + self.dome;
                }
                let rho = (r / radius_at(corners, angle(p))).min(1.0);
                self.thickness + self.dome * (1.0 - rho * rho)
            }
        }
    }

    /// The height and its gradient at `p` for a face that rises with the depth or is
    /// flat; `None` for one that rises along rays (its normals come from its smooth
    /// radius).
    pub(crate) fn height_and_slope(&self, p: DVec2) -> Option<(f64, DVec2)> {
        if self.dome == 0.0 {
            return Some((self.thickness, DVec2::ZERO));
        }
        let Rise::Depth {
            edges,
            inside,
            deepest,
            table,
        } = &self.how
        else {
            return None;
        };
        let (d, grad) = match table.as_ref().and_then(|t| t.at(p, true)) {
            Some(near) => near,
            None if !inside.contains(p) => return Some((self.thickness, DVec2::ZERO)),
            None => depth(edges, p, true),
        };
        let s = d / deepest;
        if s >= 1.0 {
            return Some((self.thickness + self.dome, DVec2::ZERO));
        }
        Some((
            self.thickness + self.dome * s * (2.0 - s),
            self.dome * (2.0 - 2.0 * s) / deepest * grad,
        ))
    }

    /// The same field with its depth computed afresh at every point, never read from its
    /// table: what the table is measured against.
    #[cfg(test)]
    pub(crate) fn untabulated(&self) -> Self {
        let mut plain = self.clone();
        if let Rise::Depth { table, .. } = &mut plain.how {
            *table = None;
        }
        plain
    }

    /// How many of the table's cells are read from it (none for a face without one).
    #[cfg(test)]
    pub(crate) fn tabulated_cells(&self) -> usize {
        match &self.how {
            Rise::Depth { table: Some(t), .. } => t.usable.iter().filter(|&&u| u).count(),
            _ => 0,
        }
    }

    /// The depth at `p` ([`Pendant::depth_at`]) for a face that rises with it.
    pub(crate) fn depth(&self, p: DVec2) -> Option<f64> {
        match &self.how {
            Rise::Depth { edges, .. } => Some(depth(edges, p, false).0),
            Rise::Rays { .. } => None,
        }
    }

    /// The depth at `p` where `p` lies inside the outline of a face that rises with it.
    pub(crate) fn depth_inside(&self, p: DVec2) -> Option<f64> {
        match &self.how {
            Rise::Depth { edges, inside, .. } if inside.contains(p) => {
                Some(depth(edges, p, false).0)
            }
            _ => None,
        }
    }
}

/// A face rising with the depth inside the outline `q`, `deepest` its deepest point's;
/// with `tabulated`, its depth tabulated for many queries.
fn depth_rise(q: &[DVec2], deepest: f64, tabulated: bool) -> Rise {
    let edges = Box::new(Edges::of(q));
    let inside = Inside::new(&[q.to_vec()]);
    let table = tabulated.then(|| Table::of(&edges, &inside));
    Rise::Depth {
        edges,
        inside,
        deepest,
        table,
    }
}

/// How many grid steps span a pillow's outline's longer side in its [`Table`].
const TABLE_STEPS: f64 = 128.0;

/// How far from the outline, in grid steps, a cell's corners must lie to be read from
/// the [`Table`]: so that all of it lies inside (every point of a cell lies within half
/// its diagonal, 0.71 of a step, of one of its corners, each inside the outline).
const TABLE_MARGIN: f64 = 0.75;

/// How far a cell's patch may stray from the depth at its middle, mm, for the cell to be
/// read from the [`Table`] (fifty nanometres, half the finest tolerance a design may
/// ask, [`crate::geom::Tolerance::MIN_MM`]): the depth creases nowhere inside but bends
/// sharply by the outline's corners and in its narrows, which the cubic cannot follow.
const TABLE_ERROR_MM: f64 = 5e-5;

/// How far a cell's patch's slope may stray from the depth's at its middle for the cell
/// to be read from the [`Table`] (a normal turned by half a thousandth of a radian, a
/// raised motif's top moved by half a thousandth of its height).
const TABLE_SLOPE_ERROR: f64 = 5e-4;

/// A pillow's depth on a square grid over its outline's box: at each node inside the
/// outline its depth, its slopes times the step and its cross slope (by differences of
/// the slopes) times the step squared — a bicubic Hermite patch on each cell — and which
/// cells lie far enough inside to be read from it.
#[derive(Clone, Debug, PartialEq)]
struct Table {
    lo: DVec2,
    step: f64,
    /// Nodes along x and along y.
    nx: usize,
    ny: usize,
    /// Row by row (x fastest): depth, ∂x·step, ∂y·step, ∂xy·step².
    nodes: Vec<[f64; 4]>,
    /// Row by row, the (nx − 1)(ny − 1) cells.
    usable: Vec<bool>,
}

impl Table {
    /// The depth inside the outline of `edges` tabulated.
    fn of(edges: &Edges, inside: &Inside) -> Table {
        let (lo, hi) = edges.bounds();
        let step = (hi - lo).max_element() / TABLE_STEPS;
        let lo = lo - DVec2::splat(step);
        let (nx, ny) = (
            ((hi.x - lo.x) / step).ceil() as usize + 2,
            ((hi.y - lo.y) / step).ceil() as usize + 2,
        );
        let margin = TABLE_MARGIN * step;
        // Each node's depth and slopes where it lies inside the outline, and whether it
        // lies clear of it.
        let exact: Vec<Option<((f64, DVec2), bool)>> = (0..nx * ny)
            .into_par_iter()
            .with_min_len(64)
            .map(|k| {
                let p = lo + step * DVec2::new((k % nx) as f64, (k / nx) as f64);
                inside.contains(p).then(|| {
                    let (d, slope) = depth(edges, p, true);
                    // The outline lies at least depth/(2√2) from a point inside it
                    // ([`distance_at_least`]): only a point near it is measured.
                    let clear = distance_at_least(d) >= margin
                        || (0..edges.len()).all(|k| {
                            let (a, b) = edges.edge(k);
                            distance_to_segment(p, a, b) >= margin
                        });
                    ((d, slope), clear)
                })
            })
            .collect();
        let at = |i: usize, j: usize| exact[j * nx + i].map(|(d, _)| d);
        let mut nodes = vec![[f64::NAN; 4]; nx * ny];
        for j in 1..ny - 1 {
            for i in 1..nx - 1 {
                // A clear node, its cross slope from its neighbours' slopes (each inside:
                // the depth is smooth there, clear of the outline or not).
                let (Some(((d, g), true)), Some(w), Some(e), Some(s), Some(n)) = (
                    exact[j * nx + i],
                    at(i - 1, j),
                    at(i + 1, j),
                    at(i, j - 1),
                    at(i, j + 1),
                ) else {
                    continue;
                };
                let cross = ((n.1.x - s.1.x) + (e.1.y - w.1.y)) / 4.0 * step;
                nodes[j * nx + i] = [d, g.x * step, g.y * step, cross];
            }
        }
        let mut table = Table {
            lo,
            step,
            nx,
            ny,
            nodes,
            usable: Vec::new(),
        };
        // A cell is read from the table where its corners are tabulated and its patch
        // meets the depth at its middle (where a cubic's error is largest) within
        // TABLE_ERROR_MM, its slope within TABLE_SLOPE_ERROR.
        table.usable = (0..(nx - 1) * (ny - 1))
            .into_par_iter()
            .with_min_len(64)
            .map(|c| {
                let (i, j) = (c % (nx - 1), c / (nx - 1));
                let corners = [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)];
                if corners
                    .iter()
                    .any(|&(a, b)| table.nodes[b * nx + a][0].is_nan())
                {
                    return false;
                }
                let mid = lo + step * DVec2::new(i as f64 + 0.5, j as f64 + 0.5);
                let (d, slope) = table.patch((i, j), DVec2::splat(0.5), true);
                let (want, want_slope) = depth(edges, mid, true);
                (d - want).abs() < TABLE_ERROR_MM
                    && (slope - want_slope).length() < TABLE_SLOPE_ERROR
            })
            .collect();
        table
    }

    /// The depth at `p` and, with `slope`, its gradient, where `p` lies in a cell read
    /// from the table (every such cell lies inside the outline).
    fn at(&self, p: DVec2, slope: bool) -> Option<(f64, DVec2)> {
        let g = (p - self.lo) / self.step;
        let (i, j) = (g.x.floor(), g.y.floor());
        if !(i >= 0.0 && j >= 0.0 && i < (self.nx - 1) as f64 && j < (self.ny - 1) as f64) {
            return None;
        }
        let (i, j) = (i as usize, j as usize);
        if !self.usable[j * (self.nx - 1) + i] {
            return None;
        }
        Some(self.patch((i, j), g - DVec2::new(i as f64, j as f64), slope))
    }

    /// Cell `(i, j)`'s patch at `local` within it (each coordinate from 0 to 1): the depth
    /// and, with `slope`, its gradient.
    fn patch(&self, (i, j): (usize, usize), local: DVec2, slope: bool) -> (f64, DVec2) {
        let (s, t) = (local.x, local.y);
        // Hermite's value and slope bases at 0 and 1, and their derivatives.
        let basis = |s: f64| {
            let (s2, s3) = (s * s, s * s * s);
            (
                [2.0 * s3 - 3.0 * s2 + 1.0, -2.0 * s3 + 3.0 * s2],
                [s3 - 2.0 * s2 + s, s3 - s2],
                [6.0 * s2 - 6.0 * s, -6.0 * s2 + 6.0 * s],
                [3.0 * s2 - 4.0 * s + 1.0, 3.0 * s2 - 2.0 * s],
            )
        };
        let (hs, gs, dhs, dgs) = basis(s);
        let (ht, gt, dht, dgt) = basis(t);
        let (mut d, mut ds, mut dt) = (0.0, 0.0, 0.0);
        for b in 0..2 {
            for a in 0..2 {
                let [f, fx, fy, fxy] = self.nodes[(j + b) * self.nx + i + a];
                d += f * hs[a] * ht[b]
                    + fx * gs[a] * ht[b]
                    + fy * hs[a] * gt[b]
                    + fxy * gs[a] * gt[b];
                if slope {
                    ds += f * dhs[a] * ht[b]
                        + fx * dgs[a] * ht[b]
                        + fy * dhs[a] * gt[b]
                        + fxy * dgs[a] * gt[b];
                    dt += f * hs[a] * dht[b]
                        + fx * gs[a] * dht[b]
                        + fy * hs[a] * dgt[b]
                        + fxy * gs[a] * dgt[b];
                }
            }
        }
        (d, DVec2::new(ds, dt) / self.step)
    }
}

/// A point's angle about the origin, in (−π, π].
fn angle(p: DVec2) -> f64 {
    p.y.atan2(p.x)
}

/// Where the ray from the origin along `theta` meets a star-shaped outline (its corners by
/// angle): the edge whose corners' angles hold `theta`, found by bisection, and its
/// neighbours, so that a ray through a corner meets one of them.
fn radius_at(corners: &[(f64, DVec2)], theta: f64) -> f64 {
    let n = corners.len();
    let k = corners.partition_point(|&(a, _)| a <= theta);
    // The edge from corner k − 1 to corner k holds theta (k = 0 or n: the edge across the
    // angle's wrap, from the last corner to the first).
    let dir = DVec2::from_angle(theta);
    (0..3)
        .filter_map(|j| {
            let i = (k + n + j - 2) % n;
            super::ray_meets(dir, corners[i].1, corners[(i + 1) % n].1)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The least distance from a point inside an outline to the outline, given the point's
/// [`depth`] there: depth/(2√2). Every point of the outline lies at least δ from the
/// point (δ its distance to the outline), and the outline runs from its nearest point
/// both ways at least δ before it is 2δ away (or winds round the point within 2δ, over
/// a length of at least 2πδ): F ≥ 2δ/(2δ)³ = 1/(4δ²), and the depth √(2/F) ≤ 2√2·δ.
fn distance_at_least(depth: f64) -> f64 {
    depth / (2.0 * std::f64::consts::SQRT_2)
}

/// How many edges the depth's sum takes at a time: each run's terms are found side by
/// side (so the compiler can work on several edges in one instruction) and then added in
/// order, so the sum is the same as one term at a time.
const RUN: usize = 16;

/// The depth at `p` inside a pillow's outline (√(2/F), F the integral of |p − q|⁻³ round
/// it, in closed form on each edge), and with `slope` its gradient.
fn depth(edges: &Edges, p: DVec2, slope: bool) -> (f64, DVec2) {
    let n = edges.tx.len();
    let (mut f, mut grad) = (0.0, DVec2::ZERO);
    let mut r = [0.0; RUN + 1];
    let (mut term, mut gx, mut gy) = ([0.0; RUN], [0.0; RUN], [0.0; RUN]);
    for first in (0..n).step_by(RUN) {
        let len = RUN.min(n - first);
        // Each corner's distance from p, the run's last end too (each edge starts where
        // the last ended, so each is found once).
        let (x, y) = (&edges.x[first..=first + len], &edges.y[first..=first + len]);
        for ((r, &x), &y) in r.iter_mut().zip(x).zip(y) {
            *r = DVec2::new(x, y).distance(p);
        }
        let run = Run {
            x,
            y,
            tx: &edges.tx[first..first + len],
            ty: &edges.ty[first..first + len],
            r: &r[..=len],
        };
        let on_a_line = if slope {
            run.terms::<true>(p, &mut term, &mut gx, &mut gy)
        } else {
            run.terms::<false>(p, &mut term, &mut gx, &mut gy)
        };
        if on_a_line {
            return depth_one_by_one(edges, p, slope);
        }
        for k in 0..len {
            f += term[k];
            if slope {
                grad += DVec2::new(gx[k], gy[k]);
            }
        }
    }
    from_sum(f, grad)
}

/// The depth √(2/F) and its gradient from F and F's gradient (none where F is not
/// positive: on the outline).
fn from_sum(f: f64, grad: DVec2) -> (f64, DVec2) {
    if f <= 0.0 {
        return (0.0, DVec2::ZERO);
    }
    let depth = (2.0 / f).sqrt();
    (depth, -depth / (2.0 * f) * grad)
}

/// An outline's edges for the depth's sum, coordinate by coordinate: its corners (the
/// first again at the end, so edge k runs from corner k to corner k + 1) and each edge's
/// unit direction.
#[derive(Clone, Debug, PartialEq)]
struct Edges {
    x: Vec<f64>,
    y: Vec<f64>,
    tx: Vec<f64>,
    ty: Vec<f64>,
}

impl Edges {
    /// The edges of the closed outline `q`, those of no length left out.
    fn of(q: &[DVec2]) -> Edges {
        let mut e = Edges {
            x: Vec::new(),
            y: Vec::new(),
            tx: Vec::new(),
            ty: Vec::new(),
        };
        for i in 0..q.len() {
            let (start, end) = (q[i], q[(i + 1) % q.len()]);
            let len = start.distance(end);
            if len > 0.0 {
                let along = (end - start) / len;
                e.x.push(start.x);
                e.y.push(start.y);
                e.tx.push(along.x);
                e.ty.push(along.y);
            }
        }
        if let (Some(&x), Some(&y)) = (e.x.first(), e.y.first()) {
            e.x.push(x);
            e.y.push(y);
        }
        e
    }

    /// Edge `k`'s start and end.
    fn edge(&self, k: usize) -> (DVec2, DVec2) {
        (
            DVec2::new(self.x[k], self.y[k]),
            DVec2::new(self.x[k + 1], self.y[k + 1]),
        )
    }

    /// The corners' box.
    fn bounds(&self) -> (DVec2, DVec2) {
        (0..self.len()).map(|k| self.edge(k).0).fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(l, h), e| (l.min(e), h.max(e)),
        )
    }

    /// How many edges.
    fn len(&self) -> usize {
        self.tx.len()
    }
}

/// A run of an outline's edges ([`RUN`] or fewer): their corners (one more than the
/// edges), directions, and the corners' distances from the point asked.
struct Run<'a> {
    x: &'a [f64],
    y: &'a [f64],
    tx: &'a [f64],
    ty: &'a [f64],
    r: &'a [f64],
}

/// Which side of its foot a point along an edge lies: 1 at or past it, −1 short of it.
fn side(x: f64) -> f64 {
    if x >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// How far past the foot of the perpendicular from `p` an edge's line begins and ends
/// (along its direction), and `p`'s signed distance from the line.
fn along_and_across(p: DVec2, start: DVec2, end: DVec2, t: DVec2) -> (f64, f64, f64) {
    let a = start - p;
    (a.dot(t), (end - p).dot(t), a.perp_dot(t))
}

impl Run<'_> {
    /// Each edge's term of F at `p` into `term` and, with `SLOPE`, its gradient's x and
    /// y into `gx` and `gy`; true (and the terms not to be used) where `p` lies on an
    /// edge's line, which the closed form divides by.
    fn terms<const SLOPE: bool>(
        &self,
        p: DVec2,
        term: &mut [f64; RUN],
        gx: &mut [f64; RUN],
        gy: &mut [f64; RUN],
    ) -> bool {
        let mut on_a_line = false;
        for k in 0..self.tx.len() {
            let t = DVec2::new(self.tx[k], self.ty[k]);
            let (start, end) = (
                DVec2::new(self.x[k], self.y[k]),
                DVec2::new(self.x[k + 1], self.y[k + 1]),
            );
            let (x0, x1, signed) = along_and_across(p, start, end, t);
            let (r0, r1) = (self.r[k], self.r[k + 1]);
            let d = signed.abs();
            on_a_line |= d < 1e-12;
            term[k] = tails(x0, x1, r0, r1, d);
            if SLOPE {
                let g = tails_slope(x0, x1, r0, r1, signed, t);
                gx[k] = g.x;
                gy[k] = g.y;
            }
        }
        on_a_line
    }
}

/// An edge's term of F off its line: ∫ dx/(d² + x²)^{3/2} = x/(d²r) from `x0` to `x1`,
/// `r0` and `r1` the ends' distances, `d` the distance from the line (not zero).
/// x/(d²r) = sign(x)(1/d² − 1/(r(r + |x|))), the 1/d² parts cancelling when both ends lie
/// on one side of the foot; the two tails over one division: sign(x₀)/a₀ − sign(x₁)/a₁,
/// a = r(r + |x|).
fn tails(x0: f64, x1: f64, r0: f64, r1: f64, d: f64) -> f64 {
    let (a0, a1) = (r0 * (r0 + x0.abs()), r1 * (r1 + x1.abs()));
    let ends = if side(x0) != side(x1) {
        2.0 / (d * d)
    } else {
        0.0
    };
    ends + (side(x0) * a1 - side(x1) * a0) / (a0 * a1)
}

/// The gradient of [`tails`] with the point asked (`signed` its signed distance from the
/// line, `t` the edge's direction).
fn tails_slope(x0: f64, x1: f64, r0: f64, r1: f64, signed: f64, t: DVec2) -> DVec2 {
    let d = signed.abs();
    // ∂F/∂d = −[x(2x² + 3d²)/(d³r³)] from x₀ to x₁, written as sign(x)·2/d³ (the ends'
    // part) plus a remainder that stays finite as d → 0.
    let rest = |x: f64, r: f64| {
        let ax = x.abs();
        -side(x) * d * (3.0 * x * x + 4.0 * d * d)
            / ((2.0 * ax * ax * ax + 3.0 * ax * d * d + 2.0 * r * r * r) * r * r * r)
    };
    let ends_d = if side(x0) != side(x1) {
        -4.0 / (d * d * d)
    } else {
        0.0
    };
    let df_dd = ends_d - (rest(x1, r1) - rest(x0, r0));
    let df_dx = 1.0 / (r1 * r1 * r1) - 1.0 / (r0 * r0 * r0);
    // x₀, x₁ move as −t with p, d as −sign·(t.y, −t.x).
    -df_dx * t - df_dd * side(signed) * DVec2::new(t.y, -t.x)
}

/// [`depth`] an edge at a time: for a point on an edge's line (on the outline itself, or
/// in line with an edge), where the closed form takes the edge's line's own limit.
fn depth_one_by_one(edges: &Edges, p: DVec2, slope: bool) -> (f64, DVec2) {
    let mut f = 0.0;
    let mut grad = DVec2::ZERO;
    for k in 0..edges.len() {
        let (start, end) = edges.edge(k);
        let t = DVec2::new(edges.tx[k], edges.ty[k]);
        let (r0, r1) = (start.distance(p), end.distance(p));
        let (x0, x1, signed) = along_and_across(p, start, end, t);
        if signed.abs() < 1e-12 {
            if x0 <= 0.0 && x1 >= 0.0 {
                return (0.0, DVec2::ZERO);
            }
            f += (1.0 / (x0 * x0) - 1.0 / (x1 * x1)).abs() / 2.0;
            if slope {
                // ∂F/∂x₁ = 1/|x₁|³, ∂F/∂x₀ = −1/|x₀|³, both x moving as −t with p.
                let (r0, r1) = (x0.abs(), x1.abs());
                grad -= (1.0 / (r1 * r1 * r1) - 1.0 / (r0 * r0 * r0)) * t;
            }
            continue;
        }
        f += tails(x0, x1, r0, r1, signed.abs());
        if slope {
            grad += tails_slope(x0, x1, r0, r1, signed, t);
        }
    }
    from_sum(f, grad)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 30 mm chand's outline, as a pillow pendant's.
    fn chand() -> Vec<DVec2> {
        let spec = crate::units::UnitSpec::new("chand", 30.0);
        crate::units::profile(&spec)
            .unwrap()
            .outline(crate::geom::Tolerance::default())
            .points
    }

    #[test]
    fn a_point_inside_lies_at_least_its_depth_over_two_root_two_from_the_outline() {
        for name in ["chand", "khanch-koyali", "keri", "heart"] {
            let spec = crate::units::UnitSpec::new(name, 30.0);
            let q = crate::units::profile(&spec)
                .unwrap()
                .outline(crate::geom::Tolerance::default())
                .points;
            let edges = Edges::of(&q);
            let inside = Inside::new(std::slice::from_ref(&q));
            let (lo, hi) = edges.bounds();
            let (mut tried, mut tightest) = (0, f64::INFINITY);
            let n = 80;
            for c in 0..n * n {
                let s = DVec2::new((c % n) as f64 + 0.5, (c / n) as f64 + 0.5) / n as f64;
                let p = lo + (hi - lo) * s;
                if !inside.contains(p) {
                    continue;
                }
                let distance = (0..edges.len())
                    .map(|k| {
                        let (a, b) = edges.edge(k);
                        distance_to_segment(p, a, b)
                    })
                    .fold(f64::INFINITY, f64::min);
                let bound = distance_at_least(depth(&edges, p, false).0);
                assert!(bound <= distance, "{name} at {p}: {bound} > {distance}");
                tried += 1;
                tightest = tightest.min(distance / bound);
            }
            // The bound is a bound, not far off: the depth is near the distance by a
            // straight stretch.
            assert!(
                tried > 1000 && tightest < 3.5,
                "{name}: {tried}, {tightest}"
            );
        }
    }

    #[test]
    fn the_depth_summed_by_runs_is_the_depth_summed_edge_by_edge_bit_for_bit() {
        let q = chand();
        let edges = Edges::of(&q);
        assert!(edges.len() > 2 * RUN, "{} edges", edges.len());
        let (lo, hi) = edges.bounds();
        let n = 60;
        let grid = (0..n * n).map(|c| {
            let s = DVec2::new((c % n) as f64 + 0.5, (c / n) as f64 + 0.5) / n as f64;
            lo + (hi - lo) * s
        });
        // Points inside and out, on the outline's corners and in its edges' middles.
        let on = (0..edges.len()).flat_map(|k| {
            let (a, b) = edges.edge(k);
            [a, 0.5 * (a + b)]
        });
        let mut deep = 0;
        for p in grid.chain(on) {
            for slope in [false, true] {
                let (d, g) = depth(&edges, p, slope);
                let (want, want_g) = depth_one_by_one(&edges, p, slope);
                assert_eq!(d.to_bits(), want.to_bits(), "depth at {p}");
                assert_eq!(g.x.to_bits(), want_g.x.to_bits(), "slope at {p}");
                assert_eq!(g.y.to_bits(), want_g.y.to_bits(), "slope at {p}");
                deep += usize::from(d > 1.0);
            }
        }
        // On the outline the depth is zero; well inside, millimetres.
        assert!(deep > 500, "{deep} points over a millimetre deep");
        let (a, b) = edges.edge(3);
        assert_eq!(depth(&edges, a, true), (0.0, DVec2::ZERO));
        assert_eq!(depth(&edges, 0.5 * (a + b), false).0, 0.0);
    }
}
