use super::*;
use crate::input::InputError;

const PAJEB_CHAIN: &str = r#"
[assembly]
metal = "silver-925"

[[chain]]
link = "cable"
wire_mm = 0.8
inner_mm = [4.0, 2.4]
length_mm = 250
"#;

fn refused(text: &str) -> String {
    match parse(text, "a.toml") {
        Err(e) => e.to_string(),
        Ok(_) => panic!("accepted:\n{text}"),
    }
}

#[test]
fn a_chain_of_a_length_builds_its_links_apart_each_through_the_next() {
    let a = parse(PAJEB_CHAIN, "pajeb-chain.toml").expect("valid");
    assert_eq!(a.name, "pajeb-chain");
    // 250 mm end to end: links of 5.6 mm outside at a 3.75 mm pitch.
    let chain = a.chains[0];
    assert_eq!(chain.count, 66);
    let length = chain.length_mm(0.25);
    assert!((length - 250.0).abs() <= 0.5 * 3.75, "{length}");
    let built = build(&a).expect("builds");
    let r = &built.report;
    assert_eq!(
        (built.parts.len(), built.placed.len(), r.parts),
        (1, 66, 66)
    );
    assert!(built.parts[0].checks.is_valid() && built.parts[0].checks.shells == 1);
    // Only neighbours come near: the next but one clears a link's end by 1.9 mm.
    assert_eq!(r.pairs_measured, 65);
    assert!(r.linked);
    // The least gap: the clearance where two links cross, a little more on the mesh
    // (its section is an inscribed polygon).
    let gap = r.least_gap_mm.expect("neighbours measured");
    assert!((0.25..0.25 + 0.02).contains(&gap), "{gap}");
    // Weight: every link alike, of sterling silver.
    assert_eq!(a.metal.key, "silver-925");
    let each = built.parts[0].mesh.volume() * a.metal.density_g_cm3 / 1000.0;
    assert!((r.weight_g - 66.0 * each).abs() < 1e-9, "{}", r.weight_g);
    assert_eq!(r.bill[0].count, 66);
    // The whole measures the chain's length end to end (the end links' facets drawn
    // round their half circles, up to 0.008 mm out).
    assert!((r.size_mm[0] - length).abs() < 0.02, "{:?}", r.size_mm);
}

#[test]
fn a_link_moved_off_its_neighbour_is_refused_and_one_pushed_into_it_too() {
    let a = parse(
        &PAJEB_CHAIN.replace("length_mm = 250", "count = 4"),
        "a.toml",
    )
    .unwrap();
    let built = build(&a).expect("builds");
    // Moved a pitch along: past its neighbour, through neither it nor the next.
    let mut off = built.placed.clone();
    off[3].pose = DAffine3::from_translation(DVec3::new(8.0, 0.0, 0.0)) * off[3].pose;
    let e = neighbours(&a, &built.parts, &off).unwrap_err().to_string();
    assert!(
        e.contains("links 3 and 4 do not pass through each other"),
        "{e}"
    );
    // Pulled 0.2 mm back toward the first: its far end closes on the third link, to
    // the clearance less 0.2 mm (a little more on the facets).
    let mut pushed = built.placed.clone();
    pushed[1].pose = DAffine3::from_translation(DVec3::new(-0.2, 0.0, 0.0)) * pushed[1].pose;
    let e = neighbours(&a, &built.parts, &pushed)
        .unwrap_err()
        .to_string();
    assert!(e.contains("parts 2 and 3 come 0.0"), "{e}");
}

#[test]
fn a_round_link_chain_of_a_count_builds() {
    let text = r#"
[assembly]
metal = "22k"
clearance_mm = 0.3

[[chain]]
link = "round"
wire_mm = 1.0
inner_mm = 3.2
count = 9
"#;
    let a = parse(text, "a.toml").unwrap();
    let built = build(&a).expect("builds");
    assert_eq!(built.placed.len(), 9);
    let gap = built.report.least_gap_mm.expect("neighbours measured");
    assert!(gap >= 0.3, "{gap}");
    // Inside 3.2 less the clearance between centres.
    let x: Vec<f64> = built.placed.iter().map(|p| p.pose.translation.x).collect();
    assert!((x[1] - x[0] - 2.9).abs() < 1e-12);
}

