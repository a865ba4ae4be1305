//! Tests of `band`.

use super::*;
use crate::check::check;
use crate::geom::Tolerance;
use crate::piece::Bangle;

/// The reference bangle's band (2-6, 12 × 1.6 mm).
fn reference() -> (Bangle, Band) {
    let b = Bangle {
        inner_diameter_mm: 60.325,
        width_mm: 12.0,
        thickness_mm: 1.6,
    };
    let band = b.face_band(Tolerance::default());
    (b, band)
}

fn square(c: DVec2, half: f64) -> Vec<DVec2> {
    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .map(|&(x, y)| c + half * DVec2::new(x, y))
        .collect()
}

fn built(regions: &[Region]) -> (Mesh, f64) {
    let (b, band) = reference();
    let surface = b.surface();
    let mesh = band_relief(&band, &surface, SheetChart::of(&surface), regions)
        .expect("builds on the face");
    let c = check(&mesh);
    assert!(c.is_valid(), "{}", c.problems());
    assert_eq!(c.shells, 1);
    let plain = if regions.is_empty() {
        b.exact_volume()
    } else {
        built(&[]).0.volume()
    };
    (mesh, plain)
}

#[test]
fn a_plain_band_has_the_true_volume_in_few_facets() {
    let (mesh, plain) = built(&[]);
    let rel = (mesh.volume() - plain) / plain;
    assert!(
        rel.abs() <= crate::piece::VOLUME_REL_TOL,
        "volume off by {rel}"
    );
    let (b, band) = reference();
    // Every corner and every flat within the tolerance of the true faces; the bore
    // never smaller than nominal.
    let tol = Tolerance::default().mm();
    let half = std::f64::consts::PI / band.segments as f64;
    assert!(band.face_corner_radius - b.outer_radius() <= tol);
    assert!(b.outer_radius() - band.face_corner_radius * half.cos() <= tol);
    let bore_half = std::f64::consts::PI / band.bore_segments as f64;
    assert!(band.bore_corner_radius * bore_half.cos() >= b.inner_radius());
    assert_eq!(band.bore_segments % band.segments, 0);
    assert!(band.segments < b.segments(Tolerance::default()));
    // The face's and the bore's facets one quad each; each edge a zip of the two.
    let (n, nb) = (band.segments, band.bore_segments);
    assert_eq!(mesh.triangles.len(), 2 * n + 2 * nb + 2 * (n + nb));
}

#[test]
fn raised_sunk_and_pierced_squares_change_the_volume_by_their_slabs() {
    let (_, band) = reference();
    // The radius of a circle of the bore polygon's area (the face's polygon has the
    // true face's).
    let (b, _) = reference();
    let ratio = |n: usize| {
        let n = n as f64;
        (n * (std::f64::consts::TAU / n).sin() / std::f64::consts::TAU).sqrt()
    };
    let r = band.bore_corner_radius * ratio(band.bore_segments);
    let rr = b.outer_radius();
    // A 4 × 4 mm square with a 2 × 2 hole, on the sheet: 12 mm² of face (pierced
    // without its hole, which would fall out: 16 mm²).
    let mut hole = square(DVec2::new(50.0, 6.0), 1.0);
    hole.reverse();
    let outer = square(DVec2::new(50.0, 6.0), 2.0);
    // Between radii a and b over sheet area A of a cylinder of radius R: A(b² − a²)/2R.
    let slab = |area: f64, a: f64, b: f64| area * (b * b - a * a) / (2.0 * rr);
    for (shape, rise, change) in [
        (
            vec![outer.clone(), hole.clone()],
            Rise::By(0.5),
            slab(12.0, rr, rr + 0.5),
        ),
        (
            vec![outer.clone(), hole],
            Rise::By(-0.4),
            -slab(12.0, rr - 0.4, rr),
        ),
        (vec![outer], Rise::Through, -slab(16.0, r, rr)),
    ] {
        let (mesh, plain) = built(&[Region { shape, rise }]);
        let got = mesh.volume() - plain;
        // Facets within the tolerance of the true faces over the square's area.
        let allowance = 16.0 * Tolerance::default().mm();
        assert!(
            (got - change).abs() < allowance,
            "{rise:?}: volume changed by {got:.4} mm³, the slab is {change:.4} mm³"
        );
    }
}

