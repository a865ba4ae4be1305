//! A pavé on the sheet: the close (hexagonal) packing its stones are laid in, and the
//! beads that hold them, each raised from the metal in the gap between three stones (or
//! between two and the edge of the pavé) and shared by them. Plane geometry only, in the
//! sheet's millimetres; the bodies stage stands the beads on the face.
//!
//! Uses `geom` (nothing else): the layout and the bodies stage call it.

use glam::DVec2;

/// A stone of a pavé on the sheet: its centre and its girdle's radius, mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seat {
    /// Its centre on the sheet, mm.
    pub at: DVec2,
    /// Its girdle's radius (the larger half of its size), mm.
    pub radius: f64,
}

/// A bead on the sheet: its centre and radius, mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bead {
    /// Its centre on the sheet, mm.
    pub at: DVec2,
    /// Its radius, mm.
    pub radius: f64,
}

/// How far a bead reaches over each girdle it holds: this share of the stone's width.
pub const BEAD_OVER: f64 = 0.08;

/// Two stones are neighbours when their centres stand closer than this many times the
/// sum of their radii (a hexagonal packing's nearest are about 1.1 times it, its next
/// √3 times that).
const NEIGHBOUR: f64 = 1.35;

/// The difference `b − a` on a sheet wrapping round every `period` mm in x (none: flat).
fn apart(a: DVec2, b: DVec2, period: Option<f64>) -> DVec2 {
    let mut d = b - a;
    if let Some(p) = period {
        d.x -= p * (d.x / p).round();
    }
    d
}

/// Each stone's neighbours (indices, ascending).
fn neighbours(seats: &[Seat], period: Option<f64>) -> Vec<Vec<usize>> {
    let mut out = vec![Vec::new(); seats.len()];
    for i in 0..seats.len() {
        for j in i + 1..seats.len() {
            let d = apart(seats[i].at, seats[j].at, period).length();
            if d < NEIGHBOUR * (seats[i].radius + seats[j].radius) {
                out[i].push(j);
                out[j].push(i);
            }
        }
    }
    out
}

/// The point of equal power to three circles (centres `p`, radii `r`): the gap between
/// them, as far from each girdle as from the others when the stones are alike.
fn radical_centre(p: [DVec2; 3], r: [f64; 3]) -> Option<DVec2> {
    let row = |k: usize| {
        let (a, b) = (p[0], p[k]);
        (
            2.0 * (b - a),
            b.length_squared() - a.length_squared() - r[k] * r[k] + r[0] * r[0],
        )
    };
    let ((n1, c1), (n2, c2)) = (row(1), row(2));
    let det = n1.perp_dot(n2);
    if det.abs() < 1e-12 {
        return None;
    }
    Some(DVec2::new(c1 * n2.y - c2 * n1.y, n1.x * c2 - n2.x * c1) / det)
}

/// The bead at `at` holding the stones `held`: as large as reaches `BEAD_OVER` of the
/// stone's width over the girdle furthest from it.
fn bead_at(at: DVec2, held: &[Seat], period: Option<f64>) -> Bead {
    let reach = held
        .iter()
        .map(|s| apart(s.at, at, period).length() - s.radius + 2.0 * BEAD_OVER * s.radius)
        .fold(0.0f64, f64::max);
    Bead { at, radius: reach }
}

/// The beads holding a pavé of `seats` on a sheet wrapping every `period` mm (none:
/// flat): one in each gap between three mutual neighbours, and one outside each edge of
/// the pavé (a pair of neighbours with a gap on one side only), mirrored over it, where
/// the setter raises it from the metal round the pavé. Centres on the sheet (wrapped
/// into `0..period`).
pub fn beads(seats: &[Seat], period: Option<f64>) -> Vec<Bead> {
    let near = neighbours(seats, period);
    let mut out = Vec::new();
    // Each edge's gaps: how many triangles it borders, and the one bead beside it.
    let mut sides: std::collections::HashMap<(usize, usize), (usize, DVec2)> =
        std::collections::HashMap::new();
    for i in 0..seats.len() {
        for (a, &j) in near[i].iter().enumerate() {
            for &k in &near[i][a + 1..] {
                if j < i || k < i || !near[j].contains(&k) {
                    continue;
                }
                let o = seats[i].at;
                let (pj, pk) = (
                    o + apart(o, seats[j].at, period),
                    o + apart(o, seats[k].at, period),
                );
                let Some(q) = radical_centre(
                    [o, pj, pk],
                    [seats[i].radius, seats[j].radius, seats[k].radius],
                ) else {
                    continue;
                };
                out.push(bead_at(q, &[seats[i], seats[j], seats[k]], period));
                for (x, y) in [(i, j), (i, k), (j, k)] {
                    let e = sides.entry((x.min(y), x.max(y))).or_insert((0, q));
                    e.0 += 1;
                }
            }
        }
    }
    let bordered: std::collections::HashSet<(usize, usize)> = sides.keys().copied().collect();
    let mut edges: Vec<_> = sides.into_iter().filter(|(_, s)| s.0 == 1).collect();
    edges.sort_by_key(|(k, _)| *k);
    for ((x, y), (_, q)) in edges {
        // Mirrored over the line through the pair.
        let a = seats[x].at;
        let b = a + apart(a, seats[y].at, period);
        let q = a + apart(a, q, period);
        let t = (b - a).normalize_or_zero();
        let foot = a + t * (q - a).dot(t);
        out.push(bead_at(2.0 * foot - q, &[seats[x], seats[y]], period));
    }
    // A pair with no third stone beside it (a row, a square grid): a bead either side,
    // where a third stone's gap would be.
    for (i, near_i) in near.iter().enumerate() {
        for &j in near_i.iter().filter(|&&j| j > i) {
            if bordered.contains(&(i, j)) {
                continue;
            }
            let a = seats[i].at;
            let d = apart(a, seats[j].at, period);
            let side = d.perp() / (2.0 * 3f64.sqrt());
            for q in [a + 0.5 * d + side, a + 0.5 * d - side] {
                out.push(bead_at(q, &[seats[i], seats[j]], period));
            }
        }
    }
    if let Some(p) = period {
        for b in &mut out {
            b.at.x = b.at.x.rem_euclid(p);
        }
    }
    out
}

