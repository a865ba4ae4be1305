//! `alankar gallery`: traditional variations of a design, built and drawn.

use crate::*;

pub(crate) fn gallery(
    path: &Path,
    count: usize,
    seed: u64,
    out: &Path,
    size: u32,
) -> Result<(), Failure> {
    use rayon::prelude::*;
    checked(count, out, size)?;
    let text = design::read_regular(path, design::MAX_DESIGN_BYTES).map_err(|e| {
        input(anyhow::anyhow!(
            "{}: cannot read the design: {e}",
            path.display()
        ))
    })?;
    let file = path.display().to_string();
    let original = design::parse(&text, &file).map_err(input)?;
    let t = Instant::now();
    let bar = indicatif::ProgressBar::new(2 * count as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg:>9} [{bar:40}] {pos}/{len} {elapsed}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_message("building");
    let variations = alankar::gallery::variations(&text, &file, count, seed, &|| bar.inc(1))
        .map_err(|e| match e {
            alankar::gallery::GalleryError::Design(d) => input(d),
            other => Failure::Internal(other.into()),
        })?;
    let built_ms = t.elapsed().as_secs_f64() * 1e3;
    std::fs::create_dir_all(out)
        .with_context(|| format!("{}: cannot make the directory", out.display()))
        .map_err(Failure::Input)?;
    bar.set_message("drawing");
    let stem = path
        .file_stem()
        .unwrap_or_default()
        .to_string_lossy()
        .into_owned();
    let cell = size / 2;
    let base = pipeline::build(&original).map_err(|e| Failure::Internal(e.into()))?;
    // Each variation: design file, solid, picture; and a contact-sheet cell.
    let cells: Vec<Result<(render::Image, String), Failure>> = std::iter::once(None)
        .chain(variations.iter().map(Some))
        .collect::<Vec<_>>()
        .par_iter()
        .map(|v| {
            let (d, mesh, report, label) = match v {
                None => (&original, &base.mesh, &base.report, "ORIGINAL".to_string()),
                Some(v) => (
                    &v.design,
                    &v.built.mesh,
                    &v.built.report,
                    format!("#{:02}", v.index),
                ),
            };
            let o = render::Options {
                view: piece_view(d),
                finish: render::Finish::of_metal(report.metal),
                ..render::Options::square(size)
            };
            let pic = render::render(mesh, &o).map_err(|e| Failure::Internal(e.into()))?;
            let small = render::render(
                mesh,
                &render::Options {
                    width: cell,
                    height: cell,
                    ..o
                },
            )
            .map_err(|e| Failure::Internal(e.into()))?;
            let caption = format!("{label}  {:.1} G {}", report.weight_g, report.metal);
            if let Some(v) = v {
                let (stem, seed) = (stem.as_str(), seed);
                write_variation(out, path, stem, seed, v, &pic)?;
                bar.inc(1);
                Ok((small, format!("{caption}\n{}", v.changes.join(", "))))
            } else {
                Ok((small, caption))
            }
        })
        .collect();
    bar.finish_and_clear();
    let cells: Vec<(render::Image, String)> = cells.into_iter().collect::<Result<_, _>>()?;
    let sheet = contact_sheet(&cells, cell);
    write_png(&out.join(format!("{stem}-gallery.png")), &sheet)?;
    let doc = index(path, seed, count, &variations, &stem, built_ms, t);
    let json = serde_json::to_string_pretty(&doc)
        .context("serialising the index")
        .map_err(Failure::Internal)?;
    export::write_bytes(&out.join(format!("{stem}-gallery.json")), json.as_bytes())
        .map_err(unwritten)?;
    say!(
        "{}: {} variations of {} (seed {seed}), each a valid solid, in {:.1} s; contact sheet {}",
        out.display(),
        variations.len(),
        path.display(),
        t.elapsed().as_secs_f64(),
        out.join(format!("{stem}-gallery.png")).display()
    );
    Ok(())
}