#[test]
fn bad_assemblies_are_refused_with_the_key_the_value_and_what_is_allowed() {
    let e = refused(&PAJEB_CHAIN.replace("[4.0, 2.4]", "[2.0, 1.2]"));
    assert!(
        e.contains("chain[0].inner_mm = [2, 1.2]: at least [2.35, 1.3] mm, for a 0.8 mm wire"),
        "{e}"
    );
    let e = refused(&PAJEB_CHAIN.replace("[4.0, 2.4]", "[2.4, 4.0]"));
    assert!(
        e.contains("the inside length (first) at least the width"),
        "{e}"
    );
    let e = refused(&PAJEB_CHAIN.replace("[4.0, 2.4]", "3.0"));
    assert!(e.contains("chain[0].inner_mm = 3: [length, width]"), "{e}");
    let e = refused(&PAJEB_CHAIN.replace("wire_mm = 0.8", "wire_mm = -1"));
    assert!(
        e.contains("chain[0].wire_mm = -1: a number from 0.3 to 4 mm"),
        "{e}"
    );
    let e = refused(&PAJEB_CHAIN.replace("wire_mm = 0.8", "wire_mm = nan"));
    assert!(e.contains("chain[0].wire_mm = NaN"), "{e}");
    let e = refused(&PAJEB_CHAIN.replace("\"cable\"", "\"curb\""));
    assert!(e.contains("chain[0].link = \"curb\": \"cable\""), "{e}");
    let e = refused(&PAJEB_CHAIN.replace("length_mm = 250", "length_mm = 250\ncount = 3"));
    assert!(e.contains("either length_mm or count"), "{e}");
    let e = refused(&PAJEB_CHAIN.replace("length_mm = 250", "length_mm = 1e9"));
    assert!(
        e.contains("chain[0].length_mm = 1000000000: from 9.35 mm"),
        "{e}"
    );
    let e = refused(&PAJEB_CHAIN.replace("length_mm = 250", ""));
    assert!(e.contains("chain[0] = no length"), "{e}");
    let e = refused(&PAJEB_CHAIN.replace("silver-925", "brass"));
    assert!(e.contains("assembly.metal = \"brass\": one of 24k"), "{e}");
    let e = refused(&PAJEB_CHAIN.replace("[assembly]", "[assembly]\nclearance_mm = 0"));
    assert!(
        e.contains("assembly.clearance_mm = 0: a number from 0.05 to 2 mm"),
        "{e}"
    );
    let e = refused(&PAJEB_CHAIN.replace("link =", "lnk ="));
    assert!(e.contains("unknown field `lnk`"), "{e}");
    let e = refused("[assembly]\n");
    assert!(e.contains("chain = none: at least one [[chain]]"), "{e}");
    assert!(is_assembly(PAJEB_CHAIN) && !is_assembly("[piece]\nkind = \"ring\"\n"));
}

/// The necklace segments in a row, read from the bundled designs.
fn segments(count: usize, ring: &str) -> Result<Assembly, InputError> {
    let text = format!(
        "[assembly]\nmetal = \"silver-925\"\n[[part]]\ndesign = \"plate-necklace-segment.toml\"\ncount = {count}\nring = {ring}\n"
    );
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    parse(&text, &dir.join("necklace.toml").display().to_string())
}

#[test]
fn plates_in_a_row_are_joined_each_to_the_next_by_a_ring_through_their_loops() {
    let a = segments(3, "{ wire_mm = 0.8, inner_mm = 3.5 }").expect("valid");
    let row = &a.rows[0];
    // The segment's loops: 2 mm holes of 0.9 mm wire at its ends, 16 mm from its middle.
    assert_eq!(row.loops[0].centre.x, 16.0);
    assert_eq!(row.loops[1].centre.x, -16.0);
    let built = build(&a).expect("builds");
    let r = &built.report;
    assert_eq!((r.parts, r.bill.len()), (3 + 2, 2));
    assert_eq!((r.bill[0].count, r.bill[1].count), (3, 2));
    // From part to part: its loops 32 mm apart and a ring's centre line across (3.5 +
    // 0.8 mm); the row outside its end loops.
    assert!((row.pitch_mm() - 36.3).abs() < 1e-12);
    assert!((r.row_lengths_mm[0] - (2.0 * 36.3 + 32.0 + 2.0 * 1.9)).abs() < 1e-9);
    // Each ring passes a loop's 1 mm hole radius with its 0.4 mm wire: 0.6 mm clear
    // (less the facets), the least gap of all.
    let gap = r.least_gap_mm.expect("rings and loops measured");
    assert!(gap > 0.5 && gap <= 0.6, "{gap}");
    // A ring moved off its loops: refused.
    let mut off = built.placed.clone();
    off[3].pose = DAffine3::from_translation(DVec3::new(0.0, 0.0, 3.0)) * off[3].pose;
    let e = neighbours(&a, &built.parts, &off).unwrap_err().to_string();
    assert!(
        e.contains("ring 1 does not pass through the loop of part 1"),
        "{e}"
    );
    // The parts' weight: the segment's own report's.
    let one = crate::pipeline::build(&row.design).unwrap().report.weight_g;
    assert!((r.bill[0].weight_g_each - one).abs() < 1e-9 * one);
}

