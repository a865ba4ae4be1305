//! Every design in `designs/` built end to end, and the reference bangle's figures
//! checked against closed forms.

#![allow(clippy::unwrap_used)]

#[path = "fingerprint.rs"]
mod fingerprint;

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use alankar::design::{self, Operation};
use alankar::pipeline::{self, Built};
use alankar::units;
use alankar::Tolerance;

fn designs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs")
}

fn build(name: &str) -> (design::Design, Built) {
    let d = design::load(&designs_dir().join(name)).unwrap_or_else(|e| panic!("{e}"));
    let b = pipeline::build(&d).unwrap_or_else(|e| panic!("{name}: {e}"));
    (d, b)
}

#[test]
fn every_bundled_design_builds_into_one_valid_solid() {
    let mut n = 0;
    let mut prints = Vec::new();
    for entry in std::fs::read_dir(designs_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            let (d, b) = build(&name);
            let c = &b.report.checks;
            assert!(c.is_valid(), "{name}: {}", c.problems());
            assert_eq!(c.shells, 1, "{name}");
            // The report measures the mesh that is written.
            let w = b.mesh.as_written();
            assert_eq!(b.report.triangles, w.triangles.len());
            assert!((b.report.volume_mm3 - w.volume()).abs() < 1e-9);
            assert!(
                b.report.inner_diameter_mm >= d.piece.inner_diameter_mm(),
                "{name}: bore undersized"
            );
            // Every copy is placed, or dropped off the edge where the design says so.
            // (Bubbles are counted as packed; their design holds the count expected.)
            let sheet = d.sheet();
            let laid: usize = d
                .patterns
                .iter()
                .map(|p| match p.layout {
                    alankar::design::Layout::Bubbles { .. } => {
                        alankar::layout::copies(p, &d.piece, &sheet, &|a, b| a.distance(b))
                            .expect("laid out")
                            .len()
                            * p.item.count()
                    }
                    _ => p.count(),
                })
                .sum();
            let f = &b.report.features;
            assert_eq!(f.placed + f.dropped, laid, "{name}");
            prints.push((
                format!("designs/{name}"),
                fingerprint::Print::Solid(b.report.triangles, b.report.volume_mm3),
            ));
            n += 1;
        }
    }
    assert!(n >= 5, "only {n} designs");
    fingerprint::compare("designs/", &prints);
}

fn exact_band_volume(d: &design::Design) -> f64 {
    let (r, rr) = (
        d.piece.bangle().unwrap().inner_radius(),
        d.piece.bangle().unwrap().outer_radius(),
    );
    PI * (rr * rr - r * r) * d.piece.bangle().unwrap().width_mm
}

#[test]
fn plain_band_has_the_closed_form_volume_and_a_true_bore() {
    let (d, b) = build("bangle-plain.toml");
    let exact = exact_band_volume(&d);
    let rel = (b.report.volume_mm3 - exact).abs() / exact;
    assert!(
        rel < 1e-3,
        "volume {} vs {exact}: {rel}",
        b.report.volume_mm3
    );
    let id = b.report.inner_diameter_mm;
    assert!(id >= 60.325, "bore {id}");
    assert!(id <= 60.325 + 0.02, "bore {id}");
    let size = b.report.size_mm;
    assert!((size[2] - 12.0).abs() < 1e-5);
    // Outer diameter within the tolerance of 2·(30.1625 + 1.6): the facets' corners may
    // stand proud and their flats lie in, each by less than the tolerance.
    assert!(
        size[0] <= 63.525 + 0.02 && size[0] >= 63.525 - 0.02,
        "{size:?}"
    );
}

/// The volume a motif of sheet area `a` adds or removes when extruded radially from
/// radius r0 to r1 on a band of outer radius `r`: a·(r1² − r0²)/(2r).
fn radial_prism(a: f64, r: f64, r0: f64, r1: f64) -> f64 {
    a * (r1 * r1 - r0 * r0) / (2.0 * r)
}

#[test]
fn reference_pattern_changes_volume_by_the_right_sign_and_amount() {
    let (plain_d, plain) = build("bangle-plain.toml");
    let r = plain_d.piece.bangle().unwrap().outer_radius();
    let t = plain_d.piece.bangle().unwrap().thickness_mm;
    let heart = units::profile(&units::UnitSpec::new("heart", 3.0))
        .unwrap()
        .outline(Tolerance::default())
        .area();
    let base = plain.report.volume_mm3;
    for (name, expect) in [
        (
            "bangle-hearts.toml",
            radial_prism(48.0 * heart, r, r, r + 0.4),
        ),
        (
            "bangle-hearts-engraved.toml",
            -radial_prism(48.0 * heart, r, r - 0.3, r),
        ),
        (
            "bangle-hearts-pierced.toml",
            -radial_prism(48.0 * heart, r, r - t, r),
        ),
    ] {
        let (d, b) = build(name);
        assert_eq!(d.patterns[0].count(), 48);
        let change = b.report.volume_mm3 - base;
        assert_eq!(change.signum(), expect.signum(), "{name}: {change}");
        assert!(
            (change - expect).abs() < 0.01 * expect.abs(),
            "{name}: volume changed by {change:.2} mm³, expected {expect:.2}"
        );
        match d.patterns[0].operation {
            Operation::Emboss { height_mm } => {
                let top = b
                    .mesh
                    .vertices
                    .iter()
                    .map(|p| p.truncate().length())
                    .fold(0.0, f64::max);
                assert!(
                    (top - (r + height_mm)).abs() < 0.011,
                    "{name}: relief top at {top}"
                );
            }
            _ => assert!((b.report.size_mm[0] - plain.report.size_mm[0]).abs() < 0.02),
        }
    }
}

#[test]
fn motifs_are_true_size_on_the_curved_surface() {
    // A single engraved circle: its rim on the outer surface measures its diameter along
    // the arc, not along the chord.
    let text = r#"
[piece]
kind = "bangle"
size = "2-0"
width_mm = 10
thickness_mm = 2
[[pattern]]
unit = { name = "circle", size_mm = 8 }
layout = "grid"
around = 1
across = 1
operation = "engrave"
depth_mm = 0.5
"#;
    let d = design::parse(text, "inline").unwrap();
    let b = pipeline::build(&d).unwrap();
    let r = d.piece.bangle().unwrap().outer_radius();
    // Where the recess's wall meets the outer face (within a facet's sag of radius r):
    // the rim. Its farthest point along the band lies 4 mm of arc from the centre
    // (at angle π); a flat 8 mm disc stuck on the cylinder would reach r·asin(4/r).
    let half_arc = b
        .mesh
        .vertices
        .iter()
        .filter(|p| (p.truncate().length() - r).abs() < 0.011 && (p.z - 5.0).abs() < 4.01)
        .map(|p| (-p.y).atan2(-p.x).abs() * r)
        .fold(0.0, f64::max);
    assert!(
        (half_arc - 4.0).abs() < 0.002,
        "rim reaches {half_arc} mm of arc"
    );
    let flat = r * (4.0 / r).asin();
    assert!(flat - 4.0 > 0.01, "the test tells the two apart ({flat})");
}

#[test]
fn every_unit_builds_embossed_and_pierced_into_one_valid_solid() {
    let (plain_d, plain) = build("bangle-plain.toml");
    let (r, t) = (
        plain_d.piece.bangle().unwrap().outer_radius(),
        plain_d.piece.bangle().unwrap().thickness_mm,
    );
    for def in units::LIBRARY {
        let name = def.name;
        let area = units::profile(&units::UnitSpec::new(name, 3.0))
            .unwrap()
            .outline(Tolerance::default())
            .area();
        for (op, expect) in [
            (
                "operation = \"emboss\"\nheight_mm = 0.4",
                radial_prism(48.0 * area, r, r, r + 0.4),
            ),
            (
                "operation = \"pierce\"",
                -radial_prism(48.0 * area, r, r - t, r),
            ),
        ] {
            let text = format!(
                "[piece]\nkind = \"bangle\"\nsize = \"2-6\"\nwidth_mm = 12\nthickness_mm = 1.6\n\
                 [[pattern]]\nunit = {{ name = \"{name}\", size_mm = 3 }}\nlayout = \"grid\"\n\
                 around = 24\nacross = 2\n{op}\n"
            );
            let d = design::parse(&text, name).unwrap();
            let b = pipeline::build(&d).unwrap_or_else(|e| panic!("{name}, {op}: {e}"));
            let c = &b.report.checks;
            assert!(
                c.is_valid() && c.shells == 1,
                "{name}, {op}: {}",
                c.problems()
            );
            // 48 separate motifs: the volume moves by 48 radial prisms of the unit's area.
            let change = b.report.volume_mm3 - plain.report.volume_mm3;
            assert!(
                (change - expect).abs() < 0.015 * expect.abs(),
                "{name}, {op}: volume changed by {change:.3} mm³, expected {expect:.3}"
            );
        }
    }
}