#[test]
fn many_squares_each_add_the_same_and_wrap_round_the_seam() {
    let period = std::f64::consts::TAU * reference().0.outer_radius();
    // 24 squares round the band, one across x = 0 (it wraps to the far end).
    let regions: Vec<Region> = (0..24)
        .map(|k| Region {
            shape: vec![square(DVec2::new(k as f64 * period / 24.0, 4.0), 1.5)],
            rise: Rise::By(0.3),
        })
        .collect();
    let (one, plain) = built(&regions[1..2]);
    let (all, _) = built(&regions);
    let each = one.volume() - plain;
    let got = (all.volume() - plain) / 24.0;
    // Each square sits differently on the facets: within the tolerance over its area.
    let allowance = 9.0 * Tolerance::default().mm();
    assert!((got - each).abs() < allowance, "{got} vs {each}");
}

/// The reference band built with `regions` from a seam at `seam`, checked.
fn built_from(regions: &[Region], seam: f64) -> Mesh {
    let (b, band) = reference();
    let surface = b.surface();
    let chart = SheetChart::of(&surface);
    let mesh = band_relief_from(&band, &surface, chart, regions, Some(seam), &[])
        .expect("builds on the face from the seam");
    let c = check(&mesh);
    assert!(c.is_valid(), "{}", c.problems());
    assert_eq!(c.shells, 1);
    mesh
}

/// `outlines` unioned in the window from `seam` as the face construction takes them,
/// raised by `h`.
fn in_window(outlines: &[Vec<DVec2>], seam: f64, h: f64) -> Vec<Region> {
    let period = SheetChart::of(&reference().0.surface()).mm_per_u;
    let outlines: Vec<crate::geom::Outline> = outlines
        .iter()
        .map(|o| crate::geom::Outline::new(o.clone()))
        .collect();
    crate::sheet::union_in_window(&outlines, period, seam, None, 1e-3)
        .into_iter()
        .map(|shape| Region {
            shape,
            rise: Rise::By(h),
        })
        .collect()
}

#[test]
fn a_border_all_round_stands_as_its_ring_from_a_seam() {
    let (b, _) = reference();
    let rr = b.outer_radius();
    let period = SheetChart::of(&b.surface()).mm_per_u;
    let seam = 7.3;
    // A strip 1 mm wide all round, a little longer than the band (it overlaps itself).
    let strip = vec![
        DVec2::new(0.0, 5.0),
        DVec2::new(period + 2.0, 5.0),
        DVec2::new(period + 2.0, 6.0),
        DVec2::new(0.0, 6.0),
    ];
    let regions = in_window(&[strip], seam, 0.3);
    assert_eq!(regions.len(), 1, "one piece, from seam to seam");
    let mesh = built_from(&regions, seam);
    let plain = built(&[]).0.volume();
    // The ring between radii R and R + 0.3 over the strip's 1 mm.
    let ring = std::f64::consts::PI * ((rr + 0.3).powi(2) - rr * rr) * 1.0;
    let got = mesh.volume() - plain;
    assert!(
        (got - ring).abs() < period * 1.0 * Tolerance::default().mm(),
        "the ring added {got:.4} mm³, its closed form {ring:.4}"
    );
}

