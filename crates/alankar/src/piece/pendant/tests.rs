//! Tests of `pendant`.

use std::f64::consts::{PI, TAU};

use super::*;
use crate::check::check;

fn disc(r: f64) -> Outline {
    Outline::new(
        (0..720)
            .map(|i| r * DVec2::from_angle(TAU * i as f64 / 720.0))
            .collect(),
    )
}

#[test]
fn a_domed_disc_has_its_closed_form_volume() {
    let p = Pendant {
        outline: disc(10.0),
        thickness_mm: 1.2,
        dome_mm: 2.0,
        bail_mm: 0.0,
        bail_wire_mm: 0.8,
        loops_at_ends: false,
        post_mm: 0.0,
        pole: None,
    };
    let m = p.plate_mesh(Tolerance::default()).unwrap();
    let c = check(&m.as_written());
    assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
    // The work estimate counts what is made.
    assert_eq!(
        p.plate_triangles(Tolerance::default()).unwrap(),
        m.triangles.len()
    );
    // The outline is a 720-gon: compare against its own area for the cylinder part.
    let exact = Pendant::exact_disc_volume(10.0, 1.2, 2.0);
    let rel = (m.volume() - exact) / exact;
    assert!(rel.abs() < 2e-3, "volume off by {rel}");
    assert!((p.height_at(DVec2::ZERO) - 3.2).abs() < 1e-12);
    assert!((p.height_at(DVec2::new(10.0, 0.0)) - 1.2).abs() < 1e-9);
    let b = Pendant { bail_mm: 2.5, ..p };
    let piece = crate::piece::Piece::Pendant(b.clone());
    let tol = Tolerance::default();
    assert_eq!(
        piece.base_mesh_triangles(tol),
        piece.base_mesh(tol).triangles.len()
    );
    let bail = b.loop_meshes(Tolerance::default()).remove(0);
    let (tube, major) = (0.4, 1.25 + 0.4);
    let torus = 2.0 * PI * PI * major * tube * tube;
    // The ring's path is a polygon of n ≥ 32 sides: within 1%.
    assert!(
        ((bail.volume() - torus) / torus).abs() < 1e-2,
        "{} vs {torus}",
        bail.volume()
    );
    assert!(check(&bail.as_written()).is_valid());
}

#[test]
fn the_smooth_depth_is_the_distance_near_a_straight_edge_and_zero_on_it() {
    let sq = Outline::new(vec![
        DVec2::new(-10.0, -10.0),
        DVec2::new(10.0, -10.0),
        DVec2::new(10.0, 10.0),
        DVec2::new(-10.0, 10.0),
    ]);
    let p = Pendant {
        outline: sq,
        thickness_mm: 1.0,
        dome_mm: 1.0,
        bail_mm: 0.0,
        bail_wire_mm: 0.8,
        loops_at_ends: false,
        post_mm: 0.0,
        pole: None,
    };
    for d in [0.01, 0.1, 0.3] {
        let got = p.depth_at(DVec2::new(0.0, -10.0 + d));
        assert!((got - d).abs() < 0.02 * d, "{d}: {got}");
    }
    assert_eq!(p.depth_at(DVec2::new(3.0, -10.0)), 0.0);
    // Smooth across the square's diagonal, where the plain distance creases.
    let f = |x: f64| p.depth_at(DVec2::new(x, x + 4.0));
    let slope = |x: f64| (f(x + 1e-4) - f(x - 1e-4)) / 2e-4;
    assert!((slope(-3.0 + 1e-3) - slope(-3.0 - 1e-3)).abs() < 1e-3);
}

/// The normal of the faceted face itself, from its partials.
fn faceted_normal(f: &DomeFace, p: DVec2) -> DVec3 {
    let (su, sv) = f.partials((p - f.lo) / f.size);
    su.cross(sv).normalize()
}

