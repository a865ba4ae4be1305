//! Writing solids to files, atomically: a temporary file beside the target, renamed
//! over it only when complete, so a failed build leaves what was there untouched. An
//! interrupted process calls [`abandon_writes`] before it exits: the temporary files go,
//! and no write in flight is renamed into place.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

mod parts;
pub use parts::{row_affine, write_parts};

use glam::DVec3;

use crate::check::MeshChecks;
use crate::mesh::Mesh;

/// Why a file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The output's extension names no format we write.
    #[error("{path}: cannot write .{ext} files; allowed: .stl (binary, or ASCII on request), .3mf, .obj")]
    Format {
        /// The path.
        path: String,
        /// Its extension.
        ext: String,
    },
    /// The mesh did not pass the checker: nothing is written.
    #[error("{path}: not written: the mesh is not a valid solid ({problems})")]
    Invalid {
        /// The path.
        path: String,
        /// What the checker found.
        problems: String,
    },
    /// The file system refused (a missing or read-only directory, a full disk), or the
    /// process is being interrupted.
    #[error("cannot write {path}: {cause}")]
    Io {
        /// The path.
        path: String,
        /// The cause.
        cause: std::io::Error,
    },
}

/// The mesh file formats written, chosen by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Binary STL (millimetres, f32).
    Stl,
    /// ASCII STL.
    StlAscii,
    /// 3MF: millimetres, the part's name, its metal as a material, metadata.
    ThreeMf,
    /// Wavefront OBJ (millimetres, full precision).
    Obj,
}

impl Format {
    /// The format `path`'s extension names (`ascii` asks for ASCII STL), before any
    /// work is done.
    pub fn of(path: &Path, ascii: bool) -> Result<Format, ExportError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        match ext.as_str() {
            "stl" if ascii => Ok(Format::StlAscii),
            "stl" => Ok(Format::Stl),
            "3mf" => Ok(Format::ThreeMf),
            "obj" => Ok(Format::Obj),
            _ => Err(ExportError::Format {
                path: path.display().to_string(),
                ext,
            }),
        }
    }
}

/// What a file says about its solid besides the triangles.
#[derive(Clone, Debug, PartialEq)]
pub struct Meta {
    /// The part's name (the design's).
    pub name: String,
    /// The metal's readable name ("22k gold").
    pub metal: String,
    /// Its display colour, sRGB.
    pub colour: [u8; 3],
    /// A line of description (size, weight).
    pub description: String,
    /// How the 3MF's thumbnail is drawn: its finish and the side it is seen from.
    pub finish: crate::render::Finish,
    /// The thumbnail's view (the piece's own best side, where the caller knows it).
    pub view: crate::render::View,
}

impl Meta {
    /// A part of this name in `metal_key`'s metal.
    pub fn new(name: &str, metal_key: &str, description: &str) -> Meta {
        let metal = crate::metal::metal(metal_key)
            .map_or_else(|| metal_key.to_string(), |m| m.name.to_string());
        let finish = crate::render::Finish::of_metal(metal_key);
        Meta {
            name: name.to_string(),
            metal,
            colour: finish.display_colour(),
            description: description.to_string(),
            finish,
            view: crate::render::View::ISO,
        }
    }

    /// The same, its thumbnail seen from `view`.
    pub fn seen_from(mut self, view: crate::render::View) -> Meta {
        self.view = view;
        self
    }
}

/// Checks that `path` names a format we write, before any work is done.
pub fn check_mesh_path(path: &Path) -> Result<(), ExportError> {
    Format::of(path, false).map(|_| ())
}

/// Writes the checked solid `mesh` to `path` in `format`, atomically; refused, writing
/// nothing, unless `checks` (the checker's verdict on this mesh as written) is a valid
/// solid of its triangles.
pub fn write_solid(
    path: &Path,
    format: Format,
    mesh: &Mesh,
    checks: &MeshChecks,
    meta: &Meta,
) -> Result<(), ExportError> {
    refuse_invalid(&path.display().to_string(), mesh, checks)?;
    write_atomically(path, |w| write_format(w, format, mesh, meta))
}

