//! Reading meshes from files, ours or anyone's, for `alankar check` and `alankar render`:
//! STL (binary or ASCII), 3MF (every object of every build item, transforms applied) and
//! Wavefront OBJ (polygons fanned into triangles). Nothing is repaired: the mesh is
//! given as the file holds it, so the checker can say what is wrong with it.

use std::io::Read;
use std::path::Path;

use glam::DVec3;

use crate::solid::Mesh;

/// The most triangles a file may hold.
pub const MAX_TRIANGLES: usize = 20_000_000;

/// Why a mesh could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// An extension we do not read.
    #[error("{path}: cannot read .{ext} files; allowed: .stl, .3mf, .obj")]
    Format {
        /// The path.
        path: String,
        /// Its extension.
        ext: String,
    },
    /// The file system refused.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not what its extension says, or is damaged.
    #[error("{path}: {why}")]
    Malformed {
        /// The path.
        path: String,
        /// What is wrong, where.
        why: String,
    },
}

/// Reads the mesh in `path`, by its extension.
pub fn read_mesh(path: &Path) -> Result<Mesh, ImportError> {
    let p = path.display().to_string();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    if !matches!(ext.as_str(), "stl" | "3mf" | "obj") {
        return Err(ImportError::Format { path: p, ext });
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|mut f| f.read_to_end(&mut bytes))
        .map_err(|source| ImportError::Io {
            path: p.clone(),
            source,
        })?;
    let bad = |why: String| ImportError::Malformed {
        path: p.clone(),
        why,
    };
    let mesh = match ext.as_str() {
        "stl" => stl(&bytes).map_err(bad)?,
        "3mf" => three_mf(&bytes).map_err(bad)?,
        _ => obj(&String::from_utf8_lossy(&bytes)).map_err(bad)?,
    };
    if mesh.triangles.is_empty() {
        return Err(ImportError::Malformed {
            path: p,
            why: "no triangles".into(),
        });
    }
    Ok(mesh)
}

/// An STL: binary when its length is 84 bytes plus 50 a triangle, else ASCII.
pub fn stl(bytes: &[u8]) -> Result<Mesh, String> {
    let binary = bytes.len() >= 84 && {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        84 + 50 * n == bytes.len()
    };
    let text = !binary && bytes.trim_ascii_start().starts_with(b"solid");
    if !binary && !text {
        return Err(format!(
            "not an STL: {} bytes, neither 84 + 50 per triangle (binary) nor text starting \"solid\"",
            bytes.len()
        ));
    }
    if binary {
        let n = (bytes.len() - 84) / 50;
        if n > MAX_TRIANGLES {
            return Err(format!("{n} triangles, more than {MAX_TRIANGLES}"));
        }
    }
    let mut cursor = std::io::Cursor::new(bytes);
    let read = stl_io::read_stl(&mut cursor).map_err(|e| format!("not a readable STL: {e}"))?;
    if read.faces.len() > MAX_TRIANGLES {
        return Err(format!(
            "{} triangles, more than {MAX_TRIANGLES}",
            read.faces.len()
        ));
    }
    Ok(Mesh {
        vertices: read
            .vertices
            .iter()
            .map(|v| DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64))
            .collect(),
        triangles: read
            .faces
            .iter()
            .map(|f| f.vertices.map(|i| i as u32))
            .collect(),
    })
}

/// A Wavefront OBJ's vertices and faces (`v`, `f` with optional `/vt/vn`, negative
/// indices counted from the end); other statements are skipped.
pub fn obj(text: &str) -> Result<Mesh, String> {
    let mut mesh = Mesh::default();
    for (k, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let xyz: Vec<f64> = words.take(3).filter_map(|w| w.parse().ok()).collect();
                if xyz.len() != 3 {
                    return Err(format!(
                        "line {}: a vertex needs three numbers: {line:?}",
                        k + 1
                    ));
                }
                mesh.vertices.push(DVec3::new(xyz[0], xyz[1], xyz[2]));
            }
            Some("f") => {
                let n = mesh.vertices.len() as i64;
                let mut corners = Vec::new();
                for w in words {
                    let i: i64 = w
                        .split('/')
                        .next()
                        .and_then(|s| s.parse().ok())
                        .ok_or_else(|| {
                            format!("line {}: a face corner {w:?} is not an index", k + 1)
                        })?;
                    let i = if i < 0 { n + i } else { i - 1 };
                    if i < 0 || i >= n {
                        return Err(format!(
                            "line {}: vertex {w} does not exist (there are {n} so far)",
                            k + 1
                        ));
                    }
                    corners.push(i as u32);
                }
                if corners.len() < 3 {
                    return Err(format!("line {}: a face needs three corners", k + 1));
                }
                for j in 1..corners.len() - 1 {
                    mesh.triangles
                        .push([corners[0], corners[j], corners[j + 1]]);
                }
                if mesh.triangles.len() > MAX_TRIANGLES {
                    return Err(format!("more than {MAX_TRIANGLES} triangles"));
                }
            }
            _ => {}
        }
    }
    Ok(mesh)
}

/// A 3MF package: every mesh object placed by a build item, with the item's transform.
pub fn three_mf(bytes: &[u8]) -> Result<Mesh, String> {
    let models = threemf::read(std::io::Cursor::new(bytes))
        .map_err(|e| format!("not a readable 3MF: {e}"))?;
    let mut mesh = Mesh::default();
    for model in &models {
        let scale = match model.unit {
            threemf::model::Unit::Micron => 1e-3,
            threemf::model::Unit::Millimeter => 1.0,
            threemf::model::Unit::Centimeter => 10.0,
            threemf::model::Unit::Inch => 25.4,
            threemf::model::Unit::Foot => 304.8,
            threemf::model::Unit::Meter => 1000.0,
        };
        for item in &model.build.item {
            let Some(object) = model
                .resources
                .object
                .iter()
                .find(|o| o.id == item.objectid)
            else {
                return Err(format!(
                    "a build item names object {} that is not there",
                    item.objectid
                ));
            };
            let Some(m) = &object.mesh else {
                continue;
            };
            let t = item
                .transform
                .unwrap_or([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
            let base = mesh.vertices.len() as u32;
            let n = m.vertices.vertex.len();
            mesh.vertices.extend(m.vertices.vertex.iter().map(|v| {
                // 3MF's row-vector transform: x' = x·m00 + y·m10 + z·m20 + m30.
                let p = DVec3::new(
                    v.x * t[0] + v.y * t[3] + v.z * t[6] + t[9],
                    v.x * t[1] + v.y * t[4] + v.z * t[7] + t[10],
                    v.x * t[2] + v.y * t[5] + v.z * t[8] + t[11],
                );
                p * scale
            }));
            for tri in &m.triangles.triangle {
                let c = [tri.v1, tri.v2, tri.v3];
                if c.iter().any(|&i| i >= n) {
                    return Err(format!(
                        "a triangle names vertex {} of {n}",
                        c.iter().max().unwrap_or(&0)
                    ));
                }
                mesh.triangles.push(c.map(|i| base + i as u32));
            }
            if mesh.triangles.len() > MAX_TRIANGLES {
                return Err(format!("more than {MAX_TRIANGLES} triangles"));
            }
        }
    }
    Ok(mesh)
}