#[test]
fn rings_too_thick_for_the_loops_or_too_small_to_join_them_are_refused() {
    let e = segments(3, "{ wire_mm = 1.8, inner_mm = 4 }")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("part[0].ring = { wire_mm = 1.8, inner_mm = 4 }: a wire of at most 1.5 mm, to pass through the parts' 2 mm loops"),
        "{e}"
    );
    let e = segments(3, "{ wire_mm = 0.8, inner_mm = 2 }")
        .unwrap_err()
        .to_string();
    assert!(e.contains("an inside of at least 3.25 mm"), "{e}");
    let e = segments(1, "{ wire_mm = 0.8, inner_mm = 3.5 }")
        .unwrap_err()
        .to_string();
    assert!(e.contains("part[0].count = 1: from 2 to 1000 parts"), "{e}");
    let text = "[assembly]\n[[part]]\ndesign = \"nowhere.toml\"\ncount = 2\nring = { wire_mm = 0.8, inner_mm = 3.5 }\n";
    let e = parse(text, "/tmp/a.toml").unwrap_err().to_string();
    assert!(
        e.contains("part[0].design = \"nowhere.toml\": a design file beside the assembly"),
        "{e}"
    );
    // A ring has no loop to join.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    let text = "[assembly]\n[[part]]\ndesign = \"ring-us7-jau.toml\"\ncount = 2\nring = { wire_mm = 0.8, inner_mm = 3.5 }\n";
    let e = parse(text, &dir.join("a.toml").display().to_string())
        .unwrap_err()
        .to_string();
    assert!(e.contains("a plate with a loop at each end"), "{e}");
}

#[test]
fn a_pair_is_the_design_and_its_mirror_image_side_by_side() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/assemblies");
    let file = dir.join("jhumka-pair.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    let a = parse(&text, &file.display().to_string()).expect("valid");
    let built = build(&a).expect("builds");
    let r = &built.report;
    assert_eq!((r.parts, r.bill.len()), (2, 2));
    let (left, right) = (&built.parts[0], &built.parts[1]);
    assert!(
        left.checks.is_valid() && left.checks.shells == 1,
        "{}",
        left.checks.problems()
    );
    // The mirror image: each vertex's x turned, the same volume, the same weight.
    assert_eq!(left.mesh.vertices[7].x, -right.mesh.vertices[7].x);
    assert!((left.mesh.volume() - right.mesh.volume()).abs() < 1e-9 * right.mesh.volume());
    assert!((r.bill[0].weight_g - r.bill[1].weight_g).abs() < 1e-9);
    // 12 mm apart across x: nothing near enough to measure.
    let placed: Vec<Mesh> = built
        .placed
        .iter()
        .map(|p| moved(&built.parts[p.part].mesh, &p.pose))
        .collect();
    let (l, rr) = (placed[0].bounds().unwrap(), placed[1].bounds().unwrap());
    assert!((rr.0.x - l.1.x - 12.0).abs() < 1e-9, "{} {}", rr.0.x, l.1.x);
    assert_eq!((r.pairs_measured, r.least_gap_mm), (0, None));
    let e = parse(
        &text.replace("apart_mm = 12", "apart_mm = 0.1"),
        &file.display().to_string(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("pair[0].apart_mm = 0.1: a number from 0.25 to 200 mm"),
        "{e}"
    );
}
