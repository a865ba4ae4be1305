//! `alankar`: the command line. Parses flags into validated options and calls the library.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use clap::{Parser, Subcommand};

use alankar::units::{self, svg, UnitSpec};
use alankar::{design, export, flat, pipeline, render, sketch};

/// Prints a line to stdout; a closed pipe (`alankar units | head`) is not an error.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

mod commands;
mod studio;

/// The allocator: mimalloc keeps the pages a build frees for the next allocation, where
/// the system's returned large blocks to the kernel and faulted them in afresh.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use commands::build::{build, build_or_fail, piece_view};
use commands::check::check_file;
use commands::draw::render;
use commands::flat::lay_flat;
use commands::gallery::gallery;
use commands::pack::{pack, PackArgs};
use commands::sketches::{parse_params, solve_sketch};
use commands::stones::{list_stones, make_stone, StoneArgs};
use commands::units::{draw_unit, list_units};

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
        /// Also write the stones alone here (.stl, .3mf, .obj), each a closed body.
        #[arg(long)]
        stones: Option<PathBuf>,
        /// Also draw the setter's map here (.svg): the stones laid flat on the piece's
        /// sheet, numbered as the report numbers them, with what each is.
        #[arg(long)]
        stone_map: Option<PathBuf>,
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
        /// For an assembly: each distinct part once in this folder (part-N.stl) with
        /// the bill of parts (bill.json: each part's count and weight).
        #[arg(long, value_name = "DIR")]
        parts: Option<PathBuf>,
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
    /// List the stones: every cut with its proportions, the parameters a design may set,
    /// the materials and their densities.
    ///
    /// Example: alankar stones --png stones.png
    Stones {
        /// Draw every cut, 6 mm in its own material, labelled, to this PNG.
        #[arg(long)]
        png: Option<PathBuf>,
    },
    /// Make one stone: its depth, volume and carats, written as a solid and drawn.
    ///
    /// Example: alankar stone round --size-mm 6.5 --material ruby -o ruby.stl --png ruby.png
    Stone(StoneArgs),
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
            stones,
            stone_map,
            preview,
            view,
            ascii,
            parts,
        } => build(
            &design,
            output,
            commands::build::Extras {
                report: report.as_deref(),
                stones: stones.as_deref(),
                stone_map: stone_map.as_deref(),
                preview: preview.as_deref(),
                parts: parts.as_deref(),
            },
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
        Command::Stones { png } => list_stones(png.as_deref()),
        Command::Stone(args) => make_stone(&args),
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

fn check_png_path(path: &Path) -> Result<(), Failure> {
    check_extension(path, "png", "the picture must be a .png file")
}

fn write_png(path: &Path, pic: &render::Image) -> Result<(), Failure> {
    let bytes = pic
        .png()
        .map_err(|e| Failure::Internal(anyhow::anyhow!(e)))?;
    export::write_bytes(path, &bytes).map_err(unwritten)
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