/// Centres of a close packing of stones `pitch` mm apart centre to centre (the stone
/// and the gap) in rows along x, over a sheet `width` mm across whose rows run from
/// `low` to `high` in y. On a sheet wrapping every `period` mm, each row has as many as
/// fit round it, spaced evenly (a little over `pitch`), and the rows are drawn together
/// until the stones of neighbouring rows stand `pitch` apart; otherwise the rows are
/// `pitch`·√3/2 apart and each as long as `length` allows. The rows are centred between
/// `low` and `high`.
pub fn lattice(pitch: f64, period: Option<f64>, length: f64, low: f64, high: f64) -> Vec<DVec2> {
    let (along, rise) = match period {
        Some(p) => {
            let n = (p / pitch).floor().max(1.0);
            let s = p / n;
            (s, (pitch * pitch - 0.25 * s * s).max(0.0).sqrt())
        }
        None => (pitch, pitch * 0.75f64.sqrt()),
    };
    if high < low || rise <= 0.0 {
        return Vec::new();
    }
    let rows = ((high - low) / rise).floor() as usize + 1;
    let first = 0.5 * (low + high) - 0.5 * (rows - 1) as f64 * rise;
    let per_row = match period {
        Some(p) => (p / along).round() as usize,
        None => (length / along).floor() as usize + 1,
    };
    let start = match period {
        Some(_) => 0.0,
        None => 0.5 * (length - (per_row - 1) as f64 * along),
    };
    let mut out = Vec::with_capacity(rows * per_row);
    for r in 0..rows {
        let shift = if r % 2 == 1 { 0.5 * along } else { 0.0 };
        let y = first + r as f64 * rise;
        for i in 0..per_row {
            let x = start + shift + i as f64 * along;
            if period.is_some() || x <= length - start + 1e-9 {
                out.push(DVec2::new(x, y));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wrapped_lattice_s_neighbours_stand_the_pitch_apart_or_a_little_more() {
        // 54.4 mm round, 2.15 mm pitch: 25 to a row at 2.176 mm, rows 1.87 mm apart.
        let pitch = 2.15;
        let pts = lattice(pitch, Some(54.4), 54.4, 1.5, 5.5);
        assert_eq!(pts.len(), 3 * 25);
        let mut nearest = f64::INFINITY;
        let mut furthest_neighbour: f64 = 0.0;
        for (i, a) in pts.iter().enumerate() {
            for b in &pts[i + 1..] {
                let d = apart(*a, *b, Some(54.4)).length();
                nearest = nearest.min(d);
                if d < 1.2 * pitch {
                    furthest_neighbour = furthest_neighbour.max(d);
                }
            }
        }
        assert!((nearest - pitch).abs() < 1e-9, "{nearest}");
        assert!((furthest_neighbour - 54.4 / 25.0).abs() < 1e-9);
    }

    #[test]
    fn each_gap_of_three_stones_gets_a_bead_and_each_edge_of_the_pave_one_outside() {
        // Two rows of three on a flat sheet: 4 triangles inside, 6 edges round them.
        let pts = lattice(2.2, None, 4.4, 0.0, 2.0);
        assert_eq!(pts.len(), 5, "{pts:?}");
        let seats: Vec<Seat> = pts.iter().map(|&at| Seat { at, radius: 1.0 }).collect();
        let b = beads(&seats, None);
        // 5 stones (3 + 2): 3 triangles, their hull 5 edges.
        assert_eq!(b.len(), 3 + 5, "{b:?}");
        // An inner bead: 2.2/√3 from each centre, reaching BEAD_OVER × 2 mm over.
        let inner = b[0];
        let d = inner.at.distance(seats[0].at);
        assert!((d - 2.2 / 3f64.sqrt()).abs() < 1e-9, "{d}");
        assert!((inner.radius - (d - 1.0 + 2.0 * BEAD_OVER)).abs() < 1e-9);
        // None of the beads lies inside a girdle.
        for bead in &b {
            for s in &seats {
                assert!(bead.at.distance(s.at) > s.radius, "{bead:?}");
            }
        }
    }
}
