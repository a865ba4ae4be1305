//! `alankar build`: a design built into a checked solid, written as STL, 3MF or OBJ, with its report and picture.

use crate::*;

/// What `alankar build` writes besides the solid: the report, the stones, the picture.
#[derive(Clone, Copy)]
pub(crate) struct Extras<'a> {
    pub(crate) report: Option<&'a Path>,
    pub(crate) stones: Option<&'a Path>,
    pub(crate) stone_map: Option<&'a Path>,
    pub(crate) preview: Option<&'a Path>,
    /// An assembly's distinct parts, each once, and its bill of parts.
    pub(crate) parts: Option<&'a Path>,
}

/// Builds the design or the assembly at `path` and writes what is asked.
pub(crate) fn build(
    path: &Path,
    output: Option<PathBuf>,
    extras: Extras,
    view: Option<&str>,
    ascii: bool,
    limits: design::Limits,
) -> Result<(), Failure> {
    let file = path.display().to_string();
    let text = design::read_regular(path, design::MAX_DESIGN_BYTES).map_err(|message| {
        Failure::Input(
            design::DesignError::Read {
                file: file.clone(),
                message,
            }
            .into(),
        )
    })?;
    if alankar::assembly::is_assembly(&text) {
        return commands::assemble::assemble(path, &text, output, extras, view, ascii);
    }
    if extras.parts.is_some() {
        return Err(input(anyhow::anyhow!(
            "{file}: --parts is for an assembly file (one with an [assembly] table)"
        )));
    }
    build_design(path, &text, output, extras, (view, ascii), limits)
}

/// Builds the design `text` (read from `path`) and writes what `extras` asks.
fn build_design(
    path: &Path,
    text: &str,
    output: Option<PathBuf>,
    extras: Extras,
    (view, ascii): (Option<&str>, bool),
    limits: design::Limits,
) -> Result<(), Failure> {
    let file = path.display().to_string();
    let Extras {
        report,
        stones,
        stone_map,
        preview,
        ..
    } = extras;
    let output = output.unwrap_or_else(|| {
        let stem = path.file_stem().unwrap_or_default().to_string_lossy();
        PathBuf::from(format!("{stem}.stl"))
    });
    let format = export::Format::of(&output, ascii).map_err(|e| Failure::Input(e.into()))?;
    if let Some(p) = preview {
        check_png_path(p)?;
    }
    let view = view
        .map(render::View::parse)
        .transpose()
        .map_err(|e| input(anyhow::anyhow!(e)))?;
    let design = design::parse_within(text, &file, limits).map_err(|e| Failure::Input(e.into()))?;
    check_outputs(&design, &output, &extras, ascii)?;
    let built = build_or_fail(path, &design)?;
    let t = Instant::now();
    let name = path
        .file_stem()
        .unwrap_or_default()
        .to_string_lossy()
        .into_owned();
    let r = &built.report;
    let meta = export::Meta::new(
        &name,
        r.metal,
        &format!(
            "{} of {:.2} g in {}, {:.2} × {:.2} × {:.2} mm, {} motifs",
            r.piece,
            r.weight_g,
            r.metal,
            r.size_mm[0],
            r.size_mm[1],
            r.size_mm[2],
            r.features.placed
        ),
    )
    .seen_from(view.unwrap_or_else(|| piece_view(&design)));
    // The stones go into a 3MF or an OBJ beside the metal, each an object of its own.
    let beside = stones_beside(&built);
    export::write_piece(
        &output,
        format,
        &built.mesh,
        &built.report.checks,
        &meta,
        &beside,
    )
    .map_err(unwritten)?;
    let mut r = built.report.clone();
    r.timings_ms.write_ms = t.elapsed().as_secs_f64() * 1e3;
    if let Some(rp) = report {
        let json = serde_json::to_string_pretty(&r)
            .context("serialising the report")
            .map_err(Failure::Internal)?;
        export::write_bytes(rp, json.as_bytes()).map_err(unwritten)?;
    }
    let size = if r.inner_diameter_nominal_mm > 0.0 {
        format!("inner Ø {:.3} mm", r.inner_diameter_mm)
    } else {
        format!(
            "{:.2} × {:.2} × {:.2} mm",
            r.size_mm[0], r.size_mm[1], r.size_mm[2]
        )
    };
    say!(
        "{}: {} triangles, {:.1} mm³, {:.2} g of {}, {size}, {} motifs; checks: {}",
        output.display(),
        r.triangles,
        r.volume_mm3,
        r.weight_g,
        r.metal,
        r.features.placed,
        if r.checks.is_valid() {
            "closed, oriented, manifold, no self-intersections"
        } else {
            "FAILED"
        },
    );
    stones_out(&built, &r, stones, &name, ascii)?;
    if let (Some(mp), Some(st)) = (stone_map, &r.stones) {
        map_out(&design, st, mp)?;
    }
    for w in &r.warnings {
        say!("warning: {w}");
    }
    say!(
        "built in {:.0} ms (+{:.0} ms writing)",
        r.timings_ms.total_ms,
        r.timings_ms.write_ms
    );
    if let Some(p) = preview {
        draw_preview(&built, view.unwrap_or_else(|| piece_view(&design)), p)?;
    }
    Ok(())
}

