//! What every bundled design and every numbered regression builds into, kept in
//! `tests/fingerprints.tsv`: its triangles and volume, or that it is refused. A change
//! meant to leave behaviour as it was (a restructuring) must leave these as they were:
//! the same triangles and the volume to 1e-9 relative. A change meant to alter them
//! rewrites the file with `ALANKAR_FINGERPRINTS=write cargo test --release --test designs
//! --test regressions`, and the diff shows what moved.
//!
//! Included by the tests that build them (`#[path = "fingerprint.rs"] mod fingerprint;`).

#![allow(dead_code)]

use std::path::Path;

/// What a file built into.
#[derive(Clone, Debug, PartialEq)]
pub enum Print {
    /// A solid of so many triangles and this volume, mm³.
    Solid(usize, f64),
    /// Refused as a design error.
    Refused,
}

impl Print {
    fn line(&self, file: &str) -> String {
        match self {
            Print::Solid(t, v) => format!("{file}\t{t}\t{v:.12e}"),
            Print::Refused => format!("{file}\trefused"),
        }
    }

    fn parse(fields: &[&str]) -> Option<Print> {
        match fields {
            ["refused"] => Some(Print::Refused),
            [t, v] => Some(Print::Solid(t.parse().ok()?, v.parse().ok()?)),
            _ => None,
        }
    }

    fn same(&self, other: &Print) -> bool {
        match (self, other) {
            (Print::Solid(t, v), Print::Solid(u, w)) => t == u && (v - w).abs() <= 1e-9 * v.abs(),
            (Print::Refused, Print::Refused) => true,
            _ => false,
        }
    }
}

fn table() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fingerprints.tsv")
}

/// Compares `got` (file, print) with the table's rows for files under `prefix`, or, with
/// `ALANKAR_FINGERPRINTS=write`, puts them in the table in place of those rows.
pub fn compare(prefix: &str, got: &[(String, Print)]) {
    let text = std::fs::read_to_string(table()).unwrap_or_default();
    let kept: Vec<(String, Print)> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .filter_map(|l| {
            let fields: Vec<&str> = l.split('\t').collect();
            Some((fields[0].to_string(), Print::parse(&fields[1..])?))
        })
        .collect();
    if std::env::var("ALANKAR_FINGERPRINTS").as_deref() == Ok("write") {
        let mut rows: Vec<(String, Print)> = kept
            .into_iter()
            .filter(|(f, _)| !f.starts_with(prefix))
            .chain(got.iter().cloned())
            .collect();
        rows.sort_by(|a, b| a.0.cmp(&b.0));
        let mut out = String::from(
            "# file\ttriangles\tvolume_mm3 (or \"refused\"): see tests/fingerprint.rs\n",
        );
        for (f, p) in &rows {
            out.push_str(&p.line(f));
            out.push('\n');
        }
        std::fs::write(table(), out).expect("writing tests/fingerprints.tsv");
        return;
    }
    let mut wrong = Vec::new();
    for (file, print) in got {
        match kept.iter().find(|(f, _)| f == file) {
            None => wrong.push(format!(
                "{file}: not in tests/fingerprints.tsv (now {print:?})"
            )),
            Some((_, want)) if !want.same(print) => {
                wrong.push(format!("{file}: was {want:?}, now {print:?}"))
            }
            _ => {}
        }
    }
    for (file, _) in kept.iter().filter(|(f, _)| f.starts_with(prefix)) {
        if !got.iter().any(|(f, _)| f == file) {
            wrong.push(format!("{file}: in tests/fingerprints.tsv but not built"));
        }
    }
    assert!(
        wrong.is_empty(),
        "what these build into changed (rewrite tests/fingerprints.tsv with ALANKAR_FINGERPRINTS=write if meant):\n{}",
        wrong.join("\n")
    );
}