#[test]
fn unit_parameters_in_a_design_reach_the_solid() {
    let with = |aspect: f64| {
        let text = format!(
            "[piece]\nkind = \"bangle\"\nsize = \"2-6\"\nwidth_mm = 12\nthickness_mm = 1.6\n\
             [[pattern]]\nunit = {{ name = \"jau\", size_mm = 4, aspect = {aspect} }}\n\
             layout = \"grid\"\naround = 24\nacross = 2\noperation = \"pierce\"\n"
        );
        let d = design::parse(&text, "jau.toml").unwrap();
        pipeline::build(&d).unwrap().report.volume_mm3
    };
    let (slim, wide) = (with(0.3), with(0.6));
    // A lens's area grows about linearly with its width: twice as wide cuts about twice
    // as much away.
    let (_, plain) = build("bangle-plain.toml");
    let ratio = (plain.report.volume_mm3 - wide) / (plain.report.volume_mm3 - slim);
    assert!((1.8..2.2).contains(&ratio), "ratio {ratio}");
}

fn inline(text: &str) -> design::Design {
    design::parse(text, "inline.toml").unwrap_or_else(|e| panic!("{e}"))
}

const BAND: &str =
    "[piece]\nkind = \"bangle\"\nsize = \"2-6\"\nwidth_mm = 12\nthickness_mm = 1.6\n";

/// The angle round the bangle's axis of a sheet point, through the surface.
fn azimuth(d: &design::Design, p: glam::DVec2) -> f64 {
    use alankar::surface::{SheetChart, Surface};
    let s = d.piece.bangle().unwrap().surface();
    let q = s.point(SheetChart::of(&s).to_uv(p));
    q.y.atan2(q.x)
}

#[test]
fn grid_pitch_round_a_2_6_bangle_is_pi_d_over_n_on_the_surface() {
    let d = inline(&format!(
        "{BAND}[[pattern]]\nunit = {{ name = \"bund\", size_mm = 2 }}\nlayout = \"grid\"\naround = 36\nacross = 1\noperation = \"pierce\"\n"
    ));
    let outer_d = 2.0 * d.piece.bangle().unwrap().outer_radius();
    let sheet = d.sheet();
    let flat = |a: glam::DVec2, b: glam::DVec2| a.distance(b);
    let pl = alankar::layout::copies(&d.patterns[0], &d.piece, &sheet, &flat).expect("laid out");
    assert_eq!(pl.len(), 36);
    for k in 0..36 {
        let (a, b) = (pl[k].at, pl[(k + 1) % 36].at);
        let turn = (azimuth(&d, b) - azimuth(&d, a)).rem_euclid(std::f64::consts::TAU);
        // The arc on the outer face between neighbours, across the seam too.
        let arc = turn * outer_d / 2.0;
        assert!((arc - PI * outer_d / 36.0).abs() < 1e-9, "{k}: {arc}");
    }
}

#[test]
fn curve_spacing_is_even_by_arc_length_on_the_surface() {
    use alankar::surface::{SheetChart, Surface};
    let d = inline(&format!(
        "{BAND}[[pattern]]\nunit = {{ name = \"circle\", size_mm = 1 }}\nlayout = \"curve\"\n\
         curve = {{ kind = \"wave\", amplitude_mm = 3, waves = 6 }}\ncount = 60\n\
         operation = \"emboss\"\nheight_mm = 0.3\n"
    ));
    let s = d.piece.bangle().unwrap().surface();
    let chart = SheetChart::of(&s);
    let sheet = d.sheet();
    let flat = |a: glam::DVec2, b: glam::DVec2| a.distance(b);
    let pl = alankar::layout::copies(&d.patterns[0], &d.piece, &sheet, &flat).expect("laid out");
    let design::Layout::Curve { path, .. } = &d.patterns[0].layout else {
        panic!("a curve layout")
    };
    // Walk the wave's image on the surface in fine chords, noting the arc length at each
    // placement.
    let n = 400_000;
    let mut at = Vec::new();
    let (mut s_len, mut prev) = (0.0, s.point(chart.to_uv(path.point(0.0))));
    let mut next = 0;
    for i in 1..=n {
        let p = path.point(i as f64 / n as f64);
        let q = s.point(chart.to_uv(p));
        s_len += q.distance(prev);
        prev = q;
        if next < pl.len() && p.distance(pl[next].at) < 2e-3 {
            at.push(s_len);
            next += 1;
        }
    }
    assert_eq!(
        at.len(),
        60,
        "found {} of the placements on the curve",
        at.len()
    );
    let pitch = s_len / 60.0;
    for k in 1..60 {
        let step = at[k] - at[k - 1];
        assert!(
            (step - pitch).abs() < 0.01 * pitch,
            "step {k}: {step} vs {pitch}"
        );
    }
    let b = pipeline::build(&d).unwrap();
    assert!(b.report.checks.is_valid() && b.report.features.placed == 60);
}

#[test]
fn the_papers_fig_3_rosettes_count_clusters_and_motifs() {
    let (d, b) = build("fig3-koyali-rosettes.toml");
    assert_eq!(d.patterns[0].count(), 48 * 9);
    let f = &b.report.features;
    assert_eq!(
        (f.clusters, f.placed, f.emboss, f.clipped, f.dropped),
        (48, 432, 432, 0, 0)
    );
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
}

#[test]
fn twelve_hundred_overlapping_motifs_merge_and_add_their_unions_volume() {
    let (d, b) = build("bangle-jau-lattice.toml");
    let (_, plain) = build("bangle-plain.toml");
    assert_eq!(b.report.features.placed, 1200);
    assert!(b.report.features.merged > 1000, "{:?}", b.report.features);
    // The union's area on the sheet, raised 0.3 mm: a radial prism of that area.
    let flat = alankar::flat::Flat::of(&d).unwrap();
    let area: f64 = flat.layers[0]
        .shapes
        .iter()
        .flatten()
        .map(|ring| signed_area(ring))
        .sum();
    let r = d.piece.bangle().unwrap().outer_radius();
    let expect = radial_prism(area, r, r, r + 0.3);
    let change = b.report.volume_mm3 - plain.report.volume_mm3;
    assert!(
        (change - expect).abs() < 0.01 * expect,
        "{change} vs {expect}"
    );
    // Far less than 1,200 separate jau would add: they overlap.
    let jau = units::profile(&units::UnitSpec::new("jau", 2.6).with("aspect", 0.35))
        .unwrap()
        .area();
    assert!(area < 0.9 * 1200.0 * jau, "{area} vs {}", 1200.0 * jau);
}

#[test]
fn motifs_off_the_edge_are_refused_clipped_or_dropped_as_asked() {
    let text = |policy: &str, op: &str| {
        format!(
            "{BAND}[[pattern]]\nunit = {{ name = \"circle\", size_mm = 3 }}\nlayout = \"curve\"\n\
             curve = {{ kind = \"border\", edge = \"lower\", offset_mm = 0.5 }}\ncount = 30\n{policy}{op}\n"
        )
    };
    let emboss = "operation = \"emboss\"\nheight_mm = 0.4";
    let e = pipeline::build(&inline(&text("", emboss)))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("runs off its edge") && e.contains("off_edge = \"clip\""),
        "{e}"
    );
    let (_, plain) = build("bangle-plain.toml");
    let r = plain_radius();
    for (op, sign) in [(emboss, 1.0), ("operation = \"pierce\"", -1.0)] {
        let b = pipeline::build(&inline(&text("off_edge = \"clip\"\n", op))).unwrap();
        let f = &b.report.features;
        assert_eq!((f.placed, f.clipped, f.dropped), (30, 30, 0));
        assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
        // A circle of radius 1.5 centred 0.5 mm from the edge keeps what lies above the
        // line it is cut at: 0.01 mm inside the edge when embossed; the edge itself when
        // pierced (the cutter runs out past it, through no metal).
        let rho: f64 = 1.5;
        let below = |d: f64| rho * rho * (d / rho).acos() - d * (rho * rho - d * d).sqrt();
        let kept = PI * rho * rho - below(if sign > 0.0 { 0.49 } else { 0.5 });
        let change = b.report.volume_mm3 - plain.report.volume_mm3;
        let expect = if sign > 0.0 {
            radial_prism(30.0 * kept, r, r, r + 0.4)
        } else {
            -radial_prism(30.0 * kept, r, r - 1.6, r)
        };
        assert!(
            (change - expect).abs() < 0.02 * expect.abs(),
            "{op}: {change} vs {expect}"
        );
    }
    let b = pipeline::build(&inline(&text("off_edge = \"drop\"\n", emboss))).unwrap();
    let f = &b.report.features;
    assert_eq!((f.placed, f.dropped), (0, 30));
}

