//! Wire measured on built pieces: its width across off the mesh, a rope's lay, one shell
//! with the piece.

use glam::DVec3;

use super::build;
use crate::mesh::Mesh;

fn design(text: &str) -> crate::design::Design {
    crate::design::parse(text, "wire.toml").expect("a valid design")
}

/// A flat 30 × 14 mm plate 1.2 mm thick with a wire along its middle, 4 mm to 26 mm.
fn on_a_plate(wire: &str) -> crate::design::Design {
    design(&format!(
        r#"
        [piece]
        kind = "plate"
        width_mm = 30
        height_mm = 14
        thickness_mm = 1.2
        dome_mm = 0
        bail_mm = 0
        metal = "22k"

        [[pattern]]
        element = {{ wire = {{ {wire} }} }}
        layout = "curve"
        curve = {{ kind = "line", from_mm = [4, 7], to_mm = [26, 7] }}
        "#
    ))
}

/// The vertices standing over the plate's 1.2 mm face by more than `over`.
fn above(mesh: &Mesh, over: f64) -> impl Iterator<Item = &DVec3> {
    mesh.vertices.iter().filter(move |v| v.z > 1.2 + over)
}

/// Where the mesh's edges cross the plane at height `z`.
fn cut_at(mesh: &Mesh, z: f64) -> Vec<DVec3> {
    let mut out = Vec::new();
    for t in 0..mesh.triangles.len() {
        let c = mesh.corners(t);
        for k in 0..3 {
            let (a, b) = (c[k], c[(k + 1) % 3]);
            if (a.z - z) * (b.z - z) < 0.0 {
                out.push(a.lerp(b, (z - a.z) / (b.z - a.z)));
            }
        }
    }
    out
}

#[test]
fn a_wire_s_width_across_is_its_diameter_on_a_flat_plate() {
    for (section, d) in [
        ("round", 0.6),
        ("half-round", 0.8),
        ("square", 0.5),
        ("rope", 1.2),
    ] {
        let b = build(&on_a_plate(&format!(
            "section = \"{section}\", diameter_mm = {d}"
        )))
        .expect("builds");
        assert!(
            b.report.checks.is_valid() && b.report.checks.shells == 1,
            "{section}: {:?}",
            b.report.checks
        );
        // Across the wire (y) over its middle, where no round end reaches: the mesh cut
        // at heights over the face, its widest cut.
        let (lo, hi) = b.mesh.bounds().unwrap();
        let middle = |p: DVec3| (p.x - lo.x - 15.0).abs() < 4.0;
        let width = (0..=60)
            .map(|k| {
                let z = 1.2 + 1e-3 + (hi.z - 1.2) * k as f64 / 61.0;
                let ys: Vec<f64> = cut_at(&b.mesh, z)
                    .into_iter()
                    .filter(|p| middle(*p))
                    .map(|p| p.y)
                    .collect();
                ys.iter().fold(f64::NEG_INFINITY, |a, y| a.max(*y))
                    - ys.iter().fold(f64::INFINITY, |a, y| a.min(*y))
            })
            .fold(0.0, f64::max);
        eprintln!("{section} {d} mm on a plate: {width:.4} mm across");
        assert!(
            (width - d).abs() < 0.02,
            "{section}: {width} mm across, not {d}"
        );
        // Its length on the face: 22 mm between its ends' middles, and a half-width
        // more at each.
        let xs = above(&b.mesh, 0.01).map(|v| v.x);
        let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
            (l.min(x), h.max(x))
        });
        assert!(
            (x1 - x0 - (22.0 + d)).abs() < 0.05,
            "{section}: {} mm long",
            x1 - x0
        );
        assert_eq!(b.report.features.wires, 1);
        assert!((b.report.features.wire_mm - 22.0).abs() < 1e-6);
    }
}

#[test]
fn a_rope_s_lay_measured_on_the_mesh_is_the_pitch_asked() {
    for (strands, pitch) in [(2, 3.6), (3, 4.5)] {
        let b = build(&on_a_plate(&format!(
            "section = \"rope\", diameter_mm = 1.2, strands = {strands}, pitch_mm = {pitch}"
        )))
        .expect("builds");
        assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
        // Along the rope's crest (its middle line seen from above), the strands rise and
        // fall `strands` times a turn: the grooves between them are the crest's lows.
        let (lo, _) = b.mesh.bounds().unwrap();
        let mid = lo.y + 7.0;
        let mut crest: Vec<(f64, f64)> = above(&b.mesh, 0.3)
            .filter(|v| (v.y - mid).abs() < 1e-4 && (v.x - lo.x - 15.0).abs() < 9.0)
            .map(|v| (v.x, v.z))
            .collect();
        crest.sort_by(|a, b| a.0.total_cmp(&b.0));
        let lows: Vec<f64> = crest
            .windows(3)
            .filter(|w| w[1].1 < w[0].1 && w[1].1 <= w[2].1)
            .map(|w| w[1].0)
            .collect();
        assert!(lows.len() >= 6, "{strands} strands: {} grooves", lows.len());
        let span = lows[lows.len() - 1] - lows[0];
        let measured = span / (lows.len() - 1) as f64 * strands as f64;
        eprintln!(
            "{strands} strands at {pitch} mm: {} grooves, a lay of {measured:.4} mm",
            lows.len()
        );
        assert!(
            (measured / pitch - 1.0).abs() < 0.02,
            "{strands} strands: a lay of {measured} mm, not {pitch}"
        );
    }
}

#[test]
fn a_wire_s_width_across_is_its_diameter_on_a_bangle_s_curved_face() {
    let b = build(&design(
        r#"
        [piece]
        kind = "bangle"
        size = "2-6"
        width_mm = 12
        thickness_mm = 1.6
        metal = "22k"

        [[pattern]]
        element = { wire = { section = "round", diameter_mm = 0.8 } }
        layout = "curve"
        curve = { kind = "border", edge = "lower", offset_mm = 6 }
        "#,
    ))
    .expect("builds");
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    // The bangle's axis is z; the wire's top the farthest from it, 0.72 mm over the face
    // (sunk a tenth of 0.8 mm). Across the wire is along the axis: every vertex standing
    // 0.05 mm off the face, over a tenth of the way round.
    let (lo, hi) = b.mesh.bounds().unwrap();
    let axis = 0.5 * (lo + hi);
    let top = b
        .mesh
        .vertices
        .iter()
        .map(|v| (v.truncate() - axis.truncate()).length())
        .fold(0.0, f64::max);
    let standing: Vec<&DVec3> = b
        .mesh
        .vertices
        .iter()
        .filter(|v| {
            let r = (v.truncate() - axis.truncate()).length();
            let angle = (v.y - axis.y).atan2(v.x - axis.x);
            r > top - 0.72 + 0.05 && angle.abs() < 0.3
        })
        .collect();
    let (z0, z1) = standing
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v.z), h.max(v.z))
        });
    eprintln!(
        "round 0.8 mm on the 2-6 bangle: {:.4} mm across, its top {top:.3} mm from the axis",
        z1 - z0
    );
    assert!(((z1 - z0) - 0.8).abs() < 0.02, "{} mm across", z1 - z0);
    assert_eq!(b.report.features.wires, 1);
}