/// The view a piece is best seen from: a pendant, plate or stud face-on from a little
/// below its top, a band from above one side, a bell from a little above.
pub(crate) fn piece_view(design: &design::Design) -> render::View {
    let (azimuth_deg, elevation_deg) = match design.piece.kind() {
        "bangle" => (30.0, 38.0),
        // From behind the crown, so a raised top shows.
        "ring" => (200.0, 35.0),
        "revolved" => (20.0, 15.0),
        "earring" if matches!(design.piece, alankar::piece::Piece::Jhumka(_)) => (20.0, 15.0),
        "nurbs" => (20.0, 50.0),
        _ => (0.0, 62.0),
    };
    render::View {
        azimuth_deg,
        elevation_deg,
    }
}

/// Builds `design` (read from `path`): what it asks that cannot be made is bad input,
/// anything else an internal failure.
pub(crate) fn build_or_fail(
    path: &Path,
    design: &design::Design,
) -> Result<pipeline::Built, Failure> {
    pipeline::build(design).map_err(|e| match e {
        pipeline::BuildError::Design(m) => {
            Failure::Input(anyhow::anyhow!("{}: {m}", path.display()))
        }
        other => Failure::Internal(anyhow::Error::new(other).context(path.display().to_string())),
    })
}

/// What `alankar build` says of the stones, and the stones written alone to `path`.
fn stones_out(
    built: &pipeline::Built,
    r: &alankar::Report,
    stones: Option<&Path>,
    name: &str,
    ascii: bool,
) -> Result<(), Failure> {
    if let Some(st) = &r.stones {
        let kinds: Vec<String> = st
            .by_material
            .iter()
            .map(|m| format!("{} {} ({:.3} ct)", m.count, m.material, m.carats))
            .collect();
        say!(
            "stones: {} in all, {:.3} ct ({}); the piece weighs {:.2} g with them{}",
            st.count,
            st.carats,
            kinds.join(", "),
            st.with_stones_g,
            st.min_gap_mm.map_or(String::new(), |g| format!(
                "; the closest two {g:.3} mm apart"
            ))
        );
    }
    if let Some(sp) = stones {
        let mesh = built.stones_mesh();
        let checks = alankar::check(&mesh);
        let meta = export::Meta::new(&format!("{name} stones"), "silver", "the stones alone");
        export::write_solid(
            sp,
            export::Format::of(sp, ascii).map_err(|e| Failure::Input(e.into()))?,
            &mesh,
            &checks,
            &meta,
        )
        .map_err(unwritten)?;
        say!(
            "{}: {} {}, each a closed body",
            sp.display(),
            built.stones.len(),
            if built.stones.len() == 1 {
                "stone"
            } else {
                "stones"
            }
        );
    }
    Ok(())
}

