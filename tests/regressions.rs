//! Numbered regressions (issue 10): every design in `tests/regressions/` once broke the
//! build (a panic, an internal failure, an invalid solid) — found by the property tests
//! or the fuzzers, and fixed. Each file says what it broke and what it must give now:
//! `# expect = "valid"` (a valid one-shell solid) or `# expect = "refused"` (a design
//! error), checked here through the library as the CLI and the studio call it.

#![allow(clippy::unwrap_used)]

use std::path::Path;

use alankar::{design, pipeline};

#[path = "fingerprint.rs"]
mod fingerprint;

fn expected(text: &str) -> &str {
    text.lines()
        .find_map(|l| l.strip_prefix("# expect = "))
        .map(|v| v.trim().trim_matches('"'))
        .unwrap_or_else(|| panic!("no `# expect = ` line"))
}

/// A regression's build through the library as the CLI and the studio call it: the
/// solid, or the error's words (`refused: …` for a design error, `INTERNAL: …` for any
/// other); `Err` where it panicked.
type Outcome = std::thread::Result<Result<pipeline::Built, String>>;

fn outcome(name: &str, text: &str) -> Outcome {
    std::panic::catch_unwind(|| {
        design::parse(text, name)
            .map_err(|e| e.to_string())
            .and_then(|d| {
                pipeline::build(&d)
                    .map_err(|e| (e.to_string(), e))
                    .map_err(|(m, e)| match e {
                        pipeline::BuildError::Design(_) => format!("refused: {m}"),
                        _ => format!("INTERNAL: {m}"),
                    })
            })
    })
}

#[test]
fn every_numbered_regression_gives_what_it_should() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/regressions");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty());
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for (k, name) in names.iter().enumerate() {
        // Numbered from 001, in order, none missing.
        assert!(
            name.starts_with(&format!("{:03}-", k + 1)),
            "{name} out of sequence"
        );
    }
    let texts: Vec<String> = files
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect();
    // Built on as many threads as the machine has cores, each taking the next file (the
    // builds are independent); checked in order.
    let outcomes: Vec<std::sync::Mutex<Option<Outcome>>> =
        files.iter().map(|_| std::sync::Mutex::new(None)).collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get());
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let (Some(name), Some(text)) = (names.get(k), texts.get(k)) else {
                    break;
                };
                *outcomes[k].lock().unwrap() = Some(outcome(name, text));
            });
        }
    });
    let mut prints = Vec::new();
    for ((name, text), outcome) in names.iter().zip(&texts).zip(outcomes) {
        let want = expected(text);
        let outcome = outcome.into_inner().unwrap().expect("built");
        let outcome = outcome.unwrap_or_else(|_| panic!("{name}: panicked"));
        let file = format!("tests/regressions/{name}");
        match (want, outcome) {
            ("valid", Ok(b)) => {
                let c = alankar::check::check(&b.mesh.as_written());
                assert!(c.is_valid() && c.shells == 1, "{name}: {}", c.problems());
                let print = fingerprint::Print::Solid(b.report.triangles, b.report.volume_mm3);
                prints.push((file, print));
            }
            ("refused", Err(m)) => {
                assert!(!m.contains("INTERNAL"), "{name}: {m}");
                prints.push((file, fingerprint::Print::Refused));
            }
            (w, o) => panic!(
                "{name}: expected {w}, got {:?}",
                o.map(|b| b.report.triangles)
            ),
        }
    }
    fingerprint::compare("tests/regressions/", &prints);
}
