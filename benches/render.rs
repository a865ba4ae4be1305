//! The renderer's speed: the Fig. 3 bangle (432 rosette motifs) built at a 0.002 mm
//! tolerance, each triangle split in four (about 1.08M triangles, the same solid), drawn
//! at 1024 × 1024 with four samples a pixel; and the reference bangle as built. `cargo
//! bench --bench render` prints the figures; nothing here asserts a time.

use std::collections::HashMap;
use std::path::Path;
use std::time::Instant;

use alankar::render::{self, Options, View};
use alankar::Mesh;
use alankar::{design, pipeline};

/// Each triangle split in four at its edges' midpoints (shared midpoints shared).
fn split_in_four(m: &Mesh) -> Mesh {
    let mut out = Mesh {
        vertices: m.vertices.clone(),
        triangles: Vec::with_capacity(m.triangles.len() * 4),
    };
    let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
    let mut at = |a: u32, b: u32, out: &mut Mesh| {
        let key = (a.min(b), a.max(b));
        *mid.entry(key).or_insert_with(|| {
            out.vertices
                .push(0.5 * (m.vertices[a as usize] + m.vertices[b as usize]));
            (out.vertices.len() - 1) as u32
        })
    };
    for t in &m.triangles {
        let [a, b, c] = *t;
        let (ab, bc, ca) = (at(a, b, &mut out), at(b, c, &mut out), at(c, a, &mut out));
        out.triangles
            .extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
    }
    out
}

fn time(mesh: &Mesh, o: &Options, runs: usize) -> (f64, f64) {
    let mut ms: Vec<f64> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            let pic = render::render(mesh, o).expect("draws");
            assert_eq!(pic.width, o.width);
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    ms.sort_by(f64::total_cmp);
    (ms[0], ms[runs / 2])
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let runs = if quick { 3 } else { 9 };
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    let text = std::fs::read_to_string(dir.join("fig3-koyali-rosettes.toml")).expect("bundled");
    let fine = design::parse(
        &format!("{text}\n[build]\ntolerance_mm = 0.002\n"),
        "fine.toml",
    )
    .expect("valid");
    let big = split_in_four(&pipeline::build(&fine).expect("builds").mesh);
    let reference =
        pipeline::build(&design::load(&dir.join("bangle-hearts.toml")).expect("bundled"))
            .expect("builds")
            .mesh;
    println!(
        "render, 1024 × 1024, 4 samples a pixel, {runs} runs, {} threads",
        rayon::current_num_threads()
    );
    println!(
        "{:<44} {:>10} {:>9} {:>9}",
        "mesh", "triangles", "min ms", "median"
    );
    for (name, mesh) in [
        ("fig3 bangle at 0.002 mm, split in four", &big),
        ("reference bangle (48 hearts)", &reference),
    ] {
        let o = Options {
            view: View {
                azimuth_deg: 30.0,
                elevation_deg: 38.0,
            },
            ..Options::square(1024)
        };
        let (min, median) = time(mesh, &o, runs);
        println!(
            "{:<44} {:>10} {:>9.0} {:>9.0}",
            name,
            mesh.triangles.len(),
            min,
            median
        );
    }
}
