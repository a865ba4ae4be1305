use std::f64::consts::{FRAC_PI_2, PI};

use glam::DVec2;

use super::*;

fn tol() -> Tolerance {
    Tolerance::new(0.005).unwrap()
}

#[test]
fn every_cut_is_one_valid_closed_solid_of_its_size_and_depth() {
    for c in CUTS {
        let s = Stone::new(c.name, 6.0, None).unwrap();
        let m = s.mesh(tol()).unwrap();
        let checks = crate::check(&m);
        assert!(checks.is_valid(), "{}: {}", c.name, checks.problems());
        assert_eq!(checks.shells, 1, "{}", c.name);
        // Its size measured on the mesh: the girdle's width and length, table to culet.
        let (lo, hi) = m.bounds().unwrap();
        let size = hi - lo;
        let (w, l) = (s.width_mm, s.length_mm);
        assert!(
            (size.x - w).abs() < 0.02 * w,
            "{}: width {} not {w}",
            c.name,
            size.x
        );
        assert!(
            (size.y - l).abs() < 0.02 * l,
            "{}: length {} not {l}",
            c.name,
            size.y
        );
        assert!(
            (size.z - s.depth_mm()).abs() < 1e-9,
            "{}: depth {} not {}",
            c.name,
            size.z,
            s.depth_mm()
        );
        // The table (or dome, or point) on top, level with the crown's height.
        assert!(
            (hi.z - (0.5 * s.girdle_mm() + s.crown_mm())).abs() < 1e-9,
            "{}",
            c.name
        );
    }
}

#[test]
fn a_tolkowsky_round_brilliant_of_six_and_a_half_mm_weighs_about_a_carat() {
    let s = Stone::new("round", 6.5, None).unwrap();
    // Tolkowsky's crown of 16.2% and pavilion of 43.1% of the width, a 3% girdle.
    assert!(
        (s.crown_mm() / 6.5 - 0.162).abs() < 0.001,
        "{}",
        s.crown_mm() / 6.5
    );
    assert!(
        (s.pavilion_mm() / 6.5 - 0.431).abs() < 0.001,
        "{}",
        s.pavilion_mm() / 6.5
    );
    // Its depth with the medium girdle 62.2%: inside the 57.5-63% an excellent cut is
    // graded within.
    let depth = s.depth_mm() / 6.5;
    assert!((0.59..=0.63).contains(&depth), "depth {depth}");
    let ct = s.carats(tol()).unwrap();
    // The trade's figure: 6.5 mm is a carat (6.4–6.5 mm round for 1.00 ct).
    assert!((ct - 1.0).abs() < 0.04, "{ct} ct");
    // Carats as volume × density / 0.2 g.
    let v = s.volume_mm3(tol()).unwrap();
    assert!((ct - v * 3.52e-3 / 0.2).abs() < 1e-12);
    // A 5.2 mm one about half a carat (the weight goes as the size cubed).
    let half = Stone::new("round", 5.2, None)
        .unwrap()
        .carats(tol())
        .unwrap();
    assert!((half / ct - (5.2f64 / 6.5).powi(3)).abs() < 0.005, "{half}");
    // The trade's chart for rounds (rounded as charts are): within 10% from 2 mm up, a
    // carat at 6.5 mm within 5% (measured: 0.029, 0.099, 0.236, 0.460, 1.012 ct).
    for (mm, chart) in [
        (2.0, 0.03),
        (3.0, 0.10),
        (4.0, 0.25),
        (5.0, 0.50),
        (6.5, 1.00),
    ] {
        let got = Stone::new("round", mm, None)
            .unwrap()
            .carats(tol())
            .unwrap();
        let within = if mm == 6.5 { 0.05 } else { 0.10 };
        assert!(
            (got / chart - 1.0).abs() <= within,
            "{mm} mm: {got} ct against the chart's {chart}"
        );
    }
}

#[test]
fn a_cabochon_holds_its_girdle_and_half_an_ellipsoid() {
    let s = Stone::new("cabochon", 8.0, None).unwrap();
    let (r, h, g) = (4.0, s.crown_mm(), s.girdle_mm());
    let want = PI * r * r * g + 2.0 / 3.0 * PI * r * r * h;
    let got = s.volume_mm3(Tolerance::new(0.002).unwrap()).unwrap();
    assert!((got - want).abs() < 0.005 * want, "{got} mm³, not {want}");
}

#[test]
fn a_round_kundan_is_a_wall_under_a_frustum() {
    let s = Stone::new("kundan", 10.0, None).unwrap();
    let p = s.proportions;
    let (r, t) = (5.0, 5.0 * p.table);
    let (wall, bevel) = (s.girdle_mm(), s.crown_mm());
    assert!((wall + bevel - p.height * 10.0).abs() < 1e-12);
    let want = PI * r * r * wall + PI * bevel / 3.0 * (r * r + r * t + t * t);
    let got = s.volume_mm3(Tolerance::new(0.002).unwrap()).unwrap();
    assert!((got - want).abs() < 0.003 * want, "{got} mm³, not {want}");
    // Glass: 2.5 g/cm³.
    assert!((s.carats(tol()).unwrap() - carats(got, 2.5)).abs() < 0.01);
}

