//! Tests of `jhumka`.

use super::*;
use crate::check::check;

pub(crate) fn bell() -> Jhumka {
    Jhumka {
        profile: Jhumka::DEFAULT_PROFILE
            .iter()
            .map(|p| DVec2::new(p[0], p[1]))
            .collect(),
        thickness_mm: 0.8,
        loop_mm: 2.0,
        wire_mm: 0.9,
    }
}

fn bell_of(profile: &[[f64; 2]], wall: f64) -> Jhumka {
    Jhumka {
        profile: profile.iter().map(|p| DVec2::new(p[0], p[1])).collect(),
        thickness_mm: wall,
        loop_mm: 0.0,
        wire_mm: 0.9,
    }
}

#[test]
fn the_profile_never_overshoots_its_points_and_a_flat_crown_builds() {
    // Issue 24: a flat crown (10 mm wide, falling 0.1 mm over its first 0.5 mm); the
    // Catmull-Rom fit rose to z = 10.29 and folded the 0.3 mm wall.
    let bell = bell_of(&[[0.0, 10.0], [0.5, 9.9], [5.0, 5.0], [10.0, 0.0]], 0.3);
    let top = (0..=10_000)
        .map(|k| bell.outer(k as f64 / 1e4).y)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(top <= 10.0 + 1e-12, "{top}");
    // Each coordinate stays between the two points of its span.
    for k in 0..=1000 {
        let p = bell.outer(k as f64 / 1e3);
        assert!(
            (-1e-12..=10.0 + 1e-12).contains(&p.x) && (-1e-12..=10.0 + 1e-12).contains(&p.y),
            "{p}"
        );
    }
    let tol = Tolerance::new(0.01).unwrap();
    let m = bell
        .bell_mesh(tol)
        .expect("a 0.3 mm wall under a flat crown");
    let c = check(&m);
    assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
}

#[test]
fn a_cone_with_a_point_on_its_line_is_the_cone_with_its_point() {
    // Issue 24: points on a cone's line, the apex on the axis: the curve is the line
    // (r + z = 10 everywhere), the crown a cone's point, and the shell a cone's.
    let wall = 0.6;
    let bell = bell_of(&[[0.0, 10.0], [2.0, 8.0], [5.0, 5.0], [10.0, 0.0]], wall);
    for k in 0..=1000 {
        let p = bell.outer(k as f64 / 1e3);
        assert!((p.x + p.y - 10.0).abs() < 1e-9, "{p}");
    }
    let tol = Tolerance::new(0.01).unwrap();
    let section = bell.section(tol).expect("a cone's wall");
    // The inner wall meets the axis a wall's width below the apex, along the normal:
    // 0.6·√2 below, on a 45° cone.
    let apex_in = section.last().unwrap();
    assert!(
        apex_in.x == 0.0 && (apex_in.y - (10.0 - wall * 2f64.sqrt())).abs() < 1e-6,
        "{apex_in}"
    );
    // The shell: the outer cone less the inner, the rim cut square to the wall.
    // Outer cone (r = 10, h = 10) less the inner cone (apex 0.6√2 lower, the same
    // slope, down to where the rim's square cut meets it).
    let m = bell.bell_mesh(tol).unwrap();
    let c = check(&m);
    assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
    let exact = Jhumka::volume_of(&[
        DVec2::new(0.0, 10.0),
        DVec2::new(10.0, 0.0),
        DVec2::new(10.0 - wall / 2f64.sqrt(), -wall / 2f64.sqrt()),
        DVec2::new(0.0, 10.0 - wall * 2f64.sqrt()),
    ]);
    assert!(
        (c.volume_mm3 - exact).abs() < 5e-3 * exact,
        "{} vs {exact}",
        c.volume_mm3
    );
    // Without the point on the line, the same cone.
    let plain = bell_of(&[[0.0, 10.0], [5.0, 5.0], [10.0, 0.0]], wall);
    let v = check(&plain.bell_mesh(tol).unwrap()).volume_mm3;
    assert!(
        (v - c.volume_mm3).abs() < 1e-6 * exact,
        "{v} vs {}",
        c.volume_mm3
    );
}

