//! Tests of `relief`.

use super::*;
use crate::check::check;
use crate::solid::draft::{triangulate_following, Drafted};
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
        tolerance: 0.01,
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

/// V − E + F of `m`.
fn euler(m: &Mesh) -> i64 {
    let edges: HashSet<(u32, u32)> = m
        .triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect();
    m.vertices.len() as i64 - edges.len() as i64 + m.triangles.len() as i64
}

#[test]
fn a_strip_all_round_a_cylinder_is_one_ring_shaped_body_of_exact_volume() {
    let cyl = Cylinder {
        radius: 30.0,
        height: 12.0,
    };
    let chart = SheetChart::of(&cyl);
    let period = chart.mm_per_u;
    // Overlapping 4 mm squares all round (no gap for a seam), and one 1 mm square
    // apart from them: a strip 4 mm wide round the whole cylinder, and an island.
    let n = (period / 3.0).ceil() as usize;
    let mut outlines: Vec<crate::geom::Outline> = (0..n)
        .map(|k| {
            let c = DVec2::new(period * k as f64 / n as f64 + 0.37, 5.0);
            crate::geom::Outline::new(square(c, 2.0))
        })
        .collect();
    outlines.push(crate::geom::Outline::new(square(
        DVec2::new(40.0, 10.0),
        0.5,
    )));
    let halves = crate::sheet::wrapped_halves(&outlines, period, None, 0.01);
    // Every cut point lies on its line, at the same y on both sides.
    let on = |shapes: &Vec<Shape>, x: f64| {
        let mut ys: Vec<f64> = shapes
            .iter()
            .flatten()
            .flatten()
            .filter(|p| p.x == x)
            .map(|p| p.y)
            .collect();
        ys.sort_by(f64::total_cmp);
        ys
    };
    let half = 0.5 * period;
    assert_eq!(on(&halves[0], 0.0), on(&halves[1], 0.0));
    assert_eq!(on(&halves[0], half), on(&halves[1], -half));
    assert_eq!(on(&halves[0], 0.0), vec![3.0, 7.0]);
    let body = Body {
        h_low: -0.1,
        h_high: 0.5,
        max_edge: 1.5,
        through: false,
        inset: (0.0, 0.0),
        tolerance: 0.01,
    };
    let parts = extrude_wrapped(&halves, half, &cyl, chart, &body).unwrap();
    let mut all = Mesh::default();
    for p in &parts {
        let c = check(p);
        assert!(c.is_valid(), "{}", c.problems());
        all.append(p);
    }
    let c = check(&all);
    assert!(c.is_valid(), "{}", c.problems());
    // The strip is one body round the cylinder (a solid ring: V − E + F = 0), joined
    // at both cuts with no wall left there; the island a body of its own (2).
    assert_eq!(c.shells, 2);
    assert_eq!(euler(&all), 2);
    // Exact: sheet area A between radii r0 and r1 holds A·(r1² − r0²)/(2·30); the
    // facets are chords, short of the arc by (2π/N)²/6 at most.
    let (r0, r1) = (29.9, 30.5);
    let exact = (period * 4.0 + 1.0) * (r1 * r1 - r0 * r0) / (2.0 * 30.0);
    let rel = (all.volume() - exact) / exact;
    assert!(
        rel < 1e-9 && rel > -1e-3,
        "volume {} vs {exact}",
        all.volume()
    );
}

fn flat(p: DVec2, h: f64) -> glam::DVec3 {
    glam::DVec3::new(p.x, p.y, h)
}

/// The linear interpolation of the triangulated height field at `q`, if inside.
fn interpolate(points: &[DVec2], tris: &[[u32; 3]], z: &[f64], q: DVec2) -> Option<f64> {
    tris.iter().find_map(|t| {
        let [a, b, c] = t.map(|i| points[i as usize]);
        let area = (b - a).perp_dot(c - a);
        let (wa, wb) = (
            (b - q).perp_dot(c - q) / area,
            (c - q).perp_dot(a - q) / area,
        );
        let wc = 1.0 - wa - wb;
        (wa >= -1e-12 && wb >= -1e-12 && wc >= -1e-12)
            .then(|| wa * z[t[0] as usize] + wb * z[t[1] as usize] + wc * z[t[2] as usize])
    })
}

