//! Plausible designs (issue 24): what a jeweller would write, on every piece kind — sizes
//! a shop sells, motifs sized to the face they sit on, layouts that fill it as a jeweller
//! would lay them (a grid at a pitch of one and a half to two motifs, a circle of motifs
//! round a pendant's middle, bubbles of a few millimetres, a border along a band's edge),
//! every operation. Each design must build into a valid solid or be refused with a
//! message; the shares built and refused are printed per piece kind, with the refusals
//! grouped by cause.
//!
//! Cases: PLAUSIBLE_CASES (default 24; CI runs 200; 1000 by hand). The share built must
//! reach PLAUSIBLE_MIN_BUILT percent of all cases (default [`FLOOR`], issue 24's 95), and
//! no piece kind may have more refusals than could come by chance at that rate (under a
//! 5% chance: 3 of 16 fail, 2 pass); the 1000-case stream shows the share per kind.
//! Paths are taken from the workspace's root. With PLAUSIBLE_LOG=FILE each case's design and outcome are written there (and each
//! case's start and end, as they come, beside it in FILE.running). With
//! PLAUSIBLE_WRITE=DIR the designs are only written, for `scripts/plausible.py` to build
//! each with the command line, each bounded in time and memory (a case that would take
//! all the machine's memory stops there, not the whole stream).

#![allow(clippy::unwrap_used)]

use std::collections::BTreeMap;
use std::fmt::Write as _;

use alankar::{design, pipeline, units};

/// The share of plausible designs that must build on every piece kind, percent, unless
/// PLAUSIBLE_MIN_BUILT says otherwise.
const FLOOR: f64 = 95.0;

/// A small deterministic generator (SplitMix64), so a case is the same everywhere.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    fn f(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in lo..=hi.
    fn n(&mut self, lo: u32, hi: u32) -> u32 {
        lo + (self.next() % u64::from(hi - lo + 1)) as u32
    }
    fn pick<'a, T>(&mut self, of: &'a [T]) -> &'a T {
        &of[self.next() as usize % of.len()]
    }
    fn chance(&mut self, p: f64) -> bool {
        self.f(0.0, 1.0) < p
    }
}

/// The face a piece offers its ornament: how it is laid out.
enum Face {
    /// A band round an axis: its circumference and width, mm.
    Band { round_mm: f64, width_mm: f64 },
    /// A plate seen face on: its width and height, mm (a pendant's, tikka's, stud's),
    /// and how far its outline lies from its middle at the nearest (0 where the middle is
    /// off it, as in a crescent's hollow), filled in from the built design.
    Plate { w_mm: f64, h_mm: f64, inner_mm: f64 },
    /// A bell or a turned bead: round it at its widest, and down its side, mm.
    Bell { round_mm: f64, side_mm: f64 },
    /// A panel: its length and width, mm.
    Panel { l_mm: f64, w_mm: f64 },
}

