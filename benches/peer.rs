//! Ours beside the strongest peer for this job, in one run: the same bangles, rings and
//! jhumkas hand-scripted on the C++ Manifold library (`manifold3d` from PyPI,
//! `benches/peer_manifold.py`: the band made, a ring's section revolved, a jhumka's
//! bell and loop imported as the meshes ours starts from; each motif
//! extruded, refined, warped onto the face, batch-unioned, added or cut). Ours is the
//! whole process — design text parsed, laid out, built, checked, the STL written to a
//! file — the peer's is geometry only. Also the preview build, and a scaling series of
//! 48 to 10,000 hearts on one kada. Prints both times, their ratio, triangles and
//! volumes. `cargo bench --bench peer` (`-- --quick` for fewer runs); nothing here
//! asserts a time.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use alankar::{design, export, pipeline, sheet};

/// The command line's allocator, so "ours" is what a command takes.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The peer's job: the band (a straight one, or a ring's section of two arcs) and every
/// laid outline with its extent along the face's normals.
fn job(d: &design::Design) -> serde_json::Value {
    let laid = sheet::lay_out(d, d.tolerance).expect("lays out");
    let tol = d.tolerance.mm();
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
    if let Some(ring) = d.piece.ring() {
        let arc = |a: Option<alankar::piece::ProfileArc>| {
            a.map(|a| serde_json::json!({"centre": [a.centre.x, a.centre.y], "radius": a.radius, "from": a.from, "to": a.to}))
        };
        let surface = d.piece.surface();
        let chart = alankar::surface::SheetChart::of(&surface);
        return serde_json::json!({
            "kind": "ring",
            "inner_radius": ring.inner_radius(),
            "width": ring.width_mm,
            "thickness": ring.thickness_mm,
            "edge": ring.edge_mm,
            "comfort": ring.comfort_mm,
            "outer_arc": arc(ring.outer_arc()),
            "bore_arc": arc(ring.bore_arc()),
            "mm_per_u": chart.mm_per_u,
            "mm_per_v": chart.mm_per_v,
            "tolerance": tol,
            "groups": groups,
        });
    }
    if let alankar::piece::Piece::Jhumka(_) = &d.piece {
        return bell_job(d, tol, groups);
    }
    let band = d.piece.bangle().expect("a flat bangle, a ring or a jhumka");
    let r_out = band.outer_radius();
    let segments = (std::f64::consts::PI / (1.0 - tol / r_out).acos()).ceil() as usize;
    serde_json::json!({
        "kind": "bangle",
        "outer_radius": r_out,
        "inner_radius": band.inner_radius(),
        "width": band.width_mm,
        "segments": segments,
        "edge": (8.0 * r_out * tol).sqrt(),
        "groups": groups,
    })
}

/// A jhumka's job: its plain bell and loop as meshes (the peer imports them), the
/// bell's face as a table up its profile (v, r, z, and the normal's r and z) to wrap the
/// sheet onto, and the edge length its motifs are refined to.
fn bell_job(d: &design::Design, tol: f64, groups: Vec<serde_json::Value>) -> serde_json::Value {
    use alankar::surface::Surface;
    let surface = d.piece.surface();
    let chart = alankar::surface::SheetChart::of(&surface);
    let n = 4000;
    let profile: Vec<[f64; 5]> = (0..=n)
        .map(|k| {
            let v = k as f64 / n as f64;
            let uv = glam::DVec2::new(0.0, v);
            let (p, q) = (surface.point(uv), surface.normal(uv));
            [v, p.x, p.z, q.x, q.z]
        })
        .collect();
    let parts: Vec<serde_json::Value> = d
        .piece
        .base_meshes(d.tolerance)
        .expect("a plain bell")
        .iter()
        .map(|m| {
            serde_json::json!({
                "vertices": m.vertices.iter().map(|v| [v.x, v.y, v.z]).collect::<Vec<_>>(),
                "triangles": m.triangles,
            })
        })
        .collect();
    serde_json::json!({
        "kind": "bell",
        "mm_per_u": chart.mm_per_u,
        "mm_per_v": chart.mm_per_v,
        "profile": profile,
        "parts": parts,
        "edge": (8.0 * surface.min_curvature_radius() * tol).sqrt(),
        "groups": groups,
    })
}

/// A kada 2-8 (65.1 mm bore), 40 mm wide: `around` × `across` hearts of `size` mm
/// embossed 0.3 mm — the scaling series, one band for every count.
fn kada(around: usize, across: usize, size: f64) -> String {
    format!(
        "[piece]\nkind = \"bangle\"\nsize = \"2-8\"\nwidth_mm = 40\nthickness_mm = 2\nmetal = \"22k\"\n\n[[pattern]]\nunit = {{ name = \"heart\", size_mm = {size} }}\nlayout = \"grid\"\naround = {around}\nacross = {across}\noperation = \"emboss\"\nheight_mm = 0.3\n"
    )
}

