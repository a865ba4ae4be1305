//! Tests of `ring`.

use super::*;
use crate::check::check;
use crate::piece::{measured_inner_diameter, ring_size_mm};

fn us7() -> Ring {
    Ring {
        inner_diameter_mm: ring_size_mm("US 7").unwrap(),
        width_mm: 4.0,
        thickness_mm: 1.8,
        edge_mm: 1.1,
        comfort_mm: 0.25,
        top: RaisedTop::default(),
    }
}

#[test]
fn faces_keep_the_exact_volume_in_few_facets_within_the_tolerance() {
    let d_shape = Ring {
        inner_diameter_mm: 60.325,
        width_mm: 8.0,
        thickness_mm: 2.5,
        edge_mm: 1.2,
        comfort_mm: 0.0,
        top: RaisedTop::default(),
    };
    let flat_face = Ring {
        edge_mm: 1.8,
        ..us7()
    };
    // A 6 mm tube bent into a 2-8 kada: its face and bore meet with no flat edge.
    let round = Ring {
        inner_diameter_mm: 63.5,
        width_mm: 6.0,
        thickness_mm: 6.0,
        edge_mm: 3.0,
        comfort_mm: 3.0,
        top: RaisedTop::default(),
    };
    let torus = 2.0 * PI * PI * (round.inner_radius() + 3.0) * 9.0;
    assert!((round.exact_volume() - torus).abs() < 1e-9 * torus);
    assert!(round.faces(Tolerance::default()).is_some());
    for (name, r) in [
        ("US 7", us7()),
        ("D-shape", d_shape),
        ("flat face", flat_face),
        ("round", round),
    ] {
        let tol = Tolerance::default();
        let m = r.base_mesh(tol);
        let c = check(&m.as_written());
        assert!(c.is_valid() && c.shells == 1, "{name}: {}", c.problems());
        // The work estimate counts what is made.
        assert_eq!(r.base_mesh_triangles(tol), m.triangles.len(), "{name}");
        // The plain band's volume is the exact one (the inscribed faceting lost
        // up to RING_VOLUME_REL_TOL of it), in a fifth of the triangles or fewer (little
        // more than half, for a round section, whose bore takes one facet to each of the
        // face's).
        let rel = (m.volume() - r.exact_volume()) / r.exact_volume();
        assert!(rel.abs() < 1e-9, "{name}: volume off by {rel}");
        let inscribed = r.faceted(tol).1;
        let share = if r.is_round() { 55 } else { 20 };
        assert!(
            100 * m.triangles.len() <= share * inscribed.triangles.len(),
            "{name}: {} triangles against {}",
            m.triangles.len(),
            inscribed.triangles.len()
        );
        // Every corner of the face within the tolerance of the true face, and the
        // bore never under its nominal size.
        // (Off the face along its normal: from the arc's centre in the section.)
        let off = |p: DVec2| match r.outer_arc() {
            Some(a) => p.distance(a.centre) - a.radius,
            None => p.x - (r.inner_radius() + r.thickness_mm),
        };
        let mid = r.inner_radius() + 0.5 * (r.comfort_mm + r.edge_mm);
        for v in &m.vertices {
            let p = DVec2::new(v.truncate().length(), v.z);
            if p.x > mid {
                let off = off(p);
                assert!(
                    off.abs() <= tol.mm(),
                    "{name}: a corner {off} mm off the face"
                );
            }
        }
        let bore = measured_inner_diameter(&m.as_written());
        assert!(
            bore >= r.inner_diameter_mm,
            "{name}: bore {bore} undersized"
        );
        assert!(
            bore - r.inner_diameter_mm <= 2.0 * tol.mm(),
            "{name}: bore {bore}"
        );
    }
}

#[test]
fn a_us_7_ring_is_a_valid_solid_with_a_true_bore_and_volume() {
    let r = us7();
    let m = r.base_mesh(Tolerance::default());
    let c = check(&m.as_written());
    assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
    let d = measured_inner_diameter(&m.as_written());
    assert!((17.32..=17.34).contains(&d), "bore {d}");
    assert!(d >= r.inner_diameter_mm, "bore {d} undersized");
    let rel = (m.volume() - r.exact_volume()) / r.exact_volume();
    assert!(rel.abs() <= RING_VOLUME_REL_TOL, "volume off by {rel}");
    assert_eq!(
        r.base_mesh_triangles(Tolerance::default()),
        m.triangles.len()
    );
}

#[test]
fn the_exact_volume_is_pappus_for_a_rectangle_and_a_half_disc() {
    // No dome, no comfort: an annulus, π(R² − r²)w.
    let flat = Ring {
        edge_mm: 1.8,
        comfort_mm: 0.0,
        ..us7()
    };
    let (r, rr) = (flat.inner_radius(), flat.inner_radius() + 1.8);
    let annulus = PI * (rr * rr - r * r) * 4.0;
    assert!((flat.exact_volume() - annulus).abs() < 1e-9 * annulus);
    // Outer face a half circle of radius 2 on a flat bore (edge 0): the annulus of the
    // bore plus a half disc revolved, πρ²/2 · 2π(R + 4ρ/3π).
    let half = Ring {
        width_mm: 4.0,
        thickness_mm: 2.0,
        edge_mm: 0.0,
        comfort_mm: 0.0,
        ..us7()
    };
    let rho = 2.0;
    let v = PI * rho * rho / 2.0 * TAU * (half.inner_radius() + 4.0 * rho / (3.0 * PI));
    assert!(
        (half.exact_volume() - v).abs() < 1e-9 * v,
        "{} vs {v}",
        half.exact_volume()
    );
}

