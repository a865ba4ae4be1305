//! The `alankar` binary end to end: a good build writes a valid STL and report; every
//! kind of bad input exits 2 with a message naming file, key, value and what is
//! allowed, and leaves no output file (and an existing one untouched).

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The reference design, as bundled.
const REFERENCE: &str = include_str!("../designs/bangle-hearts.toml");

/// A scratch directory for one test, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("alankar-cli-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
    fn files(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Asserts the run succeeded, showing what it printed to stderr when not.
fn succeeded(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn alankar(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_alankar"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap()
}

#[test]
fn build_writes_a_valid_stl_and_a_full_report() {
    let s = Scratch::new("good");
    std::fs::write(s.path("ref.toml"), REFERENCE).unwrap();
    let out = alankar(
        &["build", "ref.toml", "-o", "ref.stl", "--report", "ref.json"],
        &s.0,
    );
    succeeded(&out);
    assert_eq!(s.files(), ["ref.json", "ref.stl", "ref.toml"]);
    let mut f = std::fs::File::open(s.path("ref.stl")).unwrap();
    let stl = stl_io::read_stl(&mut f).unwrap();
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(s.path("ref.json")).unwrap()).unwrap();
    assert_eq!(
        report["triangles"].as_u64().unwrap() as usize,
        stl.faces.len()
    );
    // The STL's own volume agrees with the report.
    let v: f64 = stl
        .faces
        .iter()
        .map(|f| {
            let p = f.vertices.map(|i| {
                let v = stl.vertices[i];
                [v[0] as f64, v[1] as f64, v[2] as f64]
            });
            let cross = [
                p[1][1] * p[2][2] - p[1][2] * p[2][1],
                p[1][2] * p[2][0] - p[1][0] * p[2][2],
                p[1][0] * p[2][1] - p[1][1] * p[2][0],
            ];
            (p[0][0] * cross[0] + p[0][1] * cross[1] + p[0][2] * cross[2]) / 6.0
        })
        .sum();
    let rv = report["volume_mm3"].as_f64().unwrap();
    assert!((v - rv).abs() < 1e-6 * rv, "{v} vs {rv}");
    for key in [
        "volume_mm3",
        "surface_mm2",
        "weight_g",
        "weight_g_by_metal",
        "bbox_mm",
        "inner_diameter_mm",
        "triangles",
        "features",
        "checks",
        "warnings",
        "timings_ms",
    ] {
        assert!(!report[key].is_null(), "report lacks {key}");
    }
    assert_eq!(report["features"]["placed"], 48);
    assert_eq!(report["features_placed"], 48);
    assert_eq!(report["checks"]["manifold"], true);
    assert_eq!(report["checks"]["self_intersections"], 0);
    let metals = report["weight_g_by_metal"].as_object().unwrap();
    assert_eq!(metals.len(), 12);
    let w22 = metals["22k"].as_f64().unwrap();
    assert!((w22 - rv / 1000.0 * 17.8).abs() < 1e-9);
    assert!(report["inner_diameter_mm"].as_f64().unwrap() >= 60.325);
}

/// Runs a build of `design` in a fresh scratch dir holding an older `out.stl`, and
/// returns stderr after checking the exit code is 2 and nothing was written.
fn refused(name: &str, design: &str) -> String {
    let s = Scratch::new(name);
    std::fs::write(s.path("d.toml"), design).unwrap();
    std::fs::write(s.path("out.stl"), b"the user's earlier file").unwrap();
    let out = alankar(
        &["build", "d.toml", "-o", "out.stl", "--report", "r.json"],
        &s.0,
    );
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{name}: {err}");
    assert_eq!(
        s.files(),
        ["d.toml", "out.stl"],
        "{name}: a file was left behind"
    );
    assert_eq!(
        std::fs::read(s.path("out.stl")).unwrap(),
        b"the user's earlier file"
    );
    assert!(
        err.contains("d.toml"),
        "{name}: the message does not name the file: {err}"
    );
    assert!(!err.contains("panicked"), "{name}: {err}");
    err
}

#[test]
fn a_refusal_raised_deep_in_the_build_is_bad_input_not_an_internal_error() {
    // A 60 mm koyali pendant domed 3 mm at 0.1 µm: its face would need a million points,
    // refused where the face is followed (a solid's refusal), which once came out as
    // "internal error", exit 1.
    let err = refused(
        "deep-refusal",
        "[piece]\nkind = \"pendant\"\noutline = { name = \"khanch-koyali\", size_mm = 60 }\nthickness_mm = 1.2\ndome_mm = 3\nbail_mm = 2.5\n\n[build]\ntolerance_mm = 0.0001\n",
    );
    assert!(
        err.contains("use a coarser build.tolerance_mm") && !err.contains("internal"),
        "{err}"
    );
}

#[test]
fn unknown_key_is_named_with_the_keys_allowed() {
    let e = refused("key", &REFERENCE.replace("width_mm", "widht_mm"));
    assert!(e.contains("widht_mm") && e.contains("width_mm"), "{e}");
}

#[test]
fn unknown_unit_lists_the_known_ones() {
    let e = refused("unit", &REFERENCE.replace("\"heart\"", "\"hart\""));
    assert!(
        e.contains("pattern[0].unit.name = \"hart\"")
            && e.contains("known units: heart, tikha-pyala, tikhi-choki"),
        "{e}"
    );
}

#[test]
fn negative_and_zero_sizes_are_refused() {
    let e = refused(
        "neg",
        &REFERENCE.replace("thickness_mm = 1.6", "thickness_mm = -1.6"),
    );
    assert!(
        e.contains("piece.thickness_mm = -1.6") && e.contains("from 0.3 to 10 mm"),
        "{e}"
    );
    let e = refused("zero", &REFERENCE.replace("size_mm = 3", "size_mm = 0"));
    assert!(
        e.contains("pattern[0].unit.size_mm = 0") && e.contains("0.2 to 100 mm"),
        "{e}"
    );
    let e = refused(
        "width0",
        &REFERENCE.replace("width_mm = 12", "width_mm = 0"),
    );
    assert!(e.contains("piece.width_mm = 0"), "{e}");
    let e = refused(
        "id",
        &REFERENCE.replace("size = \"2-6\"", "inner_diameter_mm = -60"),
    );
    assert!(e.contains("piece.inner_diameter_mm = -60"), "{e}");
}

#[test]
fn nan_and_infinity_are_refused() {
    let e = refused(
        "nan",
        &REFERENCE.replace("height_mm = 0.4", "height_mm = nan"),
    );
    assert!(e.contains("pattern[0].height_mm = NaN"), "{e}");
    let e = refused("inf", &REFERENCE.replace("width_mm = 12", "width_mm = inf"));
    assert!(e.contains("piece.width_mm = inf"), "{e}");
}

#[test]
fn absurd_counts_are_refused_before_work_with_the_estimate() {
    let e = refused(
        "many",
        &REFERENCE.replace("around = 24\nacross = 2", "around = 40000\nacross = 2"),
    );
    assert!(
        e.contains("80000 motifs") && e.contains("triangles") && e.contains("MB"),
        "{e}"
    );
    let e = refused(
        "huge",
        &REFERENCE.replace("around = 24", "around = 5000000000"),
    );
    assert!(e.contains("pattern[0].around = 5000000000"), "{e}");
    let e = refused("neg-count", &REFERENCE.replace("across = 2", "across = -2"));
    assert!(
        e.contains("pattern[0].across = -2") && e.contains("whole number"),
        "{e}"
    );
}

#[test]
fn malformed_files_and_impossible_designs_are_refused() {
    let e = refused("toml", "[piece\nkind = ");
    assert!(e.contains("line 1") || e.contains("TOML"), "{e}");
    let e = refused("size", &REFERENCE.replace("\"2-6\"", "\"XL\""));
    assert!(
        e.contains("piece.size = \"XL\"") && e.contains("sixteenths"),
        "{e}"
    );
    let e = refused("op", &REFERENCE.replace("\"emboss\"", "\"etch\""));
    assert!(e.contains("\"emboss\", \"engrave\", \"pierce\""), "{e}");
    let e = refused(
        "deep",
        &REFERENCE
            .replace("\"emboss\"", "\"engrave\"")
            .replace("height_mm = 0.4", "depth_mm = 1.6"),
    );
    assert!(e.contains("pattern[0].depth_mm = 1.6"), "{e}");
    // Three rows of 5 mm hearts do not fit a 12 mm band.
    let e = refused(
        "fit",
        &REFERENCE
            .replace("size_mm = 3", "size_mm = 5")
            .replace("across = 2", "across = 3"),
    );
    assert!(e.contains("runs off its edge"), "{e}");
    // Overlapping pierced circles all round would cut the band in two.
    let ring = REFERENCE
        .replace("\"heart\", size_mm = 3", "\"circle\", size_mm = 3")
        .replace("around = 24\nacross = 2", "around = 70\nacross = 1")
        .replace("\"emboss\"", "\"pierce\"")
        .replace("height_mm = 0.4\n", "");
    let e = refused("apart", &ring);
    assert!(e.contains("falls apart into 2 pieces"), "{e}");
}

#[test]
fn missing_file_and_unknown_format_are_refused() {
    let s = Scratch::new("missing");
    let out = alankar(&["build", "nowhere.toml", "-o", "x.stl"], &s.0);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nowhere.toml"));
    std::fs::write(s.path("d.toml"), REFERENCE).unwrap();
    let out = alankar(&["build", "d.toml", "-o", "x.step"], &s.0);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("allowed: .stl"));
    assert_eq!(s.files(), ["d.toml"]);
}

