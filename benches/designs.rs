//! Every bundled design, whole process as a jeweller meets it: `alankar build` run as a
//! command of its own, the file read and validated, laid out, built, checked, the STL
//! written — the figure issue 29 asks to be 150 ms or less on every design (its median,
//! `command`). Beside it the same in this process: median, minimum and the first run
//! apart (a plate's face triangulated by the first run is kept for the runs after it, as
//! a studio keeps it between edits; a command pays it every time), the time its reading
//! took, its construction (on its face, or by the booleans), its triangles and volume,
//! and the build's own stages. `cargo bench --bench designs` (`-- --quick` for three runs
//! each); nothing here asserts a time.

use std::path::Path;
use std::time::Instant;

use alankar::{design, export, pipeline};

/// The command line's allocator, so the bench times what a command does.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let runs = if quick { 3 } else { 9 };
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .expect("the designs folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    names.sort();
    let out = std::env::temp_dir().join("alankar-designs-bench.stl");
    println!(
        "every bundled design, whole process (read → checked STL file), median of {runs}, {} threads",
        rayon::current_num_threads()
    );
    println!(
        "{:<30} {:>8} {:>9} {:>8} {:>8} {:>8} {:>9} {:>10} {:>12}  stages (median ms)",
        "design",
        "command",
        "median ms",
        "min",
        "first",
        "read",
        "built by",
        "triangles",
        "volume mm³"
    );
    let (mut over, mut all) = (Vec::new(), 0);
    for path in &names {
        let name = path.file_name().unwrap_or_default().to_string_lossy();
        let (mut whole, mut read, mut stages) = (Vec::new(), Vec::new(), Vec::new());
        let mut last = None;
        for _ in 0..runs {
            let t = Instant::now();
            let d = design::load(path).expect("a bundled design reads");
            read.push(t.elapsed().as_secs_f64() * 1e3);
            let b = pipeline::build(&d).expect("a bundled design builds");
            let mut bytes = Vec::with_capacity(b.mesh.triangles.len() * 50 + 84);
            export::write_stl(&mut bytes, &b.mesh).expect("in memory");
            std::fs::write(&out, &bytes).expect("a temporary file");
            whole.push(t.elapsed().as_secs_f64() * 1e3);
            stages.push(b.report.timings_ms.clone());
            last = Some(b);
        }
        let median = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let b = last.expect("ran");
        let first = whole[0];
        let mut command: Vec<f64> = (0..runs).map(|_| command_ms(path, &out)).collect();
        let command = median(&mut command);
        let stage = |f: &dyn Fn(&alankar::report::Timings) -> f64| {
            let mut v: Vec<f64> = stages.iter().map(f).collect();
            median(&mut v)
        };
        let m = median(&mut whole);
        all += 1;
        if command > 150.0 {
            over.push(name.to_string());
        }
        let by = serde_json::to_value(b.report.construction)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        println!(
            "{:<30} {:>8.1} {:>9.1} {:>8.1} {:>8.1} {:>8.1} {:>9} {:>10} {:>12.2}  layout {:.1} relief {:.1} boolean {:.1} check {:.1}",
            name,
            command,
            m,
            whole[0],
            first,
            median(&mut read),
            by,
            b.report.triangles,
            b.report.volume_mm3,
            stage(&|t| t.layout_ms),
            stage(&|t| t.relief_ms),
            stage(&|t| t.boolean_ms),
            stage(&|t| t.check_ms),
        );
    }
    let _ = std::fs::remove_file(&out);
    println!(
        "{} of {all} designs over 150 ms as a command: {}",
        over.len(),
        over.join(", ")
    );
}

/// One `alankar build` of `design` into `out`, as a process of its own, ms.
fn command_ms(design: &Path, out: &Path) -> f64 {
    let t = Instant::now();
    let done = std::process::Command::new(env!("CARGO_BIN_EXE_alankar"))
        .arg("build")
        .arg(design)
        .arg("-o")
        .arg(out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .expect("the command runs");
    assert!(done.success(), "{} builds", design.display());
    t.elapsed().as_secs_f64() * 1e3
}
