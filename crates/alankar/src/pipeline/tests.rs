//! Tests of `pipeline`.

use super::*;

#[test]
fn a_refusal_stays_bad_input_through_any_question_mark() {
    fn inner() -> Result<(), SolidError> {
        Err(SolidError::Refused(
            "use a coarser build.tolerance_mm".into(),
        ))
    }
    fn outer() -> Result<(), BuildError> {
        inner()?;
        Ok(())
    }
    assert_eq!(
        outer(),
        Err(BuildError::Design(
            "use a coarser build.tolerance_mm".into()
        ))
    );
    let internal: BuildError = SolidError::Internal("x".into()).into();
    assert!(matches!(internal, BuildError::Solid(_)));
}

/// The least and the most distance from a point of `stone`'s girdle to `metal`, mm,
/// measured on the meshes.
fn girdle_gaps(stone: &crate::stone::SetStone, metal: &Mesh) -> (f64, f64) {
    let half = 0.5 * stone.set.stone.girdle_mm() * stone.scale;
    let girdle: Vec<glam::DVec3> = stone
        .mesh
        .vertices
        .iter()
        .copied()
        .filter(|v| (*v - stone.centre).dot(stone.up).abs() <= half + 1e-9)
        .collect();
    let reach = 0.5 * stone.set.stone.width_mm.max(stone.set.stone.length_mm) * stone.scale + 0.3;
    let near: Vec<[glam::DVec3; 3]> = metal
        .triangles
        .iter()
        .map(|t| t.map(|i| metal.vertices[i as usize]))
        .filter(|[a, b, c]| crate::stone::report::point_triangle(stone.centre, *a, *b, *c) < reach)
        .collect();
    girdle.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
        let d = near
            .iter()
            .map(|[a, b, c]| crate::stone::report::point_triangle(*v, *a, *b, *c))
            .fold(f64::INFINITY, f64::min);
        (lo.min(d), hi.max(d))
    })
}

/// Bundled design `name` built, its metal one valid shell, every stone set `setting`.
fn built_set(name: &str, setting: &str) -> (Design, Built) {
    let d = bundled(name);
    let b = build(&d).expect("builds");
    let r = &b.report;
    assert!(
        r.checks.is_valid() && r.checks.shells == 1,
        "{}",
        r.checks.problems()
    );
    let st = r.stones.as_ref().expect("the stones reported");
    assert!(st.stones.iter().all(|s| s.setting == setting));
    (d, b)
}

fn bundled(name: &str) -> Design {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    crate::design::load(&dir.join(name)).expect("a bundled design")
}

/// V − E + F: 2 for a sphere, less 2 for every hole through the solid.
fn euler(mesh: &Mesh) -> i64 {
    let edges: crate::hash::HashSet<(u32, u32)> = mesh
        .triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect();
    mesh.vertices.len() as i64 - edges.len() as i64 + mesh.triangles.len() as i64
}

#[test]
fn a_relief_built_on_its_face_agrees_with_the_booleans() {
    for name in [
        "bangle-hearts.toml",
        "bangle-hearts-engraved.toml",
        "bangle-hearts-pierced.toml",
        "fig3-koyali-rosettes.toml",
        "ring-us7-jau.toml",
        "ring-raised-top-kamal.toml",
        "bangle-d-keri.toml",
        "pendant-lotus.toml",
        "pendant-koyali.toml",
        "pendant-bubbles-ful.toml",
        "tikka-bund.toml",
        "earring-stud-rosette.toml",
        "plate-necklace-segment.toml",
        "earring-jhumka.toml",
        "earring-jhumka-bubbles.toml",
        "revolved-vase-bead.toml",
        "bangle-milgrain.toml",
        "bangle-drafted-koyali.toml",
        "fig4-bracelet.toml",
        "bangle-jau-lattice.toml",
        "kada-round-jau.toml",
        "kada-dots.toml",
        // Stones set and wires laid on a face-built piece: settings joined and seats
        // cut by the kernel on the end they stand on (or the whole).
        "ring-solitaire.toml",
        "ring-polki.toml",
        "ring-channel-princess.toml",
        "pendant-kundan-keri.toml",
        "pendant-navratna.toml",
        "plate-kundan-choker.toml",
        "earring-jhumka-kundan.toml",
        "tikka-half-round.toml",
        // Granulation crowded at a figure's tip, and filigree over openwork.
        "pendant-granulation-scroll.toml",
        "earring-jhumka-filigree.toml",
        // Ropes standing on a bangle's face, the pyramids beside them the kernel's.
        "bangle-rope-granulation.toml",
    ] {
        let d = bundled(name);
        let face = build(&d).expect("builds");
        let booleans = build_by_booleans(&d).expect("builds");
        assert_eq!(face.report.construction, Construction::Face, "{name}");
        assert_eq!(booleans.report.construction, Construction::Booleans);
        // The same stones, each where the booleans set it.
        assert_eq!(face.stones.len(), booleans.stones.len(), "{name}");
        for (f, b) in face.stones.iter().zip(&booleans.stones) {
            assert!(f.centre.distance(b.centre) < 1e-9, "{name}");
        }
        let (a, b) = (face.report.volume_mm3, booleans.report.volume_mm3);
        // Each within the weight tolerance on the plain band and the chordal
        // tolerance over the motifs' tops (their facets differ): 1e-3 between them.
        // (A ring's plain band is the same in both, its piercings cut from its axis
        // in both; its raised tops stand their height off the facets on the face and
        // off the true face in the booleans, 0.05% apart on ring-us7-jau.)
        assert!(((a - b) / b).abs() < 1e-3, "{name}: {a} against {b} mm³");
        assert_eq!(euler(&face.mesh), euler(&booleans.mesh), "{name}");
        assert_eq!(face.report.checks.shells, 1);
        let (fa, fb) = (face.report.size_mm, booleans.report.size_mm);
        for k in 0..3 {
            // Corners of the fewer facets stand up to a third of a sag proud, each side.
            assert!(
                (fa[k] - fb[k]).abs() < 2.0 * d.tolerance.mm(),
                "{name}: size {fa:?} against {fb:?}"
            );
        }
        assert!(face.report.inner_diameter_mm >= face.report.inner_diameter_nominal_mm);
    }
}

#[test]
fn beads_built_on_a_plates_face_weigh_what_the_kernels_union_does() {
    let d = crate::design::parse(
        r#"
        [piece]
        kind = "pendant"
        outline = { name = "circle", size_mm = 24 }
        thickness_mm = 1.2
        dome_mm = 1.5
        bail_mm = 0
        metal = "22k"

        [[pattern]]
        element = { bead = { diameter_mm = 1.2, seat = 0.25 } }
        layout = "circular"
        centre_mm = [12, 12]
        count = 40
        radius_mm = 10
        "#,
        "beads.toml",
    )
    .expect("a valid design");
    let face = build(&d).expect("builds");
    let booleans = build_by_booleans(&d).expect("builds");
    assert_eq!(face.report.construction, Construction::Face);
    let crate::piece::Piece::Pendant(p) = &d.piece else {
        panic!("a pendant");
    };
    let plain = p.plate_mesh(d.tolerance).expect("a plate").volume();
    // The outline polygon holds 0.11% less than the circle, the faceted dome less again.
    let exact = crate::piece::Pendant::exact_disc_volume(12.0, 1.2, 1.5);
    assert!(
        (plain / exact - 1.0).abs() < 3e-3,
        "{plain} against {exact} mm³"
    );
    let (a, b) = (face.report.volume_mm3, booleans.report.volume_mm3);
    // The beads' share (each 0.905 mm³ whole, less what is sunk) within 0.5% of the
    // kernel's, the whole within 1e-3.
    let bead = crate::element::Bead {
        diameter_mm: 1.2,
        seat: 0.25,
        raised_mm: 0.0,
    };
    let standing = 40.0 * (bead.volume_mm3() - bead.sunk_volume_mm3());
    assert!(
        (b - plain - standing).abs() < 0.02 * standing,
        "{b} - {plain} against {standing}"
    );
    assert!(
        ((a - plain) - (b - plain)).abs() < 5e-3 * standing,
        "{a} against {b} mm³"
    );
    // One shell, the plate and its 40 beads one solid; its beads' tops 1.2 × 0.75 mm
    // over the face.
    assert_eq!(face.report.checks.shells, 1);
    assert_eq!(euler(&face.mesh), euler(&booleans.mesh));
}

