//! `alankar`: the command line. Parses flags into validated options and calls the library.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use clap::{Parser, Subcommand};

use alankar::{design, export, pipeline};

/// Alankar designs traditional Indian jewellery and makes it manufacturable.
#[derive(Parser)]
#[command(name = "alankar", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build a design into a checked, watertight solid.
    ///
    /// Example: alankar build designs/bangle-hearts.toml -o bangle.stl --report bangle.json
    Build {
        /// The design file (TOML).
        design: PathBuf,
        /// The solid to write (.stl). Default: the design's name with .stl, here.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Also write the JSON report here.
        #[arg(long)]
        report: Option<PathBuf>,
    },
}

/// Bad input exits 2; internal failures 1.
enum Failure {
    Input(anyhow::Error),
    Internal(anyhow::Error),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Build {
            design,
            output,
            report,
        } => build(&design, output, report.as_deref()),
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
    }
}

fn build(path: &Path, output: Option<PathBuf>, report: Option<&Path>) -> Result<(), Failure> {
    let output = output.unwrap_or_else(|| {
        let stem = path.file_stem().unwrap_or_default().to_string_lossy();
        PathBuf::from(format!("{stem}.stl"))
    });
    export::check_mesh_path(&output).map_err(|e| Failure::Input(e.into()))?;
    let design = design::load(path).map_err(|e| Failure::Input(e.into()))?;
    let built = pipeline::build(&design).map_err(|e| match e {
        pipeline::BuildError::Design(m) => {
            Failure::Input(anyhow::anyhow!("{}: {m}", path.display()))
        }
        other => Failure::Internal(anyhow::Error::new(other).context(path.display().to_string())),
    })?;
    let t = Instant::now();
    export::write_mesh(&output, &built.mesh).map_err(|e| Failure::Internal(e.into()))?;
    let mut r = built.report;
    r.timings_ms.write_ms = t.elapsed().as_secs_f64() * 1e3;
    if let Some(rp) = report {
        let json = serde_json::to_string_pretty(&r)
            .context("serialising the report")
            .map_err(Failure::Internal)?;
        export::write_bytes(rp, json.as_bytes()).map_err(|e| Failure::Internal(e.into()))?;
    }
    println!(
        "{}: {} triangles, {:.1} mm³, {:.2} g of {}, inner Ø {:.3} mm, {} motifs; checks: {}",
        output.display(),
        r.triangles,
        r.volume_mm3,
        r.weight_g,
        r.metal,
        r.inner_diameter_mm,
        r.features.placed,
        if r.checks.is_valid() {
            "closed, oriented, manifold, no self-intersections"
        } else {
            "FAILED"
        },
    );
    for w in &r.warnings {
        println!("warning: {w}");
    }
    println!(
        "built in {:.0} ms (+{:.0} ms writing)",
        r.timings_ms.total_ms, r.timings_ms.write_ms
    );
    Ok(())
}
