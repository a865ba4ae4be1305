use super::*;

fn wire(section: Section, d: f64) -> Wire {
    Wire {
        section,
        diameter_mm: d,
        strands: 2,
        pitch_mm: 3.0 * d,
        line: Vec::new(),
        closes: None,
        along: true,
    }
}

fn flat(q: DVec2) -> (DVec3, DVec3) {
    (q.extend(0.0), DVec3::Z)
}

fn tol() -> Tolerance {
    Tolerance::new(0.01).unwrap()
}

#[test]
fn every_section_sweeps_a_closed_body_open_or_closed() {
    let circle: Vec<DVec2> = (0..200)
        .map(|k| 6.0 * DVec2::from_angle(TAU * k as f64 / 200.0))
        .collect();
    let line = [DVec2::ZERO, DVec2::new(10.0, 0.0)];
    for (_, section) in Section::NAMES {
        for strands in [2, 3] {
            let w = Wire {
                strands,
                ..wire(section, 0.8)
            };
            for (pts, closes) in [(&circle[..], Some(DVec2::ZERO)), (&line[..], None)] {
                let w = w.clone().drawn(pts, closes, tol()).unwrap();
                let m = w.sweep(&flat, tol());
                let c = crate::check::check(&m);
                assert!(
                    c.is_valid() && c.shells == 1,
                    "{section:?} {strands}: {c:?}"
                );
                assert!(m.volume() > 0.0);
            }
        }
    }
}

#[test]
fn a_straight_wire_holds_its_section_s_volume() {
    // Ten millimetres of square wire and its two round ends: the section times the
    // length, plus the ends, less than a box of the section half a width long each.
    let w = wire(Section::Square, 1.0)
        .drawn(&[DVec2::ZERO, DVec2::new(10.0, 0.0)], None, tol())
        .unwrap();
    let m = w.sweep(&flat, tol());
    // A square 1 mm a side over the face and sunk 0.05 under it: 1.05 mm² along 10 mm,
    // the ends adding less than the ball of the half-width's box would.
    let tube = 1.05 * 10.0;
    assert!(
        m.volume() > tube && m.volume() < tube + 1.05,
        "{}",
        m.volume()
    );
    assert!((w.area_above_mm2() - 1.0).abs() < 1e-9);
    assert!((w.length_mm() - 10.0).abs() < 1e-9);
}

#[test]
fn a_round_wire_s_width_across_is_its_diameter() {
    let w = wire(Section::Round, 0.6)
        .drawn(&[DVec2::ZERO, DVec2::new(5.0, 0.0)], None, tol())
        .unwrap();
    let m = w.sweep(&flat, tol());
    let mid: Vec<&DVec3> = m
        .vertices
        .iter()
        .filter(|v| (v.x - 2.5).abs() < 0.3)
        .collect();
    let (lo, hi) = mid
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v.y), hi.max(v.y))
        });
    assert!((hi - lo - 0.6).abs() < 1e-9, "{}", hi - lo);
    let top = mid.iter().map(|v| v.z).fold(f64::NEG_INFINITY, f64::max);
    assert!((top - w.height_mm()).abs() < 1e-9);
}

#[test]
fn a_closed_rope_s_lay_closes_on_itself() {
    // 2π·6 = 37.7 mm round at a 3 mm lay for 2 strands: 25.1 half turns, 25 kept.
    let circle: Vec<DVec2> = (0..400)
        .map(|k| 6.0 * DVec2::from_angle(TAU * k as f64 / 400.0))
        .collect();
    let w = Wire {
        pitch_mm: 3.0,
        ..wire(Section::Rope, 1.0)
    }
    .drawn(&circle, Some(DVec2::ZERO), tol())
    .unwrap();
    let m = w.sweep(&flat, tol());
    let c = crate::check::check(&m);
    assert!(c.is_valid(), "{c:?}");
}

/// Three turns of an Archimedean spiral `gap` mm apart from `inner` mm out.
fn spiral(inner: f64, gap: f64) -> Vec<DVec2> {
    (0..=2000)
        .map(|k| {
            let a = 3.0 * TAU * k as f64 / 2000.0;
            (inner + gap * a / TAU) * DVec2::from_angle(a)
        })
        .collect()
}

#[test]
fn a_spiral_s_eye_is_left_open_and_crowded_turns_refused() {
    let spiral = |gap: f64| spiral(0.0, gap);
    // Turns 1 mm apart for a 0.6 mm wire: it starts past the eye, whose bends are tighter
    // than 0.35 mm.
    let w = wire(Section::Round, 0.6)
        .drawn(&spiral(1.0), None, tol())
        .unwrap();
    assert!(w.line[0].length() > 0.2, "{}", w.line[0]);
    let c = crate::check::check(&w.sweep(&flat, tol()));
    assert!(c.is_valid() && c.shells == 1, "{c:?}");
    // 0.5 mm apart: the turns would run into each other.
    let Err(Misfit::Crowded { gap_mm, .. }) =
        wire(Section::Round, 0.6).drawn(&spiral(0.5), None, tol())
    else {
        panic!("crowded turns taken");
    };
    assert!(gap_mm < 0.61, "{gap_mm}");
}

#[test]
fn a_corner_is_rounded_to_the_wire() {
    // A 6 mm square's corners, eased to a little over the 0.5 mm half-width.
    let square = [
        DVec2::new(-3.0, -3.0),
        DVec2::new(3.0, -3.0),
        DVec2::new(3.0, 3.0),
        DVec2::new(-3.0, 3.0),
    ];
    let w = wire(Section::Round, 1.0)
        .drawn(&square, Some(DVec2::ZERO), tol())
        .unwrap();
    let far = w.line.iter().map(|p| p.length()).fold(0.0, f64::max);
    let eased = 1.15 * 0.5;
    let corner = 3.0 * std::f64::consts::SQRT_2 - eased * (std::f64::consts::SQRT_2 - 1.0);
    assert!((far - corner).abs() < 0.02, "{far} {corner}");
    let c = crate::check::check(&w.sweep(&flat, tol()));
    assert!(c.is_valid() && c.shells == 1, "{c:?}");
}

#[test]
fn a_figure_drawn_smaller_keeps_its_wire_and_may_crowd_it() {
    // Turns 1 mm apart for a 0.6 mm wire: at half size they are 0.5 mm apart.
    let w = wire(Section::Round, 0.6)
        .drawn(&spiral(0.3, 1.0), None, tol())
        .unwrap();
    assert!(w.fits_at(1.0) && w.fits_at(0.8));
    assert!(!w.fits_at(0.5));
}