#[test]
fn a_motif_cut_by_the_seam_weighs_what_it_does_away_from_it() {
    let (b, _) = reference();
    let period = SheetChart::of(&b.surface()).mm_per_u;
    let seam = 3.0;
    // A slanted parallelogram (a rope's stretch) across the seam, and the same in the
    // middle of the sheet.
    let slanted = |c: f64| {
        vec![
            DVec2::new(c - 2.0, 3.0),
            DVec2::new(c + 0.5, 3.0),
            DVec2::new(c + 2.0, 9.0),
            DVec2::new(c - 0.5, 9.0),
        ]
    };
    let across = in_window(&[slanted(seam + 0.2)], seam, 0.3);
    assert_eq!(across.len(), 2, "two pieces, one at each end of the window");
    let cut = built_from(&across, seam).volume();
    let (whole, plain) = built(&[Region {
        shape: vec![slanted(seam + 0.5 * period)],
        rise: Rise::By(0.3),
    }]);
    let (a, b) = (cut - plain, whole.volume() - plain);
    // Each sits differently on the facets: within the tolerance over its 15 mm².
    assert!(
        (a - b).abs() < 15.0 * Tolerance::default().mm(),
        "cut by the seam {a:.4} mm³, whole {b:.4}"
    );
}

#[test]
fn what_the_face_cannot_take_is_left_to_the_booleans() {
    let (b, band) = reference();
    let surface = b.surface();
    let chart = SheetChart::of(&surface);
    let raised = |shape: Vec<DVec2>| Region {
        shape: vec![shape],
        rise: Rise::By(0.3),
    };
    let cases = [
        // Over the band's edge.
        vec![raised(square(DVec2::new(30.0, 0.5), 1.0))],
        // Two regions overlapping.
        vec![
            raised(square(DVec2::new(30.0, 6.0), 1.0)),
            raised(square(DVec2::new(31.0, 6.5), 1.0)),
        ],
        // One inside another.
        vec![
            raised(square(DVec2::new(30.0, 6.0), 2.0)),
            raised(square(DVec2::new(30.0, 6.0), 1.0)),
        ],
        // A border all round: no seam to start from.
        vec![raised(vec![
            DVec2::new(-1.0, 5.0),
            DVec2::new(chart.mm_per_u + 1.0, 5.0),
            DVec2::new(chart.mm_per_u + 1.0, 6.0),
            DVec2::new(-1.0, 6.0),
        ])],
    ];
    for (i, regions) in cases.iter().enumerate() {
        assert!(
            band_relief(&band, &surface, chart, regions).is_none(),
            "case {i} was built"
        );
    }
}

#[test]
fn a_tapered_square_stands_as_its_frustum_with_no_wall() {
    let (b, _) = reference();
    let rr = b.outer_radius();
    let (s, h) = (4.0, 0.5);
    let inset = h * 10f64.to_radians().tan();
    let tol = Tolerance::default();
    for by in [h, -h] {
        let rise = Rise::Drafted {
            by,
            inset,
            max_edge: tol.max_edge_on_curvature(rr - h),
            tol: tol.mm(),
        };
        let shape = vec![square(DVec2::new(50.0, 6.0), 0.5 * s)];
        let (mesh, plain) = built(&[Region { shape, rise }]);
        // Layer by layer, the square drawn in 2·inset over the height, on a face a
        // height t off the sheet's radius spread by (R + t)/R: ∫ (s − 2·inset·t/h)² (R + t)/R.
        let n = 2000;
        let frustum: f64 = (0..n)
            .map(|k| {
                let t = (k as f64 + 0.5) / n as f64 * h;
                let side = s - 2.0 * inset * t / h;
                let r = if by > 0.0 { rr + t } else { rr - t };
                side * side * r / rr * h / n as f64
            })
            .sum();
        // (A straight wall would hold 4·s·inset·h/2 ≈ 0.35 mm³ more.)
        let got = (mesh.volume() - plain) * by.signum();
        assert!(
            (got - frustum).abs() < 16.0 * tol.mm(),
            "{by}: {got:.4} mm³ against the frustum's {frustum:.4}"
        );
    }
}