fn plain_radius() -> f64 {
    inline(BAND).piece.bangle().unwrap().outer_radius()
}

#[test]
fn grid_by_pitch_closes_up_round_the_band_and_keeps_the_row_pitch() {
    let d = inline(&format!(
        "{BAND}[[pattern]]\nunit = {{ name = \"circle\", size_mm = 1.5 }}\nlayout = \"grid\"\n\
         pitch_around_mm = 5\npitch_across_mm = 2.5\noperation = \"pierce\"\n"
    ));
    let sheet = d.sheet();
    let flat = |a: glam::DVec2, b: glam::DVec2| a.distance(b);
    let pl = alankar::layout::copies(&d.patterns[0], &d.piece, &sheet, &flat).expect("laid out");
    let around = (sheet.size.x / 5.0).round() as usize;
    // 12 mm at 2.5 mm: four rows, centred.
    assert_eq!(pl.len(), around * 4);
    let ys: Vec<f64> = (0..4).map(|j| pl[j * around].at.y).collect();
    for (y, want) in ys.iter().zip([2.25, 4.75, 7.25, 9.75]) {
        assert!((y - want).abs() < 1e-12, "{ys:?}");
    }
    assert!((pl[1].at.x - pl[0].at.x - sheet.size.x / around as f64).abs() < 1e-12);
    assert!(pipeline::build(&d).unwrap().report.checks.is_valid());
}

#[test]
fn a_users_sketch_is_a_unit_and_pierces_its_exact_area() {
    let (d, b) = build("bangle-arch-windows.toml");
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    let alankar::cluster::Item::Element(alankar::element::Element::Relief(p)) = &d.patterns[0].item
    else {
        panic!("a unit")
    };
    assert_eq!(p.name, "arch-window");
    let (lo, hi) = p.bounds();
    assert!(((hi.y - lo.y) - 5.5).abs() < 1e-9 && ((hi.x - lo.x) - 0.42 * 5.5).abs() < 1e-9);
    // Sill × jamb height plus the equilateral arch: w·h_j + w²(π/3 − √3/4).
    let w: f64 = 0.42 * 5.5;
    let jamb = 5.5 - w * 3f64.sqrt() / 2.0;
    let area = w * jamb + w * w * (PI / 3.0 - 3f64.sqrt() / 4.0);
    assert!((p.area() - area).abs() < 1e-9, "{} vs {area}", p.area());
    // The bangle is a different size from the plain one: compare with its own band.
    let r = d.piece.bangle().unwrap().outer_radius();
    let band = PI * (r * r - (r - 1.5).powi(2)) * 10.0;
    let removed = radial_prism(20.0 * area, r, r - 1.5, r);
    assert!(
        (b.report.volume_mm3 - (band - removed)).abs() < 0.005 * band,
        "{} vs {}",
        b.report.volume_mm3,
        band - removed
    );
}

#[test]
fn a_3_mm_motif_keeps_its_true_size_on_the_rings_doubly_curved_face() {
    let d = inline(
        "[piece]\nkind = \"ring\"\nsize = \"US 7\"\nwidth_mm = 5\nthickness_mm = 1.8\n\
         [[pattern]]\nunit = { name = \"circle\", size_mm = 3 }\nlayout = \"grid\"\naround = 1\n\
         across = 1\noperation = \"emboss\"\nheight_mm = 0.02\n[build]\ntolerance_mm = 0.001\n",
    );
    // (Faceted to a micrometre: the top stands its 0.02 mm off the facets, which keep
    // the weight by standing up to the tolerance either side of the true face.)
    let ring = *d.piece.ring().unwrap();
    let arc = ring.outer_arc().unwrap();
    let b = pipeline::build(&d).unwrap();
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    // The motif's top: triangles whose corners all stand 0.02 mm off the outer face.
    let off = |p: glam::DVec3| {
        glam::DVec2::new(p.truncate().length(), p.z).distance(arc.centre) - arc.radius
    };
    let mut area = 0.0;
    let (mut around, mut along) = (
        (f64::INFINITY, f64::NEG_INFINITY),
        (f64::INFINITY, f64::NEG_INFINITY),
    );
    for t in &b.mesh.triangles {
        let [p, q, r] = t.map(|i| b.mesh.vertices[i as usize]);
        if [p, q, r].iter().all(|v| (off(*v) - 0.02).abs() < 2e-3) {
            area += 0.5 * (q - p).cross(r - p).length();
            for v in [p, q, r] {
                // Surface coordinates: arc length round the axis at this height, and
                // along the dome's arc.
                let rr = glam::DVec2::new(v.truncate().length(), v.z);
                let phi = (rr - arc.centre).to_angle();
                // The motif sits at u = 0.5 (θ = π): measure θ from there.
                let theta = (-v.y).atan2(-v.x);
                let s_around = theta * (arc.centre.x + arc.radius * phi.cos());
                let s_along = phi * arc.radius;
                around = (around.0.min(s_around), around.1.max(s_around));
                along = (along.0.min(s_along), along.1.max(s_along));
            }
        }
    }
    // The flat circle's area, scaled to the offset of 0.02 mm (about 0.8%).
    let flat = PI * 1.5 * 1.5;
    assert!((area - flat).abs() < 0.02 * flat, "area {area} vs {flat}");
    for (name, (lo, hi)) in [("around", around), ("along", along)] {
        let w = hi - lo;
        assert!((w - 3.0).abs() < 0.02 * 3.0, "{name}: width {w}");
    }
}

#[test]
fn thin_walls_and_small_openings_are_warned_with_their_measurements() {
    let with = |piece: &str, build: &str| {
        let d = inline(&format!(
            "[piece]\nkind = \"bangle\"\nsize = \"2-6\"\nwidth_mm = 10\n{piece}\n\
             [[pattern]]\nunit = {{ name = \"jau\", size_mm = 1.2 }}\nlayout = \"grid\"\naround = 40\n\
             across = 1\noperation = \"pierce\"\n{build}"
        ));
        pipeline::build(&d).unwrap().report.warnings.join("\n")
    };
    let w = with("thickness_mm = 0.6\nmetal = \"22k\"", "");
    assert!(
        w.contains("the piece's thinnest wall is 0.60 mm; gold-cast needs at least 1.00 mm"),
        "{w}"
    );
    // A 1.2 mm jau of aspect 0.45 is 0.54 mm wide (0.53 faceted): enough for casting.
    assert!(!w.contains("opens only"), "{w}");
    let w = with("thickness_mm = 0.6\nmetal = \"silver-925\"", "");
    assert!(
        w.contains("0.60 mm; silver-cast needs at least 0.80 mm"),
        "{w}"
    );
    let w = with(
        "thickness_mm = 0.6\nmetal = \"22k\"",
        "[build]\nprocess = \"resin\"\n",
    );
    assert!(!w.contains("thinnest wall"), "{w}");
    let w = with(
        "thickness_mm = 1.6\nmetal = \"22k\"",
        "[build]\nmin_feature_mm = 0.6\n",
    );
    assert!(
        w.contains("the pierced jau opens only 0.53 mm across")
            && w.contains("needs at least 0.60 mm"),
        "{w}"
    );
}

#[test]
fn shrinkage_scales_the_file_and_keeps_the_cast_weight() {
    let (_, plain) = build("bangle-plain.toml");
    let text = std::fs::read_to_string(designs_dir().join("bangle-plain.toml")).unwrap();
    let scaled = inline(&format!("{text}\n[build]\nshrinkage = 1.02\n"));
    let b = pipeline::build(&scaled).unwrap();
    let s3 = 1.02f64.powi(3);
    assert!(
        (b.report.volume_mm3 - plain.report.volume_mm3 * s3).abs() < 1e-6 * b.report.volume_mm3
    );
    // Equal to the f32 rounding of the coordinates the file holds.
    assert!((b.report.weight_g - plain.report.weight_g).abs() < 1e-6 * plain.report.weight_g);
    assert!((b.report.size_mm[2] - 1.02 * plain.report.size_mm[2]).abs() < 1e-5);
    assert!(b.report.checks.is_valid());
}

