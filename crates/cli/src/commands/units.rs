//! `alankar units` and `alankar unit`: the library of semantic units listed, and one drawn.

use crate::*;

pub(crate) fn list_units(
    svg_path: Option<&Path>,
    size_mm: f64,
    names: bool,
) -> Result<(), Failure> {
    if names {
        for def in units::LIBRARY {
            say!("{}", def.name);
        }
        return Ok(());
    }
    let mut entries = Vec::new();
    for def in units::LIBRARY {
        let p = units::profile(&UnitSpec::new(def.name, size_mm)).map_err(input)?;
        if svg_path.is_none() {
            let aliases = if def.aliases.is_empty() {
                String::new()
            } else {
                format!(" (also: {})", def.aliases.join(", "))
            };
            say!("{}{aliases} — {}", def.name, p.symmetry);
            say!("    {}", def.looks);
            say!(
                "    {:<12} {} ({}..={} mm)",
                "size_mm",
                def.size_is,
                units::SIZE_RANGE_MM.0,
                units::SIZE_RANGE_MM.1
            );
            for q in def.params {
                say!(
                    "    {:<12} {} (default {}, {}..={})",
                    q.name,
                    q.meaning,
                    q.default,
                    q.min,
                    q.max
                );
            }
            for rule in def.rules {
                say!("    {:<12} {rule}", "rule");
            }
        }
        entries.push(svg::Entry {
            label: vec![def.name.to_string(), p.symmetry.to_string()],
            profile: p,
        });
    }
    if let Some(path) = svg_path {
        check_svg_path(path)?;
        let title = format!("Alankar semantic units, size_mm = {size_mm}, true scale (defaults)");
        let doc = svg::sheet(&entries, 6, &title);
        export::write_bytes(path, doc.as_bytes()).map_err(unwritten)?;
        say!("{}: {} units drawn", path.display(), entries.len());
    }
    Ok(())
}

pub(crate) fn draw_unit(
    name: &str,
    params: &[String],
    size_mm: f64,
    svg_path: Option<&Path>,
) -> Result<(), Failure> {
    let mut spec = UnitSpec::new(name, size_mm);
    for (k, v) in parse_params(params)? {
        spec = spec.with(&k, v);
    }
    if let Some(path) = svg_path {
        check_svg_path(path)?;
    }
    let p = units::profile(&spec).map_err(input)?;
    let (lo, hi) = p.bounds();
    say!(
        "{}: {}, {:.3} × {:.3} mm, area {:.4} mm², symmetry residual {:.1e} mm",
        p.name,
        p.symmetry,
        hi.x - lo.x,
        hi.y - lo.y,
        p.area(),
        p.symmetry_residual()
    );
    if let Some(path) = svg_path {
        let mut label = vec![p.name.to_string(), p.symmetry.to_string()];
        label.extend(spec.params.iter().map(|(k, v)| format!("{k} = {v}")));
        let doc = svg::sheet(
            &[svg::Entry { profile: p, label }],
            1,
            &format!("size_mm = {size_mm}"),
        );
        export::write_bytes(path, doc.as_bytes()).map_err(unwritten)?;
        say!("{}: drawn", path.display());
    }
    Ok(())
}
