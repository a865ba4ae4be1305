//! Numerical edge cases (issue 10): motifs touching, exactly coincident or tangent to one
//! another and to the piece's edges, motifs larger than the piece, zero-height features,
//! sizes at the ends of each range. Each gives a valid one-shell solid or a clear design
//! error naming its key — never a panic or an internal failure — and where the answer is
//! known (coincident copies, tangency against a hair's overlap) the volume says so.
//! `cargo test --release --test edges -- --nocapture` prints the table.

#![allow(clippy::unwrap_used)]

use alankar::{design, pipeline};

/// What a case gave.
#[derive(Debug)]
enum Got {
    Valid { volume: f64, motifs: usize },
    Refused(String),
}

fn run(text: &str) -> Got {
    let outcome = std::panic::catch_unwind(|| {
        let d = match design::parse(text, "edge.toml") {
            Ok(d) => d,
            Err(e) => return Ok(Got::Refused(e.to_string())),
        };
        match pipeline::build(&d) {
            Ok(b) => {
                let c = alankar::check::check(&b.mesh.as_written());
                if c.is_valid() && c.shells == 1 {
                    Ok(Got::Valid {
                        volume: b.report.volume_mm3,
                        motifs: b.report.features.placed,
                    })
                } else {
                    Err(format!("an invalid solid was handed out: {}", c.problems()))
                }
            }
            Err(pipeline::BuildError::Design(m)) => Ok(Got::Refused(m)),
            Err(e) => Err(format!("internal failure: {e}")),
        }
    });
    match outcome {
        Ok(Ok(g)) => g,
        Ok(Err(why)) => panic!("{why}\n{text}"),
        Err(_) => panic!("a panic\n{text}"),
    }
}

const BAND: &str =
    "[piece]\nkind = \"bangle\"\ninner_diameter_mm = 60\nwidth_mm = 12\nthickness_mm = 1.6\n";

fn pattern(unit: &str, size: f64, layout: &str, op: &str) -> String {
    format!("\n[[pattern]]\nunit = {{ name = \"{unit}\", size_mm = {size} }}\n{layout}\n{op}\n")
}

/// `BAND` with one pattern of `unit` (see [`pattern`]).
fn on_band(unit: &str, size: f64, layout: &str, op: &str) -> String {
    format!("{BAND}{}", pattern(unit, size, layout, op))
}

/// The pitch round the band's outer face (r = 31.6 mm) for `n` copies.
fn pitch(n: u32) -> f64 {
    std::f64::consts::TAU * 31.6 / n as f64
}

fn row(name: &str, got: &Got) {
    match got {
        Got::Valid { volume, motifs } => {
            println!("| {name} | valid solid, one shell: {motifs} motifs, {volume:.3} mm³ |")
        }
        Got::Refused(m) => println!("| {name} | refused: {m} |"),
    }
}

fn valid(name: &str, text: &str) -> (f64, usize) {
    let got = run(text);
    row(name, &got);
    match got {
        Got::Valid { volume, motifs } => (volume, motifs),
        Got::Refused(m) => panic!("{name}: refused: {m}"),
    }
}

fn refused(name: &str, text: &str, key: &str) {
    let got = run(text);
    row(name, &got);
    match got {
        Got::Refused(m) => assert!(m.contains(key), "{name}: {m} does not name {key}"),
        Got::Valid { .. } => panic!("{name}: built; expected an error naming {key}"),
    }
}

