//! The reference bangle (2-6, 12 × 1.6 mm, 24 × 2 hearts 3 mm tall) embossed, engraved
//! and pierced, the Fig. 3 rosettes (432 motifs), the Fig. 4 bracelet and the 1,200-jau
//! rope: whole build (validated design → checked mesh → STL bytes), timed over
//! repeated runs. `cargo bench` prints the figures; nothing here asserts a time.

use std::path::Path;
use std::time::Instant;

use alankar::{design, export, pipeline};

fn main() {
    // `cargo bench -- --quick` (or ALANKAR_BENCH_RUNS) for fewer runs.
    let quick = std::env::args().any(|a| a == "--quick");
    let runs: usize = std::env::var("ALANKAR_BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(if quick { 3 } else { 15 });
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    println!(
        "reference bangle, {runs} runs each, {} threads",
        rayon::current_num_threads()
    );
    println!(
        "{:<30} {:>9} {:>9} {:>9} {:>10} {:>12}  stages (median ms)",
        "design", "min ms", "median", "max", "triangles", "volume mm³"
    );
    for name in [
        "bangle-plain.toml",
        "bangle-hearts.toml",
        "bangle-hearts-engraved.toml",
        "bangle-hearts-pierced.toml",
        "fig3-koyali-rosettes.toml",
        "fig4-bracelet.toml",
        "bangle-jau-lattice.toml",
    ] {
        let d = design::load(&dir.join(name)).expect("bundled design");
        let mut times = Vec::with_capacity(runs);
        let mut last = None;
        let mut stages = Vec::new();
        for _ in 0..runs {
            let t = Instant::now();
            let built = pipeline::build(&d).expect("reference builds");
            let mut bytes = Vec::with_capacity(built.mesh.triangles.len() * 50 + 84);
            export::write_stl(&mut bytes, &built.mesh).expect("in memory");
            times.push(t.elapsed().as_secs_f64() * 1e3);
            stages.push(built.report.timings_ms.clone());
            last = Some(built);
        }
        let built = last.expect("at least one run");
        let mut sorted = times.clone();
        sorted.sort_by(f64::total_cmp);
        let median = |f: &dyn Fn(&alankar::report::Timings) -> f64| {
            let mut v: Vec<f64> = stages.iter().map(f).collect();
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        println!(
            "{:<30} {:>9.1} {:>9.1} {:>9.1} {:>10} {:>12.2}  union2d {:.1} relief {:.1} boolean {:.1} check {:.1}",
            name,
            sorted[0],
            sorted[sorted.len() / 2],
            sorted[sorted.len() - 1],
            built.report.triangles,
            built.report.volume_mm3,
            median(&|t| t.union_2d_ms),
            median(&|t| t.relief_ms),
            median(&|t| t.boolean_ms),
            median(&|t| t.check_ms),
        );
    }
}
