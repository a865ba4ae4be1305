//! Sketch solving: the 204-constraint truss and the four library sketches, each parsed
//! and solved from its drawn positions (solve + rank analysis), timed over repeated runs.
//! `cargo bench --bench sketch` prints the figures; nothing here asserts a time.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use alankar::sketch::{self, Sketch};

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let runs = if quick { 5 } else { 30 };
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/sketches");
    let truss = std::fs::read_to_string(dir.join("stress-truss.toml")).expect("bundled sketch");
    let mut cases: Vec<(String, String)> = vec![("stress-truss".into(), truss)];
    for (name, text) in sketch::LIBRARY {
        cases.push((format!("library {name}"), text.to_string()));
    }
    println!("sketch solves, {runs} runs each");
    println!(
        "{:<26} {:>11} {:>9} {:>9} {:>9} {:>10} {:>6}",
        "sketch", "equations", "min ms", "median", "max", "residual", "iters"
    );
    for (name, text) in &cases {
        let mut times = Vec::with_capacity(runs);
        let mut last = None;
        for _ in 0..runs {
            let t = Instant::now();
            let s = Sketch::parse(text, name).expect("bundled sketch parses");
            let solved = s.solve(&BTreeMap::new()).expect("bundled sketch solves");
            times.push(t.elapsed().as_secs_f64() * 1e3);
            last = Some((s, solved));
        }
        let (_, solved) = last.expect("at least one run");
        times.sort_by(f64::total_cmp);
        let constraints = solved.report.equations;
        println!(
            "{:<26} {:>11} {:>9.2} {:>9.2} {:>9.2} {:>10.1e} {:>6}",
            name,
            constraints,
            times[0],
            times[times.len() / 2],
            times[times.len() - 1],
            solved.report.residual,
            solved.report.iterations
        );
    }
}