/// A flat 20 × 8 × 1 mm plate with no loops, and `ornament` (patterns and clusters).
fn on_a_flat_plate(ornament: &str) -> Design {
    let text = format!(
        r#"
        [piece]
        kind = "plate"
        width_mm = 20
        height_mm = 8
        thickness_mm = 1.0
        bail_mm = 0
        metal = "22k"
        {ornament}
        "#
    );
    crate::design::parse(&text, "plate.toml").expect("a valid design")
}

/// `d` built on its face: the same one-shell solid as the booleans build (volume
/// within 1e-3, the same Euler characteristic).
pub(super) fn agrees_on_face(d: &Design) -> Built {
    let face = build(d).expect("builds");
    let booleans = build_by_booleans(d).expect("builds");
    assert_eq!(face.report.construction, Construction::Face);
    let (a, b) = (face.report.volume_mm3, booleans.report.volume_mm3);
    assert!(((a - b) / b).abs() < 1e-3, "{a} against {b} mm³");
    assert_eq!(face.report.checks.shells, 1);
    assert_eq!(euler(&face.mesh), euler(&booleans.mesh));
    face
}

/// A 2-6 bangle of 22k, 12 mm wide and 1.6 mm thick.
pub(super) const BANGLE_2_6: &str = r#"
        [piece]
        kind = "bangle"
        size = "2-6"
        width_mm = 12
        thickness_mm = 1.6
        metal = "22k"
"#;

/// A granulation pyramid: three 0.9 mm beads, a fourth raised on them.
pub(super) const PYRAMID: &str = r#"
        [[cluster]]
        name = "pyramid"
        arrangement = "circular"
        count = 3
        radius_mm = 0.5
        unit = { bead = { diameter_mm = 0.9 } }
        centre = { bead = { diameter_mm = 0.9, raised_mm = 0.65 } }
"#;

#[test]
fn crowded_beads_are_joined_by_the_kernel_over_those_on_the_face() {
    // 1 mm beads 0.6 mm apart along a line on a flat plate: each ring (0.92 mm across)
    // crosses the one before it, so every other bead stands on the face and those
    // between are joined over them by the kernel; the solid is the booleans' own.
    let face = agrees_on_face(&on_a_flat_plate(
        r#"
        [[pattern]]
        element = { bead = { diameter_mm = 1.0 } }
        layout = "curve"
        curve = { kind = "line", from_mm = [4, 4], to_mm = [16, 4] }
        spacing_mm = 0.6
        "#,
    ));
    let n = face.report.features.placed as f64;
    assert!(n > 15.0, "{n} beads");
    // More than the plate (its corners rounded) by less than n whole beads, and by
    // more than the half of them apart would add above the face.
    let a = face.report.volume_mm3 - 20.0 * 8.0 * 1.0;
    let bead = std::f64::consts::PI / 6.0;
    assert!(a < n * bead && a > 0.25 * n * bead, "{a}");
}

#[test]
fn a_pyramid_s_beads_are_the_kernel_s_on_a_face_built_plate() {
    // Granulation pyramids on a flat plate: the three under a raised bead are joined
    // by the kernel with it, as spheres (a sphere joined over balls built on the face
    // met them in slivers that crossed, and the build went to the booleans).
    let face = agrees_on_face(&on_a_flat_plate(&format!(
        "{PYRAMID}
        [[pattern]]
        cluster = \"pyramid\"
        layout = \"grid\"
        around = 4
        across = 1
        "
    )));
    // Each pyramid's top 0.9 + 0.65 mm over the face, less its seat.
    let top = face.report.size_mm[2];
    assert!(top > 1.0 + 0.65 + 0.45 && top < 1.0 + 0.65 + 0.9, "{top}");
}

#[test]
fn a_preview_has_the_same_solid_in_coarser_facets() {
    for name in [
        "bangle-hearts.toml",
        "bangle-hearts-pierced.toml",
        "fig3-koyali-rosettes.toml",
        "ring-us7-jau.toml",
    ] {
        let d = bundled(name);
        let full = build(&d).expect("builds");
        let preview = build(&for_preview(d)).expect("builds");
        assert_eq!(preview.report.features, full.report.features, "{name}");
        assert_eq!(preview.report.checks.shells, full.report.checks.shells);
        // The same holes through it: one through the bore, one per piercing.
        assert_eq!(euler(&preview.mesh), euler(&full.mesh), "{name}");
        if name.starts_with("bangle") || name.starts_with("fig3") {
            assert!(preview.report.triangles < full.report.triangles, "{name}");
        }
        let (a, b) = (preview.report.volume_mm3, full.report.volume_mm3);
        assert!(((a - b) / b).abs() < 5e-3, "{name}: {a} against {b} mm³");
    }
}

