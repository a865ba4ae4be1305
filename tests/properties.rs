//! Property tests over generated designs (issue 10): every piece kind, every unit, grid
//! and bubble layouts, every operation, sizes across their ranges. The result is a valid
//! solid whose volume moves the way the operation says, or an input error naming a key —
//! never a panic, never an internal failure. Cases: PROPTEST_CASES (default 12; CI runs
//! 200; 3000 run clean by hand). What it found is kept in `tests/regressions/`.
//!
//! With PROPERTY_MESHES=DIR, every solid made is written there as `case-N.stl` with its
//! design beside it, for `scripts/check-property-meshes.py` to compare `alankar check`
//! with trimesh (CI does).

#![allow(clippy::unwrap_used)]

use alankar::{design, pipeline, units};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

#[derive(Debug, Clone)]
struct Case {
    piece: String,
    unit: &'static str,
    size: f64,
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
        (4u32..=12, 3.0f64..8.0).prop_map(|(s, w)| {
            format!("kind = \"ring\"\nsize = \"US {s}\"\nwidth_mm = {w:.1}\nthickness_mm = 1.6\n")
        }),
        (15.0f64..40.0, 0.0f64..3.0).prop_map(|(d, dome)| {
            format!("kind = \"pendant\"\noutline = {{ name = \"circle\", size_mm = {d:.1} }}\nthickness_mm = 1.2\ndome_mm = {dome:.1}\nbail_mm = 2.5\n")
        }),
    ]
}

fn case() -> impl Strategy<Value = Case> {
    let names: Vec<&'static str> = units::LIBRARY.iter().map(|d| d.name).collect();
    (
        piece(),
        proptest::sample::select(names),
        0.8f64..5.0,
        prop_oneof![
            (4u32..40, 1u32..4)
                .prop_map(|(a, c)| format!("layout = \"grid\"\naround = {a}\nacross = {c}\n")),
            (1.5f64..6.0).prop_map(|s| format!("layout = \"bubbles\"\nspacing_mm = {s:.2}\n")),
        ],
        prop_oneof![
            (0.15f64..0.8).prop_map(|h| format!("operation = \"emboss\"\nheight_mm = {h:.2}\n")),
            (0.15f64..0.6).prop_map(|d| format!("operation = \"engrave\"\ndepth_mm = {d:.2}\n")),
            Just("operation = \"pierce\"\n".to_string()),
        ],
        prop_oneof![
            Just(String::new()),
            (0.003f64..0.05).prop_map(|t| format!("\n[build]\ntolerance_mm = {t:.4}\n")),
        ],
    )
        .prop_map(|(piece, unit, size, layout, operation, build)| Case {
            piece,
            unit,
            size,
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
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha));
    let result = runner.run(&case(), |c| {
        let text = format!(
            "[piece]\n{}metal = \"22k\"\n\n[[pattern]]\nunit = {{ name = \"{}\", size_mm = {:.2} }}\n{}{}off_edge = \"drop\"\n{}",
            c.piece, c.unit, c.size, c.layout, c.operation, c.build
        );
        let plain = format!("[piece]\n{}metal = \"22k\"\n{}", c.piece, c.build);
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
                    let base = pipeline::build(&design::parse(&plain, "plain.toml").unwrap()).unwrap();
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
        match outcome {
            Ok(Ok(_)) => Ok(()),
            Ok(Err(why)) => Err(TestCaseError::fail(format!("{why}\n{text}"))),
            Err(_) => Err(TestCaseError::fail(format!("a panic\n{text}"))),
        }
    });
    if let Err(e) = result {
        panic!("{e}");
    }
}