/// Refuses `--stones` for a design that sets none, before anything is built or written.
/// Every file `build` is to write checked before it builds: each writable, of a format
/// it can write, the stones' files only for a design that sets stones.
fn check_outputs(
    design: &design::Design,
    output: &Path,
    extras: &Extras,
    ascii: bool,
) -> Result<(), Failure> {
    if let Some(sp) = extras.stones {
        export::Format::of(sp, ascii).map_err(|e| Failure::Input(e.into()))?;
    }
    if let Some(mp) = extras.stone_map {
        check_extension(mp, "svg", "the setter's map is drawn as SVG; name it .svg")?;
    }
    for p in std::iter::once(output)
        .chain(extras.report)
        .chain(extras.stones)
        .chain(extras.stone_map)
        .chain(extras.preview)
    {
        check_writable(p)?;
    }
    refuse_stones_unset(design, extras.stones, "--stones")?;
    refuse_stones_unset(design, extras.stone_map, "--stone-map")
}

/// The setter's map of `design`'s stones (`report` numbers them) written to `path`.
fn map_out(
    design: &design::Design,
    report: &alankar::stone::report::StonesReport,
    path: &Path,
) -> Result<(), Failure> {
    let flat = flat::Flat::of(design).map_err(|e| input(anyhow::anyhow!(e)))?;
    let svg = flat::stone_map(&flat, report, design.tolerance).ok_or_else(|| {
        Failure::Internal(anyhow::anyhow!(
            "the stones laid flat are not the stones built"
        ))
    })?;
    export::write_bytes(path, svg.as_bytes()).map_err(unwritten)?;
    say!(
        "{}: the setter's map, {} stones numbered",
        path.display(),
        report.count
    );
    Ok(())
}

fn refuse_stones_unset(
    design: &design::Design,
    stones: Option<&Path>,
    flag: &str,
) -> Result<(), Failure> {
    let sets_stones = design.patterns.iter().any(|p| {
        matches!(
            p.item,
            alankar::cluster::Item::Element(alankar::element::Element::Stone(_))
        )
    });
    match stones {
        Some(sp) if !sets_stones => Err(input(anyhow::anyhow!(
            "{flag} {}: the design sets no stones (give a [[pattern]] a stone = {{ cut = …, size_mm = … }})",
            sp.display()
        ))),
        _ => Ok(()),
    }
}

/// The stones of `built` as bodies beside its metal, each named by its number, material,
/// cut and size.
pub(crate) fn stones_beside(built: &pipeline::Built) -> Vec<export::Beside<'_>> {
    built
        .stones
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let st = &s.set.stone;
            export::Beside {
                name: format!(
                    "stone {}: {} {} {} mm",
                    k + 1,
                    st.material.map_or("stone", |m| m.name),
                    st.cut.name,
                    alankar::stone::shown(st.width_mm)
                ),
                mesh: &s.mesh,
                material: st.material.map_or("stone", |m| m.name),
                colour: st.colour(),
            }
        })
        .collect()
}

/// The preview: the piece and its stones, drawn from `view`, to `p`.
fn draw_preview(built: &pipeline::Built, view: render::View, p: &Path) -> Result<(), Failure> {
    let t = Instant::now();
    let o = render::Options {
        view,
        finish: render::Finish::of_metal(built.report.metal),
        ..render::Options::square(1024)
    };
    let pic = built.picture(&o).map_err(|e| Failure::Internal(e.into()))?;
    write_png(p, &pic)?;
    say!(
        "{}: drawn in {:.0} ms",
        p.display(),
        t.elapsed().as_secs_f64() * 1e3
    );
    Ok(())
}
