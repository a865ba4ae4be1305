//! A 1,000-link cable chain (the pajeb's link, 0.8 mm wire, 4 × 2.4 mm inside) built as an
//! assembly: its one distinct link swept and checked once, placed a thousand times, every
//! near pair measured apart and every link through its neighbour; then its 3MF (one
//! object, a thousand build items). `cargo bench --bench assembly` prints the figures;
//! nothing here asserts a time.

use std::time::Instant;

use alankar::{assembly, export};

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let runs = if quick { 3 } else { 9 };
    let text = include_str!("../designs/assemblies/pajeb-chain.toml")
        .replace("length_mm = 250", "count = 1000");
    let a = assembly::parse(&text, "chain-1000.toml").expect("a valid assembly");
    let (mut build, mut write) = (Vec::new(), Vec::new());
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        let built = assembly::build(&a).expect("it builds");
        build.push(t.elapsed().as_secs_f64() * 1e3);
        let t = Instant::now();
        let meta = export::Meta::new("chain", built.report.metal, "bench");
        let parts = built.file_parts(a.metal.name, meta.colour);
        let bytes = export::three_mf_parts(&parts, &meta).expect("written");
        write.push(t.elapsed().as_secs_f64() * 1e3);
        last = Some((built, bytes.len()));
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (built, bytes) = last.expect("a run");
    let r = &built.report;
    println!(
        "assembly of {} links ({} distinct part, {} triangles each), {runs} runs, {} threads",
        r.parts,
        r.bill.len(),
        r.bill[0].triangles,
        rayon::current_num_threads()
    );
    println!(
        "build (links made and placed, {} near pairs measured, linking checked): median {:.1} ms",
        r.pairs_measured,
        median(&mut build)
    );
    println!(
        "3MF (one object, {} build items, thumbnail): median {:.1} ms, {} bytes",
        r.parts,
        median(&mut write),
        bytes
    );
    println!(
        "chain {:.1} mm, {:.2} g, least gap {:.4} mm",
        r.chain_lengths_mm[0],
        r.weight_g,
        r.least_gap_mm.unwrap_or(f64::NAN)
    );
}