#[test]
fn touching_tangent_and_coincident_motifs() {
    let emboss = "operation = \"emboss\"\nheight_mm = 0.4";
    let grid = "layout = \"grid\"\naround = 40\nacross = 1";
    let plain = valid("plain band", BAND).0;
    let p = pitch(40);
    // Circles exactly tangent round the band, overlapping by 1 µm, and 1 µm apart.
    let (tangent, n) = valid(
        "40 circles exactly tangent",
        &on_band("circle", p, grid, emboss),
    );
    assert_eq!(n, 40);
    let (over, _) = valid(
        "40 circles overlapping by 1 µm",
        &on_band("circle", p + 1e-3, grid, emboss),
    );
    let (apart, _) = valid(
        "40 circles 1 µm apart",
        &on_band("circle", p - 1e-3, grid, emboss),
    );
    // A µm of size changes the relief by about its rim: far under 0.1%.
    for v in [over, apart] {
        assert!(
            ((v - plain) / (tangent - plain) - 1.0).abs() < 1e-3,
            "{v} against {tangent}"
        );
    }
    // Two identical patterns: the same solid as one.
    let one = pattern(
        "heart",
        3.0,
        "layout = \"grid\"\naround = 24\nacross = 2",
        emboss,
    );
    let (single, _) = valid("24 × 2 hearts", &format!("{BAND}{one}"));
    let (twice, m) = valid(
        "the same 24 × 2 hearts twice (coincident)",
        &format!("{BAND}{one}{one}"),
    );
    assert_eq!(m, 96);
    assert!(
        (twice - single).abs() < 1e-6 * single,
        "{twice} against {single}"
    );
    // Emboss and pierce of the same outlines at the same places: the pierce wins.
    let pierce = "operation = \"pierce\"";
    let (cut, _) = valid(
        "hearts pierced",
        &on_band(
            "heart",
            3.0,
            "layout = \"grid\"\naround = 24\nacross = 2",
            pierce,
        ),
    );
    let (both, _) = valid(
        "hearts embossed and pierced at the same places",
        &format!(
            "{BAND}{one}{}",
            pattern(
                "heart",
                3.0,
                "layout = \"grid\"\naround = 24\nacross = 2",
                pierce
            )
        ),
    );
    assert!((both - cut).abs() < 1e-3 * cut, "{both} against {cut}");
    // Other operations on the same outlines: the deeper cut, or the higher relief, wins.
    let hearts = "layout = \"grid\"\naround = 24\nacross = 2";
    let engrave = "operation = \"engrave\"\ndepth_mm = 0.3";
    let (engraved, _) = valid(
        "hearts engraved 0.3",
        &on_band("heart", 3.0, hearts, engrave),
    );
    let (v, _) = valid(
        "hearts engraved and pierced at the same places",
        &format!(
            "{BAND}{}{}",
            pattern("heart", 3.0, hearts, engrave),
            pattern("heart", 3.0, hearts, pierce)
        ),
    );
    assert!((v - cut).abs() < 1e-3 * cut, "{v} against {cut}");
    let (v, _) = valid(
        "hearts embossed 0.4 and engraved 0.3 at the same places",
        &format!("{BAND}{one}{}", pattern("heart", 3.0, hearts, engrave)),
    );
    assert!(
        (v - engraved).abs() < 1e-3 * engraved,
        "{v} against {engraved}"
    );
    let low = pattern(
        "heart",
        3.0,
        hearts,
        "operation = \"emboss\"\nheight_mm = 0.2",
    );
    let (v, _) = valid(
        "hearts embossed 0.4 and 0.2 at the same places",
        &format!("{BAND}{one}{low}"),
    );
    // The single heights are built on the band's face, the overlapping two by the
    // booleans: their facets differ, each within the tolerance (1e-3 of the volume).
    assert!((v - single).abs() < 1e-3 * single, "{v} against {single}");
    // Pierced circles tangent round the band: the band still holds together (they meet
    // at points), or the design is refused as falling apart; never an invalid solid.
    let got = run(&on_band("circle", p, grid, pierce));
    row("40 pierced circles exactly tangent", &got);
    // Pierced circles that overlap cut the band in two.
    refused(
        "40 pierced circles overlapping by 0.5 mm across the full width",
        &on_band(
            "circle",
            12.0,
            "layout = \"grid\"\naround = 17\nacross = 1",
            pierce,
        ),
        "falls apart",
    );
}

#[test]
fn motifs_at_and_past_the_piece_edges() {
    let emboss = "operation = \"emboss\"\nheight_mm = 0.4";
    let one = "layout = \"grid\"\naround = 12\nacross = 1";
    // A circle as wide as the band touches both edges.
    for off in ["error", "clip", "drop"] {
        let text = format!(
            "{BAND}{}off_edge = \"{off}\"\n",
            pattern("circle", 12.0, one, emboss)
        );
        let got = run(&text);
        row(
            &format!("circles exactly the band's width, off_edge = {off}"),
            &got,
        );
    }
    // Larger than the band.
    refused(
        "a 40 mm circle on a 12 mm band, off_edge = error",
        &format!(
            "{BAND}{}off_edge = \"error\"\n",
            pattern("circle", 40.0, one, emboss)
        ),
        "pattern[0]",
    );
    let (clipped, n) = valid(
        "a 40 mm circle on a 12 mm band, off_edge = clip",
        &format!(
            "{BAND}{}off_edge = \"clip\"\n",
            pattern("circle", 40.0, one, emboss)
        ),
    );
    assert!(n > 0 && clipped > valid("plain band", BAND).0);
    let got = run(&format!(
        "{BAND}{}off_edge = \"drop\"\n",
        pattern("circle", 40.0, one, emboss)
    ));
    row("a 40 mm circle on a 12 mm band, off_edge = drop", &got);
    if let Got::Valid { motifs, .. } = got {
        assert_eq!(motifs, 0);
    }
    // A motif whose copies cover the whole band (a continuous border).
    let border = format!(
        "{BAND}{}off_edge = \"clip\"\n",
        pattern(
            "circle",
            20.0,
            "layout = \"grid\"\naround = 40\nacross = 1",
            emboss
        )
    );
    valid(
        "40 overlapping 20 mm circles clipped: the band covered",
        &border,
    );
}