#[test]
fn a_navratna_sets_nine_stones_apart_from_one_solid_of_metal_and_weighs_them() {
    let (d, b) = built_set("pendant-navratna.toml", "bezel");
    let r = &b.report;
    assert_eq!(r.features.stones, 9);
    assert_eq!(b.stones.len(), 9);
    let metal = Kernel::import(&b.mesh, "the metal").unwrap();
    let st = r.stones.as_ref().expect("the stones reported");
    let mut total = 0.0;
    for (k, s) in b.stones.iter().enumerate() {
        let c = crate::check(&s.mesh);
        assert!(c.is_valid() && c.shells == 1, "stone {k}: {}", c.problems());
        // Each weighs what the same stone unplaced does (placing moves, never scales).
        let alone = s.set.stone.carats(d.tolerance).unwrap();
        assert!(
            (st.stones[k].carats / alone - 1.0).abs() < 1e-9,
            "stone {k}"
        );
        total += alone;
        // Its seat holds it clear of the metal: none of its volume inside it.
        let whole = s.mesh.volume();
        let clear = Kernel::import(&s.mesh, "a stone")
            .unwrap()
            .difference(&metal)
            .unwrap()
            .mesh()
            .volume();
        assert!(
            (clear / whole - 1.0).abs() < 1e-6,
            "stone {k}: {clear} of {whole} mm³ clear"
        );
    }
    assert!((st.carats - total).abs() < 1e-9);
    assert!((st.with_stones_g - (r.weight_g + total * 0.2)).abs() < 1e-9);
    // The ruby at the centre, its table level, its girdle on the pendant's axis.
    assert_eq!(st.stones[0].material, "ruby");
    let [x, y, _] = st.stones[0].centre_mm;
    assert!(x.abs() < 1e-9 && y.abs() < 1e-9, "({x}, {y})");
    // Nine materials, one each; the closest two still apart.
    assert_eq!(st.by_material.len(), 9);
    assert!(st.by_material.iter().all(|m| m.count == 1));
    let gap = st.min_gap_mm.expect("a gap");
    assert!(gap > 0.5, "{gap}");
    assert!(st.stones.iter().all(|s| s.setting == "bezel"));
    // Each stone stands its seat's clearance (0.05 mm) off the metal, measured on the
    // meshes: it sits in its seat, the metal nowhere nearer.
    for s in &st.stones {
        let g = s.metal_gap_mm.expect("metal round every stone");
        assert!((g - 0.05).abs() < 0.001, "stone {}: {g} mm", s.number);
    }
    // Its girdle stands the clearance off its seat all round, measured point by point.
    for (k, s) in b.stones.iter().enumerate() {
        let (lo, hi) = girdle_gaps(s, &b.mesh);
        assert!(
            lo > 0.05 - 1e-5 && hi < 0.05 + 1e-5,
            "stone {k}: {lo} to {hi} mm"
        );
    }
    let least = st.min_metal_gap_mm.unwrap();
    assert!(st.stones.iter().all(|s| s.metal_gap_mm.unwrap() >= least));
    // Under the default least gap between stones (0.15 mm) no warning; asked for more
    // than the stones stand apart, warned of.
    assert!(
        !r.warnings.iter().any(|w| w.contains("apart")),
        "{:?}",
        r.warnings
    );
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../designs/pendant-navratna.toml"),
    )
    .unwrap();
    let wide = format!("{text}\n[build]\nmin_gap_mm = 2.5\n");
    let b = crate::pipeline::build(&crate::design::parse(&wide, "n.toml").unwrap()).unwrap();
    let [a, c] = st.min_gap_between.unwrap();
    let warned = format!("stones {a} and {c} stand {gap:.3} mm apart, closer than 2.5 mm");
    assert!(
        b.report.warnings.iter().any(|w| w.starts_with(&warned)),
        "{:?}",
        b.report.warnings
    );
    let refused =
        match crate::design::parse(&format!("{text}\n[build]\nmin_gap_mm = -1\n"), "n.toml") {
            Err(e) => e.to_string(),
            Ok(_) => panic!("a negative gap accepted"),
        };
    assert!(
        refused.contains("build.min_gap_mm = -1: must be a number from 0 to 5 mm"),
        "{refused}"
    );
}

#[test]
fn a_solitaire_s_report_says_its_stone_is_held_in_prongs() {
    let b = crate::pipeline::build(&bundled("ring-solitaire.toml")).unwrap();
    let st = b.report.stones.as_ref().expect("the stones reported");
    assert_eq!(st.count, 1);
    assert_eq!(st.stones[0].setting, "prongs");
    assert_eq!(st.min_gap_mm, None);
    // Its seat holds it its clearance off every prong.
    let g = st.stones[0].metal_gap_mm.unwrap();
    assert!((g - 0.05).abs() < 0.001, "{g} mm");
}

#[test]
fn bad_stones_in_a_design_are_refused_naming_the_key_the_value_and_what_is_allowed() {
    let design = |pattern: &str| {
        format!(
            "[piece]\nkind = \"pendant\"\noutline = {{ name = \"circle\", size_mm = 20 }}\nthickness_mm = 1.4\ndome_mm = 1\n\n[[pattern]]\n{pattern}\nlayout = \"grid\"\naround = 1\nacross = 1\n"
        )
    };
    let refused = |pattern: &str| match crate::design::parse(&design(pattern), "s.toml") {
        Err(e) => e.to_string(),
        Ok(_) => panic!("accepted: {pattern}"),
    };
    for (pattern, says) in [
        (
            "stone = { cut = \"rund\", size_mm = 4 }\nsetting = { kind = \"bezel\" }",
            "pattern[0].stone.cut = \"rund\": known cuts: round, oval",
        ),
        (
            "stone = { cut = \"round\", size_mm = -4 }\nsetting = { kind = \"bezel\" }",
            "pattern[0].stone.size_mm = -4: the girdle's width, mm, from 0.5 to 40",
        ),
        (
            "stone = { cut = \"round\", size_mm = 4, material = \"glas\" }\nsetting = { kind = \"bezel\" }",
            "pattern[0].stone.material = \"glas\": known materials: diamond",
        ),
        (
            "stone = { cut = \"round\", size_mm = 4 }\nsetting = { kind = \"chanel\" }",
            "pattern[0].setting.kind = \"chanel\": allowed: \"bezel\", \"kundan\", \"prongs\", \"flush\", \"pave\", \"channel\"",
        ),
        (
            "stone = { cut = \"kundan\", size_mm = 4 }\nsetting = { kind = \"prongs\" }",
            "pattern[0].setting.kind = \"prongs\": prongs hold a stone by its crown",
        ),
        (
            "stone = { cut = \"round\", size_mm = 4 }\nsetting = { kind = \"prongs\", prongs = 9 }",
            "pattern[0].setting.prongs = 9: how many prongs, a whole number, from 2 to 8",
        ),
        (
            "stone = { cut = \"round\", size_mm = 4 }\nsetting = { kind = \"bezel\", prongs = 4 }",
            "pattern[0].setting.prongs = given: a bezel setting takes no prongs",
        ),
        (
            "stone = { cut = \"round\", size_mm = 4 }\nsetting = { kind = \"bezel\", tip = \"claw\" }",
            "pattern[0].setting.tip = given: a bezel setting takes no tip",
        ),
        (
            "stone = { cut = \"round\", size_mm = 4 }\nsetting = { kind = \"prongs\", tip = \"hook\" }",
            "pattern[0].setting.tip = \"hook\": allowed: \"round\" (a ball as thick as the prong) or \"claw\"",
        ),
        (
            "stone = { cut = \"round\", size_mm = 4 }\nsetting = { kind = \"bezel\", wall_mm = 9 }",
            "pattern[0].setting.wall_mm = 9: the collar's wall, mm, from 0.3 to 3",
        ),
        (
            "stone = { cut = \"round\", size_mm = 4 }",
            "pattern[0].setting = missing: give setting = { kind = \"bezel\" }",
        ),
        (
            "stone = { cut = \"round\", size_mm = 4 }\nsetting = { kind = \"bezel\" }\noperation = \"emboss\"",
            "pattern[0].operation = \"emboss\": a stone takes operation = \"set\"",
        ),
        (
            "unit = { name = \"jau\", size_mm = 3 }\noperation = \"set\"",
            "pattern[0].stone = missing: operation = \"set\" sets a stone",
        ),
        (
            "stone = { cut = \"kundan\", size_mm = 4 }\nsetting = { kind = \"flush\" }",
            "pattern[0].setting.kind = \"flush\": a flush setting sinks a faceted or domed stone into the metal; a flat kundan is held by a bezel or a kundan setting",
        ),
        (
            "stone = { cut = \"kundan\", size_mm = 4 }\nsetting = { kind = \"channel\" }",
            "pattern[0].setting.kind = \"channel\": a channel setting holds a faceted or domed stone by its girdle; a flat kundan is held by a bezel or a kundan setting",
        ),
        (
            "stone = { cut = \"round\", size_mm = 4 }\nsetting = { kind = \"pave\", depth_mm = 3 }",
            "pattern[0].setting.depth_mm = 3: how far the girdle's top lies under the face, mm, from 0 to 2",
        ),
        (
            "stone = { cut = \"round\", size_mm = 4 }\nsetting = { kind = \"bezel\", depth_mm = 0.2 }",
            "pattern[0].setting.depth_mm = given: a bezel setting takes no depth_mm",
        ),
        (
            "stone = { cut = \"round\", size_mm = 4 }\nsetting = { kind = \"pave\", lift_mm = 0.2 }",
            "pattern[0].setting.lift_mm = given: a pave setting takes no lift_mm",
        ),
        (
            "stone = { cut = \"round\", size_mm = 4, table = 0.1 }\nsetting = { kind = \"bezel\" }",
            "pattern[0].stone.table = 0.1: the table's width over the girdle's, from 0.3 to 0.95",
        ),
    ] {
        let e = refused(pattern);
        assert!(e.contains(says), "{pattern}:\n{e}");
    }
    // What is accepted builds.
    let d = crate::design::parse(
        &design("stone = { cut = \"oval\", size_mm = 4, material = \"emerald\" }\nsetting = { kind = \"bezel\", back = \"closed\" }"),
        "s.toml",
    )
    .expect("valid");
    let b = build(&d).expect("builds");
    assert_eq!(b.stones.len(), 1);
    assert!(b.report.checks.is_valid());
}