/// A piece a shop would sell: its `[piece]` table, its kind's name, its face and its
/// thickness, mm.
fn piece(r: &mut Rng) -> (String, &'static str, Face, f64) {
    match r.n(0, 9) {
        0 => {
            let s = r.n(2, 10);
            let (w, t) = (r.f(6.0, 16.0), r.f(1.4, 2.6));
            let d = 25.4 * (2.0 + s as f64 / 16.0);
            (
                format!("kind = \"bangle\"\nsize = \"2-{s}\"\nwidth_mm = {w:.1}\nthickness_mm = {t:.1}\n"),
                "bangle",
                Face::Band { round_mm: std::f64::consts::PI * (d + 2.0 * t), width_mm: w },
                t,
            )
        }
        1 => {
            let (d, w, t) = (r.f(58.0, 70.0), r.f(10.0, 22.0), r.f(3.0, 6.0));
            (
                format!("kind = \"kada\"\ninner_diameter_mm = {d:.1}\nwidth_mm = {w:.1}\nthickness_mm = {t:.1}\n"),
                "kada",
                Face::Band { round_mm: std::f64::consts::PI * (d + 2.0 * t), width_mm: w },
                t,
            )
        }
        2 => {
            let (s, w) = (r.n(4, 12), r.f(4.0, 8.0));
            let d = 11.63 + 0.8128 * s as f64;
            (
                format!(
                    "kind = \"ring\"\nsize = \"US {s}\"\nwidth_mm = {w:.1}\nthickness_mm = 1.8\n"
                ),
                "ring",
                Face::Band {
                    round_mm: std::f64::consts::PI * (d + 3.6),
                    width_mm: w,
                },
                1.8,
            )
        }
        3 => {
            let (d, dome) = (r.f(18.0, 40.0), r.f(0.0, 0.1 * 40.0_f64.min(18.0)));
            (
                format!("kind = \"pendant\"\noutline = {{ name = \"circle\", size_mm = {d:.1} }}\nthickness_mm = 1.4\ndome_mm = {dome:.1}\nbail_mm = 3\n"),
                "pendant",
                Face::Plate { w_mm: d, h_mm: d, inner_mm: 0.0 },
                1.4,
            )
        }
        4 => {
            let u = *r.pick(&["bund", "heart", "kamal", "chand"]);
            let (d, dome) = (r.f(18.0, 30.0), r.f(0.0, 1.5));
            (
                format!("kind = \"tikka\"\noutline = {{ name = \"{u}\", size_mm = {d:.1} }}\nthickness_mm = 1.3\ndome_mm = {dome:.1}\nbail_mm = 2.5\n"),
                "tikka",
                Face::Plate { w_mm: 0.7 * d, h_mm: 0.7 * d, inner_mm: 0.0 },
                1.3,
            )
        }
        5 => {
            let (h, k) = (r.f(12.0, 20.0), r.f(0.7, 1.0));
            let pts = [
                (0.0, 1.0),
                (0.31, 0.93),
                (0.5, 0.71),
                (0.69, 0.36),
                (0.94, 0.07),
                (1.0, 0.0),
            ];
            let profile: Vec<String> = pts
                .iter()
                .map(|(x, z)| format!("[{:.2}, {:.2}]", x * 0.57 * h * k, z * h))
                .collect();
            let widest = 0.57 * h * k;
            (
                format!("kind = \"earring\"\nstyle = \"jhumka\"\nprofile_mm = [{}]\nthickness_mm = 1.0\nbail_mm = 2\n", profile.join(", ")),
                "jhumka",
                Face::Bell { round_mm: std::f64::consts::PI * widest, side_mm: 1.1 * h },
                1.0,
            )
        }
        6 => {
            let (d, dome) = (r.f(8.0, 14.0), r.f(0.0, 1.0));
            (
                format!("kind = \"earring\"\nstyle = \"stud\"\noutline = {{ name = \"circle\", size_mm = {d:.1} }}\nthickness_mm = 1.2\ndome_mm = {dome:.1}\n"),
                "stud",
                Face::Plate { w_mm: d, h_mm: d, inner_mm: 0.0 },
                1.2,
            )
        }
        7 => {
            let (w, h, dome) = (r.f(20.0, 40.0), r.f(10.0, 20.0), r.f(0.0, 1.2));
            (
                format!("kind = \"plate\"\nwidth_mm = {w:.1}\nheight_mm = {h:.1}\nthickness_mm = 1.3\ndome_mm = {dome:.1}\nbail_mm = 2\n"),
                "plate",
                Face::Plate { w_mm: w, h_mm: h, inner_mm: 0.0 },
                1.3,
            )
        }
        8 => {
            let (h, rad) = (r.f(10.0, 16.0), r.f(4.0, 7.0));
            let pts = [
                (0.0, 1.0),
                (0.39, 0.95),
                (0.55, 0.8),
                (0.58, 0.63),
                (0.77, 0.38),
                (0.95, 0.15),
                (1.0, 0.0),
            ];
            let profile: Vec<String> = pts
                .iter()
                .map(|(x, z)| format!("[{:.2}, {:.2}]", x * rad, z * h))
                .collect();
            (
                format!(
                    "kind = \"revolved\"\nprofile_mm = [{}]\nthickness_mm = 1.2\n",
                    profile.join(", ")
                ),
                "revolved",
                Face::Bell {
                    round_mm: std::f64::consts::TAU * rad,
                    side_mm: 1.2 * h,
                },
                1.2,
            )
        }
        _ => {
            let (l, w, bend) = (r.f(24.0, 50.0), r.f(14.0, 30.0), r.f(0.0, 8.0));
            let rows: Vec<String> = (0..5)
                .map(|i| {
                    let x = l * (i as f64 / 4.0 - 0.5);
                    let z = -bend * (x / (0.5 * l)).powi(2);
                    let row: Vec<String> = (0..4)
                        .map(|j| format!("[{x:.3}, {:.3}, {z:.3}]", w * (j as f64 / 3.0 - 0.5)))
                        .collect();
                    format!("[{}]", row.join(", "))
                })
                .collect();
            (
                format!(
                    "kind = \"nurbs\"\nthickness_mm = 1.4\ndegree = [3, 3]\ncontrol_mm = [{}]\n",
                    rows.join(", ")
                ),
                "nurbs",
                Face::Panel { l_mm: l, w_mm: w },
                1.4,
            )
        }
    }
}

