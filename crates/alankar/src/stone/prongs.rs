//! A prong setting's metal, in the stone's frame: round wires standing up round the
//! girdle from below the face, each leaning in over the crown to a round tip or tapering
//! to a claw's, and a gallery ring under the girdle joining them. The seat (the stone grown by the
//! clearance) is cut from them after, so each prong takes the girdle's and the crown's
//! shape where it holds the stone: its bearing and its contact.

use std::f64::consts::TAU;

use glam::{DVec2, DVec3};

use super::{Set, Stone, Tip};
use crate::geom::{barycentric, Tolerance};
use crate::mesh::Mesh;

/// Where prong `k` of `n` stands: its ray's angle from +x (the first half a step from +y,
/// so four prongs hold a round or a princess at its corners).
fn prong_angle(k: usize, n: usize) -> f64 {
    std::f64::consts::FRAC_PI_2 + std::f64::consts::PI / n as f64 + TAU * k as f64 / n as f64
}

/// The girdle's point on the ray at `angle` (the girdle is seen whole from its centre).
fn on_girdle(ring: &[DVec2], angle: f64) -> DVec2 {
    let d = DVec2::from_angle(angle);
    let n = ring.len();
    let mut best: Option<f64> = None;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        // d·t = a + (b − a)·s, for t > 0 and s in [0, 1].
        let e = b - a;
        let den = d.perp_dot(e);
        if den.abs() < 1e-15 {
            continue;
        }
        let t = a.perp_dot(e) / den;
        let s = a.perp_dot(d) / den;
        if t > 0.0 && (-1e-12..=1.0 + 1e-12).contains(&s) {
            best = Some(best.map_or(t, |b: f64| b.max(t)));
        }
    }
    d * best.unwrap_or(0.0)
}

/// The metal of `set`'s prongs, its wires reaching `sink_mm` below the face; `seat` the
/// stone grown by the clearance (cut from them after), which a claw lies on.
pub(super) fn metal(
    set: &Set,
    ring: &[DVec2],
    seat: &Mesh,
    sink_mm: f64,
    tol: Tolerance,
) -> Vec<Mesh> {
    let st: &Stone = &set.stone;
    let s = &set.setting;
    let r = 0.5 * s.prong_mm;
    let (c, half) = (s.clearance_mm, 0.5 * st.girdle_mm());
    let face = set.face_z();
    let mut out = Vec::new();
    for k in 0..s.prongs {
        let angle = prong_angle(k, s.prongs);
        let out_dir = DVec2::from_angle(angle);
        let edge = on_girdle(ring, angle);
        // The wire's axis a quarter of its diameter outside the girdle, so the seat cuts a
        // bearing into it; from under the face up past the girdle, then leaning in over
        // the crown to its tip, a third of the crown up and as far in as it is thick.
        let foot = (edge + out_dir * (c + 0.5 * r)).extend(face - sink_mm);
        let knee = (edge + out_dir * (c + 0.5 * r)).extend(half);
        let (tip, tip_r) = match s.tip {
            Tip::Round => ((edge - out_dir * (0.6 * r)).extend(half + s.over_mm), r),
            // A claw reaches further in over the crown than a ball does (a wire's
            // thickness past the girdle, half the way to the table at most), its point a
            // third of the wire thick lying half sunk in the seat there (the seat cut
            // from it, it bears on the crown along its underside).
            Tip::Claw => {
                let rt = CLAW_POINT * r;
                let table = match st.cut.style {
                    super::Style::Brilliant | super::Style::Step => st.proportions.table,
                    _ => 0.0,
                };
                let to_table = edge.length() * (1.0 - table.clamp(0.0, 1.0));
                let at = edge - out_dir * (2.0 * r).min(0.5 * to_table);
                let z = top_of(seat, at).unwrap_or(half + s.over_mm);
                (at.extend(z + 0.5 * rt), rt)
            }
        };
        out.push(rod(foot, knee, r, r, tol));
        out.push(rod(knee, tip, r, tip_r, tol));
        out.push(ball(knee, r, tol));
        out.push(ball(tip, tip_r, tol));
    }
    // The gallery: a band round the girdle, clear of it by the clearance, a third of the
    // way down the pavilion, as deep as a prong is thick.
    let z1 = -half - 0.3 * st.pavilion_mm();
    let inner: Vec<DVec2> = super::setting::grown(ring, c, tol);
    let outer: Vec<DVec2> = super::setting::grown(ring, c + 1.5 * r, tol);
    if let Some(band) = super::flat::band(&outer, &inner, z1 - 1.4 * r, z1) {
        out.push(band);
    }
    out
}