#[test]
fn a_flush_stone_lies_sunk_under_the_face_held_by_a_lip_over_its_crown_all_round() {
    let text = "[piece]\nkind = \"pendant\"\noutline = { name = \"circle\", size_mm = 16 }\nthickness_mm = 2.4\ndome_mm = 0.5\n\n[[pattern]]\nstone = { cut = \"round\", size_mm = 4 }\nsetting = { kind = \"flush\", depth_mm = 0.2 }\nlayout = \"grid\"\naround = 1\nacross = 1\noperation = \"set\"\n";
    let b = build(&crate::design::parse(text, "f.toml").unwrap()).expect("builds");
    assert!(
        b.report.checks.is_valid() && b.report.checks.shells == 1,
        "{}",
        b.report.checks.problems()
    );
    let st = b.report.stones.as_ref().unwrap();
    assert_eq!(st.stones[0].setting, "flush");
    let g = st.stones[0].metal_gap_mm.unwrap();
    assert!((g - 0.05).abs() < 0.002, "{g} mm off the metal");
    // Over the girdle's top, inside its circle: metal all round (the lip), none of it
    // further in than the lip's 0.1 mm (and the seat's clearance, and a facet's sag).
    let s = &b.stones[0];
    let (up, e1) = (s.up, s.up.any_orthonormal_vector());
    let e2 = up.cross(e1);
    let (girdle, r) = (0.5 * s.set.stone.girdle_mm(), 2.0);
    let mut sides = [false; 12];
    let mut inmost = f64::INFINITY;
    let mut highest = f64::NEG_INFINITY;
    for v in &b.mesh.vertices {
        let q = *v - s.centre;
        let (h, x, y) = (q.dot(up), q.dot(e1), q.dot(e2));
        if h > girdle && x.hypot(y) < r {
            inmost = inmost.min(x.hypot(y));
            let a = y.atan2(x).rem_euclid(std::f64::consts::TAU);
            sides[(a / std::f64::consts::TAU * 12.0) as usize % 12] = true;
        }
        if x.hypot(y) < r + 0.3 {
            highest = highest.max(h);
        }
    }
    assert!(sides.iter().all(|&s| s), "{sides:?}");
    assert!(inmost > r - 0.1 - 0.03, "metal {inmost} mm from the axis");
    // The face round the opening stands over the girdle's top by the depth at most
    // (less the dome's fall away from the stone's centre), the lip's metal between.
    let over = highest - girdle;
    assert!(
        over > 0.1 && over < 0.2 + 1e-6,
        "the face {over} over the girdle's top"
    );
}

#[test]
fn a_stone_set_too_deep_in_a_ring_is_warned_of_where_it_reaches_the_finger_and_refused_closed_behind(
) {
    // A 4 mm round (2.45 mm deep) in a bezel on a 1.6 mm ring, its girdle `lift` over
    // the face.
    let ring = |lift: f64, back: &str| {
        format!(
            "[piece]\nkind = \"ring\"\nsize = \"US 6\"\nwidth_mm = 6\nthickness_mm = 1.6\nmetal = \"18k\"\n\n[[pattern]]\nstone = {{ cut = \"round\", size_mm = 4 }}\nsetting = {{ kind = \"bezel\", back = \"{back}\", lift_mm = {lift} }}\nlayout = \"circular\"\ncentre_mm = [15.96, 3]\ncount = 1\nradius_mm = 0\noperation = \"set\"\n"
        )
    };
    let built = |lift: f64, back: &str| {
        let d = crate::design::parse(&ring(lift, back), "r.toml").unwrap();
        let b = crate::pipeline::build(&d).unwrap();
        // The metal along the stone's axis from its culet down, measured on the mesh.
        let s = &b.stones[0];
        let from = super::stones::lowest(s, d.shrinkage);
        let behind = super::stones::metal_behind(&b.mesh, from, -s.up);
        let stones: Vec<String> = b
            .report
            .warnings
            .iter()
            .filter(|w| w.contains("stone 1"))
            .cloned()
            .collect();
        (stones, behind)
    };
    // Girdle on the face: the culet 0.12 mm inside the bore, the seat open to it, so a
    // setting closed behind cannot be made: refused.
    let Err(e) =
        crate::pipeline::build(&crate::design::parse(&ring(0.0, "closed"), "r.toml").unwrap())
    else {
        panic!("a closed seat through the back accepted");
    };
    assert_eq!(
        e.to_string(),
        "pattern[0].setting: stone 1's seat breaks through the back of the ring: its setting is closed behind, but no metal is left under it; set it higher (setting.lift_mm), set a smaller stone, make the piece thicker, or give back = \"open\""
    );
    // Open behind, the seat may go through; the stone in the finger is still warned of.
    let (w, _) = built(0.0, "open");
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].starts_with("stone 1 reaches 0.12 mm inside the bore"));
    // Lifted 0.8 mm: 0.61 mm of metal behind the seat, under the 1 mm gold casts.
    let (w, behind) = built(0.8, "closed");
    let (at, t) = behind.unwrap();
    // The seat floor its clearance off the pavilion (0.05 mm across the facets, more
    // along the axis at the culet).
    assert!(at > 0.05 && at < 0.1 && (t - 0.61).abs() < 0.01, "{at} {t}");
    assert_eq!(
        w,
        ["only 0.61 mm of metal behind stone 1's seat, thinner than the 1.00 mm wall gold-cast casts: set it higher (setting.lift_mm), set a smaller stone, or make the piece thicker"]
    );
    // Lifted clear: no warning of it.
    let (w, behind) = built(1.6, "closed");
    assert!(behind.unwrap().1 >= 1.0, "{behind:?}");
    assert!(w.is_empty(), "{w:?}");
}

