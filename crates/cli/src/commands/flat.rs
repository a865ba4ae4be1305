//! `alankar flat`: a design's motifs laid flat (SVG, DXF).

use crate::*;

pub(crate) fn lay_flat(
    path: &Path,
    svg_path: Option<&Path>,
    dxf_path: Option<&Path>,
    limits: design::Limits,
) -> Result<(), Failure> {
    if svg_path.is_none() && dxf_path.is_none() {
        return Err(input(anyhow::anyhow!(
            "say where to draw it: --svg FILE.svg and/or --dxf FILE.dxf"
        )));
    }
    if let Some(p) = svg_path {
        check_svg_path(p)?;
    }
    if let Some(p) = dxf_path {
        check_extension(p, "dxf", "the drawing must be a .dxf file")?;
    }
    let design = design::load_within(path, limits).map_err(input)?;
    let flat =
        flat::Flat::of(&design).map_err(|m| input(anyhow::anyhow!("{}: {m}", path.display())))?;
    let write = |p: &Path, text: String| export::write_bytes(p, text.as_bytes()).map_err(unwritten);
    if let Some(p) = svg_path {
        write(p, flat.svg())?;
    }
    if let Some(p) = dxf_path {
        write(p, flat.dxf())?;
    }
    let layers: Vec<String> = flat
        .layers
        .iter()
        .map(|l| format!("{} {}", l.name.to_ascii_lowercase(), l.shapes.len()))
        .collect();
    let how = if flat.outline.is_some() {
        "laid flat".to_string()
    } else {
        format!("unrolled (cut at {:.2} mm)", flat.seam)
    };
    say!(
        "{}: {:.2} × {:.2} mm {how}, {} closed loops, {} beads, {} wires; shapes: {}",
        path.display(),
        flat.size.x,
        flat.size.y,
        flat.loops(),
        flat.beads.len(),
        flat.wire_runs(),
        layers.join(", ")
    );
    Ok(())
}