#[test]
fn a_3_mm_motif_keeps_its_true_size_on_a_pendant_dome() {
    // A 24 mm domed pendant (dome 2 mm); the motif 6 mm off centre, where the dome slopes
    // one in six.
    let d = inline(
        "[piece]\nkind = \"pendant\"\noutline = { name = \"circle\", size_mm = 24 }\nthickness_mm = 1.2\n\
         dome_mm = 2\nbail_mm = 0\n[[pattern]]\nunit = { name = \"circle\", size_mm = 3 }\n\
         layout = \"circular\"\ncentre_mm = [18, 12]\ncount = 1\nradius_mm = 0\n\
         operation = \"emboss\"\nheight_mm = 0.02\n",
    );
    let alankar::piece::Piece::Pendant(p) = &d.piece else {
        panic!("a pendant")
    };
    let b = pipeline::build(&d).unwrap();
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    let f = |x: f64, y: f64| p.height_at(glam::DVec2::new(x, y));
    let slope = |x: f64, y: f64| {
        let h = 1e-5;
        glam::DVec2::new(
            (f(x + h, y) - f(x - h, y)) / (2.0 * h),
            (f(x, y + h) - f(x, y - h)) / (2.0 * h),
        )
    };
    let off =
        |v: glam::DVec3| (v.z - f(v.x, v.y)) / (1.0 + slope(v.x, v.y).length_squared()).sqrt();
    let (mut area, mut xs, mut ys) = (
        0.0,
        (f64::INFINITY, f64::NEG_INFINITY),
        (f64::INFINITY, f64::NEG_INFINITY),
    );
    // The top stands its height off the faceted face, which sags under the dome by up to
    // the tolerance between its corners.
    let within = 3e-3 + d.tolerance.mm();
    for t in &b.mesh.triangles {
        let [a, q, r] = t.map(|i| b.mesh.vertices[i as usize]);
        if [a, q, r].iter().all(|v| (off(*v) - 0.02).abs() < within) {
            area += 0.5 * (q - a).cross(r - a).length();
            for v in [a, q, r] {
                xs = (xs.0.min(v.x), xs.1.max(v.x));
                ys = (ys.0.min(v.y), ys.1.max(v.y));
            }
        }
    }
    let flat = PI * 1.5 * 1.5;
    assert!((area - flat).abs() < 0.02 * flat, "area {area} vs {flat}");
    // Across the slope the width runs along the surface: dx·√(1 + f_x²).
    let sx = slope(6.0, 0.0).x;
    let along = (xs.1 - xs.0) * (1.0 + sx * sx).sqrt();
    assert!(
        (along - 3.0).abs() < 0.02 * 3.0,
        "across the slope {along} ({sx})"
    );
    assert!(
        ((ys.1 - ys.0) - 3.0).abs() < 0.02 * 3.0,
        "along the contour {}",
        ys.1 - ys.0
    );
    // Without the surface's stretch the motif would come out short across the slope.
    assert!(xs.1 - xs.0 < 2.97, "{}", xs.1 - xs.0);
}

#[test]
fn a_3_mm_motif_keeps_its_true_size_on_the_jhumka_bell() {
    let d = inline(
        "[piece]\nkind = \"earring\"\nthickness_mm = 1\nbail_mm = 0\n\
         [[pattern]]\nunit = { name = \"circle\", size_mm = 3 }\nlayout = \"grid\"\naround = 1\n\
         across = 1\noperation = \"emboss\"\nheight_mm = 0.02\n",
    );
    let alankar::piece::Piece::Jhumka(bell) = &d.piece else {
        panic!("a jhumka")
    };
    let b = pipeline::build(&d).unwrap();
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    // The outer profile, finely, with its arc length.
    let n = 20_000;
    let prof: Vec<glam::DVec2> = (0..=n).map(|k| bell.outer(k as f64 / n as f64)).collect();
    let mut s = vec![0.0];
    for w in prof.windows(2) {
        s.push(s[s.len() - 1] + w[0].distance(w[1]));
    }
    // The arc length at the nearest point of the profile, and how far out of it (+) or in
    // (−) a point stands.
    let nearest = |q: glam::DVec2| {
        let (k, _) = prof
            .iter()
            .enumerate()
            .map(|(k, p)| (k, p.distance(q)))
            .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        let (a, b) = (prof[k.saturating_sub(1)], prof[(k + 1).min(n)]);
        let out = glam::DVec2::new(a.y - b.y, b.x - a.x).normalize();
        (s[k], (q - prof[k]).dot(out))
    };
    let (mut area, mut around, mut along) = (
        0.0,
        (f64::INFINITY, f64::NEG_INFINITY),
        (f64::INFINITY, f64::NEG_INFINITY),
    );
    for t in &b.mesh.triangles {
        let [p, q, r] = t.map(|i| b.mesh.vertices[i as usize]);
        let rz = |v: glam::DVec3| glam::DVec2::new(v.truncate().length(), v.z);
        let on = [p, q, r].map(|v| nearest(rz(v)));
        // The top: 0.02 mm off the bell's facets, which lie inside the true bell by up to
        // the tolerance (0.01 mm); the plain face lies on or inside it, the walls run
        // between. A triangle all of whose corners stand more than 0.005 mm out is the top's.
        if on.iter().all(|&(_, out)| out > 0.005 && out < 0.025) {
            area += 0.5 * (q - p).cross(r - p).length();
            for (v, (sv, _)) in [p, q, r].iter().zip(on) {
                // The motif sits at u = 0.5 (θ = π).
                let theta = (-v.y).atan2(-v.x);
                let a = theta * v.truncate().length();
                around = (around.0.min(a), around.1.max(a));
                along = (along.0.min(sv), along.1.max(sv));
            }
        }
    }
    let flat = PI * 1.5 * 1.5;
    assert!((area - flat).abs() < 0.02 * flat, "area {area} vs {flat}");
    for (name, (lo, hi)) in [("around", around), ("along", along)] {
        assert!(
            ((hi - lo) - 3.0).abs() < 0.02 * 3.0,
            "{name}: width {}",
            hi - lo
        );
    }
}

#[test]
fn tapered_walls_draw_in_by_the_draft_angle() {
    let with = |taper: &str, op: &str| {
        let d = inline(&format!(
            "{BAND}[[pattern]]\nunit = {{ name = \"circle\", size_mm = 4 }}\nlayout = \"grid\"\naround = 1\n\
             across = 1\n{op}\n{taper}"
        ));
        let b = pipeline::build(&d).unwrap();
        assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
        b.report.volume_mm3
    };
    let (_, plain) = build("bangle-plain.toml");
    // Straight and drafted, each built on the band's face, against its plain band.
    let base = plain.report.volume_mm3;
    let emboss = "operation = \"emboss\"\nheight_mm = 1";
    let (straight, drafted) = (
        with("", emboss) - base,
        with("taper_deg = 10", emboss) - base,
    );
    // The wall slopes from the outline on the face to the top 1·tan 10° in: a frustum
    // from r0 = 2 to r1 against a cylinder of r = 2.
    let top = 10f64.to_radians().tan();
    let (r0, r1) = (2.0, 2.0 - top);
    let frustum = (r0 * r0 + r0 * r1 + r1 * r1) / (3.0 * 4.0);
    assert!(
        (drafted / straight - frustum).abs() < 0.01,
        "{} vs {frustum}",
        drafted / straight
    );
    // An engraving narrows towards its floor: it removes less, a frustum from r = 2 at the
    // face to 2 − 0.8·tan 15° at its floor (0.897 of the straight cut).
    let engrave = "operation = \"engrave\"\ndepth_mm = 0.8";
    let (cut, cut_drafted) = (
        base - with("", engrave),
        base - with("taper_deg = 15", engrave),
    );
    let floor = 2.0 - 0.8 * 15f64.to_radians().tan();
    let narrowed = (4.0 + 2.0 * floor + floor * floor) / 12.0;
    assert!(
        (cut_drafted / cut - narrowed).abs() < 0.01,
        "{cut_drafted} vs {cut}: {} against {narrowed}",
        cut_drafted / cut
    );
    // Too steep for the motif: refused, saying why.
    let d = inline(&format!(
        "{BAND}[[pattern]]\nunit = {{ name = \"circle\", size_mm = 1 }}\nlayout = \"grid\"\naround = 1\n\
         across = 1\noperation = \"emboss\"\nheight_mm = 3\ntaper_deg = 30\n"
    ));
    let e = pipeline::build(&d).unwrap_err().to_string();
    assert!(
        e.contains("meets itself before the top") && e.contains("taper_deg"),
        "{e}"
    );
}

