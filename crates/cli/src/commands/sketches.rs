//! `alankar sketch`: a constrained sketch solved, its report and drawing.

use crate::*;

/// `--param key=value` flags as a map.
pub(crate) fn parse_params(
    params: &[String],
) -> Result<std::collections::BTreeMap<String, f64>, Failure> {
    let mut out = std::collections::BTreeMap::new();
    for kv in params {
        let (k, v) = kv.split_once('=').ok_or_else(|| {
            input(anyhow::anyhow!(
                "--param {kv:?}: write it as key=value, e.g. aspect=0.4"
            ))
        })?;
        let value: f64 = v
            .trim()
            .parse()
            .map_err(|_| input(anyhow::anyhow!("--param {kv:?}: {v:?} is not a number")))?;
        out.insert(k.trim().to_string(), value);
    }
    Ok(out)
}

pub(crate) fn solve_sketch(
    what: &str,
    params: &[String],
    svg_path: Option<&Path>,
    report_path: Option<&Path>,
) -> Result<(), Failure> {
    if let Some(p) = svg_path {
        check_svg_path(p)?;
    }
    let overrides = parse_params(params)?;
    let s = match sketch::library(what) {
        Some(s) if !Path::new(what).exists() => s,
        _ => {
            let text =
                design::read_regular(Path::new(what), design::MAX_SKETCH_BYTES).map_err(|e| {
                    input(anyhow::anyhow!(
                        "{what}: cannot read the sketch ({e}); library sketches: {}",
                        sketch::LIBRARY
                            .iter()
                            .map(|(n, _)| *n)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ))
                })?;
            sketch::Sketch::parse(&text, what).map_err(input)?
        }
    };
    let write_report = |r: &sketch::SolveReport| -> Result<(), Failure> {
        if let Some(p) = report_path {
            let json = serde_json::to_string_pretty(r)
                .context("serialising the report")
                .map_err(Failure::Internal)?;
            export::write_bytes(p, json.as_bytes()).map_err(unwritten)?;
        }
        Ok(())
    };
    let solved = match s.solve(&overrides) {
        Ok(solved) => solved,
        Err(e) => {
            if let sketch::SketchError::Unsolvable { report, .. } = &e {
                write_report(report)?;
            }
            return Err(input(e));
        }
    };
    let r = &solved.report;
    let (lo, hi) = solved.profile.bounds();
    say!(
        "{what}: {}, {} degrees of freedom ({} unknowns, {} equations), residual {:.1e} mm in {} iterations; outline {:.3} × {:.3} mm, area {:.4} mm²",
        r.status,
        r.dof,
        r.unknowns,
        r.equations,
        r.residual,
        r.iterations,
        hi.x - lo.x,
        hi.y - lo.y,
        solved.profile.area()
    );
    if !r.movable.is_empty() {
        say!("can still move: {}", r.movable.join(", "));
    }
    for d in &r.redundant {
        say!("redundant: {d}");
    }
    write_report(r)?;
    if let Some(p) = svg_path {
        let doc = sketch::svg::draw(&solved, &format!("{what}: {}, DOF {}", r.status, r.dof));
        export::write_bytes(p, doc.as_bytes()).map_err(unwritten)?;
        say!("{}: drawn", p.display());
    }
    Ok(())
}