/// A claw's point's radius over the wire's.
const CLAW_POINT: f64 = 1.0 / 3.0;

/// The highest point of `mesh` straight over `p` (seen from above), if any.
pub(super) fn top_of(mesh: &Mesh, p: DVec2) -> Option<f64> {
    mesh.triangles
        .iter()
        .filter_map(|t| {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
            let (a2, b2, c2) = (a.truncate(), b.truncate(), c.truncate());
            // A triangle seen edge on from above covers nothing.
            if (b2 - a2).perp_dot(c2 - a2).abs() < 1e-15 {
                return None;
            }
            let (wb, wc) = barycentric(p, a2, b2, c2)?;
            (wb >= 0.0 && wc >= 0.0 && wb + wc <= 1.0)
                .then_some(a.z + wb * (b.z - a.z) + wc * (c.z - a.z))
        })
        .fold(None, |best: Option<f64>, z| {
            Some(best.map_or(z, |b| b.max(z)))
        })
}

/// A closed round rod from `a` (radius `ra`) to `b` (radius `rb`), faceted to `tol`, its
/// ends flat.
fn rod(a: DVec3, b: DVec3, ra: f64, rb: f64, tol: Tolerance) -> Mesh {
    let n = tol.arc_segments(ra.max(rb), TAU).max(12);
    let axis = (b - a).normalize();
    let u = axis.any_orthonormal_vector();
    let v = axis.cross(u);
    let round: Vec<DVec3> = (0..n)
        .map(|i| {
            let t = TAU * i as f64 / n as f64;
            t.cos() * u + t.sin() * v
        })
        .collect();
    let lower: Vec<DVec3> = round.iter().map(|&q| a + ra * q).collect();
    let upper: Vec<DVec3> = round.iter().map(|&q| b + rb * q).collect();
    super::setting::capped(a, &lower, b, &upper)
}

/// A closed ball about `centre` of radius `r`, faceted to `tol`.
fn ball(centre: DVec3, r: f64, tol: Tolerance) -> Mesh {
    let rings = tol.arc_segments(r, std::f64::consts::PI).max(6);
    let around = tol.arc_segments(r, TAU).max(12);
    let mut m = Mesh::default();
    m.vertices.push(centre - DVec3::Z * r);
    for j in 1..rings {
        let phi = std::f64::consts::PI * j as f64 / rings as f64 - std::f64::consts::FRAC_PI_2;
        for i in 0..around {
            let t = TAU * i as f64 / around as f64;
            m.vertices
                .push(centre + r * DVec3::new(phi.cos() * t.cos(), phi.cos() * t.sin(), phi.sin()));
        }
    }
    m.vertices.push(centre + DVec3::Z * r);
    let at = |j: usize, i: usize| (1 + (j - 1) * around + i % around) as u32;
    let top = (m.vertices.len() - 1) as u32;
    for i in 0..around {
        m.triangles.push([0, at(1, i + 1), at(1, i)]);
        m.triangles
            .push([top, at(rings - 1, i), at(rings - 1, i + 1)]);
        for j in 1..rings - 1 {
            let (a, b, c, d) = (at(j, i), at(j, i + 1), at(j + 1, i + 1), at(j + 1, i));
            m.triangles.push([a, b, c]);
            m.triangles.push([a, c, d]);
        }
    }
    m
}