#[test]
fn a_pave_band_s_stones_stand_a_setter_s_gap_apart_packed_close_each_held_by_beads() {
    let (d, b) = built_set("ring-pave-band.toml", "pave");
    let st = b.report.stones.as_ref().unwrap();
    let n = b.stones.len();
    // Every pair of neighbours (centres within 1.35 stones) at least the least gap
    // apart and at most twice it, measured between the stones' meshes.
    let gap = d.min_gap_mm;
    let (mut least, mut most, mut pairs) = (f64::INFINITY, 0.0f64, 0);
    for i in 0..n {
        let c = crate::check(&b.stones[i].mesh);
        assert!(c.is_valid() && c.shells == 1, "stone {i}: {}", c.problems());
        for j in i + 1..n {
            if b.stones[i].centre.distance(b.stones[j].centre) < 1.35 * 2.0 {
                let g = crate::stone::report::gap(&b.stones[i].mesh, &b.stones[j].mesh);
                least = least.min(g);
                most = most.max(g);
                pairs += 1;
            }
        }
    }
    assert!(
        least >= gap && most <= 2.0 * gap,
        "gaps {least} to {most} mm"
    );
    // A close packing: about three neighbours a stone (six each, fewer on the rims).
    assert!(pairs > 2 * n, "{pairs} pairs of {n} stones");
    // As many stones as the pavé's area holds hexagons of the stone and the gap: its
    // rows (along the band's axis, z), each a row's spacing wide, round the face.
    let mut rows: Vec<f64> = b.stones.iter().map(|s| s.centre.z).collect();
    rows.sort_by(f64::total_cmp);
    rows.dedup_by(|a, b| (*a - *b).abs() < 0.1);
    let rise = (rows[rows.len() - 1] - rows[0]) / (rows.len() - 1) as f64;
    let s0 = &b.stones[0];
    let radius = s0.centre.truncate().length() + 0.5 * s0.set.stone.girdle_mm() + 0.05;
    let area = std::f64::consts::TAU * radius * rows.len() as f64 * rise;
    let pitch = 2.0 + gap;
    let expected = area / (pitch * pitch * 0.75f64.sqrt());
    assert!(
        (n as f64 / expected - 1.0).abs() < 0.05,
        "{n} stones in {area} mm², {expected} expected"
    );
    for (k, s) in b.stones.iter().enumerate() {
        // It sits in its seat, its clearance (0.05 mm) off the metal, nowhere nearer.
        let g = st.stones[k].metal_gap_mm.expect("metal round every stone");
        assert!((g - 0.05).abs() < 0.002, "stone {k}: {g} mm");
        let (lo, hi) = girdle_gaps(s, &b.mesh);
        assert!(
            lo > 0.05 - 1e-5 && hi < 0.05 + 1e-5,
            "stone {k}'s girdle {lo} to {hi} mm off"
        );
        // Beads stand over its crown on three sides at least: metal over its girdle's
        // top within its girdle, in three of twelve directions round it.
        let up = s.up;
        let e1 = up.any_orthonormal_vector();
        let e2 = up.cross(e1);
        let mut sides = [false; 12];
        for v in &b.mesh.vertices {
            let q = *v - s.centre;
            let (h, x, y) = (q.dot(up), q.dot(e1), q.dot(e2));
            if h > 0.5 * s.set.stone.girdle_mm() && x.hypot(y) < 1.0 {
                let a = y.atan2(x).rem_euclid(std::f64::consts::TAU);
                sides[(a / std::f64::consts::TAU * 12.0) as usize % 12] = true;
            }
        }
        let held = sides.iter().filter(|&&s| s).count();
        assert!(held >= 3, "stone {k}: metal over its crown on {held} sides");
    }
}

/// Whether `p` lies inside the closed `mesh`: a ray from it crosses the surface an odd
/// number of times.
fn inside(mesh: &Mesh, p: glam::DVec3) -> bool {
    let dir = glam::DVec3::new(1.0, 0.31, 0.17).normalize();
    let mut hits = 0;
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
        let (e1, e2) = (b - a, c - a);
        let h = dir.cross(e2);
        let det = e1.dot(h);
        if det.abs() < 1e-15 {
            continue;
        }
        let s = p - a;
        let u = s.dot(h) / det;
        let q = s.cross(e1);
        let v = dir.dot(q) / det;
        if u >= 0.0 && v >= 0.0 && u + v <= 1.0 && e2.dot(q) / det > 0.0 {
            hits += 1;
        }
    }
    hits % 2 == 1
}

#[test]
fn a_channel_s_stones_sit_in_grooves_in_two_rails_that_run_on_from_stone_to_stone() {
    let (_, b) = built_set("ring-channel-princess.toml", "channel");
    let st = b.report.stones.as_ref().unwrap();
    assert_eq!(b.stones.len(), 24);
    let set = &b.stones[0].set;
    let inner = 0.5 * set.stone.width_mm - crate::stone::Setting::lip_mm(&set.stone);
    let rail = inner + 0.5 * set.setting.wall_mm;
    for (k, s) in b.stones.iter().enumerate() {
        // Its seat holds it the clearance off the metal; its girdle's nearest point to
        // the rails' grooves 0.05 mm off them.
        let g = st.stones[k].metal_gap_mm.unwrap();
        assert!((g - 0.05).abs() < 1e-4, "stone {k}: {g} mm");
        let (lo, _) = girdle_gaps(s, &b.mesh);
        assert!((lo - 0.05).abs() < 1e-5, "stone {k}'s girdle {lo} mm off");
        // Halfway to the next stone round the band, both rails are metal at the
        // girdle's height, and between them there is none over the band's face.
        let next = &b.stones[(k + 1) % 24];
        let mid = 0.5 * (s.centre + next.centre);
        let across = glam::DVec3::Z;
        assert!(
            inside(&b.mesh, mid + rail * across),
            "stone {k}: no rail on +z"
        );
        assert!(
            inside(&b.mesh, mid - rail * across),
            "stone {k}: no rail on −z"
        );
        assert!(!inside(&b.mesh, mid), "stone {k}: metal between the rails");
    }
}

#[test]
fn a_jhumka_s_ruby_kundans_sit_in_their_cups_their_clearance_off_all_round() {
    let (_, b) = built_set("earring-jhumka-kundan.toml", "kundan");
    let st = b.report.stones.as_ref().unwrap();
    assert_eq!(b.stones.len(), 10);
    assert!(st.stones.iter().all(|s| s.material == "ruby"));
    for (k, s) in b.stones.iter().enumerate() {
        let c = crate::check(&s.mesh);
        assert!(c.is_valid() && c.shells == 1, "stone {k}: {}", c.problems());
        // The cup holds it its clearance (0.05 mm) off, its girdle that far off all
        // round, to within the sag of the outline's offset arcs, faceted to the
        // tolerance (measured: 0.0490 to 0.0504 mm).
        let g = st.stones[k].metal_gap_mm.unwrap();
        assert!((g - 0.05).abs() < 0.005, "stone {k}: {g} mm");
        let (lo, hi) = girdle_gaps(s, &b.mesh);
        assert!(lo > 0.048 && hi < 0.0505, "stone {k}: {lo} to {hi} mm");
    }
}

