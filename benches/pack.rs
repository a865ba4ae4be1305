//! Bubble packing beside the peer: ours and gmsh's Frontal-Delaunay (algorithm 6, from
//! PyPI, run by scripts/pack-peer.py) on the same test surfaces and spacings, the same
//! metrics computed by the same code on both meshes, in one run; then ours from 1k to
//! 100k bubbles for the growth of its time. `cargo bench --bench pack` prints the
//! figures (`-- --quick`: fewer sizes); nothing here asserts a time.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use alankar::design::Layout;
use alankar::pack::{self, mesh::Triangulation, Metrics, SizeField, Start};

fn row(name: &str, tool: &str, m: &Metrics, iterations: &str, ms: f64) {
    println!(
        "{:<16} {:<7} {:>7} {:>6.1} {:>6.1} {:>6.1} {:>6.1} {:>7.4} {:>6.3} {:>6.3} {:>6} {:>8.0}",
        name,
        tool,
        m.bubbles,
        m.valence6_percent,
        m.min_angle_deg,
        m.mean_min_angle_deg,
        m.min_angle_50_percent,
        m.mean_radius_ratio,
        m.edge_over_h_mean,
        m.edge_over_h_cv,
        iterations,
        ms
    );
}

/// Ours: pack and triangulate, timed together.
fn ours(surface: &str, field: SizeField, start: Start) -> (Metrics, usize, bool, f64) {
    let d = pack::reference_domain(surface).expect("a test surface");
    let o = pack::Options {
        field,
        start,
        ..pack::Options::uniform(1.0)
    };
    let t = Instant::now();
    let p = pack::pack(&d, &o).expect("packs");
    let tri = pack::mesh::triangulate(&d, &p.bubbles);
    let ms = t.elapsed().as_secs_f64() * 1e3;
    (tri.metrics(), p.iterations, p.converged, ms)
}

/// gmsh through the script: its meshing time and the metrics of its mesh.
fn peer(surface: &str, h: f64, graded_field: bool) -> Option<(Metrics, f64)> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/pack-peer.py");
    let out = std::env::temp_dir().join(format!("alankar-peer-{surface}-{h}.obj"));
    let mut cmd = Command::new("python3");
    cmd.arg(&script).arg(surface).arg(h.to_string()).arg(&out);
    if graded_field {
        cmd.arg("--graded");
    }
    let run = cmd.output().ok()?;
    if !run.status.success() {
        eprintln!("peer failed: {}", String::from_utf8_lossy(&run.stderr));
        return None;
    }
    let line = String::from_utf8_lossy(&run.stdout);
    let v: serde_json::Value = serde_json::from_str(line.trim()).ok()?;
    let ms = v["wall_ms"].as_f64()?;
    let (points, tris) = Triangulation::read_obj(&std::fs::read_to_string(&out).ok()?)?;
    let _ = std::fs::remove_file(&out);
    let t = Triangulation::from_mesh(points, tris, |p| {
        if graded_field {
            h * (0.2 + p.x.abs())
        } else {
            h
        }
    });
    Some((t.metrics(), ms))
}

/// The reference bangle (2-6, 12 mm wide, 1.6 mm thick: bangle-hearts' band) with its
/// face bubble-packed, 3 mm apart, adaptive to its curvature.
const REFERENCE_BANGLE_BUBBLES: &str = r#"
[piece]
kind = "bangle"
size = "2-6"
width_mm = 12
thickness_mm = 1.6
metal = "22k"

[[pattern]]
unit = { name = "bund", size_mm = 2 }
layout = "bubbles"
spacing_mm = 3
operation = "emboss"
height_mm = 0.3
"#;

