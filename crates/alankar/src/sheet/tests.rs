//! Tests of `sheet`.

use super::*;

fn square_at(x: f64, w: f64) -> Outline {
    Outline::new(vec![
        DVec2::new(x, 0.0),
        DVec2::new(x + w, 0.0),
        DVec2::new(x + w, 1.0),
        DVec2::new(x, 1.0),
    ])
}

#[test]
fn the_seam_goes_in_the_widest_gap() {
    let sq = vec![square_at(1.0, 1.0), square_at(5.0, 1.0)];
    // Gaps: 2..5 (3 wide) and 6..11 wrapping to 1 (5 wide): seam at 8.5.
    let at = seam_gap(&sq, 10.0).unwrap();
    assert!((at - 8.5).abs() < 1e-12, "{at}");
    // A square across the seam is moved whole into the window.
    let across = vec![square_at(-0.5, 1.0), square_at(4.0, 1.0)];
    let b = seam_batches(&across, 10.0);
    assert_eq!(b.len(), 1);
    let start = seam_gap(&across, 10.0).unwrap();
    for o in &b[0] {
        let (lo, hi) = o.bounds();
        assert!(lo.x >= start && hi.x <= start + 10.0, "{lo} {hi} {start}");
    }
}

#[test]
fn a_continuous_border_is_split_in_two() {
    let ring: Vec<Outline> = (0..10).map(|i| square_at(i as f64, 1.5)).collect();
    assert!(seam_gap(&ring, 10.0).is_none());
    let b = seam_batches(&ring, 10.0);
    assert_eq!(b.len(), 2);
    assert_eq!(b.iter().map(Vec::len).sum::<usize>(), 10);
}

#[test]
fn overlapping_squares_union_to_one_shape() {
    let shapes = union_on_sheet(
        &[
            square_at(0.0, 2.0),
            square_at(1.0, 2.0),
            square_at(5.0, 1.0),
        ],
        0.01,
    );
    assert_eq!(shapes.len(), 2);
    let areas: Vec<f64> = shapes
        .iter()
        .map(|s| crate::geom::signed_area(&s[0]))
        .collect();
    assert!(areas.iter().any(|a| (a - 3.0).abs() < 1e-6), "{areas:?}");
}

#[test]
fn a_slit_or_a_neck_finer_than_the_tolerance_goes_and_every_corner_stays() {
    let area = |shapes: &[Shape]| -> f64 {
        shapes
            .iter()
            .flatten()
            .map(|r| crate::geom::signed_area(r))
            .sum()
    };
    // Two unit-high strips 0.1 µm apart close into one 4 × 1 strip; one 0.3 mm
    // further on keeps its gap.
    let shapes = union_on_sheet(
        &[
            square_at(0.0, 2.0),
            square_at(2.0 + 1e-7, 2.0),
            square_at(4.3, 1.0),
        ],
        0.01,
    );
    assert_eq!(shapes.len(), 2, "{shapes:?}");
    assert!((area(&shapes) - 5.0).abs() < 1e-5, "{}", area(&shapes));
    // Two unit squares joined by a strip 1 mm long and 0.1 µm wide part, each whole.
    let strip = Outline::new(vec![
        DVec2::new(0.5, 0.5),
        DVec2::new(2.5, 0.5),
        DVec2::new(2.5, 0.5 + 1e-7),
        DVec2::new(0.5, 0.5 + 1e-7),
    ]);
    let shapes = union_on_sheet(&[square_at(0.0, 1.0), strip, square_at(2.0, 1.0)], 0.01);
    assert_eq!(shapes.len(), 2, "{shapes:?}");
    assert!((area(&shapes) - 2.0).abs() < 1e-5, "{}", area(&shapes));
    // A five-pointed star (36° tips, sharp notches) beside the slit keeps its area and
    // its points through the offsets.
    let star: Vec<DVec2> = (0..10)
        .map(|k| {
            let a = std::f64::consts::PI * k as f64 / 5.0;
            let r = if k % 2 == 0 { 3.0 } else { 1.2 };
            DVec2::new(r * a.cos(), r * a.sin())
        })
        .collect();
    let before = crate::geom::signed_area(&star);
    let slit = [square_at(10.0, 2.0), square_at(12.0 + 1e-7, 2.0)];
    let shapes = union_on_sheet(&[&slit[..], &[Outline::new(star.clone())]].concat(), 0.01);
    assert_eq!(shapes.len(), 2);
    let star_shape = shapes.iter().find(|s| s[0][0].x < 5.0).unwrap();
    let after = crate::geom::signed_area(&star_shape[0]);
    assert!((after - before).abs() < 1e-7 * before, "{after} {before}");
    for p in &star {
        let near = star_shape[0]
            .iter()
            .map(|q| q.distance(*p))
            .fold(f64::MAX, f64::min);
        assert!(near < 1e-7, "corner {p} moved {near} mm");
    }
}

#[test]
fn a_window_cuts_a_continuous_border_at_its_ends_keeping_the_area() {
    // Ten overlapping squares round a 10 mm period: one strip 10 mm long.
    let ring: Vec<Outline> = (0..10).map(|i| square_at(i as f64 + 0.3, 1.5)).collect();
    let shapes = union_in_window(&ring, 10.0, 2.0, None, 0.01);
    assert_eq!(shapes.len(), 1);
    let area = crate::geom::signed_area(&shapes[0][0]);
    assert!((area - 10.0).abs() < 1e-6, "{area}");
    let (lo, hi) = crate::geom::bounds(&shapes[0][0]);
    assert!((lo.x - 2.0).abs() < 1e-9 && (hi.x - 12.0).abs() < 1e-9);
}