#[test]
fn a_choker_segment_s_kundans_sit_in_their_cups_a_phool_s_centre_and_ring_stones_too() {
    let (_, b) = built_set("plate-kundan-choker.toml", "kundan");
    let st = b.report.stones.as_ref().unwrap();
    assert_eq!(b.stones.len(), 11);
    let of = |m: &str| st.stones.iter().filter(|s| s.material == m).count();
    // The phool's centre and its ring of eight, both stones of a cluster, and the two keri.
    assert_eq!((of("kundan-glass"), of("ruby"), of("emerald")), (1, 8, 2));
    for (k, s) in b.stones.iter().enumerate() {
        let c = crate::check(&s.mesh);
        assert!(c.is_valid() && c.shells == 1, "stone {k}: {}", c.problems());
        let (lo, hi) = girdle_gaps(s, &b.mesh);
        assert!(lo > 0.048 && hi < 0.0505, "stone {k}: {lo} to {hi} mm");
        // Enamelled behind: under the seat (its clearance under the stone) the cup's
        // floor, as thick as its wall (1 mm, the thinnest gold-cast), then the recess.
        let (at, t) = super::stones::metal_behind(&b.mesh, super::stones::lowest(s, 1.0), -s.up)
            .expect("metal behind the stone");
        assert!(
            (at - 0.05).abs() < 1e-6,
            "stone {k}: the seat {at} mm under it"
        );
        assert!((t - 1.0).abs() < 1e-6, "stone {k}: a floor of {t} mm");
    }
    assert!(b.report.warnings.is_empty(), "{:?}", b.report.warnings);
}

#[test]
fn an_enamel_recess_takes_the_cup_s_outline_from_the_back_up_to_its_floor() {
    // On a flat plate 1.8 mm thick the recess under each cup is the seat's outline (the
    // girdle grown by the cup's clearance, 0.05 mm) from the back up to the floor: 1.8 −
    // (0.05 + 1.0 − 0.3) = 1.05 mm deep. Enamelled less closed, the metal taken is that prism.
    let text = |back: &str| {
        format!("[piece]\nkind = \"plate\"\nwidth_mm = 30\nheight_mm = 14\nthickness_mm = 1.8\n\n[[pattern]]\nstone = {{ cut = \"kundan\", unit = {{ name = \"keri\", size_mm = 5 }} }}\nsetting = {{ kind = \"kundan\", back = \"{back}\" }}\nlayout = \"grid\"\naround = 3\nacross = 1\n")
    };
    let volume = |back: &str| {
        let b = build(&crate::design::parse(&text(back), "e.toml").unwrap()).expect("builds");
        assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
        (
            b.report.volume_mm3,
            b.stones[0]
                .set
                .stone
                .girdle(crate::geom::Tolerance::new(0.005).unwrap()),
        )
    };
    let (closed, _) = volume("closed");
    let (enamel, girdle) = volume("enamel");
    // Steiner's formula: an outline grown by c gains its perimeter times c and a circle's
    // area π c² (the keri's concave side curves less tightly than 0.05 mm).
    let g = crate::geom::Outline::new(girdle);
    let perimeter: f64 = (0..g.points.len())
        .map(|i| g.points[i].distance(g.points[(i + 1) % g.points.len()]))
        .sum();
    let c = 0.05;
    let area = g.area() + perimeter * c + std::f64::consts::PI * c * c;
    let expected = 3.0 * area * 1.05;
    let taken = closed - enamel;
    assert!(
        (taken / expected - 1.0).abs() < 0.01,
        "taken {taken} mm³ against {expected}"
    );
}

#[test]
fn stones_in_clusters_and_enamelled_backs_are_refused_where_they_cannot_be() {
    let refused = |text: &str, says: &str| match crate::design::parse(text, "c.toml") {
        Err(e) => assert!(e.to_string().contains(says), "{text}\n{e}"),
        Ok(_) => panic!("accepted: {text}"),
    };
    let pendant = "[piece]\nkind = \"pendant\"\noutline = { name = \"circle\", size_mm = 24 }\nthickness_mm = 1.4\n\n";
    let cluster = |centre: &str| {
        format!("{pendant}[[cluster]]\nname = \"phool\"\narrangement = \"circular\"\ncount = 6\nradius_mm = 5\nunit = {{ name = \"jau\", size_mm = 3 }}\ncentre = {centre}\n\n[[pattern]]\ncluster = \"phool\"\nlayout = \"grid\"\naround = 1\nacross = 1\noperation = \"emboss\"\nheight_mm = 0.3\n")
    };
    refused(
        &cluster("{ stone = { cut = \"rund\", size_mm = 4 }, setting = { kind = \"bezel\" } }"),
        "cluster[0].centre.stone.cut = \"rund\": known cuts: round",
    );
    refused(
        &cluster("{ stone = { cut = \"round\", size_mm = 4 } }"),
        "cluster[0].centre.setting = missing: give setting = { kind = \"bezel\" }",
    );
    refused(
        &cluster("{ stone = { cut = \"round\", size_mm = 4 }, setting = { kind = \"bezel\" }, size_mm = 3 }"),
        "unknown field `size_mm`",
    );
    refused(
        &cluster("{ stone = { cut = \"kundan\", size_mm = 4 }, setting = { kind = \"bezel\", back = \"enamel\" } }"),
        "cluster[0].centre.setting.back = \"enamel\": an enamelled back is a kundan's",
    );
    // A cup's floor 1.5 mm thick on the stone's face: the 1.4 mm pendant has no room
    // behind it.
    refused(
        &cluster("{ stone = { cut = \"kundan\", size_mm = 4 }, setting = { kind = \"kundan\", back = \"enamel\", wall_mm = 1.5, lift_mm = 0 } }"),
        "cluster[0].centre.setting.back = \"enamel\": the 1.4 mm piece leaves no room for a recess behind the cup's 1.5 mm floor, at least 0.2 mm is needed: make the piece 1.75 mm thick",
    );
    // A unit's outline is cut as a kundan, a polki or a cabochon; a domed one is held by
    // a bezel.
    let one = |stone: &str, setting: &str| {
        format!("{pendant}[[pattern]]\nstone = {stone}\nsetting = {{ kind = \"{setting}\" }}\nlayout = \"grid\"\naround = 1\nacross = 1\n")
    };
    refused(
        &one("{ cut = \"round\", unit = { name = \"keri\", size_mm = 6 } }", "bezel"),
        "pattern[0].stone.unit = \"keri\": a unit's outline is cut as a kundan, a polki or a cabochon",
    );
    refused(
        &one("{ cut = \"cabochon\", unit = { name = \"keri\", size_mm = 6 } }", "prongs"),
        "pattern[0].setting.kind = \"prongs\": a cabochon cut to the keri's outline is held by a bezel",
    );
    let b = build(&crate::design::parse(&one("{ cut = \"cabochon\", unit = { name = \"keri\", size_mm = 6 }, material = \"emerald\" }", "bezel"), "c.toml").unwrap())
        .expect("a keri cabochon in a bezel builds");
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    assert_eq!(b.stones.len(), 1);
    let (lo, hi) = girdle_gaps(&b.stones[0], &b.mesh);
    assert!(
        lo > 0.048 && hi < 0.0505,
        "the keri cabochon's girdle {lo} to {hi} mm off"
    );
    refused(
        "[piece]\nkind = \"ring\"\nsize = \"US 7\"\nwidth_mm = 6\nthickness_mm = 1.8\n\n[[pattern]]\nstone = { cut = \"kundan\", size_mm = 3 }\nsetting = { kind = \"kundan\", back = \"enamel\" }\nlayout = \"grid\"\naround = 1\nacross = 1\n",
        "pattern[0].setting.back = \"enamel\": an enamel recess is cut into the back of a pendant, tikka, plate or stud; a ring's back is worn against the skin",
    );
    // Accepted: a kundan at the centre, its wall the process's thinnest (gold-cast: 1 mm).
    let d = crate::design::parse(
        &cluster("{ stone = { cut = \"kundan\", size_mm = 4, material = \"ruby\" }, setting = { kind = \"kundan\" } }"),
        "c.toml",
    )
    .expect("valid");
    let stones = d.patterns[0].item.stones();
    assert_eq!(stones.len(), 1);
    assert_eq!(stones[0].written, "cluster[0].centre");
    assert_eq!(stones[0].setting.wall_mm, 1.0);
    let b = build(&d).expect("builds");
    assert_eq!(b.stones.len(), 1);
    assert_eq!(b.report.features.emboss, 6);
}