/// A body written beside the metal: a stone, its own object in a 3MF (of its material and
/// colour) and its own group in an OBJ.
pub struct Beside<'a> {
    /// Its name ("stone 3: ruby round 2.5 mm").
    pub name: String,
    /// Its closed mesh, mm.
    pub mesh: &'a Mesh,
    /// Its material's readable name.
    pub material: &'a str,
    /// Its display colour, sRGB.
    pub colour: [u8; 3],
}

/// Writes the checked solid `mesh` and the bodies `beside` it (a piece's stones) to
/// `path` in `format`, atomically: the metal and each stone an object of its own in a 3MF,
/// a group of its own in an OBJ; an STL holds the metal alone (its stones go in a file of
/// their own). Refused, writing nothing, unless the metal and each body beside it is a
/// valid solid.
pub fn write_piece(
    path: &Path,
    format: Format,
    mesh: &Mesh,
    checks: &MeshChecks,
    meta: &Meta,
    beside: &[Beside],
) -> Result<(), ExportError> {
    let name = path.display().to_string();
    refuse_any_invalid(&name, mesh, checks, beside)?;
    write_atomically(path, |w| piece_into(w, format, mesh, meta, beside))
}

/// The file `name` of the checked solid `mesh` and the bodies `beside` it in `format`, as
/// bytes (a download), as [`write_piece`] writes it; refused unless the metal and each
/// body is a valid solid.
pub fn piece_bytes(
    name: &str,
    format: Format,
    mesh: &Mesh,
    checks: &MeshChecks,
    meta: &Meta,
    beside: &[Beside],
) -> Result<Vec<u8>, ExportError> {
    refuse_any_invalid(name, mesh, checks, beside)?;
    let mut out = Vec::new();
    piece_into(&mut out, format, mesh, meta, beside).map_err(|cause| ExportError::Io {
        path: name.to_string(),
        cause,
    })?;
    Ok(out)
}

/// Refuses the file `name` unless `checks` is the checker's verdict of a valid solid on
/// `mesh` and each body `beside` it is one.
fn refuse_any_invalid(
    name: &str,
    mesh: &Mesh,
    checks: &MeshChecks,
    beside: &[Beside],
) -> Result<(), ExportError> {
    refuse_invalid(name, mesh, checks)?;
    for b in beside {
        refuse_invalid(
            &format!("{name} ({})", b.name),
            b.mesh,
            &crate::check::check(b.mesh),
        )?;
    }
    Ok(())
}

/// `mesh` and the bodies `beside` it in `format`, streamed into `w`: each an object of its
/// own in a 3MF, a group of its own in an OBJ; an STL holds the metal alone.
fn piece_into(
    w: &mut dyn Write,
    format: Format,
    mesh: &Mesh,
    meta: &Meta,
    beside: &[Beside],
) -> std::io::Result<()> {
    match format {
        Format::ThreeMf if !beside.is_empty() => {
            let mut parts = vec![Part {
                name: &meta.name,
                mesh,
                material: &meta.metal,
                colour: meta.colour,
                transform: None,
            }];
            parts.extend(beside.iter().map(|b| Part {
                name: &b.name,
                mesh: b.mesh,
                material: b.material,
                colour: b.colour,
                transform: None,
            }));
            w.write_all(&three_mf_parts(&parts, meta).map_err(std::io::Error::other)?)
        }
        Format::Obj if !beside.is_empty() => {
            write_obj(w, mesh, meta)?;
            let mut base = mesh.vertices.len() as u32;
            for b in beside {
                obj_body(w, "g", &b.name, b.mesh, base)?;
                base += b.mesh.vertices.len() as u32;
            }
            Ok(())
        }
        _ => write_format(w, format, mesh, meta),
    }
}

