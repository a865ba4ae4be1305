//! Ours beside the strongest peer for this job, in one run: the same bangles hand-scripted
//! on the C++ Manifold library (`manifold3d` from PyPI, `benches/peer_manifold.py`: each
//! motif extruded, refined, warped onto the band, batch-unioned, added or cut). Ours is the
//! whole process — design text parsed, laid out, built, checked, STL bytes written — the
//! peer's is geometry only. Prints both times, their ratio, triangles and volumes. `cargo
//! bench --bench peer` (`-- --quick` for fewer runs); nothing here asserts a time.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use alankar::{design, export, pipeline, sheet};

/// The peer's job: the band and every laid outline with its radial extent.
fn job(d: &design::Design) -> serde_json::Value {
    let band = d.piece.bangle().expect("a flat bangle");
    let laid = sheet::lay_out(d, d.tolerance).expect("lays out");
    let tol = d.tolerance.mm();
    let r_out = band.outer_radius();
    let segments = (std::f64::consts::PI / (1.0 - tol / r_out).acos()).ceil() as usize;
    let groups: Vec<serde_json::Value> = laid
        .groups
        .iter()
        .map(|(key, g)| {
            let (low, high) = key.offsets_mm();
            serde_json::json!({
                "cuts": key.cuts,
                "low": low,
                "high": high,
                "outlines": g.outlines.iter().map(|o| o.points.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>()).collect::<Vec<_>>(),
            })
        })
        .collect();
    serde_json::json!({
        "outer_radius": r_out,
        "inner_radius": band.inner_radius(),
        "width": band.width_mm,
        "segments": segments,
        "edge": (8.0 * r_out * tol).sqrt(),
        "groups": groups,
    })
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let runs = if quick { 3 } else { 9 };
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../benches/peer_manifold.py");
    println!(
        "whole process (ours: design → checked STL bytes) vs manifold3d geometry only, median of {runs}, {} threads",
        rayon::current_num_threads()
    );
    println!(
        "{:<30} {:>8} {:>9} {:>9} {:>7} {:>10} {:>10} {:>12} {:>12} {:>8}",
        "design",
        "motifs",
        "ours ms",
        "peer ms",
        "ratio",
        "ours tris",
        "peer tris",
        "ours mm³",
        "peer mm³",
        "Δvol"
    );
    for name in [
        "bangle-hearts.toml",
        "bangle-hearts-engraved.toml",
        "bangle-hearts-pierced.toml",
        "fig3-koyali-rosettes.toml",
    ] {
        let text = std::fs::read_to_string(dir.join(name)).expect("bundled");
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..runs {
            let t = Instant::now();
            let d = design::parse(&text, name).expect("valid");
            let b = pipeline::build(&d).expect("builds");
            let mut bytes = Vec::new();
            export::write_stl(&mut bytes, &b.mesh).expect("in memory");
            times.push(t.elapsed().as_secs_f64() * 1e3);
            last = Some((d, b));
        }
        times.sort_by(f64::total_cmp);
        let ours = times[runs / 2];
        let (d, b) = last.expect("ran");
        let path = std::env::temp_dir().join(format!("alankar-peer-{name}.json"));
        std::fs::write(&path, job(&d).to_string()).expect("temp file");
        let peer = Command::new("python3")
            .arg(&script)
            .arg(&path)
            .arg(runs.to_string())
            .output()
            .ok()
            .filter(|o| o.status.success())
            .and_then(|o| serde_json::from_slice::<serde_json::Value>(&o.stdout).ok());
        let _ = std::fs::remove_file(&path);
        match peer {
            Some(p) => {
                let (pms, ptris, pvol) = (
                    p["ms"].as_f64().unwrap_or(f64::NAN),
                    p["triangles"].as_u64().unwrap_or(0),
                    p["volume_mm3"].as_f64().unwrap_or(f64::NAN),
                );
                println!(
                    "{:<30} {:>8} {:>9.0} {:>9.0} {:>7.2} {:>10} {:>10} {:>12.2} {:>12.2} {:>7.3}%",
                    name,
                    b.report.features.placed,
                    ours,
                    pms,
                    ours / pms,
                    b.report.triangles,
                    ptris,
                    b.report.volume_mm3,
                    pvol,
                    100.0 * (b.report.volume_mm3 - pvol) / pvol
                );
            }
            None => println!(
                "{name:<30} {:>9.0} (peer unavailable: pip install manifold3d numpy)",
                ours
            ),
        }
    }
}