#[test]
fn a_polki_ring_s_polkis_sit_in_their_cups_none_reaching_the_finger() {
    let (_, b) = built_set("ring-polki.toml", "kundan");
    let st = b.report.stones.as_ref().unwrap();
    assert_eq!(b.stones.len(), 7);
    assert!(st
        .stones
        .iter()
        .all(|s| s.cut == "polki" && s.material == "diamond"));
    for (k, s) in b.stones.iter().enumerate() {
        let (lo, hi) = girdle_gaps(s, &b.mesh);
        assert!(lo > 0.048 && hi < 0.0505, "stone {k}: {lo} to {hi} mm");
    }
    let g = st.min_gap_mm.unwrap();
    assert!(g >= 0.15, "the closest two {g} mm apart");
    assert!(b.report.warnings.is_empty(), "{:?}", b.report.warnings);
}

#[test]
fn an_open_back_s_light_hole_passes_through_the_piece_however_deep_it_is_under_the_stone() {
    // The navratna's 1.4 mm pendant domes 1.2 mm more at its centre, the solitaire's
    // crown rises 1.4 mm over its band: the light holes reach through both to the back
    // (they had stopped 0.5 mm past the rim's thickness, blind under the dome).
    for (name, setting, opened) in [
        ("pendant-navratna.toml", "bezel", 6),
        ("ring-solitaire.toml", "prongs", 1),
    ] {
        let (_, b) = built_set(name, setting);
        let open: Vec<_> = b
            .stones
            .iter()
            .filter(|s| s.set.setting.back == crate::stone::Back::Open)
            .collect();
        // The navratna's three cabochons (pearl, coral, cat's eye) are closed behind.
        assert_eq!(open.len(), opened, "{name}");
        for (k, s) in open.into_iter().enumerate() {
            let behind = super::stones::metal_behind(&b.mesh, super::stones::lowest(s, 1.0), -s.up);
            // Across a ring's bore is its far side, 17 mm on.
            assert!(
                behind.is_none_or(|(at, _)| at > 10.0),
                "{name}: stone {k}: metal behind it {behind:?}"
            );
        }
    }
}

/// The centres of the beads standing over the face at `face_z` within `reach` mm of the
/// axis, recovered from `mesh`: its vertices more than `over` mm over the face, grouped
/// where they lie within `join` mm of each other, and a sphere fitted to each group
/// (least squares, exact for points on a sphere).
fn bead_centres(mesh: &Mesh, face_z: f64, reach: f64, over: f64, join: f64) -> Vec<glam::DVec3> {
    let high: Vec<glam::DVec3> = mesh
        .vertices
        .iter()
        .copied()
        .filter(|v| v.z > face_z + over && v.truncate().length() < reach)
        .collect();
    let mut group: Vec<usize> = (0..high.len()).collect();
    fn root(g: &mut [usize], mut i: usize) -> usize {
        while g[i] != i {
            g[i] = g[g[i]];
            i = g[i];
        }
        i
    }
    for i in 0..high.len() {
        for j in i + 1..high.len() {
            if high[i].distance(high[j]) < join {
                let (a, b) = (root(&mut group, i), root(&mut group, j));
                group[a] = b;
            }
        }
    }
    let mut groups: std::collections::BTreeMap<usize, Vec<glam::DVec3>> = Default::default();
    for (i, p) in high.iter().enumerate() {
        let r = root(&mut group, i);
        groups.entry(r).or_default().push(*p);
    }
    groups
        .values()
        .map(|pts| {
            // |p|² = 2c·p + k, linear in (c, k).
            let mut ata = nalgebra::Matrix4::<f64>::zeros();
            let mut atb = nalgebra::Vector4::<f64>::zeros();
            for p in pts {
                let row = nalgebra::Vector4::new(2.0 * p.x, 2.0 * p.y, 2.0 * p.z, 1.0);
                ata += row * row.transpose();
                atb += row * p.length_squared();
            }
            let x = ata
                .lu()
                .solve(&atb)
                .unwrap_or_else(|| panic!("no sphere through {pts:?}"));
            glam::DVec3::new(x[0], x[1], x[2])
        })
        .collect()
}

#[test]
fn a_border_on_a_piece_with_an_outline_is_refused_where_it_cannot_run() {
    let text = |curve: &str| {
        format!("[piece]\nkind = \"pendant\"\noutline = {{ name = \"circle\", size_mm = 20 }}\nthickness_mm = 1.4\n\n[[pattern]]\nelement = {{ bead = {{ diameter_mm = 0.8 }} }}\nlayout = \"curve\"\ncurve = {curve}\nspacing_mm = 1\n")
    };
    let refused = |curve: &str, says: &str| match crate::design::parse(&text(curve), "b.toml") {
        Err(e) => assert!(e.to_string().contains(says), "{curve}: {e}"),
        Ok(_) => panic!("accepted: {curve}"),
    };
    refused(
        "{ kind = \"border\", edge = \"lower\", offset_mm = 1 }",
        "pattern[0].curve.edge = \"lower\": a border on a piece with an outline follows the outline all round: leave edge out",
    );
    refused(
        "{ kind = \"border\", offset_mm = 12 }",
        "pattern[0].curve.offset_mm = 12",
    );
    refused(
        "{ kind = \"border\", offset_mm = -1 }",
        "pattern[0].curve.offset_mm = -1",
    );
    // On a band the edge is still asked for.
    let band = "[piece]\nkind = \"bangle\"\nsize = \"2-6\"\nwidth_mm = 10\nthickness_mm = 1.6\n\n[[pattern]]\nelement = { bead = { diameter_mm = 0.8 } }\nlayout = \"curve\"\ncurve = { kind = \"border\", offset_mm = 1 }\nspacing_mm = 1\n";
    let e = crate::design::parse(band, "b.toml")
        .expect_err("refused")
        .to_string();
    assert!(
        e.contains(
            "pattern[0].curve.edge = missing: a border on a piece that closes round on itself (a band, a ring, a jhumka's or a revolved piece's wall) runs along one of its edges"
        ),
        "{e}"
    );
}