/// The file `name` of the checked solid `mesh` in `format`, as bytes (for a file, or a
/// download); refused unless `checks` is the checker's verdict of a valid solid on it.
pub fn solid_bytes(
    name: &str,
    format: Format,
    mesh: &Mesh,
    checks: &MeshChecks,
    meta: &Meta,
) -> Result<Vec<u8>, ExportError> {
    piece_bytes(name, format, mesh, checks, meta, &[])
}

/// Refuses the file `name` of `mesh` unless `checks` is the checker's verdict of a
/// valid solid on its triangles.
fn refuse_invalid(name: &str, mesh: &Mesh, checks: &MeshChecks) -> Result<(), ExportError> {
    if checks.is_valid() && checks.triangles == mesh.triangles.len() {
        return Ok(());
    }
    Err(ExportError::Invalid {
        path: name.to_string(),
        problems: if checks.triangles != mesh.triangles.len() {
            format!(
                "checked {} triangles, not these {}",
                checks.triangles,
                mesh.triangles.len()
            )
        } else {
            checks.problems()
        },
    })
}

/// `mesh` in `format`, streamed into `w`.
fn write_format(
    w: &mut dyn Write,
    format: Format,
    mesh: &Mesh,
    meta: &Meta,
) -> std::io::Result<()> {
    match format {
        Format::Stl => write_stl(w, mesh),
        Format::StlAscii => write_stl_ascii(w, mesh, &meta.name),
        Format::Obj => write_obj(w, mesh, meta),
        Format::ThreeMf => w.write_all(&three_mf(mesh, meta).map_err(std::io::Error::other)?),
    }
}

/// Writes `bytes` to `path` atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), ExportError> {
    write_atomically(path, |w| w.write_all(bytes))
}

fn facet_normal(mesh: &Mesh, t: &[u32; 3]) -> (DVec3, [DVec3; 3]) {
    let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
    ((b - a).cross(c - a).normalize_or_zero(), [a, b, c])
}

/// A binary STL of `mesh`, millimetres, facet normals from the corners: an 80-byte
/// header of zeros, the triangle count, then 50 bytes a triangle (normal, three corners,
/// all little-endian f32, and a zero attribute count). Facets are laid out in parallel a
/// block at a time, the next block while `w` takes the last, so the file streams at what
/// `w` can take.
pub fn write_stl(w: &mut dyn Write, mesh: &Mesh) -> std::io::Result<()> {
    let n = mesh.triangles.len();
    let count = u32::try_from(n).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "a binary STL holds at most 4,294,967,295 triangles",
        )
    })?;
    let mut header = [0u8; 84];
    header[80..84].copy_from_slice(&count.to_le_bytes());
    w.write_all(&header)?;
    let block = |k: usize| k * STL_BLOCK..((k + 1) * STL_BLOCK).min(n);
    let blocks = n.div_ceil(STL_BLOCK);
    let mut current = Vec::new();
    let mut spare = Vec::new();
    if blocks > 0 {
        stl_facets(mesh, block(0), &mut current);
    }
    for k in 1..=blocks {
        // The next block is laid out by the thread pool (a rayon job, never a thread of
        // its own: called from a pool's task, as the gallery writes its variations, a
        // thread blocked joining one whose facets wait on the pool would deadlock it).
        let mut next = (k < blocks).then(|| std::mem::take(&mut spare));
        let written = rayon::in_place_scope(|s| {
            if let Some(buf) = next.as_mut() {
                s.spawn(move |_| stl_facets(mesh, block(k), buf));
            }
            w.write_all(&current)
        });
        written?;
        if let Some(buf) = next {
            spare = std::mem::replace(&mut current, buf);
        }
    }
    Ok(())
}

/// Triangles laid out a block at a time while the last is written.
const STL_BLOCK: usize = 1 << 16;

/// The 50-byte STL facets of `mesh`'s triangles in `range`, into `out`, in parallel.
fn stl_facets(mesh: &Mesh, range: std::ops::Range<usize>, out: &mut Vec<u8>) {
    use rayon::prelude::*;
    const FACET: usize = 50;
    out.clear();
    out.resize(FACET * range.len(), 0);
    out.par_chunks_mut(FACET)
        .zip(mesh.triangles[range].par_iter())
        .for_each(|(out, t)| {
            let (n, [a, b, c]) = facet_normal(mesh, t);
            for (k, x) in [n, a, b, c]
                .iter()
                .flat_map(|v| [v.x, v.y, v.z])
                .enumerate()
            {
                out[4 * k..4 * k + 4].copy_from_slice(&(x as f32).to_le_bytes());
            }
        });
}