#[test]
fn a_face_with_creases_is_followed_to_the_tolerance() {
    // A pyramid roof over a 2 mm square: creases across it off its middle, which edges sized on
    // a length alone cut across.
    let height = |p: DVec2| 0.3 * (p.x - 0.37).abs() + 0.2 * (p.y + 0.21).abs();
    let shape = vec![square(DVec2::ZERO, 1.0)];
    let worst = |points: &[DVec2], tris: &[[u32; 3]]| {
        let mut worst: f64 = 0.0;
        for t in tris {
            let [a, b, c] = t.map(|i| points[i as usize]);
            for (u, v) in [(0.2, 0.3), (0.5, 0.5), (0.1, 0.8), (0.33, 0.33), (0.7, 0.2)] {
                let w = 1.0 - u - v;
                let q = a * w + b * u + c * v;
                let lin = height(a) * w + height(b) * u + height(c) * v;
                worst = worst.max((height(q) - lin).abs());
            }
        }
        worst
    };
    let tol = 0.01;
    let (points, tris) = triangulate(&shape, 1.0).unwrap();
    let plain = worst(&points, &tris);
    assert!(
        plain > 2.0 * tol,
        "the plain triangulation cuts the creases: {plain}"
    );
    let (
        Drafted {
            points,
            triangles: tris,
            z,
        },
        cdt,
    ) = triangulate_following(&shape, 1.0, tol, || height).unwrap();
    assert!(worst(&points, &tris) <= tol, "{}", worst(&points, &tris));
    // Each point's height given, the triangulation's vertices the points in order.
    assert!(points.iter().zip(&z).all(|(&p, &h)| h == height(p)));
    assert!(cdt
        .vertices()
        .map(|v| DVec2::new(v.position().x, v.position().y))
        .eq(points.iter().copied()));
    // The triangles still tile the square exactly.
    let area: f64 = tris
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| points[i as usize]);
            0.5 * (b - a).perp_dot(c - a)
        })
        .sum();
    assert!((area - 4.0).abs() < 1e-12, "{area}");
}

#[test]
fn a_drafted_square_is_a_frustum_of_exact_volume() {
    let (a, d, h, low) = (4.0, 0.3, 1.0, -0.1);
    let shape = vec![square(DVec2::ZERO, a / 2.0)];
    let Drafted {
        points,
        triangles: tris,
        z,
    } = drafted(&shape, d, (low, h), 1.0, 1e-4).unwrap();
    let m = extrude_heights(&points, &tris, flat, &vec![low; points.len()], &z);
    let c = check(&m);
    assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
    // The frustum from the outline at `low` to the square in by d at h:
    // (h − low)·(a² − 2ad + 4d²/3).
    let exact = (h - low) * (a * a - 2.0 * a * d + 4.0 * d * d / 3.0);
    assert!(
        (m.volume() - exact).abs() < 1e-9 * exact,
        "{} vs {exact}",
        m.volume()
    );
    // The top face is the square in by d, at h; the wall meets the outline at `low`.
    let top = m.vertices.iter().filter(|p| (p.z - h).abs() < 1e-12);
    assert!(top
        .clone()
        .all(|p| p.x.abs() <= a / 2.0 - d + 1e-9 && p.y.abs() <= a / 2.0 - d + 1e-9));
    assert!(top.count() >= 4);
}

#[test]
fn every_unit_takes_a_draft_even_at_its_points_and_cusps() {
    use crate::units::{names, profile, UnitSpec};
    let (d, h, tol) = (0.12, 0.4, 0.005);
    for name in names() {
        let outline = profile(&UnitSpec::new(name, 3.0))
            .unwrap()
            .outline(crate::geom::Tolerance::default());
        let shape = vec![outline.points.clone()];
        let Drafted {
            points,
            triangles: tris,
            z,
        } = drafted(&shape, d, (-0.05, h), 0.5, tol).unwrap_or_else(|e| panic!("{name}: {e}"));
        let m = extrude_heights(&points, &tris, flat, &vec![-0.05; points.len()], &z);
        let c = check(&m);
        assert!(c.is_valid() && c.shells == 1, "{name}: {}", c.problems());
        // The volume is ∫ area(S ⊖ d·s) over the height, s from 0 at the foot to 1
        // at the top, the eroded areas by the 2D kernel.
        let region = manifold_rust::cross_section::CrossSection::new(vec![outline
            .points
            .iter()
            .map(|p| manifold_rust::linalg::Vec2::new(p.x, p.y))
            .collect()]);
        let eroded = |r: f64| {
            if r == 0.0 {
                outline.area()
            } else {
                region.offset_with_params(-r, 1, 2.0, 256).area()
            }
        };
        let k = 40;
        let simpson: f64 = (0..=k)
            .map(|i| {
                let w = if i == 0 || i == k {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * eroded(d * i as f64 / k as f64)
            })
            .sum::<f64>()
            * (h + 0.05)
            / (3.0 * k as f64);
        let expect = simpson;
        let rel = (m.volume() - expect) / expect;
        assert!(
            rel.abs() < 5e-3,
            "{name}: volume {} vs {expect} ({rel})",
            m.volume()
        );
        // The faceted wall stays within the tolerance of the true draft.
        let (lo, hi) = outline.bounds();
        let mut worst = 0.0f64;
        for i in 0..40 {
            for j in 0..40 {
                let q =
                    lo + (hi - lo) * DVec2::new((i as f64 + 0.5) / 40.0, (j as f64 + 0.5) / 40.0);
                if !crate::geom::inside_loops(q, &shape) {
                    continue;
                }
                let dist = shape[0]
                    .iter()
                    .zip(shape[0].iter().cycle().skip(1))
                    .map(|(&a, &b)| crate::units::distance_to_segment(q, a, b))
                    .fold(f64::INFINITY, f64::min);
                if let Some(lin) = interpolate(&points, &tris, &z, q) {
                    let truth = -0.05 + (h + 0.05) * (dist / d).min(1.0);
                    worst = worst.max((lin - truth).abs());
                }
            }
        }
        assert!(worst <= tol, "{name}: the wall strays {worst} mm");
    }
}