/// The bubble packing of a piece's face alone, apart from the rest of its build: the
/// design's first bubbles pattern packed on its piece (domain, start, relaxation), median
/// and least of `runs`.
fn piece_packing(quick: bool) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    println!(
        "bubble packing of a piece's face, apart from its build (median and least of the runs)"
    );
    println!(
        "{:<34} {:>8} {:>8} {:>8} {:>7}",
        "face", "bubbles", "median", "least", "iters"
    );
    let reference = alankar::parse(REFERENCE_BANGLE_BUBBLES, "reference-bangle-bubbles.toml")
        .expect("the reference bangle with bubbles");
    let mut faces = vec![("reference bangle, 3 mm".to_string(), reference)];
    for name in [
        "pendant-bubbles-ful.toml",
        "pendant-bubbles-sunburst.toml",
        "earring-jhumka-bubbles.toml",
    ] {
        let d = alankar::design::load(&dir.join(name)).expect("a bundled design");
        faces.push((name.to_string(), d));
    }
    let runs = if quick { 3 } else { 7 };
    for (name, d) in faces {
        let Some(ask) = d.patterns.iter().find_map(|p| match &p.layout {
            Layout::Bubbles { ask, .. } => Some(ask.clone()),
            _ => None,
        }) else {
            continue;
        };
        let mut times = Vec::new();
        let mut packed = (0, 0);
        for _ in 0..runs {
            let t = Instant::now();
            let (placements, packing) = pack::piece::on_piece(&d.piece, &ask).expect("packs");
            times.push(t.elapsed().as_secs_f64() * 1e3);
            packed = (placements.len(), packing.iterations);
        }
        times.sort_by(f64::total_cmp);
        println!(
            "{:<34} {:>8} {:>8.1} {:>8.1} {:>7}",
            name,
            packed.0,
            times[times.len() / 2],
            times[0],
            packed.1
        );
    }
    println!();
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    piece_packing(quick);
    println!(
        "bubble packing vs gmsh Frontal-Delaunay (algorithm 6), ~10k nodes, {} threads (gmsh 1)",
        rayon::current_num_threads()
    );
    println!(
        "{:<16} {:<7} {:>7} {:>6} {:>6} {:>6} {:>6} {:>7} {:>6} {:>6} {:>6} {:>8}",
        "case",
        "tool",
        "nodes",
        "val6%",
        "min°",
        "mmin°",
        "≥50%",
        "r-ratio",
        "e/h",
        "cv",
        "iters",
        "ms"
    );
    let cases: Vec<(&str, &str, f64, bool, Start)> = vec![
        ("disk", "disk", 0.019, false, Start::Quadtree),
        ("square", "square", 0.0107, false, Start::Quadtree),
        ("cylinder", "cylinder", 0.0295, false, Start::Quadtree),
        ("sphere", "sphere", 0.038, false, Start::Quadtree),
        ("torus", "torus", 0.037, false, Start::Quadtree),
        ("graded disk", "disk", 0.05, true, Start::Quadtree),
        ("disk, random", "disk", 0.019, false, Start::Random),
    ];
    for (name, surface, h, g, start) in cases {
        let field = if g {
            SizeField::graded_across_x(h)
        } else {
            SizeField::Uniform(h)
        };
        let (m, it, conv, ms) = ours(surface, field, start);
        row(
            name,
            "alankar",
            &m,
            &format!("{it}{}", if conv { "" } else { "*" }),
            ms,
        );
        if start == Start::Quadtree {
            match peer(surface, h, g) {
                Some((m, ms)) => row(name, "gmsh", &m, "-", ms),
                None => println!("{name:<16} gmsh    (peer unavailable: pip install gmsh)"),
            }
        }
    }
    println!("(* the iteration cap was reached before convergence)");
    println!();
    println!("growth of our time on the unit disk, ~1k to ~100k bubbles (N log N: µs/bubble grows by log N)");
    println!(
        "{:>9} {:>9} {:>9} {:>12} {:>14}",
        "spacing", "bubbles", "ms", "µs/bubble", "µs/(N·ln N)"
    );
    let sizes: &[f64] = if quick {
        &[0.06, 0.019]
    } else {
        &[0.06, 0.034, 0.019, 0.0106, 0.006]
    };
    for &h in sizes {
        let (m, _, _, ms) = ours("disk", SizeField::Uniform(h), Start::Quadtree);
        let n = m.bubbles as f64;
        println!(
            "{:>9} {:>9} {:>9.0} {:>12.1} {:>14.3}",
            h,
            m.bubbles,
            ms,
            1e3 * ms / n,
            1e3 * ms / (n * n.ln())
        );
    }
}