#[test]
fn milgrain_runs_round_a_pendant_s_outline_evenly_spaced_none_missing_at_the_seam() {
    let d = bundled("pendant-milgrain.toml");
    let b = build(&d).expect("builds");
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    // 1 mm beads sunk 0.3: centres 0.2 mm over the 1.6 mm face, their caps 0.4 mm over
    // their centres 0.6 mm across, 0.5 mm apart at the 1.1 mm pitch (the petals stand
    // 0.4 mm, lower than the caps).
    let (lo, hi) = b.mesh.bounds().unwrap();
    assert!(
        (lo.x + 17.0).abs() < 1e-6 && (hi.x - 17.0).abs() < 1e-6,
        "centred: {lo} {hi}"
    );
    // (The bail stands past 16.5 mm from the middle.)
    let centres = bead_centres(&b.mesh, 1.6, 16.5, 0.6, 0.35);
    let middle = centres.iter().copied().sum::<glam::DVec3>() / centres.len() as f64;
    // The loop 1.2 mm in from the 34 mm outline: 15.8 mm round, 99.27 mm long, so 90
    // beads at 1.103 mm.
    assert_eq!(centres.len(), 90);
    let mut by_angle: Vec<(f64, glam::DVec3)> = centres
        .iter()
        .map(|c| ((c.y - middle.y).atan2(c.x - middle.x), *c))
        .collect();
    by_angle.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (k, (_, c)) in by_angle.iter().enumerate() {
        let r = (c.truncate() - middle.truncate()).length();
        assert!((r - 15.8).abs() < 0.01, "bead {k} {r} mm from the middle");
        assert!((c.z - 1.8).abs() < 0.01, "bead {k}'s centre at z {}", c.z);
        // Each to the next, the seam's pair (last to first) too: within 2% of the pitch.
        let next = by_angle[(k + 1) % by_angle.len()].1;
        let pitch = c.truncate().distance(next.truncate());
        assert!(
            (pitch / 1.1 - 1.0).abs() < 0.02,
            "beads {k} and the next {pitch} mm apart"
        );
    }
}

#[test]
fn beads_trace_a_scroll_a_spiral_and_a_unit_s_outline_at_their_pitch() {
    let d = bundled("pendant-granulation-scroll.toml");
    let b = build(&d).expect("builds");
    assert!(b.report.checks.is_valid() && b.report.checks.shells == 1);
    // Each curve's beads as many as its length at the pitch (the open curves a bead in
    // the middle of each pitch's share, the closed ones evenly round).
    let metric = |p: glam::DVec2, q: glam::DVec2| p.distance(q);
    let mut placed = 0;
    for p in &d.patterns {
        let crate::design::Layout::Curve { path, spacing, .. } = &p.layout else {
            panic!("a curve")
        };
        let crate::pattern::Spacing::Pitch(pitch) = spacing else {
            panic!("a pitch")
        };
        let length = crate::pattern::path_length(path, &metric);
        let n = crate::pattern::along(path, *spacing, true, 0.0, &metric).len();
        let want = if path.wraps() {
            (length / pitch).round()
        } else {
            (length / pitch).floor()
        };
        assert!(
            (n as f64 - want).abs() <= 1.0,
            "{n} beads along {length} mm at {pitch}"
        );
        placed += n;
    }
    assert_eq!(b.report.features.beads, placed);
    // Bad curves named by their keys.
    let text = |curve: &str| {
        format!("[piece]\nkind = \"pendant\"\noutline = {{ name = \"circle\", size_mm = 20 }}\nthickness_mm = 1.4\n\n[[pattern]]\nelement = {{ bead = {{ diameter_mm = 0.6 }} }}\nlayout = \"curve\"\ncurve = {curve}\nspacing_mm = 0.8\n")
    };
    for (curve, says) in [
        (
            "{ kind = \"spiral\", inner_mm = 2, outer_mm = 2, turns = 2 }",
            "pattern[0].curve.outer_mm = 2: a spiral's outer radius must differ from its inner_mm",
        ),
        (
            "{ kind = \"spiral\", inner_mm = 0.5, outer_mm = 3, turns = 80 }",
            "pattern[0].curve.turns = 80",
        ),
        (
            "{ kind = \"scroll\", size_mm = -4, turns = 1 }",
            "pattern[0].curve.size_mm = -4",
        ),
        (
            "{ kind = \"outline\", unit = { name = \"lotus\", size_mm = 6 } }",
            "pattern[0].curve.unit.name = \"lotus\"",
        ),
    ] {
        match crate::design::parse(&text(curve), "c.toml") {
            Err(e) => assert!(e.to_string().contains(says), "{curve}: {e}"),
            Ok(_) => panic!("accepted: {curve}"),
        }
    }
    // A spiral running off the piece: its beads refused there, as any motif's.
    let off = text(
        "{ kind = \"spiral\", centre_mm = [18, 10], inner_mm = 0.5, outer_mm = 6, turns = 2 }",
    );
    let Err(e) = build(&crate::design::parse(&off, "c.toml").unwrap()) else {
        panic!("a spiral off the piece accepted")
    };
    assert!(
        e.to_string()
            .starts_with("pattern[0]: a bead 0.6 mm placed ")
            && e.to_string()
                .contains("runs off its outline; use a curve further in"),
        "{e}"
    );
}

#[test]
fn a_bead_too_big_for_the_band_is_refused_and_one_too_fine_to_cast_warned_of() {
    let bangle = |d: f64, offset: f64| {
        format!("[piece]\nkind = \"bangle\"\nsize = \"2-6\"\nwidth_mm = 6\nthickness_mm = 1.6\n\n[[pattern]]\nelement = {{ bead = {{ diameter_mm = {d} }} }}\nlayout = \"curve\"\ncurve = {{ kind = \"border\", edge = \"lower\", offset_mm = {offset} }}\nspacing_mm = {}\n", d + 1.0)
    };
    let Err(e) = build(&crate::design::parse(&bangle(8.0, 3.0), "b.toml").unwrap()) else {
        panic!("an 8 mm bead on a 6 mm band accepted")
    };
    assert!(
        e.to_string()
            .starts_with("pattern[0]: a bead 8 mm placed at ")
            && e.to_string()
                .contains("the 6.00 mm band spans -1.01..7.00 mm across and runs off its edge"),
        "{e}"
    );
    let b = build(&crate::design::parse(&bangle(0.3, 1.0), "b.toml").unwrap()).expect("builds");
    assert_eq!(
        b.report.warnings,
        ["pattern[0].element.bead.diameter_mm = 0.3: beads that fine are below the 0.50 mm detail gold-cast fills; make them at least 0.50 mm, or set the granulation by hand after casting"]
    );
}

#[test]
fn a_pyramid_on_a_bangle_stands_on_its_face_on_its_three_beads_rings() {
    // Six pyramids round a 2-6 bangle: each made one solid by the kernel (its top bead
    // resting on three), cut where its three beads dip into the face, three rings a
    // pyramid (the top bead does not reach the face); built with no boolean joining them
    // to the band, the booleans' own solid.
    let d = crate::design::parse(
        &format!(
            r#"{BANGLE_2_6}
            {PYRAMID}
            [[pattern]]
            cluster = "pyramid"
            layout = "grid"
            around = 6
            across = 1
            "#
        ),
        "pyramids.toml",
    )
    .expect("a valid design");
    let built = agrees_on_face(&d);
    assert_eq!(built.report.features.placed, 24);
    let laid = sheet::lay_out(&d, d.tolerance).expect("lays out");
    let surface = d.piece.surface();
    let chart = SheetChart::of(&surface);
    let (_, rest) = bodies::beads_on_face(&laid.others, &surface, chart, d.tolerance);
    let found_on =
        |body, guess: &[glam::DVec2]| solid::Standing::on_sheet(body, guess, &surface, chart);
    let (found, left) = standing::bodies_standing(rest, (&surface, chart), &found_on, d.tolerance);
    assert!(left.is_empty());
    assert_eq!(found.len(), 6);
    for (body, puts) in found {
        let mut lost = Vec::new();
        let (_, shapes, puts) =
            standing::cut_on_surface(body, puts, (&surface, chart), &mut lost).expect("stands");
        assert_eq!((shapes.len(), puts.len(), lost.len()), (3, 4, 0));
    }
}