#[test]
fn a_3_mm_motif_keeps_its_true_size_on_a_nurbs_patch() {
    use alankar::surface::{SheetChart, Surface};
    // The bajuband's net, a motif 8 mm from one end, where the net's own parameter runs
    // at a different speed from the middle's.
    let text = std::fs::read_to_string(designs_dir().join("bajuband-nurbs-panel.toml")).unwrap();
    let piece = &text[..text.find("[[pattern]]").unwrap()];
    let d = inline(&format!(
        "{piece}[[pattern]]\nunit = {{ name = \"circle\", size_mm = 3 }}\nlayout = \"circular\"\n\
         centre_mm = [8, 9]\ncount = 1\nradius_mm = 0\noperation = \"emboss\"\nheight_mm = 0.02\n"
    ));
    let alankar::piece::Piece::Patch(p) = &d.piece else {
        panic!("a patch")
    };
    let face = &p.face;
    let chart = SheetChart::of(face);
    let b = pipeline::build(&d).unwrap();
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    // Each vertex's foot on the face by Gauss–Newton from the motif's centre.
    let centre = chart.to_uv(glam::DVec2::new(8.0, 9.0));
    let foot = |q: glam::DVec3| {
        let mut uv = centre;
        for _ in 0..30 {
            let (su, sv) = face.partials(uv);
            let r = q - face.point(uv);
            let (a, bb, c) = (su.dot(su), su.dot(sv), sv.dot(sv));
            let (x, y) = (su.dot(r), sv.dot(r));
            let det = a * c - bb * bb;
            uv += glam::DVec2::new((c * x - bb * y) / det, (a * y - bb * x) / det);
        }
        (uv, (q - face.point(uv)).dot(face.normal(uv)))
    };
    let (mut area, mut lo, mut hi) = (0.0, glam::DVec2::INFINITY, glam::DVec2::NEG_INFINITY);
    for t in &b.mesh.triangles {
        let [a, q, r] = t.map(|i| b.mesh.vertices[i as usize]);
        let feet = [a, q, r].map(foot);
        if feet
            .iter()
            .all(|(uv, h)| (h - 0.02).abs() < 3e-3 && uv.distance(centre) < 0.2)
        {
            area += 0.5 * (q - a).cross(r - a).length();
            for (uv, _) in feet {
                lo = lo.min(uv);
                hi = hi.max(uv);
            }
        }
    }
    let flat = PI * 1.5 * 1.5;
    assert!((area - flat).abs() < 0.02 * flat, "area {area} vs {flat}");
    let (su, sv) = face.partials(centre);
    for (name, w) in [
        ("along u", (hi.x - lo.x) * su.length()),
        ("along v", (hi.y - lo.y) * sv.length()),
    ] {
        assert!((w - 3.0).abs() < 0.02 * 3.0, "{name}: width {w}");
    }
    // The sheet runs by arc length: 10 mm steps along the middle line are 10 mm on it.
    let mid = |x: f64| face.point(chart.to_uv(glam::DVec2::new(x, chart.mm_per_v / 2.0)));
    for x in [0.0, 10.0, 20.0, 30.0, 40.0] {
        let mut len = 0.0;
        for k in 0..1000 {
            let (a, c) = (x + k as f64 * 0.01, x + (k + 1) as f64 * 0.01);
            len += mid(a).distance(mid(c));
        }
        assert!((len - 10.0).abs() < 1e-3, "from {x}: {len}");
    }
}

#[test]
fn every_layout_and_operation_works_on_every_piece() {
    let text = std::fs::read_to_string(designs_dir().join("bajuband-nurbs-panel.toml")).unwrap();
    let nurbs = text[..text.find("[[pattern]]").unwrap()].to_string();
    let pieces = [
        ("bangle", BAND.to_string()),
        ("round kada", "[piece]\nkind = \"kada\"\nsize = \"2-8\"\nsection = \"round\"\nwidth_mm = 6\nthickness_mm = 6\n".into()),
        ("ring", "[piece]\nkind = \"ring\"\nsize = \"US 7\"\nwidth_mm = 5\nthickness_mm = 1.8\n".into()),
        ("raised ring", "[piece]\nkind = \"ring\"\nsize = \"US 8\"\nwidth_mm = 6\nthickness_mm = 1.8\ntop_mm = 1.2\n".into()),
        ("pendant", "[piece]\nkind = \"pendant\"\noutline = { name = \"circle\", size_mm = 24 }\nthickness_mm = 1.2\ndome_mm = 2\n".into()),
        ("tikka", "[piece]\nkind = \"tikka\"\noutline = { name = \"bund\", size_mm = 22 }\nthickness_mm = 1.2\n".into()),
        ("plate", "[piece]\nkind = \"plate\"\nwidth_mm = 30\nheight_mm = 14\nthickness_mm = 1.2\ndome_mm = 0.8\n".into()),
        ("jhumka", "[piece]\nkind = \"earring\"\nthickness_mm = 1\n".into()),
        ("stud", "[piece]\nkind = \"earring\"\nstyle = \"stud\"\noutline = { name = \"circle\", size_mm = 12 }\nthickness_mm = 1.2\n".into()),
        ("revolved", "[piece]\nkind = \"revolved\"\nprofile_mm = [[0, 12], [4, 11], [7, 6], [6, 1], [4, 0]]\nthickness_mm = 1\n".into()),
        ("nurbs", nurbs),
    ];
    for (name, piece) in &pieces {
        let plain = pipeline::build(&inline(piece)).unwrap_or_else(|e| panic!("{name}: {e}"));
        let sheet = inline(piece).sheet();
        let (w, h) = (sheet.size.x, sheet.size.y);
        let unit = "unit = { name = \"jau\", size_mm = 1.6 }\n";
        let cases = [
            (
                "grid, emboss",
                "layout = \"grid\"\naround = 3\nacross = 1\noperation = \"emboss\"\nheight_mm = 0.3\n".to_string(),
                3,
                1.0,
            ),
            (
                "circular, engrave",
                format!(
                    "layout = \"circular\"\ncentre_mm = [{}, {}]\ncount = 4\nradius_mm = {}\noperation = \"engrave\"\ndepth_mm = 0.2\n",
                    w / 2.0,
                    h / 2.0,
                    (0.15 * w.min(h)).min(4.0)
                ),
                4,
                -1.0,
            ),
            // Off the middle line (a stud's post stands behind the middle).
            (
                "curve, pierce",
                format!(
                    "layout = \"curve\"\ncurve = {{ kind = \"line\", from_mm = [{}, {}], to_mm = [{}, {}] }}\ncount = 3\noperation = \"pierce\"\n",
                    0.3 * w,
                    0.4 * h,
                    0.7 * w,
                    0.4 * h
                ),
                3,
                -1.0,
            ),
        ];
        for (what, pattern, count, sign) in cases {
            let d = inline(&format!("{piece}[[pattern]]\n{unit}{pattern}"));
            let b = pipeline::build(&d).unwrap_or_else(|e| panic!("{name}, {what}: {e}"));
            let c = &b.report.checks;
            assert!(
                c.is_valid() && c.shells == 1,
                "{name}, {what}: {}",
                c.problems()
            );
            assert_eq!(b.report.features.placed, count, "{name}, {what}");
            let change = b.report.volume_mm3 - plain.report.volume_mm3;
            assert!(change * sign > 0.0, "{name}, {what}: volume moved {change}");
        }
    }
}

#[test]
fn a_pendant_takes_any_outline_a_sketch_or_a_crescent() {
    // A user's sketch as the outline, centred, with the bail above it.
    let sketch = designs_dir().join("sketches/arch-window.toml");
    let d = inline(&format!(
        "[[sketch]]\nname = \"arch\"\nfile = {:?}\n[piece]\nkind = \"pendant\"\n\
         outline = {{ name = \"arch\", size_mm = 20 }}\nthickness_mm = 1.2\n",
        sketch.display().to_string()
    ));
    let alankar::piece::Piece::Pendant(p) = &d.piece else {
        panic!("a pendant")
    };
    let (lo, hi) = p.outline.bounds();
    assert!((lo + hi).length() < 1e-9, "not centred: {lo} {hi}");
    let b = pipeline::build(&d).unwrap();
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    // A crescent stud (not star-shaped): its post behind the crescent's body, not its
    // empty centre.
    let d = inline(
        "[piece]\nkind = \"earring\"\nstyle = \"stud\"\noutline = { name = \"chand\", size_mm = 12 }\n\
         thickness_mm = 1.2\n[[pattern]]\nunit = { name = \"bund\", size_mm = 1 }\nlayout = \"grid\"\n\
         around = 5\nacross = 5\noperation = \"emboss\"\nheight_mm = 0.2\noff_edge = \"drop\"\n",
    );
    let alankar::piece::Piece::Pendant(p) = &d.piece else {
        panic!("a stud")
    };
    let (c, depth) = p.pole.expect("a crescent is not star-shaped");
    assert!(p.outline.contains(c) && depth > 0.5);
    let b = pipeline::build(&d).unwrap();
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    assert!(b.report.features.placed > 0 && b.report.features.dropped > 0);
    let rel = (b.report.volume_mm3 - pipeline::build(&inline(
        "[piece]\nkind = \"earring\"\nstyle = \"stud\"\noutline = { name = \"chand\", size_mm = 12 }\nthickness_mm = 1.2\n",
    )).unwrap().report.volume_mm3) / b.report.volume_mm3;
    assert!(rel > 0.0, "the bund added no metal");
}