#[test]
fn bad_unit_parameters_in_a_design_are_refused_with_the_range() {
    let jau = REFERENCE.replace(
        "unit = { name = \"heart\", size_mm = 3 }",
        "unit = { name = \"jau\", size_mm = 3, aspect = 0 }",
    );
    assert_ne!(jau, REFERENCE, "the reference design's unit line moved");
    let e = refused("aspect", &jau);
    assert!(
        e.contains("pattern[0].unit.aspect = 0") && e.contains("from 0.1 to 0.95"),
        "{e}"
    );
    let e = refused("lobe", &jau.replace("aspect = 0", "lobe = 2"));
    assert!(
        e.contains("pattern[0].unit.lobe = 2")
            && e.contains(
                "jau has no such parameter; its parameters: aspect (0.1..=0.95, default 0.45)"
            ),
        "{e}"
    );
}

#[test]
fn units_lists_and_draws_every_unit() {
    let s = Scratch::new("units");
    let out = alankar(&["units"], &s.0);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for name in alankar::units::names() {
        assert!(text.contains(&format!("{name} ")), "{name} missing: {text}");
    }
    assert!(text.contains("khanch-koyali — N-shape sphenoid"), "{text}");
    assert!(
        text.contains("aspect       width ÷ height (default 0.45, 0.1..=0.95)"),
        "{text}"
    );
    // A rule joining two parameters is listed with them, and holds at the defaults.
    assert!(text.contains("rule         offset > 1 − inner"), "{text}");
    let out = alankar(&["units", "--svg", "cat.svg", "--size-mm", "8"], &s.0);
    succeeded(&out);
    let svg = std::fs::read_to_string(s.path("cat.svg")).unwrap();
    // One filled path per unit, each label, and the sheet in millimetres.
    assert_eq!(
        svg.matches("fill=\"#d9a520\"").count(),
        alankar::units::LIBRARY.len()
    );
    assert!(svg.contains(">gole-trikon</text>") && svg.contains(">rotational 3-fold</text>"));
    assert!(svg.starts_with("<svg") && svg.contains("mm\" height=\""));
}