#[test]
fn a_domed_polygons_normals_turn_smoothly_across_its_corners_and_a_floor_cut_along_them_never_folds(
) {
    // A coarse 48-gon: the face creases along the ray through each corner.
    let outline = Outline::new(
        (0..48)
            .map(|i| 10.0 * DVec2::from_angle(TAU * (i as f64 + 0.5) / 48.0))
            .collect(),
    );
    let p = Pendant {
        outline,
        thickness_mm: 1.2,
        dome_mm: 2.0,
        bail_mm: 0.0,
        bail_wire_mm: 0.8,
        loops_at_ends: false,
        post_mm: 0.0,
        pole: None,
    };
    let f = p.surface();
    let corner = TAU * 5.5 / 48.0;
    let at = |a: f64| 6.0 * DVec2::from_angle(a);
    let uv = |q: DVec2| (q - f.lo) / f.size;
    // The faceted face's own normal jumps across the ray (its slope round the dome
    // changes by ~2·d·r·(2π/n)/R² = 0.031 rad there); the face's normal does not.
    // (60 nm either side: the partials' differences reach 20 nm.)
    let (a, b) = (at(corner - 1e-5), at(corner + 1e-5));
    let jump = faceted_normal(&f, a).angle_between(faceted_normal(&f, b));
    assert!(jump > 0.02, "the faceted face creases by {jump} rad");
    let turn = f.normal(uv(a)).angle_between(f.normal(uv(b)));
    assert!(turn < 1e-4, "the normal turns {turn} rad");
    // Within half the crease of the face's own normal everywhere round the dome.
    for k in 0..960 {
        let q = at(TAU * k as f64 / 960.0);
        let off = f.normal(uv(q)).angle_between(faceted_normal(&f, q));
        assert!(off < 0.6 * jump, "{off} rad off the face's normal at {q}");
    }
    // Points 0.6 µm apart across the crease, cut 0.6 mm in along the normals, stay
    // in order round the dome (the faceted normals fold them over by ~19 µm).
    let angles: Vec<f64> = (-50..=50)
        .map(|k| {
            let q = at(corner + 1e-4 * k as f64);
            let floor = f.offset_point(uv(q), -0.6);
            floor.y.atan2(floor.x)
        })
        .collect();
    assert!(angles.windows(2).all(|w| w[1] > w[0]), "the floor folds");
    // A circle's dome (a fine polygon) has the paraboloid's normal.
    let d = p.dome_mm;
    let q = at(0.3);
    let want = DVec3::new(2.0 * d * q.x / 100.0, 2.0 * d * q.y / 100.0, 1.0).normalize();
    let disc = Pendant {
        outline: disc(10.0),
        ..p
    }
    .surface();
    let off = disc.normal((q - disc.lo) / disc.size).angle_between(want);
    assert!(off < 1e-4, "{off} rad off the paraboloid's normal");
}

#[test]
fn a_face_kept_is_the_face_of_that_plate_and_tolerance_only() {
    let spec = crate::units::UnitSpec::new("khanch-koyali", 20.0);
    let outline = crate::units::profile(&spec)
        .unwrap()
        .outline(Tolerance::default());
    let pole = Pendant::pole_of(&outline);
    let p = Pendant {
        outline,
        thickness_mm: 1.0,
        dome_mm: 1.0,
        bail_mm: 0.0,
        bail_wire_mm: 0.9,
        loops_at_ends: false,
        post_mm: 0.0,
        pole: Some(pole),
    };
    let taller = Pendant {
        dome_mm: 1.5,
        ..p.clone()
    };
    let (fine, coarse) = (Tolerance::default(), Tolerance::new(0.05).unwrap());
    // Asked twice, each the same as made afresh; a taller dome or another tolerance
    // is not given the face kept for another.
    for (q, tol) in [
        (&p, fine),
        (&p, fine),
        (&taller, fine),
        (&p, coarse),
        (&taller, fine),
    ] {
        let fresh = q.triangulate_face(tol).unwrap();
        let kept = q.face(tol).unwrap();
        assert_eq!(
            (&kept.points, &kept.triangles, &kept.heights),
            (&fresh.points, &fresh.triangles, &fresh.heights)
        );
        // Each point's height is the face's there.
        let field = q.field();
        assert!(fresh
            .points
            .iter()
            .zip(&fresh.heights)
            .all(|(&p, &h)| h == field.height(p)));
    }
    assert_ne!(
        p.face_triangulation(fine).unwrap(),
        taller.face_triangulation(fine).unwrap()
    );
}

#[test]
fn an_outline_that_is_not_star_shaped_domes_as_a_pillow_of_true_volume() {
    let spec = crate::units::UnitSpec::new("khanch-koyali", 30.0);
    let outline = crate::units::profile(&spec)
        .unwrap()
        .outline(Tolerance::default());
    assert!(!Pendant::is_star_shaped(&outline));
    let pole = Pendant::pole_of(&outline);
    let p = Pendant {
        outline,
        thickness_mm: 1.2,
        dome_mm: 1.2,
        bail_mm: 2.5,
        bail_wire_mm: 0.9,
        loops_at_ends: false,
        post_mm: 8.0,
        pole: Some(pole),
    };
    // The rim is the plate's thickness, the deepest point the dome's top.
    for q in p.outline.points.iter().step_by(17) {
        assert!((p.height_at(*q) - 1.2).abs() < 1e-9);
    }
    assert!((p.height_at(pole.0) - 2.4).abs() < 1e-9);
    assert!(crate::geom::inside_loops(
        pole.0,
        std::slice::from_ref(&p.outline.points)
    ));
    let m = p.plate_mesh(Tolerance::default()).unwrap();
    let c = check(&m.as_written());
    assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
    let rel = (m.volume() - p.plate_volume()) / p.plate_volume();
    assert!(rel.abs() < 2e-3, "volume off by {rel}");
    // More than the flat plate, less than the plate with its whole dome.
    let a = p.outline.area();
    assert!(p.plate_volume() > 1.2 * a && p.plate_volume() < 2.4 * a);
    // The post stands behind the deepest point, inside the outline.
    let post = p.post_mesh(Tolerance::default()).unwrap();
    let (lo, hi) = post.bounds().unwrap();
    assert!(((lo + hi) / 2.0).truncate().distance(pole.0) < 0.05);
    // Motifs lie on a face that is the outline drawn in by the rim.
    let dom = p.face_domain(0.3);
    assert!(crate::geom::signed_area(&dom) < a && crate::geom::signed_area(&dom) > 0.8 * a);
}

