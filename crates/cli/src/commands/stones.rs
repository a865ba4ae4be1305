//! `alankar stones` and `alankar stone`: the library of cuts and materials listed, and
//! one stone made, weighed and written.

use alankar::stone::{self, Stone};

use crate::*;

pub(crate) fn list_stones(png: Option<&Path>) -> Result<(), Failure> {
    if let Some(path) = png {
        check_png_path(path)?;
        check_writable(path)?;
    }
    say!("cuts (size_mm is the girdle's width; length_mm its length, else width × ratio):");
    for c in stone::CUTS {
        let p = &c.proportions;
        let shape = match c.style {
            stone::Style::Brilliant | stone::Style::Step => format!(
                "table {:.0}%, crown {}°, pavilion {}°, girdle {:.1}%",
                p.table * 100.0,
                p.crown_deg,
                p.pavilion_deg,
                p.girdle * 100.0
            ),
            stone::Style::Cabochon | stone::Style::Rose => format!(
                "height {:.0}%, girdle {:.0}%",
                p.height * 100.0,
                p.girdle * 100.0
            ),
            stone::Style::Flat => format!(
                "thickness {:.0}%, table {:.0}%, bevel {}°",
                p.height * 100.0,
                p.table * 100.0,
                p.crown_deg
            ),
        };
        say!(
            "  {:<14} {} — ratio {}, {shape}; {} unless given",
            c.name,
            c.title,
            c.ratio,
            c.material
        );
    }
    say!("  a kundan, polki or cabochon may be cut to a unit's outline: unit = {{ name = \"jau\", size_mm = 5 }} in place of size_mm");
    say!(
        "parameters (fractions of the girdle's width, angles in degrees; size_mm {} to {}):",
        stone::SIZE_RANGE_MM.0,
        stone::SIZE_RANGE_MM.1
    );
    for (key, low, high, what) in stone::PARAMETERS {
        say!("  {key:<14} {what} ({low} to {high})");
    }
    say!(
        "materials (density g/cm³; or give density, {} to {}):",
        stone::DENSITY_RANGE.0,
        stone::DENSITY_RANGE.1
    );
    for m in stone::MATERIALS {
        say!("  {:<14} {} {}", m.key, m.name, m.density);
    }
    if let Some(path) = png {
        let mut cells = Vec::new();
        for c in stone::CUTS {
            let s = Stone::new(c.name, 6.0, None).map_err(input)?;
            let mesh = s.mesh(alankar::Tolerance::default()).map_err(input)?;
            let pic = drawn(&mesh, &s, 320)?;
            let size = format!(
                "{} x {} mm",
                stone::shown(s.width_mm),
                stone::shown(s.length_mm)
            );
            let weight = stone::carats(mesh.volume(), s.density);
            cells.push((
                pic,
                format!("{} {size}\n{} {weight:.2} ct", c.name, c.material),
            ));
        }
        write_png(path, &commands::gallery::contact_sheet(&cells, 320))?;
        say!("{}: {} cuts drawn", path.display(), cells.len());
    }
    Ok(())
}

/// The stone drawn from above and aside, in its colour, `side` pixels square.
fn drawn(mesh: &alankar::Mesh, s: &Stone, side: u32) -> Result<render::Image, Failure> {
    render::render(
        mesh,
        &render::Options {
            width: side,
            height: side,
            view: render::View {
                azimuth_deg: 30.0,
                elevation_deg: 40.0,
            },
            finish: render::Finish::Gem {
                colour: s.colour(),
                faceted: s.faceted(),
            },
            supersample: 2,
            two_sided: false,
            framing: render::Framing::Fit,
        },
    )
    .map_err(input)
}

/// `alankar stone`'s flags.
#[derive(clap::Args)]
pub(crate) struct StoneArgs {
    /// The cut (see `alankar stones`).
    pub(crate) cut: String,
    /// The girdle's width, mm.
    #[arg(long, default_value_t = 6.0, allow_negative_numbers = true)]
    pub(crate) size_mm: f64,
    /// The girdle's length, mm (default: the width times the cut's ratio).
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) length_mm: Option<f64>,
    /// The material (default: the cut's own).
    #[arg(long)]
    pub(crate) material: Option<String>,
    /// A density of its own, g/cm³, instead of a material's.
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) density: Option<f64>,
    /// A proportion as key=value (table, crown_deg, pavilion_deg, girdle, height).
    #[arg(long = "param", value_name = "KEY=VALUE")]
    pub(crate) params: Vec<String>,
    /// Write the stone as a solid here (.stl, .3mf, .obj).
    #[arg(short, long)]
    pub(crate) output: Option<PathBuf>,
    /// Draw it here (.png).
    #[arg(long)]
    pub(crate) png: Option<PathBuf>,
}

pub(crate) fn make_stone(ask: &StoneArgs) -> Result<(), Failure> {
    let format = ask
        .output
        .as_deref()
        .map(|o| export::Format::of(o, false).map_err(|e| Failure::Input(e.into())))
        .transpose()?;
    if let Some(p) = &ask.png {
        check_png_path(p)?;
    }
    for p in ask.output.iter().chain(ask.png.iter()) {
        check_writable(p)?;
    }
    let mut s = Stone::new(&ask.cut, ask.size_mm, ask.length_mm).map_err(input)?;
    if let Some(m) = &ask.material {
        s = s.of(m).map_err(input)?;
    }
    if let Some(d) = ask.density {
        s = s.of_density(d).map_err(input)?;
    }
    for (k, v) in parse_params(&ask.params)? {
        s = s.with(&k, v).map_err(input)?;
    }
    let tol = alankar::Tolerance::default();
    let mesh = s.mesh(tol).map_err(input)?;
    let checks = alankar::check(&mesh);
    if !checks.is_valid() {
        return Err(Failure::Internal(anyhow::anyhow!(
            "the {} came out invalid: {}",
            s.cut.name,
            checks.problems()
        )));
    }
    say!(
        "{} {} × {} mm: depth {:.3} mm (crown {:.3}, girdle {:.3}, pavilion {:.3}), {:.4} mm³, {:.3} ct at {} g/cm³, {} triangles",
        s.cut.title,
        stone::shown(s.width_mm),
        stone::shown(s.length_mm),
        s.depth_mm(),
        s.crown_mm(),
        s.girdle_mm(),
        s.pavilion_mm(),
        checks.volume_mm3,
        stone::carats(checks.volume_mm3, s.density),
        s.density,
        mesh.triangles.len()
    );
    if let (Some(path), Some(format)) = (&ask.output, format) {
        let meta = export::Meta::new(s.cut.name, "silver", &format!("{} stone", s.cut.title));
        export::write_solid(path, format, &mesh, &checks, &meta).map_err(unwritten)?;
        say!("{}: written", path.display());
    }
    if let Some(path) = &ask.png {
        write_png(path, &drawn(&mesh, &s, 768)?)?;
        say!("{}: drawn", path.display());
    }
    Ok(())
}