#[test]
fn a_shoulder_bends_over_both_its_spans_so_a_thick_wall_fits_under_it() {
    // A plausible bead (issue 24's stream, case 334): the crown falls 0.51 mm over
    // 1.65 mm, then turns down 49° to the neck. The circle through the shoulder and
    // its neighbours has a radius of 2.15 mm; the Catmull–Rom slope there gathered the
    // bend at the point (radius 1.04 mm), and the 1.2 mm wall folded. Along that
    // circle, the tightest bend is over the wall's thickness.
    let bell = bell_of(
        &[
            [0.0, 10.22],
            [1.65, 9.71],
            [2.32, 8.18],
            [2.45, 6.44],
            [3.25, 3.88],
            [4.01, 1.53],
            [4.22, 0.0],
        ],
        1.2,
    );
    let n = 20_000;
    let p: Vec<DVec2> = (0..=n).map(|k| bell.outer(k as f64 / n as f64)).collect();
    let tightest = (1..n)
        .filter_map(|k| {
            let (a, b, c) = (p[k - 1], p[k], p[k + 1]);
            let turn = (b - a).perp_dot(c - b);
            (turn < 0.0).then(|| a.distance(b) * b.distance(c) * c.distance(a) / (2.0 * turn.abs()))
        })
        .fold(f64::INFINITY, f64::min);
    assert!(tightest > 1.25, "{tightest}");
    let m = bell
        .bell_mesh(Tolerance::new(0.01).unwrap())
        .expect("a 1.2 mm wall");
    let c = check(&m);
    assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
}

#[test]
fn a_round_crown_crosses_the_axis_square() {
    // The default bell: its crown is smooth (no point), level where it meets the axis.
    let bell = Jhumka {
        profile: Jhumka::DEFAULT_PROFILE
            .iter()
            .map(|p| DVec2::new(p[0], p[1]))
            .collect(),
        thickness_mm: 0.8,
        loop_mm: 0.0,
        wire_mm: 0.9,
    };
    let (a, b) = (bell.outer(0.0), bell.outer(1e-4));
    assert!(((b.y - a.y) / (b.x - a.x)).abs() < 1e-3, "{a} {b}");
}

#[test]
fn the_bell_and_its_loop_are_valid_solids_with_their_volumes() {
    let b = bell();
    let tol = Tolerance::default();
    let m = b.bell_mesh(tol).unwrap();
    let c = check(&m.as_written());
    assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
    let exact = Jhumka::volume_of(&b.section(tol).unwrap());
    assert!(
        ((m.volume() - exact) / exact).abs() < 2e-3,
        "{} vs {exact}",
        m.volume()
    );
    let l = b.loop_mesh(tol).unwrap();
    assert!(check(&l.as_written()).is_valid());
    let torus = 2.0 * PI * PI * 1.45 * 0.45 * 0.45;
    assert!(((l.volume() - torus) / torus).abs() < 1e-2);
}

#[test]
fn a_pipe_revolved_is_pappus() {
    // A square section 1 × 1 at radius 3..4: π(4² − 3²)·1.
    let sq = [
        DVec2::new(3.0, 0.0),
        DVec2::new(4.0, 0.0),
        DVec2::new(4.0, 1.0),
        DVec2::new(3.0, 1.0),
    ];
    let m = revolve(&sq, 512);
    assert!(check(&m.as_written()).is_valid());
    let exact = 7.0 * PI;
    assert!(((m.volume() - exact) / exact).abs() < 1e-4);
    // A cone with its tip on the axis: πr²h/3.
    let cone = [
        DVec2::new(0.0, 0.0),
        DVec2::new(2.0, 0.0),
        DVec2::new(0.0, 3.0),
    ];
    let m = revolve(&cone, 1024);
    assert!(
        check(&m.as_written()).is_valid(),
        "{}",
        check(&m.as_written()).problems()
    );
    assert!(((m.volume() - 4.0 * PI) / (4.0 * PI)).abs() < 1e-4);
}