#[test]
fn unit_draws_one_with_parameters_and_refuses_bad_ones() {
    let s = Scratch::new("unit");
    let out = alankar(
        &[
            "unit",
            "jau",
            "--param",
            "aspect=0.3",
            "--size-mm",
            "4",
            "--svg",
            "jau.svg",
        ],
        &s.0,
    );
    succeeded(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("jau: two axes, 1.200 × 4.000 mm"), "{text}");
    let svg = std::fs::read_to_string(s.path("jau.svg")).unwrap();
    // The lens is two exact SVG arcs, not a polyline.
    assert_eq!(svg.matches(" A ").count(), 2, "{svg}");
    for (args, want) in [
        (vec!["unit", "rose"], "known units: heart, tikha-pyala"),
        (
            vec!["unit", "jau", "--param", "aspect=0"],
            "jau.aspect = 0 is outside 0.1..=0.95",
        ),
        (
            vec!["unit", "jau", "--param", "lobe=1"],
            "its parameters: aspect",
        ),
        (
            vec!["unit", "jau", "--param", "aspect"],
            "write it as key=value",
        ),
        (
            vec!["unit", "jau", "--size-mm", "-3"],
            "size_mm = -3 is outside 0.2..=100 mm",
        ),
        (
            vec!["unit", "jau", "--svg", "jau.png"],
            "must be an .svg file",
        ),
    ] {
        let out = alankar(&args, &s.0);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    assert_eq!(s.files(), ["jau.svg"]);
}

/// Splits SVG text into words and numbers, so two drawings compare with a tolerance.
#[test]
fn stones_lists_every_cut_and_material_and_stone_makes_one_weighed_and_checked() {
    let s = Scratch::new("stones");
    let out = alankar(&["stones", "--png", "stones.png"], &s.0);
    succeeded(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    for c in alankar::stone::CUTS {
        assert!(
            text.contains(&format!("  {:<14} {}", c.name, c.title)),
            "{}: {text}",
            c.name
        );
    }
    for m in alankar::stone::MATERIALS {
        assert!(
            text.contains(&format!("  {:<14} {} {}", m.key, m.name, m.density)),
            "{text}"
        );
    }
    assert!(
        text.contains("round brilliant — ratio 1, table 53%, crown 34.5°, pavilion 40.75°"),
        "{text}"
    );
    assert!(std::fs::metadata(s.path("stones.png")).unwrap().len() > 10_000);
    // One stone: a 6.5 mm Tolkowsky round in ruby, its carats by the ruby's density, its
    // solid written, read back by the checker as one valid shell of the same volume.
    let out = alankar(
        &[
            "stone",
            "round",
            "--size-mm",
            "6.5",
            "--material",
            "ruby",
            "-o",
            "r.stl",
            "--png",
            "r.png",
        ],
        &s.0,
    );
    succeeded(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    let volume: f64 = text
        .split("), ")
        .nth(1)
        .and_then(|t| t.split(" mm³").next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no volume in {text}"));
    let carats: f64 = text
        .split(" mm³, ")
        .nth(1)
        .and_then(|t| t.split(" ct").next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no carats in {text}"));
    assert!((carats - volume * 4.0e-3 / 0.2).abs() < 1e-3, "{text}");
    assert!(text.contains("round brilliant 6.5 × 6.5 mm"), "{text}");
    let mesh = alankar::import::read_mesh(&s.path("r.stl")).unwrap();
    let checks = alankar::check(&mesh);
    assert!(
        checks.is_valid() && checks.shells == 1,
        "{}",
        checks.problems()
    );
    assert!((checks.volume_mm3 - volume).abs() < 1e-3 * volume);
    // Bad stones: each refusal names the key, the value and what is allowed, exit 2.
    for (args, says) in [
        (
            &["stone", "rund"][..],
            "unknown stone cut \"rund\" (cuts: round, oval",
        ),
        (
            &["stone", "round", "--size-mm", "-2"][..],
            "stone size_mm = -2 is out of range: the girdle's width, mm, 0.5 to 40",
        ),
        (
            &["stone", "oval", "--material", "glas"][..],
            "unknown stone material \"glas\"",
        ),
        (
            &["stone", "oval", "--density", "NaN"][..],
            "stone density = NaN is out of range",
        ),
        (
            &["stone", "round", "--param", "table=1.2"][..],
            "stone table = 1.2 is out of range: the table's width over the girdle's, 0.3 to 0.95",
        ),
    ] {
        let out = alankar(args, &s.0);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn build_writes_the_stones_apart_and_reports_them() {
    let s = Scratch::new("build-stones");
    let design = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/pendant-navratna.toml");
    let d = design.to_str().unwrap();
    let out = alankar(
        &[
            "build",
            d,
            "-o",
            "m.stl",
            "--stones",
            "s.stl",
            "--report",
            "r.json",
            "--preview",
            "p.png",
        ],
        &s.0,
    );
    succeeded(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("stones: 9 in all"), "{text}");
    assert!(
        text.contains("s.stl: 9 stones, each a closed body"),
        "{text}"
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(s.path("r.json")).unwrap()).unwrap();
    assert_eq!(r["stones"]["count"], 9);
    assert_eq!(r["features"]["stones"], 9);
    // The stones read back as nine closed shells, of the report's volume in all.
    let stones = alankar::import::read_mesh(&s.path("s.stl")).unwrap();
    let checks = alankar::check(&stones);
    assert!(
        checks.is_valid() && checks.shells == 9,
        "{}",
        checks.problems()
    );
    let reported: f64 = r["stones"]["stones"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["volume_mm3"].as_f64().unwrap())
        .sum();
    assert!(
        (checks.volume_mm3 / reported - 1.0).abs() < 1e-5,
        "{} against {reported}",
        checks.volume_mm3
    );
    // The 3MF holds the metal and each stone an object of its own, named; the setter's
    // map beside it numbers each stone as the report does.
    let out = alankar(&["build", d, "-o", "m.3mf", "--stone-map", "map.svg"], &s.0);
    succeeded(&out);
    assert!(String::from_utf8_lossy(&out.stdout)
        .contains("map.svg: the setter's map, 9 stones numbered"));
    let map = std::fs::read_to_string(s.path("map.svg")).unwrap();
    assert_eq!(map.matches(r#"<path class="stone""#).count(), 9);
    for k in 1..=9 {
        assert!(map.contains(&format!(r#"data-number="{k}""#)), "stone {k}");
    }
    assert!(map.contains("1  round 5.50 × 5.50 mm  ruby"), "{map}");
    let out = alankar(
        &["build", d, "-o", "m2.3mf", "--stone-map", "map.png"],
        &s.0,
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("name it .svg"));
    assert!(!s.path("m2.3mf").exists());
    let bodies = alankar::import::read_bodies(&s.path("m.3mf")).unwrap();
    assert_eq!(bodies.len(), 10);
    assert_eq!(bodies[0].name, "pendant-navratna");
    assert_eq!(bodies[1].name, "stone 1: ruby round 5.5 mm");
    // A design without stones has none to write: refused before anything is written.
    let plain = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/pendant-lotus.toml");
    let out = alankar(
        &[
            "build",
            plain.to_str().unwrap(),
            "-o",
            "l.stl",
            "--stones",
            "ls.stl",
        ],
        &s.0,
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("the design sets no stones"));
    assert!(!s.path("ls.stl").exists() && !s.path("l.stl").exists());
    let out = alankar(
        &[
            "build",
            plain.to_str().unwrap(),
            "-o",
            "l.stl",
            "--stone-map",
            "l.svg",
        ],
        &s.0,
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr)
        .contains("--stone-map l.svg: the design sets no stones"));
    assert!(!s.path("l.svg").exists() && !s.path("l.stl").exists());
}

fn svg_tokens(text: &str) -> Vec<Result<f64, String>> {
    let mut out = Vec::new();
    let mut word = String::new();
    let flush = |w: &mut String, out: &mut Vec<Result<f64, String>>| {
        if !w.is_empty() {
            out.push(w.parse::<f64>().map_err(|_| w.clone()));
            w.clear();
        }
    };
    for c in text.chars() {
        if c.is_whitespace() || "\"=<>/,".contains(c) {
            flush(&mut word, &mut out);
        } else {
            word.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

#[test]
fn the_readme_catalogue_is_what_alankar_draws_today() {
    let s = Scratch::new("catalogue");
    let out = alankar(&["units", "--svg", "cat.svg"], &s.0);
    assert!(out.status.success());
    let fresh = svg_tokens(&std::fs::read_to_string(s.path("cat.svg")).unwrap());
    let committed = svg_tokens(include_str!("../docs/catalogue.svg"));
    assert_eq!(
        fresh.len(),
        committed.len(),
        "docs/catalogue.svg is stale: run `alankar units --svg docs/catalogue.svg` and \
         rsvg-convert it to docs/catalogue.png"
    );
    for (a, b) in fresh.iter().zip(&committed) {
        match (a, b) {
            (Ok(x), Ok(y)) => assert!((x - y).abs() < 1e-4, "{x} vs {y}: catalogue is stale"),
            _ => assert_eq!(a, b, "docs/catalogue.svg is stale"),
        }
    }
}

/// The closed POLYLINEs of an ASCII DXF, by layer, each with its vertex count: our own
/// reader of the group-code/value pairs.
fn dxf_loops(text: &str) -> Vec<(String, usize, bool)> {
    let lines: Vec<&str> = text.lines().map(str::trim).collect();
    assert!(lines.len() % 2 == 0, "DXF pairs are code, value");
    let pairs: Vec<(i32, &str)> = lines
        .chunks(2)
        .map(|c| (c[0].parse().unwrap(), c[1]))
        .collect();
    assert_eq!(pairs.last(), Some(&(0, "EOF")));
    let mut out = Vec::new();
    let mut i = 0;
    while i < pairs.len() {
        if pairs[i] == (0, "POLYLINE") {
            let (mut layer, mut closed, mut vertices) = (String::new(), false, 0);
            i += 1;
            while pairs[i].0 != 0 {
                match pairs[i].0 {
                    8 => layer = pairs[i].1.to_string(),
                    70 => closed = pairs[i].1.parse::<i32>().unwrap() & 1 == 1,
                    _ => {}
                }
                i += 1;
            }
            while pairs[i] == (0, "VERTEX") {
                vertices += 1;
                i += 1;
                while pairs[i].0 != 0 {
                    i += 1;
                }
            }
            assert_eq!(pairs[i], (0, "SEQEND"));
            out.push((layer, vertices, closed));
        }
        i += 1;
    }
    out
}

#[test]
fn flat_draws_svg_and_dxf_that_read_back_with_every_loop() {
    let s = Scratch::new("flat");
    let bracelet = include_str!("../designs/fig4-bracelet.toml");
    std::fs::write(s.path("b.toml"), bracelet).unwrap();
    let out = alankar(
        &["flat", "b.toml", "--svg", "b.svg", "--dxf", "b.dxf"],
        &s.0,
    );
    let text = String::from_utf8_lossy(&out.stdout);
    succeeded(&out);
    assert!(
        text.contains("248 closed loops, 0 beads, 0 wires; shapes: emboss 224, pierce 24"),
        "{text}"
    );
    let loops = dxf_loops(&std::fs::read_to_string(s.path("b.dxf")).unwrap());
    let count = |layer: &str| loops.iter().filter(|(l, _, _)| l == layer).count();
    assert_eq!(
        (count("SHEET"), count("EMBOSS"), count("PIERCE")),
        (1, 224, 24)
    );
    assert!(loops.iter().all(|(_, n, closed)| *closed && *n >= 3));
    let svg = std::fs::read_to_string(s.path("b.svg")).unwrap();
    let rings = |class: &str| -> usize {
        svg.lines()
            .filter(|l| l.contains(&format!("class=\"{class}\"")))
            .map(|l| l.matches("M ").count())
            .sum()
    };
    assert_eq!((rings("emboss"), rings("pierce")), (224, 24));
    // True scale: the sheet is the outer face unrolled, 2π·(31 + 2.2) by 20 mm.
    let length = std::f64::consts::TAU * 33.2;
    assert!(
        svg.contains(&format!("width=\"{:.4}\" height=\"20.0000\"", length)),
        "{svg:.400}"
    );
    for (args, want) in [
        (
            vec!["flat", "b.toml"],
            "--svg FILE.svg and/or --dxf FILE.dxf",
        ),
        (
            vec!["flat", "b.toml", "--dxf", "b.txt"],
            "must be a .dxf file",
        ),
        (
            vec!["flat", "missing.toml", "--svg", "m.svg"],
            "missing.toml",
        ),
    ] {
        let out = alankar(&args, &s.0);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

#[test]
fn bad_clusters_and_layouts_are_refused_naming_the_key() {
    let with = |tables: &str| {
        format!(
            "{}\n{tables}",
            REFERENCE.split("[[pattern]]").next().unwrap()
        )
    };
    let ring = "[[cluster]]\nname = \"r\"\narrangement = \"circular\"\ncount = 6\nradius_mm = 2\nunit = { name = \"jau\", size_mm = 1 }\n";
    let use_r = "[[pattern]]\ncluster = \"r\"\nlayout = \"grid\"\naround = 12\nacross = 1\noperation = \"pierce\"\n";
    for (name, design, want) in [
        ("unknown-cluster", with(&format!("{ring}{}", use_r.replace("\"r\"", "\"s\"")))
            , "pattern[0].cluster = \"s\": known clusters: r"),
        ("cycle", with(&format!("{}{use_r}", ring.replace("unit = { name = \"jau\", size_mm = 1 }", "cluster = \"r\""))),
            "a cluster cannot contain itself (r → r)"),
        ("arrangement", with(&format!("{}{use_r}", ring.replace("circular", "hexagonal"))),
            "cluster[0].arrangement = \"hexagonal\": allowed: \"circular\", \"rectangular\""),
        ("rows-on-ring", with(&format!("{}rows = 2\n{use_r}", ring)),
            "cluster[0].rows = given"),
        ("wrong-layout-key", with(&format!("{ring}{}", use_r.replace("across = 1", "across = 1\ncount = 3"))),
            "pattern[0].count = given: layout = \"grid\" takes around, across"),
        ("layout", with(&format!("{ring}{}", use_r.replace("\"grid\"", "\"spiral\""))),
            "pattern[0].layout = \"spiral\": allowed: \"grid\", \"circular\", \"curve\""),
        ("curve-kind", with("[[pattern]]\nunit = { name = \"jau\", size_mm = 1 }\nlayout = \"curve\"\ncurve = { kind = \"zigzag\" }\ncount = 3\noperation = \"pierce\"\n"),
            "zigzag"),
        ("off-edge", with(&format!("{ring}{}", use_r.replace("across = 1", "across = 1\noff_edge = \"wrap\""))),
            "pattern[0].off_edge = \"wrap\": allowed: \"error\", \"clip\", \"drop\", \"fit\""),
        ("ring-unit", with(&format!("{}{use_r}", ring.replace("size_mm = 1", "size_mm = -1"))),
            "cluster[0].unit.size_mm = -1"),
        ("too-many", with(&format!("{ring}[[cluster.ring]]\ncount = 300\nradius_mm = 4\n{}", use_r.replace("around = 12", "around = 400"))),
            "the limit is 100000 (raise it with --max-motifs)"),
    ] {
        let e = refused(name, &design);
        assert!(e.contains(want), "{name}: {e}");
    }
}

#[test]
fn sketch_solves_draws_and_reports_and_refuses_conflicts() {
    let s = Scratch::new("sketch");
    let out = alankar(
        &[
            "sketch",
            "gole-trikon",
            "--param",
            "round=0.6",
            "--svg",
            "t.svg",
            "--report",
            "t.json",
        ],
        &s.0,
    );
    succeeded(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains(
            "gole-trikon: well-constrained, 0 degrees of freedom (23 unknowns, 23 equations)"
        ),
        "{text}"
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(s.path("t.json")).unwrap()).unwrap();
    assert_eq!(report["dof"], 0);
    assert!(report["residual"].as_f64().unwrap() < 1e-10);
    assert!(report["iterations"].as_u64().unwrap() >= 1);
    let svg = std::fs::read_to_string(s.path("t.svg")).unwrap();
    // Every constraint is marked: six tangencies among them.
    assert_eq!(svg.matches("class=\"constraint\"").count(), 16);
    assert_eq!(svg.matches(">T</text>").count(), 6);
    // A user's sketch file, and one made inconsistent: exit 2, conflicts named, and the
    // report still written.
    let arch = include_str!("../designs/sketches/arch-window.toml");
    std::fs::write(s.path("a.toml"), arch).unwrap();
    let out = alankar(&["sketch", "a.toml", "--param", "size_mm=8"], &s.0);
    assert!(String::from_utf8_lossy(&out.stdout).contains("outline 3.600 × 8.000 mm"));
    let bad = format!("{arch}\n[[constraint]]\nkind = \"length\"\non = [\"sill\"]\nvalue = 1\n");
    std::fs::write(s.path("bad.toml"), bad).unwrap();
    let out = alankar(&["sketch", "bad.toml", "--report", "bad.json"], &s.0);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("cannot all hold")
            && err.contains("constraint[5] length sill = width_ratio * size_mm")
            && err.contains("constraint[7] length sill = 1"),
        "{err}"
    );
    let report = std::fs::read_to_string(s.path("bad.json")).unwrap();
    assert!(report.contains("\"status\": \"inconsistent\""), "{report}");
    let out = alankar(&["sketch", "nothing-here"], &s.0);
    assert!(String::from_utf8_lossy(&out.stderr)
        .contains("library sketches: jau, gole-trikon, tikhi-choki, khanch-koyali"));
}

#[test]
fn pack_reports_its_metrics_and_writes_the_triangulated_centres() {
    let s = Scratch::new("pack");
    let out = alankar(
        &[
            "pack",
            "--surface",
            "sphere",
            "--spacing",
            "0.15",
            "--report",
            "m.json",
            "--mesh",
            "m.obj",
            "--svg",
            "m.svg",
        ],
        &s.0,
    );
    succeeded(&out);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(s.path("m.json")).unwrap()).unwrap();
    let m = &json["metrics"];
    let bubbles = m["bubbles"].as_u64().unwrap() as f64;
    let expect = json["expected_uniform"].as_f64().unwrap();
    assert!(
        (bubbles - expect).abs() < 0.05 * expect,
        "{bubbles} vs {expect}"
    );
    assert!(m["valence6_percent"].as_f64().unwrap() > 85.0);
    assert!(json["iterations"].as_u64().unwrap() > 0 && json["wall_ms"].as_f64().unwrap() > 0.0);
    // The OBJ is a closed surface: V − E + F = 2 for the sphere.
    let obj = std::fs::read_to_string(s.path("m.obj")).unwrap();
    let v = obj.lines().filter(|l| l.starts_with("v ")).count() as i64;
    let f = obj.lines().filter(|l| l.starts_with("f ")).count() as i64;
    assert_eq!(v as f64, bubbles);
    assert_eq!(v - 3 * f / 2 + f, 2, "Euler characteristic");
    assert!(std::fs::read_to_string(s.path("m.svg"))
        .unwrap()
        .starts_with("<svg"));
    // Bad input exits 2 naming the flag.
    for (args, says) in [
        (vec!["pack", "--surface", "cube"], "allowed: disk, square"),
        (vec!["pack", "--spacing", "-1"], "--spacing -1"),
        (vec!["pack", "--spacing", "1e-6"], "bubbles"),
        (
            vec!["pack", "--adaptive", "--graded"],
            "one of --adaptive and --graded",
        ),
    ] {
        let out = alankar(&args, &s.0);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

/// A PNG's width and height, from its header.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let be = |k: usize| u32::from_be_bytes([bytes[k], bytes[k + 1], bytes[k + 2], bytes[k + 3]]);
    (be(16), be(20))
}

/// The volume `alankar check` prints.
fn checked_volume(stdout: &str) -> f64 {
    let line = stdout
        .lines()
        .find(|l| l.trim_start().starts_with("volume:"))
        .unwrap();
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

#[test]
fn every_export_checks_back_and_defects_are_each_reported() {
    let s = Scratch::new("exports");
    std::fs::write(s.path("ref.toml"), REFERENCE).unwrap();
    let out = alankar(
        &[
            "build",
            "ref.toml",
            "-o",
            "ref.stl",
            "--report",
            "ref.json",
            "--preview",
            "ref.png",
            "--view",
            "iso",
        ],
        &s.0,
    );
    succeeded(&out);
    assert_eq!(
        png_size(&std::fs::read(s.path("ref.png")).unwrap()),
        (1024, 1024)
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(s.path("ref.json")).unwrap()).unwrap();
    let volume = report["volume_mm3"].as_f64().unwrap();
    for (file, extra) in [
        ("ref.3mf", None),
        ("ref.obj", None),
        ("text.stl", Some("--ascii")),
    ] {
        let mut args = vec!["build", "ref.toml", "-o", file];
        args.extend(extra);
        let out = alankar(&args, &s.0);
        assert!(
            out.status.success(),
            "{file}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    assert!(std::fs::read_to_string(s.path("text.stl"))
        .unwrap()
        .starts_with("solid ref"));
    for file in ["ref.stl", "text.stl", "ref.3mf", "ref.obj"] {
        let out = alankar(&["check", file], &s.0);
        let text = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(0), "{file}: {text}");
        assert!(text.contains("verdict:    a valid solid"), "{text}");
        // The report's volume, to the 4 decimals printed (STL's f32 coordinates within
        // 1e-6 of it relatively).
        let v = checked_volume(&text);
        assert!(
            ((v - volume) / volume).abs() < 1e-6,
            "{file}: {v} vs {volume}"
        );
    }
    // A missing triangle and an overlapping second shell, each reported.
    let stl = std::fs::read(s.path("ref.stl")).unwrap();
    let n = u32::from_le_bytes([stl[80], stl[81], stl[82], stl[83]]) as usize;
    let mut missing = stl[..80].to_vec();
    missing.extend(((n - 1) as u32).to_le_bytes());
    missing.extend(&stl[84 + 50..]);
    std::fs::write(s.path("missing.stl"), &missing).unwrap();
    let mut twice = stl[..80].to_vec();
    twice.extend(((2 * n) as u32).to_le_bytes());
    twice.extend(&stl[84..]);
    for k in 0..n {
        let mut t = stl[84 + 50 * k..84 + 50 * (k + 1)].to_vec();
        for corner in 0..3 {
            let at = 12 + 12 * corner;
            let x = f32::from_le_bytes([t[at], t[at + 1], t[at + 2], t[at + 3]]) + 1.0;
            t[at..at + 4].copy_from_slice(&x.to_le_bytes());
        }
        twice.extend(t);
    }
    std::fs::write(s.path("twice.stl"), &twice).unwrap();
    let out = alankar(&["check", "missing.stl", "--json", "missing.json"], &s.0);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(3), "{text}");
    assert!(
        text.contains("closed:     NO (3 open edges)") && text.contains("open edge ("),
        "{text}"
    );
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(s.path("missing.json")).unwrap()).unwrap();
    assert_eq!(j["checks"]["open_edges"], 3);
    assert_eq!(j["valid"], false);
    let out = alankar(&["check", "twice.stl"], &s.0);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(3), "{text}");
    assert!(
        text.contains("shells:     2") && text.contains("shell 2: "),
        "{text}"
    );
    assert!(!text.contains("self-intersecting pairs: 0"), "{text}");
    // Not a mesh, or not there: exit 2.
    std::fs::write(s.path("junk.stl"), b"hello").unwrap();
    let out = alankar(&["check", "junk.stl"], &s.0);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not an STL"));
    assert_eq!(
        alankar(&["check", "nowhere.obj"], &s.0).status.code(),
        Some(2)
    );
}

#[test]
fn render_draws_designs_and_meshes_and_refuses_bad_views() {
    let s = Scratch::new("render");
    std::fs::write(s.path("ref.toml"), REFERENCE).unwrap();
    let out = alankar(
        &[
            "render",
            "ref.toml",
            "--png",
            "a.png",
            "--size",
            "256",
            "--metal",
            "silver-925",
        ],
        &s.0,
    );
    succeeded(&out);
    assert_eq!(
        png_size(&std::fs::read(s.path("a.png")).unwrap()),
        (256, 256)
    );
    assert!(alankar(&["build", "ref.toml", "-o", "ref.obj"], &s.0)
        .status
        .success());
    let out = alankar(
        &[
            "render",
            "ref.obj",
            "--png",
            "t.png",
            "--size",
            "128",
            "--turntable",
            "6",
            "--view",
            "0,25",
        ],
        &s.0,
    );
    succeeded(&out);
    assert_eq!(
        png_size(&std::fs::read(s.path("t.png")).unwrap()),
        (3 * 128, 2 * 128)
    );
    for bad in [
        vec!["render", "ref.obj", "--png", "x.png", "--view", "sideways"],
        vec!["render", "ref.obj", "--png", "x.png", "--size", "5"],
        vec!["render", "ref.obj", "--png", "x.jpg"],
        vec!["render", "ref.obj", "--png", "x.png", "--metal", "brass"],
        vec![
            "build",
            "ref.toml",
            "-o",
            "x.stl",
            "--preview",
            "x.png",
            "--view",
            "1,2,3",
        ],
    ] {
        let out = alankar(&bad, &s.0);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
    }
    assert_eq!(s.files(), ["a.png", "ref.obj", "ref.toml", "t.png"]);
}

#[test]
fn gallery_makes_distinct_valid_variations_the_same_for_the_same_seed() {
    let s = Scratch::new("gallery");
    std::fs::write(s.path("ref.toml"), REFERENCE).unwrap();
    let run = |dir: &str, seed: &str, threads: &str| {
        let out = Command::new(env!("CARGO_BIN_EXE_alankar"))
            .args([
                "gallery", "ref.toml", "--count", "6", "--seed", seed, "--out", dir, "--size",
                "128",
            ])
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(&s.0)
            .output()
            .unwrap();
        succeeded(&out);
        let index: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(s.path(dir).join("ref-gallery.json")).unwrap(),
        )
        .unwrap();
        let texts: Vec<String> = (1..=6)
            .map(|k| std::fs::read_to_string(s.path(dir).join(format!("ref-{k:02}.toml"))).unwrap())
            .collect();
        (index, texts)
    };
    let (a, ta) = run("a", "3", "2");
    let (b, tb) = run("b", "3", "1");
    let (_, tc) = run("c", "4", "2");
    assert_eq!(ta, tb, "the same seed on one thread or two");
    assert_ne!(ta, tc, "another seed");
    assert_eq!(a["variations"], b["variations"]);
    let shapes: std::collections::HashSet<String> = a["variations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| {
            assert_eq!(v["valid"], true);
            format!("{} {}", v["triangles"], v["volume_mm3"])
        })
        .collect();
    assert_eq!(shapes.len(), 6, "no two alike");
    // Each is a design that builds again to its solid, and its STL checks.
    for k in 1..=6 {
        let toml = format!("a/ref-{k:02}.toml");
        let out = alankar(&["build", &toml, "-o", "again.stl"], &s.0);
        succeeded(&out);
        let out = alankar(&["check", &format!("a/ref-{k:02}.stl")], &s.0);
        assert_eq!(out.status.code(), Some(0));
        assert_eq!(
            png_size(&std::fs::read(s.path(&format!("a/ref-{k:02}.png"))).unwrap()),
            (128, 128)
        );
    }
    assert_eq!(
        png_size(&std::fs::read(s.path("a/ref-gallery.png")).unwrap()).0,
        3 * 64
    );
    // A directory with something in it is refused, untouched.
    let out = alankar(&["gallery", "ref.toml", "--count", "2", "--out", "a"], &s.0);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not an empty directory"));
    assert_eq!(
        alankar(&["gallery", "ref.toml", "--count", "0", "--out", "z"], &s.0)
            .status
            .code(),
        Some(2)
    );
    assert!(!s.path("z").exists());
}

#[test]
fn an_assembly_builds_into_a_3mf_of_its_parts_with_its_report_and_bill() {
    let s = Scratch::new("assembly");
    let chain = include_str!("../designs/assemblies/pajeb-chain.toml");
    std::fs::write(s.path("chain.toml"), chain).unwrap();
    let out = alankar(
        &[
            "build",
            "chain.toml",
            "--report",
            "r.json",
            "--parts",
            "parts",
        ],
        &s.0,
    );
    succeeded(&out);
    // An assembly's file is a 3MF unless asked otherwise: its parts as objects.
    assert_eq!(s.files(), ["chain.3mf", "chain.toml", "parts", "r.json"]);
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(s.path("r.json")).unwrap()).unwrap();
    assert_eq!(report["parts"], 66);
    assert_eq!(report["bill"][0]["count"], 66);
    assert_eq!(report["linked"], true);
    assert!(report["least_gap_mm"].as_f64().unwrap() >= 0.25);
    let bill: serde_json::Value =
        serde_json::from_slice(&std::fs::read(s.path("parts/bill.json")).unwrap()).unwrap();
    assert_eq!(bill["parts"][0]["count"], 66);
    assert_eq!(bill["parts"][0]["file"], "part-1.stl");
    let mut f = std::fs::File::open(s.path("parts/part-1.stl")).unwrap();
    let link = stl_io::read_stl(&mut f).unwrap();
    assert_eq!(
        link.faces.len() as u64,
        report["bill"][0]["triangles"].as_u64().unwrap()
    );
    // A bad assembly is refused as a bad design is, naming the key; nothing written.
    let tight = chain.replace("[4.0, 2.4]", "[2.0, 1.2]");
    let err = refused("assembly-tight", &tight);
    assert!(
        err.contains("chain[0].inner_mm = [2, 1.2]: at least [2.35, 1.3] mm"),
        "{err}"
    );
    // --parts is for an assembly.
    std::fs::write(s.path("ref.toml"), REFERENCE).unwrap();
    let out = alankar(
        &["build", "ref.toml", "-o", "ref.stl", "--parts", "p"],
        &s.0,
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--parts is for an assembly file"));
    assert!(!s.path("ref.stl").exists() && !s.path("p").exists());
}