#[test]
fn zero_heights_and_sizes_at_the_ends_of_their_ranges() {
    let grid = "layout = \"grid\"\naround = 24\nacross = 1";
    refused(
        "emboss height 0",
        &on_band("heart", 3.0, grid, "operation = \"emboss\"\nheight_mm = 0"),
        "height_mm = 0",
    );
    refused(
        "engrave depth 0",
        &on_band("heart", 3.0, grid, "operation = \"engrave\"\ndepth_mm = 0"),
        "depth_mm = 0",
    );
    valid(
        "emboss height 0.01 mm (the least)",
        &on_band(
            "heart",
            3.0,
            grid,
            "operation = \"emboss\"\nheight_mm = 0.01",
        ),
    );
    valid(
        "engrave 1.5 mm into 1.6 (0.1 mm left)",
        &on_band(
            "heart",
            3.0,
            grid,
            "operation = \"engrave\"\ndepth_mm = 1.5",
        ),
    );
    refused(
        "engrave 1.55 mm into 1.6",
        &on_band(
            "heart",
            3.0,
            grid,
            "operation = \"engrave\"\ndepth_mm = 1.55",
        ),
        "depth_mm",
    );
    refused(
        "unit size 0.1 mm (least 0.2)",
        &on_band(
            "heart",
            0.1,
            grid,
            "operation = \"emboss\"\nheight_mm = 0.1",
        ),
        "size_mm = 0.1",
    );
    valid(
        "unit size 0.2 mm (the least)",
        &on_band(
            "circle",
            0.2,
            grid,
            "operation = \"emboss\"\nheight_mm = 0.1",
        ),
    );
    let piece = |d: f64, w: f64, t: f64| {
        format!("[piece]\nkind = \"bangle\"\ninner_diameter_mm = {d}\nwidth_mm = {w}\nthickness_mm = {t}\n")
    };
    for (d, w, t) in [
        (30.0, 1.0, 0.3),
        (120.0, 80.0, 10.0),
        (30.0, 80.0, 10.0),
        (120.0, 1.0, 0.3),
    ] {
        let text = piece(d, w, t);
        let got = run(&text);
        row(
            &format!("bangle bore {d} mm, width {w}, thickness {t} (range ends)"),
            &got,
        );
        if let Got::Valid { volume, .. } = got {
            // A rectangular-section band: π((r+t)² − r²) w, within the faceting.
            let r = d / 2.0;
            let exact = std::f64::consts::PI * ((r + t) * (r + t) - r * r) * w;
            assert!(
                (volume / exact - 1.0).abs() < 0.01,
                "{volume} against {exact}"
            );
        }
    }
    for (d, w, t) in [(29.0, 3.0, 1.0), (121.0, 3.0, 1.0)] {
        refused(
            &format!("bangle bore {d} mm (outside 30 to 120)"),
            &piece(d, w, t),
            "inner_diameter_mm",
        );
    }
    let ring = |s: &str, w: f64, t: f64| {
        format!("[piece]\nkind = \"ring\"\nsize = \"{s}\"\nwidth_mm = {w}\nthickness_mm = {t}\n")
    };
    for (s, w, t) in [
        ("US 3", 1.0, 0.3),
        ("US 13", 30.0, 5.0),
        ("US 3", 30.0, 5.0),
    ] {
        valid(
            &format!("ring {s}, width {w}, thickness {t} (range ends)"),
            &ring(s, w, t),
        );
    }
    // The chordal tolerance at both ends of its range.
    let tol = |t: f64| format!("{BAND}\n[build]\ntolerance_mm = {t}\n");
    valid("plain band at tolerance 0.5 mm (the coarsest)", &tol(0.5));
    let got = run(&tol(1e-4));
    row("plain band at tolerance 0.0001 mm (the finest)", &got);
    refused("tolerance 0", &tol(0.0), "build.tolerance_mm");
}