#[test]
fn bubble_layout_packs_the_face_and_scales_motifs_to_their_bubbles() {
    // Uniform bubbles on a band: a near-hexagonal count over the face between margins,
    // plus half a row's worth along each margin row the boundary bubbles sit on:
    // A/(√3/2·h²) + P/(2h).
    let d = inline(&format!(
        "{BAND}[[pattern]]\nunit = {{ name = \"bund\", size_mm = 1.5 }}\nlayout = \"bubbles\"\n\
         spacing_mm = 2\nmargin_mm = 1\noperation = \"emboss\"\nheight_mm = 0.2\n"
    ));
    let sheet = d.sheet();
    let p = &d.patterns[0];
    let expect = alankar::pack::expected_count(sheet.size.x * (sheet.size.y - 2.0), 2.0)
        + 2.0 * sheet.size.x / (2.0 * 2.0);
    // Packed when laid out: the count is the packing's.
    let placed =
        alankar::layout::copies(p, &d.piece, &sheet, &|a, b| a.distance(b)).expect("laid out");
    let got = placed.len() as f64;
    assert!(
        (got - expect).abs() < 0.05 * expect,
        "{got} bubbles, {expect:.0} expected"
    );
    assert!(placed
        .iter()
        .all(|q| q.scale == 1.0 && q.at.y >= 1.0 - 1e-9 && q.at.y <= sheet.size.y - 1.0 + 1e-9));
    let b = pipeline::build(&d).unwrap();
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    assert_eq!(b.report.features.placed, placed.len());
    // Curvature-adaptive on the jhumka: the quarter of dots where the bell bends most
    // are smaller than the quarter where it bends least.
    let (d, b) = build("earring-jhumka-bubbles.toml");
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    let sheet = d.sheet();
    let placed = alankar::layout::copies(&d.patterns[0], &d.piece, &sheet, &|a, b| a.distance(b))
        .expect("laid out");
    use alankar::pack::Face;
    let face = alankar::pack::domain::ParamFace::whole(d.piece.surface());
    let chart = alankar::surface::SheetChart::of(&d.piece.surface());
    let mut by_bend: Vec<(f64, f64)> = placed
        .iter()
        .map(|q| (face.curvature(chart.to_uv(q.at).extend(0.0)), q.scale))
        .collect();
    by_bend.sort_by(|a, b| a.0.total_cmp(&b.0));
    let quarter = by_bend.len() / 4;
    let mean = |s: &[(f64, f64)]| s.iter().map(|x| x.1).sum::<f64>() / s.len() as f64;
    let (flat, bent) = (
        mean(&by_bend[..quarter]),
        mean(&by_bend[by_bend.len() - quarter..]),
    );
    assert!(bent < 0.9 * flat, "most bent {bent:.3} vs least {flat:.3}");
    assert!(placed
        .iter()
        .all(|q| q.scale > 0.0 && q.scale <= 1.0 + 1e-9));
    // Bad input names the key.
    let bad = |extra: &str| {
        design::parse(
            &format!("{BAND}[[pattern]]\nunit = {{ name = \"bund\", size_mm = 1.5 }}\nlayout = \"bubbles\"\noperation = \"emboss\"\nheight_mm = 0.2\n{extra}"),
            "t.toml",
        )
        .unwrap_err()
        .to_string()
    };
    assert!(bad("").contains("pattern[0].spacing_mm = missing"));
    assert!(bad("spacing_mm = 2\nbubble_field = \"golden\"\n")
        .contains("allowed: \"uniform\", \"curvature\""));
    assert!(bad("spacing_mm = 2\nmin_mm = 1\n").contains("pattern[0].min_mm = given"));
    assert!(bad("spacing_mm = 0.01\n").contains("pattern[0].spacing_mm = 0.01"));
    assert!(bad("spacing_mm = 2\naround = 4\n").contains("around"));
    assert!(bad("spacing_mm = 2\norient = \"tangent\"\n").contains("allowed for bubbles"));
    assert!(bad("spacing_mm = 2\ncentre_mm = [1, 1]\n").contains("pattern[0].centre_mm = given"));
}