#[test]
fn a_bell_built_on_its_face_is_the_revolved_section_less_its_piercing() {
    use crate::solid::{band_relief, Region, Rise};
    use crate::surface::SheetChart;
    let (bell, tol) = (bell(), Tolerance::default());
    let faces = bell.faces(tol).expect("the bell's faces");
    let surface = bell.surface();
    let chart = SheetChart::of(&surface);
    let built = |regions: &[Region]| {
        let mesh = band_relief(&faces, &surface, chart, regions).expect("built on its face");
        let c = check(&mesh);
        assert!(c.is_valid(), "{}", c.problems());
        assert_eq!(c.shells, 1);
        mesh
    };
    // Plain: the section revolved (the sheet's top edge one more ring of it).
    let plain = built(&[]).volume();
    let revolved = bell.bell_mesh(tol).unwrap().volume();
    assert!(
        ((plain - revolved) / revolved).abs() < 1e-5,
        "{plain} against {revolved} mm³"
    );
    // A rectangle of the sheet pierced: it takes out the wall between θ0..θ1 and the
    // profile's t(v1)..t(v0), ∫∫∫ r |∂(r, z)/∂(t, s)| ds dt dθ over the wall's depth s.
    let (x0, x1) = (0.4013 * chart.mm_per_u, 0.4713 * chart.mm_per_u);
    let (y0, y1) = (0.3513 * chart.mm_per_v, 0.5513 * chart.mm_per_v);
    let square = vec![
        DVec2::new(x0, y0),
        DVec2::new(x1, y0),
        DVec2::new(x1, y1),
        DVec2::new(x0, y1),
    ];
    let pierced = built(&[Region {
        shape: vec![square],
        rise: Rise::Through,
    }])
    .volume();
    let (t_lo, t_hi) = (surface.t(0.5513), surface.t(0.3513));
    let at = |t: f64, s: f64| bell.outer(t) - s * bell.thickness_mm * bell.spline().outward(t);
    let (m, h) = (400, 1e-6);
    let mut wall = 0.0;
    for i in 0..m {
        let t = t_lo + (i as f64 + 0.5) / m as f64 * (t_hi - t_lo);
        for j in 0..m {
            let s = (j as f64 + 0.5) / m as f64;
            let dt = (at(t + h, s) - at(t - h, s)) / (2.0 * h);
            let ds = (at(t, s + h) - at(t, s - h)) / (2.0 * h);
            wall += at(t, s).x * dt.perp_dot(ds).abs();
        }
    }
    let hole = wall * (t_hi - t_lo) / m as f64 / m as f64 * TAU * 0.07;
    let took = plain - pierced;
    assert!(
        (took - hole).abs() < 0.02 * hole,
        "took {took} mm³, the hole is {hole}"
    );
}

#[test]
fn the_bell_sheet_runs_by_arc_length_up_the_profile() {
    // Equal steps of v are equal lengths along the profile (the spline's own
    // parameter gave steps from a tenth to twice the mean), within 0.3% (the monotone
    // profile's speed has a kink at each point, which the map's cubic between its
    // samples rounds), and the sheet's height is the profile's length from the rim to
    // the face's top.
    let face = bell().surface();
    let chart = crate::surface::SheetChart::of(&face);
    let n = 400;
    let p = |k: usize| face.point(DVec2::new(0.0, k as f64 / n as f64));
    let steps: Vec<f64> = (0..n).map(|k| p(k).distance(p(k + 1))).collect();
    let length: f64 = steps.iter().sum();
    let mean = length / n as f64;
    let worst = steps
        .iter()
        .map(|s| (s / mean - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(worst < 3e-3, "steps vary by {worst:.4}");
    assert!(
        (chart.mm_per_v - length).abs() < 1e-3 * length,
        "{} vs {length}",
        chart.mm_per_v
    );
}