/// How far a plate's outline lies from its middle at the nearest, mm; 0 where the
/// middle is off the plate.
fn inner(piece: &str) -> f64 {
    let d = design::parse(&format!("[piece]\n{piece}"), "plain.toml").unwrap();
    let (Some(outline), centre) = (d.piece.sheet_domain(), 0.5 * d.sheet().size) else {
        return 0.0;
    };
    let edge = |k: usize| (outline[k], outline[(k + 1) % outline.len()]);
    let mut inside = false;
    let mut nearest = f64::INFINITY;
    for k in 0..outline.len() {
        let (a, b) = edge(k);
        if (a.y > centre.y) != (b.y > centre.y)
            && centre.x < a.x + (centre.y - a.y) / (b.y - a.y) * (b.x - a.x)
        {
            inside = !inside;
        }
        let t = ((centre - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        nearest = nearest.min(centre.distance(a + t * (b - a)));
    }
    if inside {
        nearest
    } else {
        0.0
    }
}

/// A pattern for `face`: its unit or cluster and its layout, sized to the face.
fn pattern(r: &mut Rng, face: &Face, cluster: &mut String) -> String {
    let names: Vec<&'static str> = units::LIBRARY.iter().map(|d| d.name).collect();
    let unit = *r.pick(&names);
    // The face's short side: motifs a quarter to a half of it, within what a motif is.
    let short = match *face {
        Face::Band { width_mm, .. } => width_mm,
        Face::Plate { w_mm, h_mm, .. } => 0.5 * w_mm.min(h_mm),
        Face::Bell { side_mm, .. } => 0.5 * side_mm,
        Face::Panel { w_mm, .. } => 0.5 * w_mm,
    };
    // Bubbles (on a band one pattern in four, elsewhere one in three) fill a face with
    // many small motifs: a tenth to a quarter of it.
    let bubbly = r.chance(match face {
        Face::Band { .. } => 0.25,
        _ => 0.34,
    });
    let size = if bubbly {
        (short * r.f(0.12, 0.25)).clamp(1.0, 5.0)
    } else {
        (short * r.f(0.25, 0.5)).clamp(1.2, 8.0)
    };
    // A cluster one time in five: a rosette of petals round a centre, as big as a motif.
    let item = if r.chance(0.2) {
        let petal = 0.4 * size;
        *cluster = format!(
            "[[cluster]]\nname = \"c\"\narrangement = \"circular\"\ncount = {}\nradius_mm = {:.2}\nunit = {{ name = \"{unit}\", size_mm = {petal:.2} }}\ncentre = {{ name = \"circle\", size_mm = {:.2} }}\n\n",
            r.n(5, 8),
            0.3 * size,
            0.3 * size
        );
        "cluster = \"c\"\n".to_string()
    } else {
        format!("unit = {{ name = \"{unit}\", size_mm = {size:.2} }}\n")
    };
    let pitch = size * r.f(1.4, 2.0);
    let layout = match *face {
        _ if bubbly => format!(
            "layout = \"bubbles\"\nspacing_mm = {:.2}\n",
            size * r.f(1.2, 1.5)
        ),
        Face::Band { round_mm, width_mm } => match r.n(0, 2) {
            0 | 1 => {
                let across = ((width_mm / pitch).floor() as u32).clamp(1, 3);
                format!(
                    "layout = \"grid\"\naround = {}\nacross = {across}\n",
                    (round_mm / pitch).floor().max(3.0)
                )
            }
            _ => {
                let edge = *r.pick(&["upper", "lower"]);
                let offset = 0.5 * size + r.f(0.3, 0.8);
                if 2.0 * offset + 0.2 > width_mm {
                    format!(
                        "layout = \"grid\"\naround = {}\nacross = 1\n",
                        (round_mm / pitch).floor().max(3.0)
                    )
                } else {
                    format!("layout = \"curve\"\ncurve = {{ kind = \"border\", edge = \"{edge}\", offset_mm = {offset:.2} }}\nspacing_mm = {pitch:.2}\n")
                }
            }
        },
        Face::Plate {
            w_mm,
            h_mm,
            inner_mm,
        } => match r.n(0, 1) {
            // A circle of motifs round the middle, inside the outline as the jeweller
            // sees it (on a crescent, a grid instead).
            1 if inner_mm > 2.0 * size => {
                let radius = (inner_mm - 0.7 * size) * r.f(0.6, 0.9);
                let count = ((std::f64::consts::TAU * radius / pitch).floor() as u32).clamp(3, 24);
                format!("layout = \"circular\"\ncount = {count}\nradius_mm = {radius:.2}\n")
            }
            _ => format!(
                "layout = \"grid\"\naround = {}\nacross = {}\n",
                ((w_mm / pitch).floor() as u32).max(1),
                ((h_mm / pitch).floor() as u32).max(1)
            ),
        },
        Face::Bell { round_mm, side_mm } => format!(
            "layout = \"grid\"\naround = {}\nacross = {}\n",
            ((round_mm / pitch).floor() as u32).max(3),
            ((0.6 * side_mm / pitch).floor() as u32).clamp(1, 3)
        ),
        Face::Panel { l_mm, w_mm } => format!(
            "layout = \"grid\"\naround = {}\nacross = {}\n",
            ((l_mm / pitch).floor() as u32).max(1),
            ((w_mm / pitch).floor() as u32).max(1)
        ),
    };
    format!("{item}{layout}")
}

/// An operation a jeweller would ask of a piece `t` mm thick.
fn operation(r: &mut Rng, t: f64) -> String {
    match r.n(0, 6) {
        0..=2 => format!("operation = \"emboss\"\nheight_mm = {:.2}\n", r.f(0.2, 0.5)),
        3 => format!(
            "operation = \"emboss\"\nheight_mm = {:.2}\ntaper_deg = {:.0}\n",
            r.f(0.25, 0.5),
            r.f(5.0, 12.0)
        ),
        4 | 5 => format!(
            "operation = \"engrave\"\ndepth_mm = {:.2}\n",
            r.f(0.15, (0.3 * t).min(0.4))
        ),
        _ => "operation = \"pierce\"\n".to_string(),
    }
}

/// The cause of a refusal: its message with the numbers and quoted values taken out.
fn cause(message: &str) -> String {
    let mut out = String::new();
    let mut quoted = false;
    let mut last_hash = false;
    for ch in message.chars() {
        if ch == '"' {
            quoted = !quoted;
            if quoted {
                out.push_str("\"…\"");
            }
            continue;
        }
        if quoted {
            continue;
        }
        if ch.is_ascii_digit() || (ch == '.' && last_hash) {
            if !last_hash {
                out.push('#');
            }
            last_hash = true;
        } else {
            last_hash = false;
            out.push(ch);
        }
    }
    out.chars().take(150).collect()
}

#[test]
fn plausible_designs_build_on_every_piece_kind() {
    let cases: usize = std::env::var("PLAUSIBLE_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(24);
    let floor: f64 = std::env::var("PLAUSIBLE_MIN_BUILT")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(FLOOR);
    // Paths relative to the workspace (cargo runs the test in crates/cli).
    let path = |v: std::ffi::OsString| {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(v)
    };
    let log_to = std::env::var_os("PLAUSIBLE_LOG").map(path);
    let mut r = Rng(0x5EED_2026);
    let designs: Vec<(&'static str, String)> = (0..cases)
        .map(|_| {
            let (piece, kind, mut face, t) = piece(&mut r);
            if let Face::Plate { inner_mm, .. } = &mut face {
                *inner_mm = inner(&piece);
            }
            let mut cluster = String::new();
            let pattern = pattern(&mut r, &face, &mut cluster);
            let op = operation(&mut r, t);
            (
                kind,
                format!("[piece]\n{piece}metal = \"22k\"\n\n{cluster}[[pattern]]\n{pattern}{op}"),
            )
        })
        .collect();
    // PLAUSIBLE_WRITE=DIR: the designs written there (case-K-KIND.toml), not built, for
    // scripts/plausible.py to build each with the command line, bounded in time and memory.
    if let Some(dir) = std::env::var_os("PLAUSIBLE_WRITE").map(path) {
        std::fs::create_dir_all(&dir).unwrap();
        for (k, (kind, text)) in designs.iter().enumerate() {
            std::fs::write(dir.join(format!("case-{k:04}-{kind}.toml")), text).unwrap();
        }
        return;
    }
    use rayon::prelude::*;
    // Each case: built (Ok(None)), refused (Ok(Some(message))) or failed (Err).
    let outcomes: Vec<Result<Option<String>, String>> = designs
        .par_iter()
        .enumerate()
        .map(|(k, (kind, text))| {
            // Each case's start and end as it goes, for one that takes long or dies.
            let mark = |what: &str| {
                if let Some(p) = &log_to {
                    use std::io::Write;
                    let mut f = std::fs::OpenOptions::new()
                        .create(true)
                        .append(true)
                        .open(p.with_extension("running"))
                        .unwrap();
                    let _ = writeln!(f, "{k} {kind} {what}");
                }
            };
            mark("started");
            let started = std::time::Instant::now();
            let outcome = std::panic::catch_unwind(|| {
                let d = match design::parse(text, "plausible.toml") {
                    Ok(d) => d,
                    Err(e) => return Ok(Some(e.to_string())),
                };
                match pipeline::build(&d) {
                    Ok(b) if b.report.checks.is_valid() && b.report.checks.shells == 1 => Ok(None),
                    Ok(b) => Err(format!(
                        "an invalid solid was handed out: {}",
                        b.report.checks.problems()
                    )),
                    Err(pipeline::BuildError::Design(m)) => Ok(Some(m)),
                    Err(e) => Err(format!("internal failure: {e}")),
                }
            })
            .unwrap_or_else(|_| Err("a panic".into()));
            mark(&format!(
                "ended in {:.1} s",
                started.elapsed().as_secs_f64()
            ));
            outcome
        })
        .collect();
    let mut by_kind: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
    let mut causes: BTreeMap<String, (usize, &str)> = BTreeMap::new();
    let mut failures = Vec::new();
    let mut log = String::new();
    for ((kind, text), outcome) in designs.iter().zip(&outcomes) {
        let e = by_kind.entry(kind).or_default();
        e.1 += 1;
        let said = match outcome {
            Ok(None) => {
                e.0 += 1;
                "built".to_string()
            }
            Ok(Some(m)) => {
                let c = causes.entry(cause(m)).or_insert((0, kind));
                c.0 += 1;
                format!("refused: {m}")
            }
            Err(why) => {
                failures.push(format!("{why}\n{text}"));
                format!("FAILED: {why}")
            }
        };
        let _ = writeln!(log, "# {kind}: {said}\n{text}");
    }
    if let Some(p) = &log_to {
        std::fs::write(p, &log).unwrap();
    }
    let built: usize = by_kind.values().map(|v| v.0).sum();
    println!(
        "plausible designs: {built} of {cases} built ({:.1}%)",
        100.0 * built as f64 / cases as f64
    );
    for (kind, (b, n)) in &by_kind {
        println!(
            "  {kind:9} {b:4} of {n:4} built ({:5.1}%)",
            100.0 * *b as f64 / *n as f64
        );
    }
    let mut grouped: Vec<_> = causes.into_iter().collect();
    grouped.sort_by_key(|g| std::cmp::Reverse(g.1 .0));
    for (c, (n, kind)) in &grouped {
        println!("  refused {n:3}× (first on a {kind}): {c}");
    }
    assert!(
        failures.is_empty(),
        "{} failed:\n{}",
        failures.len(),
        failures.join("\n\n")
    );
    let share = 100.0 * built as f64 / cases as f64;
    assert!(
        share >= floor,
        "{built} of {cases} plausible designs built ({share:.1}%), under the floor of {floor}%"
    );
    // A kind's few cases (16 or so of CI's 200) cannot show 95% to a design: one refusal
    // is 94%. A kind fails where its refusals are too many to be chance at the floor's
    // rate (under a 5% chance of so many); the 1000-case stream measures each kind.
    let rate = 1.0 - floor / 100.0;
    for (kind, (b, n)) in &by_kind {
        let chance = at_least(n - b, *n, rate);
        assert!(
            chance >= 0.05,
            "{kind}: {b} of {n} plausible designs built ({:.1}%): {} refusals or more come by chance {:.1}% of the time at the floor of {floor}%",
            100.0 * *b as f64 / *n as f64,
            n - b,
            100.0 * chance
        );
    }
}

/// The chance of at least `k` of `n` independent events of chance `p` each.
fn at_least(k: usize, n: usize, p: f64) -> f64 {
    let mut term = (1.0 - p).powi(n as i32);
    let mut below = 0.0;
    for i in 0..k {
        below += term;
        term *= (n - i) as f64 / (i + 1) as f64 * p / (1.0 - p);
    }
    (1.0 - below).max(0.0)
}
