//! Property tests over generated designs (issue 10): every piece kind, every unit, grid
//! and bubble layouts, every operation, sizes across their ranges. The result is a valid
//! solid whose volume moves the way the operation says, or an input error naming a key —
//! never a panic, never an internal failure. Cases: PROPTEST_CASES (default 12; CI runs
//! 200; 1000 by hand, with PROPERTY_KEEP_GOING). What it found is kept in
//! `tests/regressions/`.
//!
//! With PROPERTY_MESHES=DIR, every solid made is written there as `case-N.stl` with its
//! design beside it, for `scripts/check-property-meshes.py` to compare `alankar check`
//! with trimesh (CI does). Each case's outcome and time go to `log.txt` there. With
//! PROPERTY_KEEP_GOING=1 as well, a failing case is written as `failed-N.toml` (its reason
//! at the top) and the stream goes on; the test fails at the end if any case failed.

#![allow(clippy::unwrap_used)]

use alankar::{design, pipeline, units};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

#[derive(Debug, Clone)]
struct Case {
    piece: String,
    cluster: String,
    motif: String,
    layout: String,
    operation: String,
    build: String,
}

fn piece() -> impl Strategy<Value = String> {
    prop_oneof![
        (0u32..=14, 6.0f64..20.0, 1.0f64..3.0).prop_map(|(s, w, t)| {
            let size = if s < 14 { format!("2-{s}") } else { "3-0".into() };
            format!("kind = \"bangle\"\nsize = \"{size}\"\nwidth_mm = {w:.1}\nthickness_mm = {t:.1}\n")
        }),
        (55.0f64..75.0, 10.0f64..25.0, 2.0f64..6.0).prop_map(|(d, w, t)| {
            format!("kind = \"kada\"\ninner_diameter_mm = {d:.1}\nwidth_mm = {w:.1}\nthickness_mm = {t:.1}\n")
        }),
        (4u32..=12, 3.0f64..8.0).prop_map(|(s, w)| {
            format!("kind = \"ring\"\nsize = \"US {s}\"\nwidth_mm = {w:.1}\nthickness_mm = 1.6\n")
        }),
        (15.0f64..40.0, 0.0f64..3.0).prop_map(|(d, dome)| {
            format!("kind = \"pendant\"\noutline = {{ name = \"circle\", size_mm = {d:.1} }}\nthickness_mm = 1.2\ndome_mm = {dome:.1}\nbail_mm = 2.5\n")
        }),
        (proptest::sample::select(vec!["bund", "heart", "kamal", "chand"]), 15.0f64..30.0, 0.0f64..2.0)
            .prop_map(|(u, d, dome)| {
                format!("kind = \"tikka\"\noutline = {{ name = \"{u}\", size_mm = {d:.1} }}\nthickness_mm = 1.2\ndome_mm = {dome:.1}\nbail_mm = 2.5\n")
            }),
        (8.0f64..20.0, 0.5f64..1.0).prop_map(|(h, k)| {
            // A bell: the jhumka's profile scaled to `h` mm tall, its mouth `k` as wide.
            let pts = [(0.0, 1.0), (0.31, 0.93), (0.5, 0.71), (0.69, 0.36), (0.94, 0.07), (1.0, 0.0)];
            let profile: Vec<String> = pts
                .iter()
                .map(|(r, z)| format!("[{:.2}, {:.2}]", r * 0.57 * h * k, z * h))
                .collect();
            format!("kind = \"earring\"\nstyle = \"jhumka\"\nprofile_mm = [{}]\nthickness_mm = 1.0\nbail_mm = 2\n", profile.join(", "))
        }),
        (6.0f64..14.0, 0.0f64..1.2).prop_map(|(d, dome)| {
            format!("kind = \"earring\"\nstyle = \"stud\"\noutline = {{ name = \"circle\", size_mm = {d:.1} }}\nthickness_mm = 1.0\ndome_mm = {dome:.1}\n")
        }),
        (15.0f64..40.0, 8.0f64..20.0, 0.0f64..1.5).prop_map(|(w, h, dome)| {
            format!("kind = \"plate\"\nwidth_mm = {w:.1}\nheight_mm = {h:.1}\nthickness_mm = 1.2\ndome_mm = {dome:.1}\nbail_mm = 2\n")
        }),
        (8.0f64..16.0, 3.0f64..7.0).prop_map(|(h, r)| {
            let pts = [(0.0, 1.0), (0.39, 0.95), (0.55, 0.8), (0.58, 0.63), (0.77, 0.38), (0.95, 0.15), (1.0, 0.0)];
            let profile: Vec<String> =
                pts.iter().map(|(x, z)| format!("[{:.2}, {:.2}]", x * r, z * h)).collect();
            format!("kind = \"revolved\"\nprofile_mm = [{}]\nthickness_mm = 1\n", profile.join(", "))
        }),
        (20.0f64..50.0, 12.0f64..30.0, 0.0f64..8.0).prop_map(|(l, w, bend)| {
            // A panel bent round its length: 5 × 4 control points.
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
            format!("kind = \"nurbs\"\nthickness_mm = 1.3\ndegree = [3, 3]\ncontrol_mm = [{}]\n", rows.join(", "))
        }),
    ]
}

