//! `alankar pack`: bubble packing of a test domain or a design's face.

use crate::*;

/// `alankar pack`'s flags.
#[derive(clap::Args)]
pub(crate) struct PackArgs {
    /// The test surface: disk, square, cylinder, sphere or torus.
    #[arg(long, default_value = "disk")]
    pub(crate) surface: String,
    /// Pack a design's piece instead, with its first `layout = "bubbles"` pattern's
    /// settings (the spacing and field flags are then ignored).
    #[arg(long)]
    pub(crate) design: Option<PathBuf>,
    /// The centre-to-centre spacing h (the bubble diameter), mm.
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    pub(crate) spacing: f64,
    /// Size bubbles by curvature (small where it bends), between --min and --max.
    #[arg(long)]
    pub(crate) adaptive: bool,
    /// Grade the spacing as h·(0.2 + |x|) (smallest along x = 0), between --min and --max.
    #[arg(long)]
    pub(crate) graded: bool,
    /// The smallest spacing for --adaptive or --graded, mm (default spacing/4).
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) min: Option<f64>,
    /// The largest, mm (default the spacing).
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) max: Option<f64>,
    /// Start from random positions instead of the quadtree.
    #[arg(long)]
    pub(crate) random: bool,
    /// The seed.
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Write the metrics here (.json).
    #[arg(long)]
    pub(crate) report: Option<PathBuf>,
    /// Write the triangulated centres here (.obj).
    #[arg(long)]
    pub(crate) mesh: Option<PathBuf>,
    /// Draw the triangulation here (.svg): the chart, or the front of a closed surface.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// The same picture as a PNG, 1200 pixels wide.
    #[arg(long)]
    pub(crate) png: Option<PathBuf>,
}

pub(crate) fn pack(a: &PackArgs) -> Result<(), Failure> {
    use alankar::pack::{self, SizeField, Start};
    if let Some(path) = &a.design {
        return pack_design(path, a);
    }
    let domain = pack::reference_domain(&a.surface).ok_or_else(|| {
        input(anyhow::anyhow!(
            "--surface {:?}: allowed: {}",
            a.surface,
            pack::REFERENCE_DOMAINS.join(", ")
        ))
    })?;
    let positive = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 && v <= 10.0 {
            Ok(v)
        } else {
            Err(input(anyhow::anyhow!(
                "--{name} {v}: a spacing from 0 to 10 mm (the test surfaces are about 1 mm across)"
            )))
        }
    };
    let h = positive("spacing", a.spacing)?;
    let lo = positive("min", a.min.unwrap_or(h / 4.0))?;
    let hi = positive("max", a.max.unwrap_or(h))?;
    if lo > hi {
        return Err(input(anyhow::anyhow!("--min {lo} is more than --max {hi}")));
    }
    let field = if a.adaptive && a.graded {
        return Err(input(anyhow::anyhow!(
            "give one of --adaptive and --graded"
        )));
    } else if a.adaptive {
        SizeField::Curvature {
            angle: h * 2.0,
            min: lo,
            max: hi,
            gradation: 0.3,
        }
    } else if a.graded {
        SizeField::graded_across_x(h)
    } else {
        SizeField::Uniform(h)
    };
    let options = pack::Options {
        field,
        seed: a.seed,
        start: if a.random {
            Start::Random
        } else {
            Start::Quadtree
        },
        ..pack::Options::uniform(h)
    };
    let start = if a.random { "random" } else { "quadtree" };
    pack_and_report(&domain, &options, start, a)
}

/// Packs a design's piece with its first bubbles pattern's settings.
fn pack_design(path: &Path, a: &PackArgs) -> Result<(), Failure> {
    use alankar::design::Layout;
    let d = design::load(path).map_err(input)?;
    let ask = d
        .patterns
        .iter()
        .find_map(|p| match &p.layout {
            Layout::Bubbles { ask, .. } => Some(ask.clone()),
            _ => None,
        })
        .ok_or_else(|| {
            input(anyhow::anyhow!(
                "{}: no [[pattern]] with layout = \"bubbles\" to pack",
                path.display()
            ))
        })?;
    let (domain, options) =
        alankar::pack::piece::domain_of(&d.piece, &ask).map_err(|e| input(anyhow::anyhow!(e)))?;
    pack_and_report(&domain, &options, "quadtree", a)
}

fn pack_and_report(
    domain: &alankar::pack::Domain,
    options: &alankar::pack::Options,
    start: &str,
    a: &PackArgs,
) -> Result<(), Failure> {
    use alankar::pack;
    let h = options.field.max_spacing();
    let t = Instant::now();
    let packing = pack::pack(domain, options).map_err(input)?;
    let tri = pack::mesh::triangulate(domain, &packing.bubbles);
    let wall_ms = t.elapsed().as_secs_f64() * 1e3;
    let m = tri.metrics();
    let report = serde_json::json!({
        "surface": domain.name,
        "spacing_mm": h,
        "field": format!("{:?}", options.field),
        "start": start,
        "seed": options.seed,
        "expected_uniform": pack::expected_count(domain.area, h),
        "metrics": m,
        "iterations": packing.iterations,
        "converged": packing.converged,
        "residual": packing.residual,
        "added": packing.added,
        "removed": packing.removed,
        "wall_ms": wall_ms,
    });
    say!(
        "{}: {} bubbles, {:.1}% valence 6, min angle {:.1}°, mean min angle {:.1}°, {:.1}% ≥ 50°, radius ratio {:.4}, edge/h {:.3} ± {:.3}, {} iterations{}, {:.0} ms",
        domain.name,
        m.bubbles,
        m.valence6_percent,
        m.min_angle_deg,
        m.mean_min_angle_deg,
        m.min_angle_50_percent,
        m.mean_radius_ratio,
        m.edge_over_h_mean,
        m.edge_over_h_cv,
        packing.iterations,
        if packing.converged { " (converged)" } else { " (cap)" },
        wall_ms
    );
    if let Some(p) = &a.report {
        let json = serde_json::to_string_pretty(&report)
            .context("serialising the metrics")
            .map_err(Failure::Internal)?;
        export::write_bytes(p, json.as_bytes()).map_err(unwritten)?;
    }
    if let Some(p) = &a.mesh {
        export::write_bytes(p, tri.obj().as_bytes()).map_err(unwritten)?;
    }
    if let Some(p) = &a.svg {
        export::write_bytes(p, tri.svg().as_bytes()).map_err(unwritten)?;
    }
    if let Some(p) = &a.png {
        let bytes = tri
            .png(1200)
            .map_err(|e| Failure::Internal(anyhow::anyhow!(e)))?;
        export::write_bytes(p, &bytes).map_err(unwritten)?;
    }
    Ok(())
}