/// Refuses a picture size, a count or an output directory the gallery cannot take
/// (a directory that exists and holds anything: nothing there is touched).
fn checked(count: usize, out: &Path, size: u32) -> Result<(), Failure> {
    if !(64..=2048).contains(&size) {
        return Err(input(anyhow::anyhow!(
            "--size {size}: allowed 64 to 2048 pixels"
        )));
    }
    if !(1..=alankar::gallery::MAX_COUNT).contains(&count) {
        return Err(input(anyhow::anyhow!(
            "--count {count}: allowed 1 to {}",
            alankar::gallery::MAX_COUNT
        )));
    }
    if out.exists() {
        let empty = std::fs::read_dir(out)
            .map(|mut d| d.next().is_none())
            .unwrap_or(false);
        if !empty {
            return Err(input(anyhow::anyhow!(
                "{}: exists and is not an empty directory; give a new one (nothing there is touched)",
                out.display()
            )));
        }
    }
    Ok(())
}

/// Variation `v` of the design at `path` written into `out`: its design file (headed by
/// what changed), its solid (STL) and its picture.
fn write_variation(
    out: &Path,
    path: &Path,
    stem: &str,
    seed: u64,
    v: &alankar::gallery::Variation,
    pic: &render::Image,
) -> Result<(), Failure> {
    let name = format!("{stem}-{:02}", v.index);
    let header = format!(
        "# Variation {} of {} (alankar gallery, seed {seed}): {}\n",
        v.index,
        path.display(),
        v.changes.join("; ")
    );
    let write =
        |file: String, bytes: &[u8]| export::write_bytes(&out.join(file), bytes).map_err(unwritten);
    write(
        format!("{name}.toml"),
        format!("{header}{}", v.text).as_bytes(),
    )?;
    let meta = export::Meta::new(&name, v.built.report.metal, &v.changes.join("; "));
    export::write_solid(
        &out.join(format!("{name}.stl")),
        export::Format::Stl,
        &v.built.mesh,
        &v.built.report.checks,
        &meta,
    )
    .map_err(unwritten)?;
    write(
        format!("{name}.png"),
        &pic.png()
            .map_err(|e| Failure::Internal(anyhow::anyhow!(e)))?,
    )?;
    Ok(())
}

/// The contact sheet: the cells (the original first), each captioned under it.
pub(crate) fn contact_sheet(cells: &[(render::Image, String)], cell: u32) -> render::Image {
    // The contact sheet: the original first, each cell captioned.
    let cols = (cells.len() as f64).sqrt().ceil() as u32;
    let rows = (cells.len() as u32).div_ceil(cols);
    let strip = (cell / 7).max(24);
    let mut sheet = render::Image::filled(cols * cell, rows * (cell + strip), [255, 255, 255]);
    let text_h = (strip as f32 * 0.3).max(6.0);
    for (k, (pic, caption)) in cells.iter().enumerate() {
        let (x, y) = ((k as u32 % cols) * cell, (k as u32 / cols) * (cell + strip));
        sheet.paste(pic, x, y);
        for (line, words) in caption.lines().enumerate() {
            let fits = ((cell as f32 - 8.0) / render::font::width("M", text_h)) as usize;
            let shown: String = words.chars().take(fits).collect();
            render::font::draw(
                &mut sheet,
                &shown,
                x as f32 + 4.0,
                (y + cell) as f32 + 3.0 + line as f32 * (text_h * 1.5),
                text_h,
                [40, 40, 40],
            );
        }
    }
    sheet
}

/// The gallery's index: each variation's file, changes, size and weight, and the times.
fn index(
    path: &Path,
    seed: u64,
    count: usize,
    variations: &[alankar::gallery::Variation],
    stem: &str,
    built_ms: f64,
    t: Instant,
) -> serde_json::Value {
    let index: Vec<serde_json::Value> = variations
        .iter()
        .map(|v| {
            serde_json::json!({
                "index": v.index,
                "design": format!("{stem}-{:02}.toml", v.index),
                "changes": v.changes,
                "triangles": v.built.report.triangles,
                "volume_mm3": v.built.report.volume_mm3,
                "metal": v.built.report.metal,
                "weight_g": v.built.report.weight_g,
                "valid": v.built.report.checks.is_valid(),
            })
        })
        .collect();
    serde_json::json!({
        "design": path.display().to_string(),
        "seed": seed,
        "count": count,
        "variations": index,
        "build_ms": built_ms,
        "total_ms": t.elapsed().as_secs_f64() * 1e3,
    })
}