/// An ASCII STL of `mesh`: the same f32 coordinates a binary STL holds, each written
/// with enough digits to read back exactly.
pub fn write_stl_ascii(w: &mut dyn Write, mesh: &Mesh, name: &str) -> std::io::Result<()> {
    let name: String = name.chars().filter(|c| c.is_ascii_graphic()).collect();
    writeln!(w, "solid {name}")?;
    for t in &mesh.triangles {
        let (n, corners) = facet_normal(mesh, t);
        writeln!(
            w,
            "  facet normal {:e} {:e} {:e}",
            n.x as f32, n.y as f32, n.z as f32
        )?;
        writeln!(w, "    outer loop")?;
        for p in corners {
            writeln!(
                w,
                "      vertex {:e} {:e} {:e}",
                p.x as f32, p.y as f32, p.z as f32
            )?;
        }
        writeln!(w, "    endloop")?;
        writeln!(w, "  endfacet")?;
    }
    writeln!(w, "endsolid {name}")
}

/// A Wavefront OBJ of `mesh`: millimetres, every coordinate written to read back exactly.
pub fn write_obj(w: &mut dyn Write, mesh: &Mesh, meta: &Meta) -> std::io::Result<()> {
    writeln!(
        w,
        "# {} — {} — written by Alankar {}",
        meta.name,
        meta.metal,
        env!("CARGO_PKG_VERSION")
    )?;
    if !meta.description.is_empty() {
        writeln!(w, "# {}", meta.description)?;
    }
    writeln!(w, "# units: millimetres")?;
    obj_body(w, "o", &meta.name, mesh, 0)
}

/// One body of an OBJ: `tag` (`o` an object, `g` a group) and its name (spaces made
/// underscores), its vertices, its faces numbered after the `base` vertices before it.
fn obj_body(
    w: &mut dyn Write,
    tag: &str,
    name: &str,
    mesh: &Mesh,
    base: u32,
) -> std::io::Result<()> {
    let name: String = name
        .chars()
        .map(|c| if c.is_whitespace() { '_' } else { c })
        .collect();
    writeln!(w, "{tag} {name}")?;
    for p in &mesh.vertices {
        writeln!(w, "v {} {} {}", p.x, p.y, p.z)?;
    }
    for t in &mesh.triangles {
        writeln!(
            w,
            "f {} {} {}",
            t[0] + base + 1,
            t[1] + base + 1,
            t[2] + base + 1
        )?;
    }
    Ok(())
}

/// One body of a 3MF package: an object of one material, placed by a build item.
pub struct Part<'a> {
    /// The object's name.
    pub name: &'a str,
    /// Its mesh, mm.
    pub mesh: &'a Mesh,
    /// Its material's readable name ("22k gold", "ruby").
    pub material: &'a str,
    /// The material's display colour, sRGB.
    pub colour: [u8; 3],
    /// Where the build item puts it: 3MF's row-vector affine (m00 m01 m02 m10 … m32),
    /// or `None` where it stands as it is.
    pub transform: Option<[f64; 12]>,
}

/// The 3MF core namespace: the model, its objects, build items and base materials.
const CORE_NS: &str = "http://schemas.microsoft.com/3dmanufacturing/core/2015/02";
/// The package relationship of a 3MF's thumbnail.
const THUMBNAIL_REL: &str =
    "http://schemas.openxmlformats.org/package/2006/relationships/metadata/thumbnail";
/// The thumbnail's side, pixels.
const THUMBNAIL_PX: u32 = 256;