/// What the pattern repeats: a unit, or a cluster of units round a centre.
fn motif() -> impl Strategy<Value = (String, String)> {
    let names: Vec<&'static str> = units::LIBRARY.iter().map(|d| d.name).collect();
    prop_oneof![
        (proptest::sample::select(names.clone()), 0.8f64..5.0)
            .prop_map(|(u, s)| (String::new(), format!("unit = {{ name = \"{u}\", size_mm = {s:.2} }}\n"))),
        (
            proptest::sample::select(names.clone()),
            proptest::sample::select(names),
            3u32..10,
            0.5f64..3.0,
            0.5f64..2.5,
        )
            .prop_map(|(u, c, n, r, s)| {
                (
                    format!("[[cluster]]\nname = \"c\"\narrangement = \"circular\"\ncount = {n}\nradius_mm = {r:.2}\nunit = {{ name = \"{u}\", size_mm = {s:.2} }}\ncentre = {{ name = \"{c}\", size_mm = {:.2} }}\n\n", 0.6 * s),
                    "cluster = \"c\"\n".to_string(),
                )
            }),
    ]
}

fn case() -> impl Strategy<Value = Case> {
    (
        piece(),
        motif(),
        prop_oneof![
            (4u32..40, 1u32..4)
                .prop_map(|(a, c)| format!("layout = \"grid\"\naround = {a}\nacross = {c}\n")),
            (1.5f64..6.0).prop_map(|s| format!("layout = \"bubbles\"\nspacing_mm = {s:.2}\n")),
            (0.0f64..30.0, 0.0f64..15.0, 1u32..24, 0.0f64..10.0).prop_map(|(x, y, n, r)| {
                format!("layout = \"circular\"\ncentre_mm = [{x:.2}, {y:.2}]\ncount = {n}\nradius_mm = {r:.2}\n")
            }),
            (0.0f64..40.0, 0.0f64..15.0, 0.0f64..40.0, 0.0f64..15.0, 1u32..30).prop_map(
                |(a, b, c, d, n)| {
                    format!("layout = \"curve\"\ncurve = {{ kind = \"line\", from_mm = [{a:.2}, {b:.2}], to_mm = [{c:.2}, {d:.2}] }}\ncount = {n}\n")
                }
            ),
            (proptest::bool::ANY, 0.5f64..5.0, 1.5f64..6.0).prop_map(|(up, o, s)| {
                let edge = if up { "upper" } else { "lower" };
                format!("layout = \"curve\"\ncurve = {{ kind = \"border\", edge = \"{edge}\", offset_mm = {o:.2} }}\nspacing_mm = {s:.2}\n")
            }),
        ],
        prop_oneof![
            (0.15f64..0.8).prop_map(|h| format!("operation = \"emboss\"\nheight_mm = {h:.2}\n")),
            (0.15f64..0.6).prop_map(|d| format!("operation = \"engrave\"\ndepth_mm = {d:.2}\n")),
            (0.15f64..0.6, 2.0f64..15.0).prop_map(|(h, t)| {
                format!("operation = \"emboss\"\nheight_mm = {h:.2}\ntaper_deg = {t:.1}\n")
            }),
            Just("operation = \"pierce\"\n".to_string()),
        ],
        prop_oneof![
            Just(String::new()),
            (0.003f64..0.05).prop_map(|t| format!("\n[build]\ntolerance_mm = {t:.4}\n")),
        ],
    )
        .prop_map(|(piece, (cluster, motif), layout, operation, build)| Case {
            piece,
            cluster,
            motif,
            layout,
            operation,
            build,
        })
}

