//! `alankar render`: a design or a mesh file drawn in metal, one view or a turntable.

use crate::*;

/// What `alankar render` draws.
enum Drawn {
    /// A design, built: its metal and its stones.
    Design(Box<pipeline::Built>),
    /// A mesh read from a file.
    Mesh(alankar::Mesh),
}

pub(crate) fn render(
    path: &Path,
    png: &Path,
    view: Option<&str>,
    size: u32,
    metal: Option<&str>,
    turntable: Option<u32>,
    limits: design::Limits,
) -> Result<(), Failure> {
    check_png_path(png)?;
    check_writable(png)?;
    let view = view
        .map(render::View::parse)
        .transpose()
        .map_err(|e| input(anyhow::anyhow!(e)))?;
    if let Some(m) = metal {
        if alankar::metal::metal(m).is_none() {
            return Err(input(anyhow::anyhow!(
                "metal {m:?}: allowed: {}",
                alankar::metal::known_keys()
            )));
        }
    }
    if let Some(n) = turntable {
        if !(1..=72).contains(&n) {
            return Err(input(anyhow::anyhow!(
                "--turntable {n}: allowed 1 to 72 views"
            )));
        }
    }
    let is_design = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    // A design is drawn with its stones; a mesh as it is.
    let (drawn, metal_key, view) = if is_design {
        let design = design::load_within(path, limits).map_err(|e| Failure::Input(e.into()))?;
        let built = build_or_fail(path, &design)?;
        let v = view.unwrap_or_else(|| piece_view(&design));
        let metal = built.report.metal.to_string();
        (Drawn::Design(Box::new(built)), metal, v)
    } else {
        let mesh = alankar::import::read_mesh(path).map_err(input)?;
        (
            Drawn::Mesh(mesh),
            "22k".to_string(),
            view.unwrap_or(render::View::ISO),
        )
    };
    let mesh = match &drawn {
        Drawn::Design(b) => &b.mesh,
        Drawn::Mesh(m) => m,
    };
    let finish = render::Finish::of_metal(metal.unwrap_or(&metal_key));
    let t = Instant::now();
    let closed = alankar::check::edges_closed_and_oriented(mesh);
    let pic = match turntable {
        Some(n) => render::turntable(mesh, finish, n, view.elevation_deg, size.clamp(16, 2048)),
        None => {
            let o = render::Options {
                width: size,
                height: size,
                view,
                finish,
                supersample: 2,
                two_sided: !closed,
                framing: render::Framing::Fit,
            };
            match &drawn {
                Drawn::Design(b) => b.picture(&o),
                Drawn::Mesh(m) => render::render(m, &o),
            }
        }
    }
    .map_err(input)?;
    write_png(png, &pic)?;
    say!(
        "{}: {} × {} drawn from {} triangles in {:.0} ms",
        png.display(),
        pic.width,
        pic.height,
        mesh.triangles.len(),
        t.elapsed().as_secs_f64() * 1e3
    );
    Ok(())
}