#[test]
fn a_ruby_weighs_more_than_a_diamond_of_its_cut_by_their_densities() {
    let d = Stone::new("oval", 6.0, Some(8.0)).unwrap();
    let r = d.clone().of("ruby").unwrap();
    let (cd, cr) = (d.carats(tol()).unwrap(), r.carats(tol()).unwrap());
    assert!((cr / cd - 4.0 / 3.52).abs() < 1e-9);
}

#[test]
fn bad_stones_are_refused_naming_the_key_the_value_and_what_is_allowed() {
    let e = Stone::new("brilliant", 6.0, None).unwrap_err().to_string();
    assert!(
        e.contains("\"brilliant\"") && e.contains("round, oval"),
        "{e}"
    );
    let e = Stone::new("round", 0.1, None).unwrap_err().to_string();
    assert!(
        e.contains("size_mm = 0.1") && e.contains("0.5 to 40"),
        "{e}"
    );
    let e = Stone::new("round", f64::NAN, None).unwrap_err().to_string();
    assert!(e.contains("size_mm = NaN"), "{e}");
    let e = Stone::new("round", 6.0, None)
        .unwrap()
        .with("table", 26.009108599289732)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("table = 26.0091 ") && e.contains("0.3 to 0.95"),
        "{e}"
    );
    let e = Stone::new("round", 6.0, None)
        .unwrap()
        .of("glass")
        .unwrap_err()
        .to_string();
    assert!(e.contains("\"glass\"") && e.contains("kundan-glass"), "{e}");
    let e = Stone::new("kundan", 6.0, None)
        .unwrap()
        .with("table", 0.3)
        .and_then(|s| s.with("crown_deg", 50.0))
        .and_then(|s| s.with("height", 0.1))
        .unwrap_err()
        .to_string();
    assert!(e.contains("bevel"), "{e}");
}

#[test]
fn a_cabochon_cut_to_a_circle_unit_is_the_round_cabochon_s_half_ellipsoid() {
    // The dome over any outline rises as a quarter ellipse across the outline's reach in:
    // over a circle that is the round cabochon's dome, of the same closed form.
    let tol = Tolerance::new(0.002).unwrap();
    let outline = crate::units::profile(&crate::units::UnitSpec::new("circle", 8.0))
        .unwrap()
        .outline(tol)
        .points;
    let s = Stone::new("cabochon", 8.0, None)
        .unwrap()
        .cut_to("circle", outline)
        .unwrap();
    let mesh = s.mesh(tol).unwrap();
    let c = crate::check(&mesh);
    assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
    let (r, h, g) = (4.0, s.crown_mm(), s.girdle_mm());
    let want = PI * r * r * g + 2.0 / 3.0 * PI * r * r * h;
    let got = mesh.volume();
    assert!((got - want).abs() < 0.005 * want, "{got} mm³, not {want}");
    let (lo, hi) = mesh.bounds().unwrap();
    assert!((hi.z - (0.5 * g + h)).abs() < 0.001 * h, "its top {}", hi.z);
    assert!((lo.z + 0.5 * g).abs() < 1e-12);
}

/// A cut's volume in closed form, from its proportions and its girdle (the polygon its
/// curves are followed by), not from its mesh: the girdle's prism; over and under it,
/// for rings of the girdle scaled about its centre (step cuts, cabochons, flat cuts),
/// frusta of pyramids, `h/3 · A (f₁² + f₁f₂ + f₂²)`; for a brilliant's or rose's facets,
/// pyramids — each facet's shadow on the girdle's plane times the mean height of its
/// corners over (or under) it, which is exact for plane facets whose shadows tile the
/// girdle once.
fn closed_form(s: &Stone, tol: Tolerance) -> f64 {
    let ring = s.girdle(tol);
    let area = crate::geom::signed_area(&ring);
    let (g, crown, pavilion) = (s.girdle_mm(), s.crown_mm(), s.pavilion_mm());
    let frusta = |steps: &[(f64, f64)], from: (f64, f64)| -> f64 {
        let mut last = from;
        let mut v = 0.0;
        for &(f, z) in steps {
            let (f1, z1) = last;
            v += (z - z1).abs() / 3.0 * area * (f1 * f1 + f1 * f + f * f);
            last = (f, z);
        }
        v
    };
    let prism = area * g;
    match s.cut.style {
        Style::Step => {
            let t = s.proportions.table;
            let up: Vec<(f64, f64)> = [(0.35, 0.5), (0.7, 0.85), (1.0, 1.0)]
                .iter()
                .map(|&(k, h)| (1.0 - k * (1.0 - t), h * crown))
                .collect();
            let down: Vec<(f64, f64)> = [(0.4, 0.5), (0.7, 0.78), (0.9, 0.93), (1.0, 1.0)]
                .iter()
                .map(|&(k, h)| (1.0 - k, h * pavilion))
                .collect();
            prism + frusta(&up, (1.0, 0.0)) + frusta(&down, (1.0, 0.0))
        }
        Style::Cabochon => {
            let k = tol
                .arc_segments(0.5 * s.width_mm.max(s.length_mm), FRAC_PI_2)
                .max(6);
            let dome: Vec<(f64, f64)> = (1..=k)
                .map(|i| {
                    let a = FRAC_PI_2 * i as f64 / k as f64;
                    (a.cos(), crown * a.sin())
                })
                .collect();
            prism + frusta(&dome, (1.0, 0.0))
        }
        Style::Flat => prism + frusta(&[(s.proportions.table, crown)], (1.0, 0.0)),
        Style::Brilliant | Style::Rose => prism + facet_pyramids(s, tol),
    }
}