/// A crescent pillow's face.
fn chand_pillow() -> Pendant {
    let spec = crate::units::UnitSpec::new("chand", 30.0);
    let outline = crate::units::profile(&spec)
        .unwrap()
        .outline(Tolerance::default());
    let pole = Pendant::pole_of(&outline);
    Pendant {
        outline,
        thickness_mm: 1.2,
        dome_mm: 2.2,
        bail_mm: 0.0,
        bail_wire_mm: 0.9,
        loops_at_ends: false,
        post_mm: 0.0,
        pole: Some(pole),
    }
}

#[test]
fn a_pillows_slope_in_closed_form_is_its_heights_difference_quotient() {
    let p = chand_pillow();
    let field = p.field();
    let (lo, hi) = p.bounds();
    let mut inside = 0;
    for i in 0..40 {
        for j in 0..40 {
            let q = lo + (hi - lo) * DVec2::new((i as f64 + 0.3) / 40.0, (j as f64 + 0.6) / 40.0);
            let (h, slope) = field.height_and_slope(q).unwrap();
            assert!((h - field.height(q)).abs() < 1e-12);
            if !crate::geom::inside_loops(q, std::slice::from_ref(&p.outline.points)) {
                assert_eq!(slope, DVec2::ZERO);
                continue;
            }
            inside += 1;
            let e = 1e-6;
            let fd = DVec2::new(
                field.height(q + DVec2::X * e) - field.height(q - DVec2::X * e),
                field.height(q + DVec2::Y * e) - field.height(q - DVec2::Y * e),
            ) / (2.0 * e);
            assert!(
                (slope - fd).length() < 1e-5 * (1.0 + fd.length()),
                "at {q}: slope {slope}, difference quotient {fd}"
            );
        }
    }
    // The crescent covers about a third of its box.
    assert!(inside > 300, "{inside} points inside");
}

#[test]
fn a_pillows_tabulated_height_and_slope_are_its_exact_ones() {
    let p = chand_pillow();
    let field = p.field();
    let exact = field.untabulated();
    assert!(
        field.tabulated_cells() > 2000,
        "{} cells",
        field.tabulated_cells()
    );
    let (lo, hi) = p.bounds();
    let (mut worst, mut worst_slope, mut read) = (0.0f64, 0.0f64, 0);
    let n = 300;
    for i in 0..n {
        for j in 0..n {
            let q = lo
                + (hi - lo)
                    * DVec2::new((i as f64 + 0.37) / n as f64, (j as f64 + 0.61) / n as f64);
            let (h, slope) = field.height_and_slope(q).unwrap();
            let (want, want_slope) = exact.height_and_slope(q).unwrap();
            if h != want {
                read += 1;
            }
            worst = worst.max((h - want).abs());
            worst_slope = worst_slope.max((slope - want_slope).length());
            assert!((field.height(q) - h).abs() < 1e-12);
        }
    }
    eprintln!(
        "{read} points read from the table; worst height {worst:e} mm, slope {worst_slope:e}"
    );
    assert!(read > 10_000, "{read} points read from the table");
    // Within the finest tolerance a design may ask; the normal turned by a few
    // thousandths of a radian at worst.
    assert!(
        worst < crate::geom::Tolerance::MIN_MM,
        "height off by {worst:e} mm"
    );
    assert!(worst_slope < 5e-3, "slope off by {worst_slope:e}");
}

#[test]
fn a_star_shaped_faces_field_meets_the_outline_where_every_edge_is_tried() {
    let spec = crate::units::UnitSpec::new("bund", 22.0);
    let outline = crate::units::profile(&spec)
        .unwrap()
        .outline(Tolerance::default());
    let (lo, hi) = outline.bounds();
    let outline = Outline::new(
        outline
            .points
            .iter()
            .map(|&q| q - 0.5 * (lo + hi))
            .collect(),
    );
    assert!(Pendant::is_star_shaped(&outline));
    let p = Pendant {
        outline,
        thickness_mm: 1.0,
        dome_mm: 1.5,
        bail_mm: 0.0,
        bail_wire_mm: 0.9,
        loops_at_ends: false,
        post_mm: 0.0,
        pole: None,
    };
    let field = p.field();
    // At every corner's angle (the bisection's boundaries) and between, the height by
    // the prepared field is the one by the outline's radius found over all its edges.
    let angles = p
        .outline
        .points
        .iter()
        .map(|c| c.y.atan2(c.x))
        .chain((0..997).map(|k| -PI + TAU * k as f64 / 997.0));
    for a in angles {
        let r = p.radius_at(a);
        for f in [0.2, 0.7, 0.999] {
            let q = DVec2::from_angle(a) * r * f;
            let want = p.thickness_mm + p.dome_mm * (1.0 - f * f);
            assert!(
                (field.height(q) - want).abs() < 1e-9,
                "at angle {a}, {f} of the way out: {} against {want}",
                field.height(q)
            );
        }
    }
}