#[test]
fn the_face_is_orthogonal_unit_normal_and_its_partials_agree_with_its_points() {
    let f = us7().surface();
    for &(u, v) in &[(0.1, 0.2), (0.6, 0.5), (0.9, 0.95)] {
        let uv = DVec2::new(u, v);
        let (su, sv) = f.partials(uv);
        let n = f.normal(uv);
        assert!(su.dot(sv).abs() < 1e-9 && n.dot(su).abs() < 1e-9 && n.dot(sv).abs() < 1e-9);
        assert!((n.length() - 1.0).abs() < 1e-12 && su.cross(sv).dot(n) > 0.0);
        let h = 1e-6;
        let du = (f.point(uv + DVec2::new(h, 0.0)) - f.point(uv - DVec2::new(h, 0.0))) / (2.0 * h);
        let dv = (f.point(uv + DVec2::new(0.0, h)) - f.point(uv - DVec2::new(0.0, h))) / (2.0 * h);
        assert!((du - su).length() < 1e-5 * su.length() && (dv - sv).length() < 1e-5 * sv.length());
    }
    // Outward: the normal points away from the finger at mid-width.
    let p = f.point(DVec2::new(0.0, 0.5));
    assert!(f.normal(DVec2::new(0.0, 0.5)).dot(p.truncate().extend(0.0)) > 0.0);
}

#[test]
fn a_raised_top_swells_to_its_crown_and_keeps_the_bore_and_an_exact_volume() {
    let outer = us7().inner_radius() + 1.8;
    let power = RaisedTop::power_for_width(8.0, outer);
    let top = RaisedTop {
        rise_mm: 1.5,
        power,
    };
    // The width at half rise is the asked 8 mm to within the whole exponent's step.
    assert!(
        (top.width_mm(outer) - 8.0).abs() < 0.5,
        "{}",
        top.width_mm(outer)
    );
    let r = Ring { top, ..us7() };
    // The lift's derivatives agree with its values.
    for th in [0.3, 1.2, PI / 2.0, 2.0, 4.0] {
        let h = 1e-5;
        let (b, db, ddb) = top.lift(th);
        let (bp, bm) = (top.lift(th + h).0, top.lift(th - h).0);
        assert!((db - (bp - bm) / (2.0 * h)).abs() < 1e-6);
        assert!((ddb - (bp - 2.0 * b + bm) / (h * h)).abs() < 1e-3);
    }
    let tol = Tolerance::default();
    let m = r.base_mesh(tol);
    let c = check(&m.as_written());
    assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
    assert_eq!(r.base_mesh_triangles(tol), m.triangles.len());
    let d = measured_inner_diameter(&m.as_written());
    assert!((17.32..=17.34).contains(&d), "bore {d}");
    // The exact volume: the plain band plus ∫ b·∫R dz + b²w/2 dθ; the mesh within
    // the ring's 0.1%, and more than the plain band by the top's share.
    let rel = (m.volume() - r.exact_volume()) / r.exact_volume();
    assert!(rel.abs() <= RING_VOLUME_REL_TOL, "volume off by {rel}");
    let gain = r.exact_volume() - us7().exact_volume();
    // Bounds: the swell over the outer face's area, between its edge and crown radii.
    let (ib, _) = top.integrals();
    assert!(gain > ib * (us7().inner_radius() + 1.1) * 4.0 && gain < ib * (outer + 1.5) * 4.0);
    // The crown stands the rise above the plain face at the top, nowhere else.
    let crown = m
        .vertices
        .iter()
        .map(|p| p.truncate().length())
        .fold(0.0, f64::max);
    assert!((crown - (outer + 1.5)).abs() < 0.01, "crown {crown}");
    let f = r.surface();
    let at_top = f.point(DVec2::new(0.25, 0.5));
    assert!((at_top.y - (outer + 1.5)).abs() < 1e-9 && at_top.x.abs() < 1e-9);
    let opposite = f.point(DVec2::new(0.75, 0.5)).truncate().length();
    assert!((opposite - outer).abs() < 1e-9, "{opposite}");
    // The face's partials agree with its points and the normal is square to them.
    for &(u, v) in &[(0.2, 0.3), (0.25, 0.5), (0.31, 0.8)] {
        let uv = DVec2::new(u, v);
        let (su, sv) = f.partials(uv);
        let n = f.normal(uv);
        assert!(n.dot(su).abs() < 1e-9 * su.length() && n.dot(sv).abs() < 1e-9 * sv.length());
        let h = 1e-6;
        let du = (f.point(uv + DVec2::new(h, 0.0)) - f.point(uv - DVec2::new(h, 0.0))) / (2.0 * h);
        assert!((du - su).length() < 1e-5 * su.length());
    }
    // A narrow crown bends tighter round the axis than the band's dome across it:
    // (R + b)²/(R + b − b'') at the crown, b'' = −rise·p/2.
    let narrow = RaisedTop {
        rise_mm: 1.5,
        power: RaisedTop::power_for_width(3.0, outer),
    };
    let rr = outer + 1.5;
    let expect = rr * rr / (rr + 1.5 * narrow.power as f64 / 2.0);
    let got = Ring {
        top: narrow,
        ..us7()
    }
    .surface()
    .min_curvature_radius();
    assert!(
        got <= expect + 1e-9 && got < us7().surface().min_curvature_radius(),
        "{got} vs {expect}"
    );
}