/// Ours, median of `runs` whole processes, with the last build.
fn ours(
    text: &str,
    name: &str,
    runs: usize,
    preview: bool,
) -> (f64, design::Design, pipeline::Built) {
    let mut times = Vec::new();
    let mut last = None;
    let out = std::env::temp_dir().join("alankar-peer-bench.stl");
    for _ in 0..runs {
        let t = Instant::now();
        let mut d = design::parse(text, name).expect("valid");
        if preview {
            d = pipeline::for_preview(d);
        }
        let b = pipeline::build(&d).expect("builds");
        let mut bytes = Vec::new();
        export::write_stl(&mut bytes, &b.mesh).expect("in memory");
        std::fs::write(&out, &bytes).expect("a temporary file");
        times.push(t.elapsed().as_secs_f64() * 1e3);
        last = Some((d, b));
    }
    let _ = std::fs::remove_file(&out);
    times.sort_by(f64::total_cmp);
    let (d, b) = last.expect("ran");
    (times[runs / 2], d, b)
}

/// The peer's geometry-only time on `d`'s job: (ms, triangles, volume), if it ran.
fn peer(d: &design::Design, name: &str, runs: usize) -> Option<(f64, u64, f64)> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../benches/peer_manifold.py");
    let path = std::env::temp_dir().join(format!("alankar-peer-{name}.json"));
    std::fs::write(&path, job(d).to_string()).expect("temp file");
    let out = Command::new("python3")
        .arg(&script)
        .arg(&path)
        .arg(runs.to_string())
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| serde_json::from_slice::<serde_json::Value>(&o.stdout).ok());
    let _ = std::fs::remove_file(&path);
    out.map(|p| {
        (
            p["ms"].as_f64().unwrap_or(f64::NAN),
            p["triangles"].as_u64().unwrap_or(0),
            p["volume_mm3"].as_f64().unwrap_or(f64::NAN),
        )
    })
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let runs = if quick { 3 } else { 9 };
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    println!(
        "whole process (ours: design → checked STL file) vs manifold3d geometry only, median of {runs}, {} threads",
        rayon::current_num_threads()
    );
    println!(
        "{:<34} {:>7} {:>9} {:>9} {:>7} {:>10} {:>10} {:>12} {:>12} {:>8}  built by",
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
    let bundled = |name: &str| std::fs::read_to_string(dir.join(name)).expect("bundled");
    let mut jobs: Vec<(String, String, bool)> = [
        "bangle-hearts.toml",
        "bangle-hearts-engraved.toml",
        "bangle-hearts-pierced.toml",
        "fig3-koyali-rosettes.toml",
        "ring-us7-jau.toml",
        "earring-jhumka.toml",
        "earring-jhumka-bubbles.toml",
    ]
    .iter()
    .map(|n| (n.to_string(), bundled(n), false))
    .collect();
    jobs.push((
        "bangle-hearts.toml (preview)".into(),
        bundled("bangle-hearts.toml"),
        true,
    ));
    // The scaling series: one band, 48 to 10,000 hearts.
    for (around, across, size) in [(24, 2, 3.0), (72, 6, 2.0), (200, 20, 0.9), (400, 25, 0.45)] {
        jobs.push((
            format!("kada {} hearts {size} mm", around * across),
            kada(around, across, size),
            false,
        ));
    }
    for (name, text, preview) in &jobs {
        let (ms, d, b) = ours(text, name, runs, *preview);
        let construction = serde_json::to_value(b.report.construction)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        let p = if *preview { None } else { peer(&d, name, runs) };
        match p {
            Some((pms, ptris, pvol)) => println!(
                "{:<34} {:>7} {:>9.1} {:>9.1} {:>7.2} {:>10} {:>10} {:>12.2} {:>12.2} {:>7.3}%  {construction}",
                name,
                b.report.features.placed,
                ms,
                pms,
                ms / pms,
                b.report.triangles,
                ptris,
                b.report.volume_mm3,
                pvol,
                100.0 * (b.report.volume_mm3 - pvol) / pvol
            ),
            None => println!(
                "{:<34} {:>7} {:>9.1} {:>9} {:>7} {:>10} {:>10} {:>12.2} {:>12} {:>8}  {construction}",
                name,
                b.report.features.placed,
                ms,
                "-",
                "-",
                b.report.triangles,
                "-",
                b.report.volume_mm3,
                "-",
                "-"
            ),
        }
    }
}