#[test]
fn bubble_motifs_follow_their_direction_field() {
    // The sunburst pendant: every grain's up points away from the centre.
    let (d, b) = build("pendant-bubbles-sunburst.toml");
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    let sheet = d.sheet();
    let centre = sheet.size / 2.0;
    let up =
        |q: &alankar::layout::Placement| glam::DVec2::from_angle(q.angle).rotate(glam::DVec2::Y);
    let placed = alankar::layout::copies(&d.patterns[0], &d.piece, &sheet, &|a, b| a.distance(b))
        .expect("laid out");
    assert!(placed.len() > 50);
    for q in placed.iter().filter(|q| q.at.distance(centre) > 1.0) {
        let out = (q.at - centre).normalize();
        assert!(up(q).dot(out) > 1.0 - 1e-9, "{:?} points {:?}", q.at, up(q));
    }
    // Round a point on a band, taken the short way round the seam; along; upright.
    for (orient, want) in [
        ("around", None),
        ("along", Some(glam::DVec2::X)),
        ("up", Some(glam::DVec2::Y)),
    ] {
        let centre_key = if orient == "around" {
            "centre_mm = [2, 6]\n"
        } else {
            ""
        };
        let d = inline(&format!(
            "{BAND}[[pattern]]\nunit = {{ name = \"jau\", size_mm = 1.5 }}\nlayout = \"bubbles\"\n\
             spacing_mm = 2\norient = \"{orient}\"\n{centre_key}operation = \"emboss\"\nheight_mm = 0.2\n"
        ));
        let sheet = d.sheet();
        let (length, c) = (sheet.size.x, glam::DVec2::new(2.0, 6.0));
        for q in alankar::layout::copies(&d.patterns[0], &d.piece, &sheet, &|a, b| a.distance(b))
            .expect("laid out")
        {
            let u = up(&q).normalize();
            match want {
                Some(w) => assert!(u.dot(w) > 1.0 - 1e-9, "{orient}: {u:?}"),
                None => {
                    let mut r = q.at - c;
                    r.x -= length * (r.x / length).round();
                    if r.length() > 1e-6 {
                        // Counter-clockwise tangent: perpendicular to the radius.
                        assert!(
                            u.dot(r.normalize()).abs() < 1e-9 && r.perp_dot(u) > 0.0,
                            "{:?}",
                            q.at
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn a_needle_that_f32_rounding_would_fold_is_collapsed_before_writing() {
    // 29 hearts around left a needle 0.5 µm long (two corners one f32 step apart) and
    // a flat triangle after rounding: 2 degenerate triangles, 16 self-intersecting pairs.
    let text = include_str!("../designs/bangle-hearts.toml").replace("around = 24", "around = 29");
    let d = design::parse(&text, "t.toml").unwrap();
    let b = pipeline::build(&d).unwrap_or_else(|e| panic!("{e}"));
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    assert_eq!(b.report.features.placed, 58);
    let written = b.mesh.as_written();
    assert!(alankar::check::check(&written).is_valid());
}

#[test]
fn a_motif_off_a_plate_is_told_in_a_plates_words() {
    let text = "[piece]\nkind = \"pendant\"\noutline = { name = \"circle\", size_mm = 20 }\nthickness_mm = 1.2\n\n[[pattern]]\nunit = { name = \"laung\", size_mm = 3 }\nlayout = \"grid\"\naround = 5\nacross = 5\noperation = \"emboss\"\nheight_mm = 0.3\noff_edge = \"error\"\n";
    let d = inline(text);
    let e = pipeline::build(&d).unwrap_err().to_string();
    assert!(
        e.contains("7.76 mm left and 7.76 mm down from the piece's centre")
            && e.contains("runs off its outline")
            && !e.contains("band")
            && !e.contains("rows"),
        "{e}"
    );
    // Every number in it is rounded to hundredths.
    for word in e.split(|c: char| !(c.is_ascii_digit() || c == '.')) {
        if let Some((_, decimals)) = word.split_once('.') {
            assert!(decimals.len() <= 2, "{word} in {e}");
        }
    }
}

#[test]
fn a_grid_on_a_round_pendant_keeps_the_cells_that_fit_and_says_how_many_it_left_out() {
    // 5 × 5 cells over the 34 mm circle's box, 6.8 mm apart: the four corner dots
    // (19.2 mm from the centre) fall off it, the next ones in (15.2 mm + 1) fit.
    let plain = r#"
[piece]
kind = "pendant"
outline = { name = "circle", size_mm = 34 }
thickness_mm = 1.2
dome_mm = 2
bail_mm = 3
"#;
    let grid = format!(
        "{plain}\n[[pattern]]\nunit = {{ name = \"circle\", size_mm = 2 }}\nlayout = \"grid\"\naround = 5\nacross = 5\noperation = \"emboss\"\nheight_mm = 0.4\n"
    );
    let b = pipeline::build(&inline(&grid)).expect("builds");
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    let f = &b.report.features;
    assert_eq!((f.placed, f.dropped), (21, 4));
    assert!(
        b.report
            .warnings
            .iter()
            .any(|w| w.contains("4 of the grid's 25 cells fall off the piece's outline")),
        "{:?}",
        b.report.warnings
    );
    // The 21 dots, each π·1²·0.4 mm³ on the dome.
    let bare = pipeline::build(&inline(plain)).expect("builds");
    let added = b.report.volume_mm3 - bare.report.volume_mm3;
    let dots = 21.0 * std::f64::consts::PI * 0.4;
    assert!(
        (added - dots).abs() < 0.02 * dots,
        "{added} mm³ added, {dots} expected"
    );
    // Asked to be told, the design is refused at the first corner.
    let told = grid.replace("height_mm = 0.4", "height_mm = 0.4\noff_edge = \"error\"");
    let e = pipeline::build(&inline(&told))
        .expect_err("refused")
        .to_string();
    assert!(
        e.contains("13.36 mm left and 13.36 mm down from the piece's centre runs off its outline"),
        "{e}"
    );
    // A grid none of whose cells fits is refused, saying what to change: 2 × 2 dots of
    // 12 mm, 12.0 mm from the centre, each reaches 18 mm out.
    let none = grid
        .replace("size_mm = 2 }", "size_mm = 12 }")
        .replace("around = 5\nacross = 5", "around = 2\nacross = 2");
    let e = pipeline::build(&inline(&none))
        .expect_err("refused")
        .to_string();
    assert!(
        e.contains("no cell of the grid") && e.contains("smaller motifs"),
        "{e}"
    );
}

#[test]
fn a_stud_leaves_out_the_piercings_that_would_cut_its_post_off() {
    // A 3 × 3 grid of 2.5 mm pierced circles on a 10 mm stud: the middle one is where
    // the post stands, and is left out (said in a warning), as are the four corners off
    // the outline; the four at the sides are pierced, 3.13 mm from the middle.
    let text = "[piece]\nkind = \"earring\"\nstyle = \"stud\"\noutline = { name = \"circle\", size_mm = 10 }\nthickness_mm = 1.2\ndome_mm = 0\n\n[build]\ntolerance_mm = 0.002\n\n[[pattern]]\nunit = { name = \"circle\", size_mm = 2.5 }\nlayout = \"grid\"\naround = 3\nacross = 3\noperation = \"pierce\"\n";
    let b = pipeline::build(&inline(text)).expect("builds");
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    assert_eq!(b.report.features.pierce, 4);
    let w = &b.report.warnings;
    assert!(
        w.iter().any(|w| w.contains(
            "1 of the grid's 9 cells would pierce the plate where the stud's post stands (its middle) and is left out"
        )) && w.iter().any(|w| w.contains("4 of the grid's 9 cells fall off the piece's outline")),
        "{w:?}"
    );
    // Four holes of π·1.25² through the flat 1.2 mm plate.
    let plain = text.split("[[pattern]]").next().unwrap();
    let bare = pipeline::build(&inline(plain)).expect("builds");
    let holes = 4.0 * std::f64::consts::PI * 1.25 * 1.25 * 1.2;
    let taken = bare.report.volume_mm3 - b.report.volume_mm3;
    assert!((taken - holes).abs() < 0.01 * holes, "{taken} vs {holes}");
    // One circle at the middle, where a circle's copies are refused off the piece (by
    // default, off_edge = "error"), is refused, saying why.
    let middle = text.replace(
        "layout = \"grid\"\naround = 3\nacross = 3\n",
        "layout = \"circular\"\ncount = 1\nradius_mm = 0\n",
    );
    let e = pipeline::build(&inline(&middle)).unwrap_err().to_string();
    assert!(
        e.contains("pattern[0]: the pierced circle 2.5 mm placed 0.00 mm")
            && e.contains("cuts the stud's post off")
            && e.contains("leave the middle unpierced"),
        "{e}"
    );
    // A ring of piercings round the post that leaves it no metal is still refused as
    // what it is: a 2.4 mm ring cut through round the middle.
    let round = text.replace(
        "unit = { name = \"circle\", size_mm = 2.5 }\nlayout = \"grid\"\naround = 3\nacross = 3\n",
        "unit = { name = \"circle\", size_mm = 1.2 }\nlayout = \"circular\"\ncount = 12\nradius_mm = 1.6\n",
    );
    let e = pipeline::build(&inline(&round)).unwrap_err().to_string();
    assert!(
        e.contains("the stud's post is cut off by pattern[0]"),
        "{e}"
    );
    // Six round it, apart, build, post and all.
    let ring = text.replace(
        "layout = \"grid\"\naround = 3\nacross = 3\n",
        "layout = \"circular\"\ncount = 6\nradius_mm = 3\n",
    );
    let b = pipeline::build(&inline(&ring)).expect("builds");
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    assert_eq!(b.report.features.pierce, 6);
}

#[test]
fn a_pierced_rosette_whose_petals_just_overlap_leaves_no_crumbs() {
    // Five 0.6 mm circles 0.45 mm from a 0.45 mm circle's middle: between two petals and
    // the centre they cover each other by about a µm, so their facets left five slivers
    // of plate a few µm wide, cut free (issue 24: "falls apart into 6 pieces"). The
    // union is one hole: the plate less its area, measured here on a 2 µm lattice.
    let text = "[piece]\nkind = \"pendant\"\noutline = { name = \"circle\", size_mm = 9.4 }\nthickness_mm = 1.2\ndome_mm = 0\n\n[build]\ntolerance_mm = 0.002\n\n[[cluster]]\nname = \"c\"\narrangement = \"circular\"\ncount = 5\nradius_mm = 0.45\nunit = { name = \"circle\", size_mm = 0.60 }\ncentre = { name = \"circle\", size_mm = 0.45 }\n\n[[pattern]]\ncluster = \"c\"\nlayout = \"circular\"\ncount = 1\nradius_mm = 0\noperation = \"pierce\"\n";
    let b = pipeline::build(&inline(text)).expect("builds");
    assert!(
        b.report.checks.is_valid() && b.report.checks.shells == 1,
        "{}",
        b.report.checks.problems()
    );
    let petals: Vec<(f64, f64)> = (0..5)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 5.0;
            (0.45 * a.cos(), 0.45 * a.sin())
        })
        .collect();
    let h = 0.002;
    let mut inside = 0usize;
    for i in -400..400 {
        for j in -400..400 {
            let (x, y) = ((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
            if x * x + y * y <= 0.225 * 0.225
                || petals
                    .iter()
                    .any(|(px, py)| (x - px).powi(2) + (y - py).powi(2) <= 0.09)
            {
                inside += 1;
            }
        }
    }
    let hole = inside as f64 * h * h * 1.2;
    let plain = text.split("[[cluster]]").next().unwrap();
    let bare = pipeline::build(&inline(plain)).expect("builds");
    let taken = bare.report.volume_mm3 - b.report.volume_mm3;
    assert!((taken - hole).abs() < 0.02 * hole, "{taken} vs {hole}");
}

#[test]
fn an_island_pierced_motifs_enclose_is_cut_out_when_too_small_to_stand_and_refused_otherwise() {
    // Eight 1 mm circles 0.6 mm from the middle of a flat plate overlap all round an
    // island 0.2 mm across (under the 1 mm wall gold casting makes): it would fall out,
    // so it goes with the holes, and the plate loses the disc the ring of circles bounds.
    let ring = |d: f64, r: f64| {
        format!(
            "[piece]\nkind = \"pendant\"\noutline = {{ name = \"circle\", size_mm = 20 }}\nthickness_mm = 1.2\ndome_mm = 0\n\n[build]\ntolerance_mm = 0.002\n\n[[pattern]]\nunit = {{ name = \"circle\", size_mm = {d} }}\nlayout = \"circular\"\ncount = 8\nradius_mm = {r}\noperation = \"pierce\"\n"
        )
    };
    let text = ring(1.0, 0.6);
    let b = pipeline::build(&inline(&text)).expect("builds");
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    assert!(
        b.report.warnings.iter().any(|w| w.contains(
            "pattern[0]: its pierced motifs overlap round an island of metal smaller than the thinnest wall gold-cast makes (1.00 mm)"
        )),
        "{:?}",
        b.report.warnings
    );
    assert_eq!(b.report.features.pierce, 8);
    // The hole: every point in a circle or inside the ring (r < 0.6), on a 2 µm lattice.
    let centres: Vec<(f64, f64)> = (0..8)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 8.0;
            (0.6 * a.cos(), 0.6 * a.sin())
        })
        .collect();
    let h = 0.002;
    let mut inside = 0usize;
    for i in -600..600 {
        for j in -600..600 {
            let (x, y) = ((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
            if x * x + y * y < 0.36
                || centres
                    .iter()
                    .any(|(cx, cy)| (x - cx).powi(2) + (y - cy).powi(2) <= 0.25)
            {
                inside += 1;
            }
        }
    }
    let hole = inside as f64 * h * h * 1.2;
    let plain = text.split("[[pattern]]").next().unwrap();
    let bare = pipeline::build(&inline(plain)).expect("builds");
    let taken = bare.report.volume_mm3 - b.report.volume_mm3;
    assert!((taken - hole).abs() < 0.01 * hole, "{taken} vs {hole}");
    // Eight 2.5 mm circles 3 mm out enclose an island 3.5 mm across: refused, where.
    let e = pipeline::build(&inline(&ring(2.5, 3.0)))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("pattern[0]: its pierced motifs overlap round an island of metal")
            && e.contains("0.00 mm")
            && e.contains("from the piece's centre")
            && e.contains("space them apart"),
        "{e}"
    );
}

#[test]
fn a_tapered_emboss_beside_and_under_cutters_builds() {
    // Issue 24 saw a tapered emboss refused beside any engraved or pierced pattern ("a
    // taper that draws the walls in 0.050 mm meets itself"); here 3 mm hearts drafted 8°
    // with 1.5 mm circles pierced through their lobes, or engraved into them. By
    // inclusion and exclusion, the piece with both is the piece with each, less the
    // plain piece, less the relief the holes take out of the hearts (at most the holes'
    // area times the relief's height).
    let piece = "[piece]\nkind = \"pendant\"\noutline = { name = \"circle\", size_mm = 24 }\nthickness_mm = 1.2\ndome_mm = 1\n\n";
    let hearts = "[[pattern]]\nunit = { name = \"heart\", size_mm = 3 }\nlayout = \"grid\"\naround = 4\nacross = 4\noperation = \"emboss\"\nheight_mm = 0.4\ntaper_deg = 8\n\n";
    let circles = "[[pattern]]\nunit = { name = \"circle\", size_mm = 1.5 }\nlayout = \"grid\"\naround = 5\nacross = 5\n";
    let volume = |text: &str| {
        let b = pipeline::build(&inline(text)).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            b.report.checks.is_valid() && b.report.checks.shells == 1,
            "{}",
            b.report.checks.problems()
        );
        (b.report.volume_mm3, b.report.features)
    };
    let (plain, _) = volume(piece);
    let (embossed, _) = volume(&format!("{piece}{hearts}"));
    for op in [
        "operation = \"pierce\"\n",
        "operation = \"engrave\"\ndepth_mm = 0.4\n",
    ] {
        let (cut, _) = volume(&format!("{piece}{circles}{op}"));
        let (both, f) = volume(&format!("{piece}{hearts}{circles}{op}"));
        // 12 hearts and 21 circles lie inside the outline.
        assert_eq!(f.placed, 33, "{op}");
        let sum = embossed + cut - plain;
        let most = 21.0 * std::f64::consts::PI * 0.75 * 0.75 * 0.4;
        assert!(
            both <= sum + 1e-3 && both >= sum - most,
            "{op}: {both} vs {sum} - [0, {most}]"
        );
    }
}

#[test]
fn bubbles_whose_motifs_reach_past_the_outline_are_left_out_and_counted() {
    // Issue 24's stream (case 973): 1 mm tikha-pyala packed at 1.2 mm on a 10.5 mm stud;
    // a few reach from their bubble's middle past the outline's rim. The packing chose
    // those places, not the jeweller: they are left out and said, not refused.
    let text = "[piece]\nkind = \"earring\"\nstyle = \"stud\"\noutline = { name = \"circle\", size_mm = 10.5 }\nthickness_mm = 1.2\ndome_mm = 0.2\n\n[[pattern]]\nunit = { name = \"tikha-pyala\", size_mm = 1.00 }\nlayout = \"bubbles\"\nspacing_mm = 1.20\noperation = \"emboss\"\nheight_mm = 0.39\ntaper_deg = 7\n";
    let b = pipeline::build(&inline(text)).expect("builds");
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    let w = b
        .report
        .warnings
        .iter()
        .find(|w| w.contains("copies fall off the piece's outline and are left out"))
        .unwrap_or_else(|| panic!("{:?}", b.report.warnings));
    // "pattern[0]: N of the pattern's M copies": M − N placed.
    let words: Vec<&str> = w.split_whitespace().collect();
    let n: usize = words[1].parse().unwrap();
    let m: usize = words[5].parse().unwrap();
    assert!(n > 0 && n < m / 4, "{w}");
    assert_eq!(b.report.features.placed, m - n);
    // Asked to be told, it is refused at the first.
    let told = format!("{text}off_edge = \"error\"\n");
    let e = pipeline::build(&inline(&told)).unwrap_err().to_string();
    assert!(e.contains("runs off its outline"), "{e}");
}

#[test]
fn beads_sit_sunk_by_their_seat_and_add_what_stands_above_the_face() {
    let (d, b) = build("bangle-milgrain.toml");
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    let alankar::cluster::Item::Element(alankar::element::Element::Bead(bead)) =
        &d.patterns[0].item
    else {
        panic!("a bead")
    };
    // Two rows round the face (circumference 2π(30.1625 + 1.6)) at 1.1 mm: 181 each.
    let round = std::f64::consts::TAU * (60.325 / 2.0 + 1.6);
    let per_row = (round / 1.1).round() as usize;
    assert_eq!(b.report.features.beads, 2 * per_row);
    assert_eq!(b.report.features.emboss, 24);
    // The same bangle without its beads: each bead adds its sphere less the cap sunk in
    // the face (a cap on a plane; the face's bend under a 1 mm bead is 0.004 mm).
    let text = std::fs::read_to_string(designs_dir().join("bangle-milgrain.toml")).unwrap();
    let hearts = text.rsplit("[[pattern]]").next().unwrap();
    let plain_text = format!(
        "{}[[pattern]]{hearts}",
        text.split("[[pattern]]").next().unwrap()
    );
    let plain = pipeline::build(&design::parse(&plain_text, "plain.toml").unwrap()).unwrap();
    let added = b.report.volume_mm3 - plain.report.volume_mm3;
    let each = bead.volume_mm3() - bead.sunk_volume_mm3();
    let expected = each * b.report.features.beads as f64;
    assert!(
        (added - expected).abs() < 0.005 * expected,
        "{added} mm³ added, {expected} expected"
    );
    // A bead stands its diameter less its seat above the face: the bangle's outer
    // diameter grows by none of it (beads lie inside the width), its height by none; the
    // mesh's largest radius is the face's plus 0.7 mm.
    let (lo, hi) = b.mesh.bounds().unwrap();
    let outer = 0.5 * (hi.x - lo.x).max(hi.y - lo.y);
    assert!(
        (outer - (30.1625 + 1.6 + 0.7)).abs() < 0.02,
        "outer radius {outer}"
    );
}

#[test]
fn a_bead_is_told_what_it_takes() {
    let base = "[piece]\nkind = \"bangle\"\nsize = \"2-6\"\nwidth_mm = 12\nthickness_mm = 1.6\n\n[[pattern]]\nlayout = \"grid\"\naround = 12\nacross = 1\n";
    let bad = |extra: &str| {
        design::parse(&format!("{base}{extra}"), "d.toml")
            .unwrap_err()
            .to_string()
    };
    let e = bad("element = { bead = { diameter_mm = 1 } }\noperation = \"emboss\"\n");
    assert!(
        e.contains("pattern[0].operation") && e.contains("takes no operation"),
        "{e}"
    );
    let e = bad("element = { bead = { diameter_mm = 1, seat = 0.7 } }\n");
    assert!(
        e.contains("pattern[0].element.bead.seat") && e.contains("0.2 to 0.5"),
        "{e}"
    );
    let e = bad("element = { bead = { diameter_mm = 0.1 } }\n");
    assert!(
        e.contains("pattern[0].element.bead.diameter_mm") && e.contains("0.3 to 10"),
        "{e}"
    );
    let e = bad("unit = { name = \"jau\", size_mm = 3 }\nelement = { bead = { diameter_mm = 1 } }\noperation = \"emboss\"\nheight_mm = 0.3\n");
    assert!(
        e.contains("pattern[0].element") && e.contains("give one of unit, cluster or element"),
        "{e}"
    );
    let e = bad("unit = { name = \"jau\", size_mm = 3 }\n");
    assert!(
        e.contains("pattern[0].operation") && e.contains("missing"),
        "{e}"
    );
    assert!(design::parse(
        &format!("{base}element = {{ bead = {{ diameter_mm = 1 }} }}\n"),
        "d.toml"
    )
    .is_ok());
}

/// The signed area of a closed ring of points (positive counter-clockwise), mm².
fn signed_area(ring: &[glam::DVec2]) -> f64 {
    let n = ring.len();
    0.5 * (0..n)
        .map(|i| ring[i].perp_dot(ring[(i + 1) % n]))
        .sum::<f64>()
}