#[test]
fn every_generated_design_gives_a_valid_solid_or_an_input_error() {
    let cases: u32 = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(12);
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let meshes = std::env::var_os("PROPERTY_MESHES").map(std::path::PathBuf::from);
    if let Some(d) = &meshes {
        std::fs::create_dir_all(d).unwrap();
    }
    let made = std::sync::atomic::AtomicUsize::new(0);
    let keep_going = meshes.is_some() && std::env::var_os("PROPERTY_KEEP_GOING").is_some();
    let failed = std::sync::atomic::AtomicUsize::new(0);
    let seen = std::sync::atomic::AtomicUsize::new(0);
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha));
    let result = runner.run(&case(), |c| {
        let text = format!(
            "[piece]\n{}metal = \"22k\"\n\n{}[[pattern]]\n{}{}{}off_edge = \"drop\"\n{}",
            c.piece, c.cluster, c.motif, c.layout, c.operation, c.build
        );
        let plain = format!("[piece]\n{}metal = \"22k\"\n{}", c.piece, c.build);
        // The case being built, for one that takes long.
        if let Some(d) = &meshes {
            std::fs::write(d.join("running.toml"), &text).unwrap();
        }
        let started = std::time::Instant::now();
        let outcome = std::panic::catch_unwind(|| {
            let d = match design::parse(&text, "case.toml") {
                Ok(d) => d,
                Err(e) => return Ok(format!("input error: {e}")),
            };
            match pipeline::build(&d) {
                Ok(b) => {
                    if !b.report.checks.is_valid() || b.report.checks.shells != 1 {
                        return Err(format!("an invalid solid was handed out: {}", b.report.checks.problems()));
                    }
                    if let Some(dir) = &meshes {
                        let k = made.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let stl = dir.join(format!("case-{k:03}.stl"));
                        let meta = alankar::export::Meta::new("case", "22k", "");
                        alankar::export::write_solid(&stl, alankar::export::Format::Stl, &b.mesh, &b.report.checks, &meta).unwrap();
                        std::fs::write(stl.with_extension("toml"), &text).unwrap();
                        std::fs::write(stl.with_extension("json"), format!("{{\"volume_mm3\": {}}}", b.report.volume_mm3)).unwrap();
                    }
                    // The plain piece made the same way (a band's face is faceted apart
                    // from the kernel's base).
                    let plain = design::parse(&plain, "plain.toml").unwrap();
                    let base = match b.report.construction {
                        pipeline::Construction::Face => pipeline::build(&plain),
                        pipeline::Construction::Booleans => pipeline::build_by_booleans(&plain),
                    }
                    .unwrap();
                    let (v, v0) = (b.report.volume_mm3, base.report.volume_mm3);
                    let placed = b.report.features.placed;
                    let ok = if placed == 0 {
                        (v - v0).abs() < 1e-6 * v0
                    } else if c.operation.contains("emboss") {
                        v > v0
                    } else {
                        v < v0
                    };
                    if ok {
                        Ok(format!("{placed} motifs, {v:.1} mm³ (plain {v0:.1})"))
                    } else {
                        Err(format!("volume {v} against the plain piece's {v0} does not follow the operation"))
                    }
                }
                Err(pipeline::BuildError::Design(m)) => Ok(format!("refused: {m}")),
                Err(e) => Err(format!("internal failure: {e}")),
            }
        });
        let outcome = match outcome {
            Ok(r) => r,
            Err(_) => Err("a panic".to_string()),
        };
        if let Some(d) = &meshes {
            let n = seen.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let said = match &outcome {
                Ok(s) | Err(s) => s.lines().next().unwrap_or("").chars().take(160).collect::<String>(),
            };
            let mark = if outcome.is_ok() { "ok" } else { "FAILED" };
            let line = format!("{n:04} {:7.1} s {mark}: {said}\n", started.elapsed().as_secs_f64());
            use std::io::Write;
            let mut log = std::fs::OpenOptions::new().create(true).append(true).open(d.join("log.txt")).unwrap();
            log.write_all(line.as_bytes()).unwrap();
            if let (Err(why), true) = (&outcome, keep_going) {
                let k = failed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let head: String = why.lines().map(|l| format!("# {l}\n")).collect();
                std::fs::write(d.join(format!("failed-{k:03}.toml")), format!("{head}{text}")).unwrap();
                return Ok(());
            }
        }
        outcome.map(|_| ()).map_err(|why| TestCaseError::fail(format!("{why}\n{text}")))
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let failed = failed.into_inner();
    assert_eq!(
        failed, 0,
        "{failed} generated designs failed; see failed-*.toml in PROPERTY_MESHES"
    );
}
