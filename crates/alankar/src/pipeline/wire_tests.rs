//! Wire measured on built pieces: its width across off the mesh, a rope's lay, one shell
//! with the piece.

use glam::DVec3;

use super::build;
use crate::mesh::Mesh;
use crate::surface::Surface;

fn design(text: &str) -> crate::design::Design {
    crate::design::parse(text, "wire.toml").expect("a valid design")
}

/// A flat `width` × `height` mm plate of 22k, 1.2 mm thick, with `rest` (its clusters
/// and patterns) after it.
fn plate_text(width: f64, height: f64, rest: &str) -> String {
    format!(
        "[piece]\nkind = \"plate\"\nwidth_mm = {width}\nheight_mm = {height}\nthickness_mm = 1.2\ndome_mm = 0\nbail_mm = 0\nmetal = \"22k\"\n\n{rest}\n"
    )
}

/// The 2-6 bangle of 22k 12 mm wide with `ornament` (its patterns) on it.
fn on_a_bangle(ornament: &str) -> crate::design::Design {
    design(&format!("{}\n{ornament}", super::tests::BANGLE_2_6))
}

/// A flat 30 × 14 mm plate 1.2 mm thick with a wire along its middle, 4 mm to 26 mm.
fn on_a_plate(wire: &str) -> crate::design::Design {
    let pattern = on_a_line(&format!("element = {{ wire = {{ {wire} }} }}"));
    design(&plate_text(30.0, 14.0, &format!("[[pattern]]\n{pattern}")))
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
        if section == "square" {
            // 0.5 × 0.5 mm over the face along 22 mm: 5.5 mm³ of 22k.
            let want = crate::metal::metal("22k").unwrap().weight_g(5.5);
            let got = b.report.wire_weight_g.unwrap();
            assert!((got - want).abs() < 1e-9, "{got} g of wire, not {want}");
        }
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
    let b = build(&on_a_bangle(
        r#"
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

#[test]
fn a_rope_round_a_bangle_stands_on_its_face_an_island_where_each_strand_dips() {
    // One two-strand rope 1.2 mm thick at a 3.6 mm lay round the 2-6 bangle's lower
    // edge: it meets the face only where a strand dips under (a strand's bottom is
    // 0.1 mm under the face when it hangs straight down, 0.1 mm over it when the two lie
    // side by side), so once a half-lay: round(length × 2 / 3.6) islands, the lay
    // fitted to close on itself. Built with no boolean, the booleans' own solid.
    let d = on_a_bangle(
        r#"
        [[pattern]]
        element = { wire = { section = "rope", diameter_mm = 1.2, pitch_mm = 3.6 } }
        layout = "curve"
        curve = { kind = "border", edge = "lower", offset_mm = 1.0 }
        "#,
    );
    let built = super::tests::agrees_on_face(&d);
    assert_eq!(built.report.checks.shells, 1);
    let laid = crate::sheet::lay_out(&d, d.tolerance).expect("lays out");
    let surface = d.piece.surface();
    let chart = crate::surface::SheetChart::of(&surface);
    let put = &laid.others[0];
    let crate::element::Element::Wire(w) = &put.element else {
        panic!("a wire");
    };
    let (body, guess) = crate::bodies::wire_to_stand(put, &surface, chart, d.tolerance).unwrap();
    let standing = crate::solid::Standing::on_sheet(body, &guess, &surface, chart);
    let on_surface = |s: glam::DVec2| surface.point(chart.to_uv(s));
    let stand = crate::solid::stand(&standing, &on_surface).unwrap();
    let islands = (w.length_mm() * 2.0 / 3.6).round() as usize;
    assert!(islands > 100, "{islands}");
    assert_eq!(stand.shapes.len(), islands);
    // Each island one outline, no holes, every rim vertex on the face.
    assert!(stand.shapes.iter().all(|s| s.len() == 1));
    let face = on_surface(glam::DVec2::new(0.0, 1.0)).truncate().length();
    for &v in stand.rim.keys() {
        let r = stand.mesh.vertices[v as usize].truncate().length();
        assert!(
            (r - face).abs() < 1e-9,
            "a rim vertex {r} mm from the axis, the face {face}"
        );
    }
}

#[test]
fn a_wire_round_a_domed_pendant_stands_on_its_face_in_one_ring_with_its_hole() {
    // A 0.8 mm round wire 2 mm in from a 24 mm pendant's edge, domed 1.5 mm: one closed
    // body meeting the face in a ring (its outline and its hole), set into the face's
    // facets with no boolean (no body left for the kernel but the bail), the booleans'
    // own solid.
    let d = design(
        r#"
        [piece]
        kind = "pendant"
        outline = { name = "circle", size_mm = 24 }
        thickness_mm = 1.4
        dome_mm = 1.5
        metal = "22k"

        [[pattern]]
        element = { wire = { section = "round", diameter_mm = 0.8 } }
        layout = "curve"
        curve = { kind = "border", offset_mm = 2 }
        "#,
    );
    let built = super::tests::agrees_on_face(&d);
    assert_eq!(built.report.checks.shells, 1);
    let laid = crate::sheet::lay_out(&d, d.tolerance).expect("lays out");
    let on_face = super::on_face(&d, &laid, &mut Default::default()).expect("on the face");
    assert!(on_face.bodies.is_empty(), "{} left", on_face.bodies.len());
    let surface = d.piece.surface();
    let chart = crate::surface::SheetChart::of(&surface);
    let on = (&surface as &dyn crate::surface::Surface, chart);
    let found_on = |body, guess: &[glam::DVec2]| {
        crate::solid::Standing::on_sheet(body, guess, &surface, chart)
    };
    let (found, left) =
        super::standing::bodies_standing(laid.others.clone(), on, &found_on, d.tolerance);
    assert_eq!((found.len(), left.len()), (1, 0));
    let on_surface = |s: glam::DVec2| surface.point(chart.to_uv(s));
    let stand = crate::solid::stand(&found[0].0, &on_surface).expect("meets the face");
    assert_eq!(stand.shapes.len(), 1);
    assert_eq!(stand.shapes[0].len(), 2);
    // The ring's outline outside its hole: counter-clockwise, then clockwise.
    let area = |l: &Vec<glam::DVec2>| crate::geom::signed_area(l);
    assert!(area(&stand.shapes[0][0]) > -area(&stand.shapes[0][1]));
    assert!(area(&stand.shapes[0][1]) < 0.0);
}

#[test]
fn on_the_half_round_tikka_the_jau_clear_of_the_border_stand_and_those_touching_it_join_it() {
    // The bundled tikka: its half-round border and eight jau of round wire, two of which
    // (beside the drop's narrowing top) touch the border where they enter the face. Those
    // three are joined to the piece by the kernel; the other six stand on the dome's
    // facets. One valid shell, the booleans' own solid.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    let d = design(&std::fs::read_to_string(dir.join("tikka-half-round.toml")).unwrap());
    let built = super::tests::agrees_on_face(&d);
    assert!(built.report.checks.is_valid());
    let laid = crate::sheet::lay_out(&d, d.tolerance).expect("lays out");
    assert_eq!(laid.others.len(), 9);
    let on_face = super::on_face(&d, &laid, &mut Default::default()).expect("on the face");
    assert_eq!(on_face.bodies.len(), 3);
}

#[test]
fn a_wire_over_a_ridge_of_the_facets_is_joined_by_the_kernel_not_stood() {
    // The tikka's half-round border alone: at the drop's top its dome creases along the
    // ray to the point, and the face there rises 0.03 mm over the chord between two of
    // the wire's rim corners, more than a vertex may lie under it; the wire is joined by
    // the kernel instead (stood, its triangles would pass under the ridge), and the piece
    // is still built on its face, one valid shell.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    let text = std::fs::read_to_string(dir.join("tikka-half-round.toml")).unwrap();
    let border = &text[..text.rfind("[[pattern]]").unwrap()];
    let d = design(border);
    let built = super::tests::agrees_on_face(&d);
    assert!(built.report.checks.is_valid());
    let laid = crate::sheet::lay_out(&d, d.tolerance).expect("lays out");
    let on_face = super::on_face(&d, &laid, &mut Default::default()).expect("on the face");
    assert_eq!((laid.others.len(), on_face.bodies.len()), (1, 1));
}

#[test]
fn filigree_over_openwork_is_one_solid_its_scrolls_standing_over_the_holes() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    let text = std::fs::read_to_string(dir.join("earring-jhumka-filigree.toml")).unwrap();
    let d = design(&text);
    let closed = design(&text.replace("openwork = true", "openwork = false"));
    let (b, c) = (build(&d).expect("builds"), build(&closed).expect("builds"));
    for x in [&b, &c] {
        assert!(
            x.report.checks.is_valid() && x.report.checks.shells == 1,
            "{:?}",
            x.report.checks
        );
    }
    // Six holes, each the inside of a 5 mm ring's centre line through the 1 mm wall:
    // about 6 · π · 2.5² mm³ less (the wall meets them at a slant; the scrolls over
    // them add back what they sink into the face elsewhere).
    let holes = 6.0 * std::f64::consts::PI * 2.5 * 2.5;
    let less = c.report.volume_mm3 - b.report.volume_mm3;
    eprintln!("openwork: {less:.2} mm³ less, six discs of the wall {holes:.2} mm³");
    assert!((less / holes - 1.0).abs() < 0.25, "{less} mm³ less");
    // Under the scrolls' middles (a millimetre and more inside their rings' wire), the
    // middle of the wall is open with the openwork and metal without it.
    let placed = crate::layout::place(&d, d.tolerance).expect("placed");
    let surface = d.piece.surface();
    let chart = crate::surface::SheetChart::of(&surface);
    let mut over = 0;
    for put in placed.puts.iter().filter(|p| p.pattern == 3) {
        let crate::element::Element::Wire(w) = &put.element else {
            panic!("a scroll")
        };
        let to_sheet = crate::bodies::wire_to_sheet(w, put, &surface, chart);
        for q in w.line.iter().step_by(7).filter(|q| q.length() < 1.4) {
            let uv = chart.to_uv(to_sheet(*q));
            let mid = surface.point(uv) - 0.5 * surface.normal(uv);
            let (open, shut) = (b.mesh.winding(mid), c.mesh.winding(mid));
            assert!(
                open.abs() < 0.01 && (shut - 1.0).abs() < 0.01,
                "{open} {shut} at {q}"
            );
            over += 1;
        }
    }
    assert!(over >= 30, "{over} points tried");
}

/// The refusal of a plate design with `pattern` (its `[[pattern]]` table's lines).
fn refused(pattern: &str) -> String {
    let text = plate_text(30.0, 14.0, &format!("[[pattern]]\n{pattern}"));
    match crate::design::parse(&text, "wire.toml") {
        Ok(d) => match build(&d) {
            Ok(_) => panic!("built: {pattern}"),
            Err(e) => e.to_string(),
        },
        Err(e) => e.to_string(),
    }
}

/// A pattern's `element` (and keys) laid along the plate's middle, 4 mm to 26 mm.
/// A pattern placing `cluster` once, its middle at `centre` (sheet mm).
fn once(cluster: &str, centre: [f64; 2]) -> String {
    format!(
        "\n[[pattern]]\ncluster = \"{cluster}\"\nlayout = \"circular\"\ncentre_mm = [{}, {}]\ncount = 1\nradius_mm = 0\n",
        centre[0], centre[1]
    )
}

fn on_a_line(element: &str) -> String {
    format!("{element}\nlayout = \"curve\"\ncurve = {{ kind = \"line\", from_mm = [4, 7], to_mm = [26, 7] }}")
}

#[test]
fn bad_wire_is_refused_naming_the_key_the_value_and_what_would_do() {
    for (pattern, says) in [
        (
            on_a_line("element = { wire = { section = \"twisted\", diameter_mm = 1 } }"),
            ["pattern[0].element.wire.section", "\"twisted\"", "\"half-round\""],
        ),
        (
            on_a_line("element = { wire = { diameter_mm = 9 } }"),
            ["pattern[0].element.wire.diameter_mm", "9", "from 0.2 to 5 mm"],
        ),
        (
            on_a_line("element = { wire = { diameter_mm = 1, pitch_mm = 3 } }"),
            ["pattern[0].element.wire.pitch_mm", "a round wire has no strands or lay", "rope"],
        ),
        (
            on_a_line("element = { wire = { section = \"rope\", diameter_mm = 1, strands = 5 } }"),
            ["pattern[0].element.wire.strands", "5", "2 or 3"],
        ),
        (
            "element = { wire = { diameter_mm = 1 } }\nlayout = \"curve\"\ncount = 4\ncurve = { kind = \"line\", from_mm = [4, 7], to_mm = [26, 7] }".to_string(),
            ["pattern[0].count", "given", "runs the whole curve"],
        ),
        (
            "element = { wire = { diameter_mm = 0.6 } }\nlayout = \"curve\"\ncurve = { kind = \"spiral\", centre_mm = [15, 7], inner_mm = 0.5, outer_mm = 4, turns = 6 }".to_string(),
            ["pattern[0].curve", "turns 0.", "at least 0.61 mm apart"],
        ),
        (
            "element = { wire = { diameter_mm = 0.6 } }\nlayout = \"grid\"\naround = 4\nacross = 1".to_string(),
            ["pattern[0].element.wire.figure", "missing", "kind = \"outline\""],
        ),
        (
            on_a_line("element = { wire = { diameter_mm = 0.6, openwork = true } }"),
            ["pattern[0].element.wire.openwork", "true", "closed figure"],
        ),
        (
            "element = { wire = { diameter_mm = 1.2 } }\nlayout = \"curve\"\ncurve = { kind = \"line\", from_mm = [4, 0.3], to_mm = [26, 0.3] }".to_string(),
            ["pattern[0]", "runs off the piece's outline", "0.60 mm in"],
        ),
        (
            on_a_line("element = { wire = { diameter_mm = 0.5 } }\noperation = \"emboss\""),
            ["pattern[0].operation", "a wire is laid on the face", "takes no operation"],
        ),
    ]
    .map(|(p, s)| (p, s.to_vec()))
    {
        let e = refused(&pattern);
        for s in says {
            assert!(e.contains(s), "{pattern}\n  said: {e}\n  not: {s}");
        }
        assert!(!e.contains("0000000"), "{e}");
    }
}

#[test]
fn a_pyramid_s_top_bead_rests_on_the_three_as_one_solid() {
    let b = build(&design(&plate_text(
        12.0,
        12.0,
        &format!("{}{}", super::tests::PYRAMID, once("pyramid", [6.0, 6.0])),
    )))
    .expect("builds");
    assert!(
        b.report.checks.is_valid() && b.report.checks.shells == 1,
        "{:?}",
        b.report.checks
    );
    assert_eq!(b.report.features.beads, 4);
    // The top bead's top: the face, its centre 0.18 mm over it (sunk 0.3 of 0.9 mm) and
    // raised 0.65 mm, and its radius.
    let (_, hi) = b.mesh.bounds().unwrap();
    let top = 1.2 + 0.18 + 0.65 + 0.45;
    assert!(
        (hi.z - top).abs() < 0.01,
        "its top at {} mm, not {top}",
        hi.z
    );
}

#[test]
fn a_cluster_s_mirrored_column_mirrors_its_wire_figure() {
    // Two spirals 4 mm apart, the second column mirrored: the pair stands as wide either
    // side of its middle (unmirrored, a spiral's end, 1.6 mm out at 0°, would stand past
    // its start's side).
    let b = build(&design(&plate_text(
        20.0,
        12.0,
        &(r#"
        [[cluster]]
        name = "pair"
        arrangement = "rectangular"
        rows = 1
        columns = 2
        pitch_mm = [4, 4]
        mirror_columns = true
        unit = { wire = { diameter_mm = 0.5, figure = { kind = "spiral", inner_mm = 0.2, outer_mm = 1.6, turns = 2 } } }
        "#
        .to_string()
            + &once("pair", [10.0, 6.0])),
    )))
    .expect("builds");
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    assert_eq!(b.report.features.wires, 2);
    let (lo, _) = b.mesh.bounds().unwrap();
    let middle = lo.x + 10.0;
    let (x0, x1) = above(&b.mesh, 0.01).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
        (l.min(v.x), h.max(v.x))
    });
    assert!(
        ((middle - x0) - (x1 - middle)).abs() < 1e-4,
        "{} and {} mm either side",
        middle - x0,
        x1 - middle
    );
}
