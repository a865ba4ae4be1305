//! `alankar`: the command line. Parses flags into validated options and calls the library.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use clap::{Parser, Subcommand};

use alankar::units::{self, svg, UnitSpec};
use alankar::{design, export, flat, pipeline, render, sketch};

mod studio;

/// Alankar designs traditional Indian jewellery and makes it manufacturable.
#[derive(Parser)]
#[command(name = "alankar", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    #[command(flatten)]
    limits: LimitArgs,
}

/// The work a design may ask for, checked before a build starts; raise a limit
/// deliberately for a design that needs more.
#[derive(clap::Args)]
struct LimitArgs {
    /// The most motifs a design may place (bubbles included).
    #[arg(long, global = true, value_name = "N", default_value_t = design::MAX_FEATURES)]
    max_motifs: usize,
    /// The most triangles a design may be estimated to need.
    #[arg(long, global = true, value_name = "N", default_value_t = design::MAX_TRIANGLES)]
    max_triangles: usize,
    /// The most memory a build may be estimated to need, MB.
    #[arg(long, global = true, value_name = "MB", default_value_t = design::MAX_MEMORY_MB)]
    max_memory_mb: usize,
}

impl LimitArgs {
    fn limits(&self) -> design::Limits {
        design::Limits {
            motifs: self.max_motifs,
            triangles: self.max_triangles,
            memory_mb: self.max_memory_mb,
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Build a design into a checked, watertight solid.
    ///
    /// Example: alankar build designs/bangle-hearts.toml -o bangle.stl --report bangle.json
    Build {
        /// The design file (TOML).
        design: PathBuf,
        /// The solid to write: .stl (binary; --ascii for text), .3mf or .obj. Default:
        /// the design's name with .stl, here.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Also write the JSON report here.
        #[arg(long)]
        report: Option<PathBuf>,
        /// Also draw the solid, shaded in its metal, to this PNG.
        #[arg(long)]
        preview: Option<PathBuf>,
        /// The preview's view: front, top, iso, back, side or AZ,EL degrees (default: the
        /// piece's own).
        #[arg(long)]
        view: Option<String>,
        /// Write the STL as text instead of binary.
        #[arg(long)]
        ascii: bool,
    },
    /// Draw a design or a mesh file, shaded in metal, to PNG.
    ///
    /// Example: alankar render designs/bangle-hearts.toml --png bangle.png --view iso --size 1024
    Render {
        /// A design (.toml) or a mesh (.stl, .3mf, .obj).
        input: PathBuf,
        /// The picture to write (.png).
        #[arg(long)]
        png: PathBuf,
        /// front, top, iso, back, side or AZ,EL degrees (default: a design's piece's own,
        /// iso for a mesh).
        #[arg(long)]
        view: Option<String>,
        /// Picture side, pixels (a turntable's cell).
        #[arg(long, default_value_t = 1024)]
        size: u32,
        /// The metal to show (default: the design's, 22k for a mesh).
        #[arg(long)]
        metal: Option<String>,
        /// A contact sheet of this many views round the piece instead of one.
        #[arg(long)]
        turntable: Option<u32>,
    },
    /// Make variations of a design that stay traditional (units swapped within their
    /// symmetry class, counts, sizes, radii, operations, layouts, metal), each a design
    /// file, a checked solid and a picture, with a labelled contact sheet.
    ///
    /// Example: alankar gallery designs/bangle-hearts.toml --count 48 --seed 7 --out gallery
    Gallery {
        /// The design file (TOML).
        design: PathBuf,
        /// How many variations (1 to 1000).
        #[arg(long, default_value_t = 24)]
        count: usize,
        /// The seed: the same seed gives the same gallery.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// A new (or empty) directory to write them into.
        #[arg(long)]
        out: PathBuf,
        /// Each variation's picture side, pixels (the contact sheet's cells are half).
        #[arg(long, default_value_t = 512)]
        size: u32,
    },
    /// Serve the studio: design in the browser, see the piece live, download the files.
    ///
    /// Example: alankar studio --port 8780   (then open the URL it prints)
    Studio {
        /// The port (0 picks a free one).
        #[arg(long, default_value_t = 8780)]
        port: u16,
        /// The address to listen on; anything but 127.0.0.1 lets other machines in
        /// (0.0.0.0: every machine that can reach this one; a warning says so).
        #[arg(long, default_value = "127.0.0.1")]
        host: std::net::IpAddr,
        /// A folder of designs whose sketch files a design may name, relative to it
        /// (`designs`); without it the studio reads no file, and a design's sketches
        /// come with it from the page.
        #[arg(long)]
        designs: Option<PathBuf>,
    },
    /// Check a mesh file as a solid: closed, oriented, manifold, self-intersections,
    /// shells; its volume, area, size and weight in every metal.
    ///
    /// Example: alankar check bangle.stl --json checks.json
    Check {
        /// The mesh (.stl, .3mf, .obj).
        mesh: PathBuf,
        /// Also write the findings as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// Lay a design's pattern flat at true scale (a bangle unrolled), for piercing,
    /// cutting or etching.
    ///
    /// Example: alankar flat designs/bangle-hearts-pierced.toml --svg flat.svg --dxf flat.dxf
    Flat {
        /// The design file (TOML).
        design: PathBuf,
        /// Write the drawing as SVG here.
        #[arg(long)]
        svg: Option<PathBuf>,
        /// Write the drawing as DXF (closed polylines, a layer per operation) here.
        #[arg(long)]
        dxf: Option<PathBuf>,
    },
    /// Solve a constrained sketch and draw it with its constraints marked.
    ///
    /// Example: alankar sketch designs/sketches/lotus-window.toml --param size_mm=5 --svg s.svg
    Sketch {
        /// The sketch file (TOML), or the name of a library sketch (jau, gole-trikon,
        /// tikhi-choki, khanch-koyali).
        sketch: String,
        /// A parameter as key=value; repeat for several.
        #[arg(long = "param", value_name = "KEY=VALUE")]
        params: Vec<String>,
        /// Draw the solved sketch here (.svg).
        #[arg(long)]
        svg: Option<PathBuf>,
        /// Write the solve report (DOF, residual, iterations, diagnostics) here (.json).
        #[arg(long)]
        report: Option<PathBuf>,
    },
    /// List every semantic unit with its symmetry class and parameters, or draw them all.
    ///
    /// Example: alankar units --svg catalogue.svg
    Units {
        /// Draw the catalogue, labelled, at true scale, to this SVG file.
        #[arg(long)]
        svg: Option<PathBuf>,
        /// The size_mm every unit is drawn at.
        #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
        size_mm: f64,
        /// Print only the names, one per line.
        #[arg(long)]
        names: bool,
    },
    /// Pack bubbles on a test surface and report the triangulated centres' quality.
    ///
    /// Example: alankar pack --surface disk --spacing 0.019 --report metrics.json --mesh disk.obj
    Pack(PackArgs),
    /// Draw one unit with chosen parameters.
    ///
    /// Example: alankar unit jau --param aspect=0.3 --size-mm 4 --svg jau.svg
    Unit {
        /// The unit's name (see `alankar units`).
        name: String,
        /// A parameter as key=value; repeat for several.
        #[arg(long = "param", value_name = "KEY=VALUE")]
        params: Vec<String>,
        /// The unit's size_mm.
        #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
        size_mm: f64,
        /// Draw it to this SVG file.
        #[arg(long)]
        svg: Option<PathBuf>,
    },
}

/// Prints a line to stdout; a closed pipe (`alankar units | head`) is not an error.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

/// Bad input exits 2; internal failures 1; a mesh read that is not a valid solid 3
/// (its defects already printed); an output the file system would not take 4;
/// an interruption (SIGINT, SIGTERM) 130.
enum Failure {
    Input(anyhow::Error),
    Internal(anyhow::Error),
    Invalid,
    Output(anyhow::Error),
}

/// A write that failed: the file system's refusal (a missing or read-only directory, a
/// full disk) is the user's to fix; a refused mesh is ours.
fn unwritten(e: export::ExportError) -> Failure {
    match e {
        export::ExportError::Io { .. } => Failure::Output(e.into()),
        other => Failure::Internal(other.into()),
    }
}

/// Refuses, before any work, an output whose directory is missing or will not take a
/// file (read-only, full): the same error the write would give, without the wait.
fn check_writable(path: &Path) -> Result<(), Failure> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let refuse =
        |why: String| Failure::Output(anyhow::anyhow!("cannot write {}: {why}", path.display()));
    if !dir.is_dir() {
        return Err(refuse(format!(
            "the directory {} does not exist",
            dir.display()
        )));
    }
    if path.is_dir() {
        return Err(refuse("it is a directory".into()));
    }
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let probe = dir.join(format!(".{name}.probe{}", std::process::id()));
    let made = std::fs::File::create(&probe).and_then(|mut f| {
        use std::io::Write as _;
        f.write_all(&[0; 4096])?;
        f.sync_all()
    });
    let _ = std::fs::remove_file(&probe);
    made.map_err(|e| refuse(e.to_string()))
}

/// On SIGINT or SIGTERM: removes what is half written, leaves every output as it was
/// or complete, and exits 130.
fn stop_cleanly_when_interrupted() {
    let _ = ctrlc::set_handler(|| {
        let removed = export::abandon_writes();
        eprintln!(
            "interrupted: stopped{}; every output is complete or as it was",
            if removed > 0 {
                format!(" ({removed} half-written file(s) removed)")
            } else {
                String::new()
            }
        );
        std::process::exit(130);
    });
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let limits = cli.limits.limits();
    // The studio stops on Ctrl-C by itself, finishing the requests in flight.
    if !matches!(cli.command, Command::Studio { .. }) {
        stop_cleanly_when_interrupted();
    }
    let result = match cli.command {
        Command::Build {
            design,
            output,
            report,
            preview,
            view,
            ascii,
        } => build(
            &design,
            output,
            report.as_deref(),
            preview.as_deref(),
            view.as_deref(),
            ascii,
            limits,
        ),
        Command::Render {
            input,
            png,
            view,
            size,
            metal,
            turntable,
        } => render(
            &input,
            &png,
            view.as_deref(),
            size,
            metal.as_deref(),
            turntable,
            limits,
        ),
        Command::Check { mesh, json } => check_file(&mesh, json.as_deref()),
        Command::Studio {
            port,
            host,
            designs,
        } => {
            let config = studio::Config {
                addr: std::net::SocketAddr::new(host, port),
                limits,
                designs,
            };
            studio::serve(config).map_err(Failure::Internal)
        }
        Command::Gallery {
            design,
            count,
            seed,
            out,
            size,
        } => gallery(&design, count, seed, &out, size),
        Command::Sketch {
            sketch,
            params,
            svg,
            report,
        } => solve_sketch(&sketch, &params, svg.as_deref(), report.as_deref()),
        Command::Flat { design, svg, dxf } => {
            lay_flat(&design, svg.as_deref(), dxf.as_deref(), limits)
        }
        Command::Units {
            svg,
            size_mm,
            names,
        } => list_units(svg.as_deref(), size_mm, names),
        Command::Unit {
            name,
            params,
            size_mm,
            svg,
        } => draw_unit(&name, &params, size_mm, svg.as_deref()),
        Command::Pack(args) => pack(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
        Err(Failure::Internal(e)) => {
            eprintln!("internal error: {e:#}");
            ExitCode::from(1)
        }
        Err(Failure::Invalid) => ExitCode::from(3),
        Err(Failure::Output(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(4)
        }
    }
}

fn build(
    path: &Path,
    output: Option<PathBuf>,
    report: Option<&Path>,
    preview: Option<&Path>,
    view: Option<&str>,
    ascii: bool,
    limits: design::Limits,
) -> Result<(), Failure> {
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
    let design = design::load_within(path, limits).map_err(|e| Failure::Input(e.into()))?;
    for p in std::iter::once(output.as_path())
        .chain(report)
        .chain(preview)
    {
        check_writable(p)?;
    }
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
    export::write_solid(&output, format, &built.mesh, &built.report.checks, &meta)
        .map_err(unwritten)?;
    let mut r = built.report;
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
    for w in &r.warnings {
        say!("warning: {w}");
    }
    say!(
        "built in {:.0} ms (+{:.0} ms writing)",
        r.timings_ms.total_ms,
        r.timings_ms.write_ms
    );
    if let Some(p) = preview {
        let t = Instant::now();
        let o = render::Options {
            view: view.unwrap_or_else(|| piece_view(&design)),
            finish: render::Finish::of_metal(r.metal),
            ..render::Options::square(1024)
        };
        let pic = render::render(&built.mesh, &o).map_err(|e| Failure::Internal(e.into()))?;
        write_png(p, &pic)?;
        say!(
            "{}: drawn in {:.0} ms",
            p.display(),
            t.elapsed().as_secs_f64() * 1e3
        );
    }
    Ok(())
}

/// The view a piece is best seen from: a pendant, plate or stud face-on from a little
/// below its top, a band from above one side, a bell from a little above.
fn piece_view(design: &design::Design) -> render::View {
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
fn build_or_fail(path: &Path, design: &design::Design) -> Result<pipeline::Built, Failure> {
    pipeline::build(design).map_err(|e| match e {
        pipeline::BuildError::Design(m) => {
            Failure::Input(anyhow::anyhow!("{}: {m}", path.display()))
        }
        other => Failure::Internal(anyhow::Error::new(other).context(path.display().to_string())),
    })
}

fn check_png_path(path: &Path) -> Result<(), Failure> {
    check_extension(path, "png", "the picture must be a .png file")
}

fn write_png(path: &Path, pic: &render::Image) -> Result<(), Failure> {
    let bytes = pic
        .png()
        .map_err(|e| Failure::Internal(anyhow::anyhow!(e)))?;
    export::write_bytes(path, &bytes).map_err(unwritten)
}

fn render(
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
    let (mesh, metal_key, view) = if is_design {
        let design = design::load_within(path, limits).map_err(|e| Failure::Input(e.into()))?;
        let built = build_or_fail(path, &design)?;
        let v = view.unwrap_or_else(|| piece_view(&design));
        (built.mesh, built.report.metal.to_string(), v)
    } else {
        let mesh = alankar::import::read_mesh(path).map_err(input)?;
        (mesh, "22k".to_string(), view.unwrap_or(render::View::ISO))
    };
    let finish = render::Finish::of_metal(metal.unwrap_or(&metal_key));
    let t = Instant::now();
    let closed = alankar::solid::edges_closed_and_oriented(&mesh);
    let pic = match turntable {
        Some(n) => render::turntable(&mesh, finish, n, view.elevation_deg, size.clamp(16, 2048)),
        None => render::render(
            &mesh,
            &render::Options {
                width: size,
                height: size,
                view,
                finish,
                supersample: 2,
                two_sided: !closed,
                framing: render::Framing::Fit,
            },
        ),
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

fn check_file(path: &Path, json: Option<&Path>) -> Result<(), Failure> {
    let t = Instant::now();
    let bodies = alankar::import::read_bodies(path).map_err(input)?;
    let mesh = alankar::import::merged(&bodies);
    let c = alankar::solid::check(&mesh);
    let area = mesh.area();
    let (lo, hi) = mesh.bounds().unwrap_or_default();
    let size = hi - lo;
    let yes = |b: bool| if b { "yes" } else { "NO" };
    say!(
        "{}: {} triangles, {} vertices",
        path.display(),
        mesh.triangles.len(),
        mesh.vertices.len()
    );
    say!(
        "  closed:     {} ({} open edges)",
        yes(c.closed),
        c.open_edges
    );
    if c.open_edges > 0 {
        let open = alankar::solid::open_edges(&mesh);
        for (a, b) in open.iter().take(3) {
            let (p, q) = (mesh.vertices[*a as usize], mesh.vertices[*b as usize]);
            say!(
                "    open edge ({:.3}, {:.3}, {:.3}) to ({:.3}, {:.3}, {:.3}) mm",
                p.x,
                p.y,
                p.z,
                q.x,
                q.y,
                q.z
            );
        }
        if open.len() > 3 {
            say!("    … and {} more", open.len() - 3);
        }
    }
    say!(
        "  oriented:   {} ({} misoriented edges)",
        yes(c.oriented),
        c.misoriented_edges
    );
    say!(
        "  manifold:   {} ({} non-manifold edges, {} pinched vertices)",
        yes(c.manifold),
        c.non_manifold_edges,
        c.non_manifold_vertices
    );
    say!("  degenerate triangles:   {}", c.degenerate_triangles);
    say!("  non-finite vertices:    {}", c.non_finite_vertices);
    say!("  self-intersecting pairs: {}", c.self_intersections);
    say!("  shells:     {}", c.shells);
    if c.shells > 1 {
        for (k, (n, lo, hi)) in alankar::solid::shell_bounds(&mesh).iter().enumerate() {
            say!(
                "    shell {}: {n} triangles, ({:.3}, {:.3}, {:.3}) to ({:.3}, {:.3}, {:.3}) mm",
                k + 1,
                lo.x,
                lo.y,
                lo.z,
                hi.x,
                hi.y,
                hi.z
            );
        }
    }
    say!("  volume:     {:.4} mm³", c.volume_mm3);
    say!("  area:       {:.4} mm²", area);
    say!(
        "  size:       {:.3} × {:.3} × {:.3} mm",
        size.x,
        size.y,
        size.z
    );
    let mut weights = std::collections::BTreeMap::new();
    for m in alankar::metal::METALS {
        weights.insert(m.key, m.weight_g(c.volume_mm3));
    }
    say!(
        "  weight:     {}",
        alankar::metal::METALS
            .iter()
            .map(|m| format!("{} {:.2} g", m.key, weights[m.key]))
            .collect::<Vec<_>>()
            .join(", ")
    );
    // A file of several bodies (a 3MF's objects: a setting and its stones, the parts of a
    // set) is valid when each is a valid solid of one shell and none crosses another.
    let each: Vec<(String, alankar::solid::MeshChecks)> = bodies
        .iter()
        .map(|b| (b.name.clone(), alankar::solid::check(&b.mesh)))
        .collect();
    if bodies.len() > 1 {
        say!("  bodies:     {}", bodies.len());
        for ((name, bc), b) in each.iter().zip(&bodies) {
            say!(
                "    {name:?}: {} triangles, volume {:.4} mm³, {}",
                b.mesh.triangles.len(),
                bc.volume_mm3,
                if bc.is_valid() && bc.shells == 1 {
                    "a valid solid".to_string()
                } else {
                    format!("NOT a valid solid: {}; {} shells", bc.problems(), bc.shells)
                }
            );
        }
    }
    let apart =
        each.iter().all(|(_, bc)| bc.is_valid() && bc.shells == 1) && c.self_intersections == 0;
    let valid = if bodies.len() > 1 {
        apart
    } else {
        c.is_valid() && c.shells == 1
    };
    say!(
        "  verdict:    {} (checked in {:.0} ms)",
        if valid && bodies.len() > 1 {
            format!("{} valid solids, none crossing another", bodies.len())
        } else if valid {
            "a valid solid".to_string()
        } else if bodies.len() > 1 && c.self_intersections > 0 {
            format!(
                "NOT valid: {} bodies, and they cross each other ({} self-intersecting pairs)",
                bodies.len(),
                c.self_intersections
            )
        } else if bodies.len() > 1 {
            format!(
                "NOT valid: {} bodies, not every one a valid solid",
                bodies.len()
            )
        } else if c.is_valid() {
            format!("valid, but {} separate shells", c.shells)
        } else if c.shells > 1 {
            format!("NOT a valid solid: {}; {} shells", c.problems(), c.shells)
        } else {
            format!("NOT a valid solid: {}", c.problems())
        },
        t.elapsed().as_secs_f64() * 1e3
    );
    if let Some(p) = json {
        let doc = serde_json::json!({
            "file": path.display().to_string(),
            "checks": c,
            "valid": valid,
            "area_mm2": area,
            "size_mm": [size.x, size.y, size.z],
            "weight_g_by_metal": weights,
            "bodies": each.iter().zip(&bodies).map(|((name, bc), b)| serde_json::json!({
                "name": name,
                "triangles": b.mesh.triangles.len(),
                "checks": bc,
                "volume_mm3": bc.volume_mm3,
            })).collect::<Vec<_>>(),
        });
        let text = serde_json::to_string_pretty(&doc)
            .context("serialising the findings")
            .map_err(Failure::Internal)?;
        export::write_bytes(p, text.as_bytes()).map_err(unwritten)?;
    }
    if valid {
        Ok(())
    } else {
        Err(Failure::Invalid)
    }
}

fn input(e: impl Into<anyhow::Error>) -> Failure {
    Failure::Input(e.into())
}

fn check_svg_path(path: &Path) -> Result<(), Failure> {
    check_extension(path, "svg", "the drawing must be an .svg file")
}

/// Refuses `path` unless its extension is `ext` (any case), saying `what`.
fn check_extension(path: &Path, ext: &str, what: &str) -> Result<(), Failure> {
    let has = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    if has.eq_ignore_ascii_case(ext) {
        Ok(())
    } else {
        Err(input(anyhow::anyhow!("{}: {what}", path.display())))
    }
}

fn list_units(svg_path: Option<&Path>, size_mm: f64, names: bool) -> Result<(), Failure> {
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

fn draw_unit(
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

fn lay_flat(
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
        "{}: {:.2} × {:.2} mm {how}, {} closed loops; shapes: {}",
        path.display(),
        flat.size.x,
        flat.size.y,
        flat.loops(),
        layers.join(", ")
    );
    Ok(())
}

/// `--param key=value` flags as a map.
fn parse_params(params: &[String]) -> Result<std::collections::BTreeMap<String, f64>, Failure> {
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

fn solve_sketch(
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

/// `alankar pack`'s flags.
#[derive(clap::Args)]
struct PackArgs {
    /// The test surface: disk, square, cylinder, sphere or torus.
    #[arg(long, default_value = "disk")]
    surface: String,
    /// Pack a design's piece instead, with its first `layout = "bubbles"` pattern's
    /// settings (the spacing and field flags are then ignored).
    #[arg(long)]
    design: Option<PathBuf>,
    /// The centre-to-centre spacing h (the bubble diameter), mm.
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    spacing: f64,
    /// Size bubbles by curvature (small where it bends), between --min and --max.
    #[arg(long)]
    adaptive: bool,
    /// Grade the spacing as h·(0.2 + |x|) (smallest along x = 0), between --min and --max.
    #[arg(long)]
    graded: bool,
    /// The smallest spacing for --adaptive or --graded, mm (default spacing/4).
    #[arg(long, allow_negative_numbers = true)]
    min: Option<f64>,
    /// The largest, mm (default the spacing).
    #[arg(long, allow_negative_numbers = true)]
    max: Option<f64>,
    /// Start from random positions instead of the quadtree.
    #[arg(long)]
    random: bool,
    /// The seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Write the metrics here (.json).
    #[arg(long)]
    report: Option<PathBuf>,
    /// Write the triangulated centres here (.obj).
    #[arg(long)]
    mesh: Option<PathBuf>,
    /// Draw the triangulation here (.svg): the chart, or the front of a closed surface.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// The same picture as a PNG, 1200 pixels wide.
    #[arg(long)]
    png: Option<PathBuf>,
}

fn pack(a: &PackArgs) -> Result<(), Failure> {
    use alankar::pack::{self, SizeField, Start};
    if let Some(path) = &a.design {
        return pack_design(path, a);
    }
    let domain = pack::test_domain(&a.surface).ok_or_else(|| {
        input(anyhow::anyhow!(
            "--surface {:?}: allowed: {}",
            a.surface,
            pack::TEST_DOMAINS.join(", ")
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

fn gallery(path: &Path, count: usize, seed: u64, out: &Path, size: u32) -> Result<(), Failure> {
    use rayon::prelude::*;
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
                let name = format!("{stem}-{:02}", v.index);
                let header = format!(
                    "# Variation {} of {} (alankar gallery, seed {seed}): {}\n",
                    v.index,
                    path.display(),
                    v.changes.join("; ")
                );
                let write = |file: String, bytes: &[u8]| {
                    export::write_bytes(&out.join(file), bytes).map_err(unwritten)
                };
                write(
                    format!("{name}.toml"),
                    format!("{header}{}", v.text).as_bytes(),
                )?;
                let meta = export::Meta::new(&name, report.metal, &v.changes.join("; "));
                export::write_solid(
                    &out.join(format!("{name}.stl")),
                    export::Format::Stl,
                    mesh,
                    &report.checks,
                    &meta,
                )
                .map_err(unwritten)?;
                write(
                    format!("{name}.png"),
                    &pic.png()
                        .map_err(|e| Failure::Internal(anyhow::anyhow!(e)))?,
                )?;
                bar.inc(1);
                Ok((small, format!("{caption}\n{}", v.changes.join(", "))))
            } else {
                Ok((small, caption))
            }
        })
        .collect();
    bar.finish_and_clear();
    let cells: Vec<(render::Image, String)> = cells.into_iter().collect::<Result<_, _>>()?;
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
    write_png(&out.join(format!("{stem}-gallery.png")), &sheet)?;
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
    let doc = serde_json::json!({
        "design": path.display().to_string(),
        "seed": seed,
        "count": count,
        "variations": index,
        "build_ms": built_ms,
        "total_ms": t.elapsed().as_secs_f64() * 1e3,
    });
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