/// A 3MF package of `mesh`: one object named for the part, of its metal ([`three_mf_parts`]).
pub fn three_mf(mesh: &Mesh, meta: &Meta) -> Result<Vec<u8>, String> {
    let part = Part {
        name: &meta.name,
        mesh,
        material: &meta.metal,
        colour: meta.colour,
        transform: None,
    };
    three_mf_parts(&[part], meta)
}

/// A 3MF package as the core specification has it: millimetres; the metadata it names
/// (Title, Description, CreationDate, Application); one group of base materials in the
/// core namespace, a material for each part; an object per part, of its material, and a
/// build item placing it; and a thumbnail of the whole (`Metadata/thumbnail.png`, drawn by
/// our renderer) with its package relationship. Written directly (resources must come
/// before what uses them, and a million triangles stream faster than they serialise).
pub fn three_mf_parts(parts: &[Part], meta: &Meta) -> Result<Vec<u8>, String> {
    use std::fmt::Write as _;
    use zip::write::SimpleFileOptions;
    if parts.is_empty() {
        return Err("a 3MF needs at least one part".into());
    }
    let esc = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
            .replace('"', "&quot;")
    };
    let (objects, object_of) = parts::objects_of(parts);
    let size: usize = objects
        .iter()
        .map(|&k| 64 * parts[k].mesh.vertices.len() + 48 * parts[k].mesh.triangles.len())
        .sum::<usize>()
        + 128 * parts.len();
    let mut xml = String::with_capacity(size + 2048);
    xml.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        xml,
        "<model unit=\"millimeter\" xml:lang=\"en-US\" xmlns=\"{CORE_NS}\">"
    );
    for (k, v) in [
        ("Title", meta.name.clone()),
        ("Description", meta.description.clone()),
        ("CreationDate", creation_date()),
        (
            "Application",
            format!("Alankar {}", env!("CARGO_PKG_VERSION")),
        ),
    ] {
        let _ = writeln!(xml, " <metadata name=\"{k}\">{}</metadata>", esc(&v));
    }
    xml.push_str(" <resources>\n  <basematerials id=\"1\">\n");
    for p in objects.iter().map(|&k| &parts[k]) {
        let [r, g, b] = p.colour;
        let _ = writeln!(
            xml,
            "   <base name=\"{}\" displaycolor=\"#{r:02X}{g:02X}{b:02X}FF\"/>",
            esc(p.material)
        );
    }
    xml.push_str("  </basematerials>\n");
    for (k, p) in objects.iter().map(|&k| &parts[k]).enumerate() {
        let _ = writeln!(
            xml,
            "  <object id=\"{}\" type=\"model\" name=\"{}\" pid=\"1\" pindex=\"{k}\">\n   <mesh>\n    <vertices>",
            k + 2,
            esc(p.name)
        );
        for v in &p.mesh.vertices {
            let _ = writeln!(
                xml,
                "     <vertex x=\"{}\" y=\"{}\" z=\"{}\"/>",
                v.x, v.y, v.z
            );
        }
        xml.push_str("    </vertices>\n    <triangles>\n");
        for t in &p.mesh.triangles {
            let _ = writeln!(
                xml,
                "     <triangle v1=\"{}\" v2=\"{}\" v3=\"{}\"/>",
                t[0], t[1], t[2]
            );
        }
        xml.push_str("    </triangles>\n   </mesh>\n  </object>\n");
    }
    xml.push_str(" </resources>\n <build>\n");
    for (p, &k) in parts.iter().zip(&object_of) {
        match p.transform {
            None => {
                let _ = writeln!(xml, "  <item objectid=\"{}\"/>", k + 2);
            }
            Some(m) => {
                let m: Vec<String> = m.iter().map(|x| x.to_string()).collect();
                let _ = writeln!(
                    xml,
                    "  <item objectid=\"{}\" transform=\"{}\"/>",
                    k + 2,
                    m.join(" ")
                );
            }
        }
    }
    xml.push_str(" </build>\n</model>\n");
    let thumbnail = thumbnail(parts, meta)?;
    let types = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<Types xmlns=\"http://schemas.openxmlformats.org/package/2006/content-types\"><Default Extension=\"rels\" ContentType=\"application/vnd.openxmlformats-package.relationships+xml\"/><Default Extension=\"model\" ContentType=\"application/vnd.ms-package.3dmanufacturing-3dmodel+xml\"/><Default Extension=\"png\" ContentType=\"image/png\"/></Types>\n";
    let rels = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<Relationships xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\"><Relationship Target=\"/3D/3dmodel.model\" Id=\"rel0\" Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"/><Relationship Target=\"/Metadata/thumbnail.png\" Id=\"rel1\" Type=\"{THUMBNAIL_REL}\"/></Relationships>\n"
    );
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (name, body) in [
        ("[Content_Types].xml", types.as_bytes()),
        ("_rels/.rels", rels.as_bytes()),
        ("3D/3dmodel.model", xml.as_bytes()),
        ("Metadata/thumbnail.png", &thumbnail[..]),
    ] {
        zip.start_file(name, options).map_err(|e| e.to_string())?;
        zip.write_all(body).map_err(|e| e.to_string())?;
    }
    Ok(zip.finish().map_err(|e| e.to_string())?.into_inner())
}