/// The crown's and pavilion's pyramids of a brilliant or rose (see [`closed_form`]).
fn facet_pyramids(s: &Stone, tol: Tolerance) -> f64 {
    let rose = s.cut.style == Style::Rose;
    let (main, half) = girdle::ray_angles(if rose { 6 } else { 8 });
    let mut angles: Vec<f64> = main.iter().chain(&half).copied().collect();
    angles.sort_by(f64::total_cmp);
    angles.dedup();
    let (ring, at) = girdle::with_rays(&s.girdle(tol), &angles).unwrap();
    let index = |t: &f64| at[angles.iter().position(|a| a == t).unwrap()];
    let mains: Vec<usize> = main.iter().map(index).collect();
    let halves: Vec<usize> = half.iter().map(index).collect();
    let m = mains.len();
    let n = ring.len();
    let tri = |a: DVec2, b: DVec2, c: DVec2| 0.5 * (b - a).perp_dot(c - a).abs();
    let q = |k: usize| facets::tip_ray(&ring, &mains, &halves, k);
    // Facets fanned from a point at height `h` to the girdle from main k to main k+1.
    let fan = |k: usize, p: DVec2, h: f64| -> f64 {
        let mut v = 0.0;
        let mut i = mains[k];
        while i != mains[(k + 1) % m] {
            let j = (i + 1) % n;
            v += tri(p, ring[i], ring[j]) * h / 3.0;
            i = j;
        }
        v
    };
    // A point `apex` over the centre, kites to the mains, tips `tip` of the way out.
    let pointed = |tip: f64, apex: f64| -> f64 {
        (0..m)
            .map(|k| {
                let before = (k + m - 1) % m;
                let (t0, t1) = (tip * q(before), tip * q(k));
                let ht = (1.0 - tip) * apex;
                let c = DVec2::ZERO;
                (tri(c, t0, ring[mains[k]]) + tri(c, ring[mains[k]], t1)) * (apex + ht) / 3.0
                    + fan(k, t1, ht)
            })
            .sum()
    };
    if rose {
        return pointed(0.5, s.crown_mm());
    }
    let (t, crown) = (s.proportions.table, s.crown_mm());
    let st = t + 0.5 * (1.0 - t);
    let corners: Vec<DVec2> = mains.iter().map(|&i| t * ring[i]).collect();
    let table = crate::geom::signed_area(&corners) * crown;
    let crown_facets: f64 = (0..m)
        .map(|k| {
            let (next, before) = ((k + 1) % m, (k + m - 1) % m);
            let star = tri(corners[k], st * q(k), corners[next]) * 2.5 * crown / 3.0;
            let kites = (tri(corners[k], st * q(before), ring[mains[k]])
                + tri(corners[k], ring[mains[k]], st * q(k)))
                * 1.5
                * crown
                / 3.0;
            star + kites + fan(k, st * q(k), 0.5 * crown)
        })
        .sum();
    table + crown_facets + pointed(0.25, s.pavilion_mm())
}

#[test]
fn every_cut_s_mesh_holds_its_closed_form_volume_to_a_thousandth() {
    // Measured: every cut within 2e-15 of its closed form at 2 and 6.5 mm.
    let tol = Tolerance::new(0.005).unwrap();
    for c in CUTS {
        for size in [2.0, 6.5] {
            let s = Stone::new(c.name, size, None).unwrap();
            let got = s.mesh(tol).unwrap().volume();
            let want = closed_form(&s, tol);
            assert!(
                (got / want - 1.0).abs() < 1e-3,
                "{} of {size} mm: the mesh {got} mm³, the closed form {want}",
                c.name
            );
        }
    }
}
