//! `alankar build` of an assembly file (one with an `[assembly]` table): its parts built
//! and checked once each, placed, measured apart and linked; written as one 3MF of many
//! objects (or an STL or OBJ of all of them), with its report, picture and bill of parts.

use crate::*;
use alankar::assembly;

/// Builds the assembly `text` (read from `path`) and writes what `extras` and `parts_dir`
/// ask beside `output` (default: its name with .3mf, here).
pub(crate) fn assemble(
    path: &Path,
    text: &str,
    output: Option<PathBuf>,
    extras: commands::build::Extras,
    view: Option<&str>,
    ascii: bool,
) -> Result<(), Failure> {
    let file = path.display().to_string();
    if extras.stones.is_some() || extras.stone_map.is_some() {
        return Err(input(anyhow::anyhow!(
            "{file}: --stones and --stone-map are for a design with stones; an assembly's parts are written with --parts DIR"
        )));
    }
    let output = output.unwrap_or_else(|| {
        let stem = path.file_stem().unwrap_or_default().to_string_lossy();
        PathBuf::from(format!("{stem}.3mf"))
    });
    let format = export::Format::of(&output, ascii).map_err(|e| Failure::Input(e.into()))?;
    if let Some(p) = extras.preview {
        check_png_path(p)?;
    }
    let view = view
        .map(render::View::parse)
        .transpose()
        .map_err(|e| input(anyhow::anyhow!(e)))?
        .unwrap_or(render::View::TOP);
    let a = assembly::parse(text, &file).map_err(|e| Failure::Input(e.into()))?;
    let built = assembly::build(&a).map_err(|e| match e {
        assembly::AssemblyError::Parts(m) => input(anyhow::anyhow!("{file}: {m}")),
        other => Failure::Internal(anyhow::Error::new(other).context(file.clone())),
    })?;
    let r = &built.report;
    let t = Instant::now();
    let meta = export::Meta::new(
        &a.name,
        r.metal,
        &format!(
            "{} parts, {:.2} g in {}, {:.1} × {:.1} × {:.1} mm",
            r.parts, r.weight_g, r.metal, r.size_mm[0], r.size_mm[1], r.size_mm[2]
        ),
    )
    .seen_from(view);
    let parts = built.file_parts(a.metal.name, meta.colour);
    export::write_parts(&output, format, &parts, &meta).map_err(unwritten)?;
    let write_ms = t.elapsed().as_secs_f64() * 1e3;
    if let Some(rp) = extras.report {
        let json = serde_json::to_string_pretty(r)
            .context("serialising the report")
            .map_err(Failure::Internal)?;
        export::write_bytes(rp, json.as_bytes()).map_err(unwritten)?;
    }
    let gap = r
        .least_gap_mm
        .map_or("no two parts near each other".to_string(), |g| {
            format!("the least gap between two {g:.3} mm")
        });
    say!(
        "{}: {} parts ({} distinct), {:.2} g of {} in all, {:.1} × {:.1} × {:.1} mm; every part checked, {gap} (clearance {} mm), every link and ring through what it joins",
        output.display(),
        r.parts,
        r.bill.len(),
        r.weight_g,
        r.metal,
        r.size_mm[0],
        r.size_mm[1],
        r.size_mm[2],
        r.clearance_mm
    );
    for (k, l) in r.chain_lengths_mm.iter().enumerate() {
        say!("chain[{k}]: {:.1} mm end to end", l);
    }
    for (k, l) in r.row_lengths_mm.iter().enumerate() {
        say!("part[{k}]: {:.1} mm from its first loop to its last", l);
    }
    for b in &r.bill {
        say!(
            "  {} × {}: {:.3} g each, {:.2} g in all",
            b.count,
            b.name,
            b.weight_g_each,
            b.weight_g
        );
    }
    if let Some(dir) = extras.parts {
        parts_out(&built, dir)?;
    }
    say!("built in {:.0} ms (+{write_ms:.0} ms writing)", r.total_ms);
    if let Some(p) = extras.preview {
        let bodies: Vec<alankar::import::Body> = built
            .placed
            .iter()
            .map(|x| alankar::import::Body {
                name: String::new(),
                mesh: assembly::moved(&built.parts[x.part].mesh, &x.pose),
            })
            .collect();
        let all = alankar::import::merged(&bodies);
        let o = render::Options {
            view,
            finish: render::Finish::of_metal(r.metal),
            ..render::Options::square(1024)
        };
        let pic = render::render(&all, &o).map_err(|e| Failure::Internal(e.into()))?;
        write_png(p, &pic)?;
        say!("{}: drawn", p.display());
    }
    Ok(())
}

/// Each distinct part once in `dir` (`part-1.stl`, …) and the bill of parts
/// (`bill.json`: each part's file, name, count and weights).
fn parts_out(built: &assembly::Built, dir: &Path) -> Result<(), Failure> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot make the folder", dir.display()))
        .map_err(Failure::Output)?;
    let mut bill = Vec::new();
    for (k, (part, line)) in built.parts.iter().zip(&built.report.bill).enumerate() {
        let file = format!("part-{}.stl", k + 1);
        let meta = export::Meta::new(&part.name, built.report.metal, &part.name);
        let at = dir.join(&file);
        export::write_solid(&at, export::Format::Stl, &part.mesh, &part.checks, &meta)
            .map_err(unwritten)?;
        bill.push(serde_json::json!({
            "file": file,
            "name": line.name,
            "count": line.count,
            "weight_g_each": line.weight_g_each,
            "weight_g": line.weight_g,
            "metal": built.report.metal,
        }));
    }
    let json = serde_json::to_string_pretty(&serde_json::json!({
        "parts": bill,
        "weight_g": built.report.weight_g,
    }))
    .context("serialising the bill")
    .map_err(Failure::Internal)?;
    export::write_bytes(&dir.join("bill.json"), json.as_bytes()).map_err(unwritten)?;
    say!(
        "{}: {} distinct parts and bill.json",
        dir.display(),
        built.parts.len()
    );
    Ok(())
}