/// The parts drawn together as `meta` says, a PNG [`THUMBNAIL_PX`] square.
fn thumbnail(parts: &[Part], meta: &Meta) -> Result<Vec<u8>, String> {
    let all = crate::import::merged(&parts::placed(parts));
    let options = crate::render::Options {
        view: meta.view,
        finish: meta.finish,
        ..crate::render::Options::square(THUMBNAIL_PX)
    };
    crate::render::render(&all, &options)
        .map_err(|e| e.to_string())?
        .png()
}

/// The day a file is written, `YYYY-MM-DD` in UTC: `SOURCE_DATE_EPOCH`'s where it is set
/// (a reproducible build), else today's.
fn creation_date() -> String {
    let seconds = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse::<i64>().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs() as i64)
        });
    let (y, m, d) = civil_from_days(seconds.div_euclid(86_400));
    format!("{y:04}-{m:02}-{d:02}")
}

/// The proleptic Gregorian date `days` after 1970-01-01 (H. Hinnant's algorithm).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

/// The temporary files being written, and whether the process is being interrupted.
static PENDING: Mutex<Pending> = Mutex::new(Pending {
    abandoned: false,
    files: Vec::new(),
});

struct Pending {
    abandoned: bool,
    files: Vec<PathBuf>,
}

fn pending() -> std::sync::MutexGuard<'static, Pending> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

/// For an interrupted process (SIGINT, SIGTERM), just before it exits: removes every
/// temporary file a write in flight has made and lets none of them be renamed into place,
/// so each output is either complete or as it was. Returns how many were removed.
pub fn abandon_writes() -> usize {
    let mut p = pending();
    p.abandoned = true;
    let files = std::mem::take(&mut p.files);
    for f in &files {
        let _ = std::fs::remove_file(f);
    }
    files.len()
}

fn interrupted() -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::Interrupted,
        "interrupted; nothing written",
    )
}

fn write_atomically(
    path: &Path,
    body: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), ExportError> {
    let io = |cause| ExportError::Io {
        path: path.display().to_string(),
        cause,
    };
    let tmp = temp_beside(path);
    {
        let mut p = pending();
        if p.abandoned {
            return Err(io(interrupted()));
        }
        p.files.push(tmp.clone());
    }
    let written = (|| {
        let f = File::create(&tmp)?;
        let mut w = BufWriter::new(f);
        body(&mut w)?;
        let f = w.into_inner().map_err(|e| e.into_error())?;
        f.sync_all()
    })();
    // The rename, under the lock: an interruption comes wholly before it or after it.
    let mut p = pending();
    p.files.retain(|f| f != &tmp);
    let result = match written {
        Ok(()) if p.abandoned => Err(interrupted()),
        Ok(()) => std::fs::rename(&tmp, path),
        Err(e) => Err(e),
    };
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

fn temp_beside(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp{}", std::process::id()))
}

#[cfg(test)]
mod tests;
