//! Reading meshes from files, ours or anyone's, for `alankar check` and `alankar render`:
//! STL (binary or ASCII), 3MF (every object of every build item, transforms applied) and
//! Wavefront OBJ (polygons fanned into triangles). Nothing is repaired: the mesh is
//! given as the file holds it, so the checker can say what is wrong with it.

use std::io::Read;
use std::path::Path;

use glam::DVec3;

use crate::mesh::Mesh;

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

/// One body a file holds: a 3MF build item's object (its components merged, every
/// transform applied), or the whole of an STL or OBJ.
#[derive(Clone, Debug)]
pub struct Body {
    /// Its name: the 3MF object's, or the file's.
    pub name: String,
    /// Its mesh, mm.
    pub mesh: Mesh,
}

/// Reads the mesh in `path`, by its extension: every body in one mesh.
pub fn read_mesh(path: &Path) -> Result<Mesh, ImportError> {
    Ok(merged(&read_bodies(path)?))
}

/// Every body in one mesh.
pub fn merged(bodies: &[Body]) -> Mesh {
    let mut mesh = Mesh::default();
    for b in bodies {
        mesh.append(&b.mesh);
    }
    mesh
}

/// Reads the bodies in `path`, by its extension.
pub fn read_bodies(path: &Path) -> Result<Vec<Body>, ImportError> {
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
    let whole = |mesh: Mesh| {
        vec![Body {
            name: path
                .file_stem()
                .map_or_else(String::new, |s| s.to_string_lossy().into_owned()),
            mesh,
        }]
    };
    let bodies = match ext.as_str() {
        "stl" => whole(stl(&bytes).map_err(bad)?),
        "3mf" => three_mf_bodies(&bytes).map_err(bad)?,
        _ => whole(obj(&String::from_utf8_lossy(&bytes)).map_err(bad)?),
    };
    if bodies.iter().all(|b| b.mesh.triangles.is_empty()) {
        return Err(ImportError::Malformed {
            path: p,
            why: "no triangles".into(),
        });
    }
    Ok(bodies)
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

/// A 3MF package: every mesh object placed by a build item, with the item's transform,
/// as one mesh.
pub fn three_mf(bytes: &[u8]) -> Result<Mesh, String> {
    Ok(merged(&three_mf_bodies(bytes)?))
}

/// An affine map in 3MF's row-vector form: p' = p·M, M's rows (m00 m01 m02), (m10 m11
/// m12), (m20 m21 m22), then the translation (m30 m31 m32).
pub(crate) type Affine = [f64; 12];

const IDENTITY: Affine = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];

pub(crate) fn apply(t: &Affine, v: DVec3) -> DVec3 {
    DVec3::new(
        v.x * t[0] + v.y * t[3] + v.z * t[6] + t[9],
        v.x * t[1] + v.y * t[4] + v.z * t[7] + t[10],
        v.x * t[2] + v.y * t[5] + v.z * t[8] + t[11],
    )
}

/// `first` then `then`: p·first·then.
fn compose(first: &Affine, then: &Affine) -> Affine {
    let row = |r: [f64; 3]| {
        [
            r[0] * then[0] + r[1] * then[3] + r[2] * then[6],
            r[0] * then[1] + r[1] * then[4] + r[2] * then[7],
            r[0] * then[2] + r[1] * then[5] + r[2] * then[8],
        ]
    };
    let [a, b, c] = [
        row([first[0], first[1], first[2]]),
        row([first[3], first[4], first[5]]),
        row([first[6], first[7], first[8]]),
    ];
    let t = apply(then, DVec3::new(first[9], first[10], first[11]));
    [
        a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2], t.x, t.y, t.z,
    ]
}

/// How deep components may nest (a file whose components refer round in a circle would
/// otherwise never end).
const MAX_NESTING: usize = 16;

/// A 3MF package's bodies: each build item's object, its components (to any depth, each
/// with its transform) merged into one mesh, in millimetres.
pub fn three_mf_bodies(bytes: &[u8]) -> Result<Vec<Body>, String> {
    let models = threemf::read(std::io::Cursor::new(bytes))
        .map_err(|e| format!("not a readable 3MF: {e}"))?;
    let mut bodies = Vec::new();
    let mut triangles = 0;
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
            let mut mesh = Mesh::default();
            let at = item.transform.unwrap_or(IDENTITY);
            gather(model, item.objectid, &at, 0, &mut mesh)?;
            for v in &mut mesh.vertices {
                *v *= scale;
            }
            triangles += mesh.triangles.len();
            if triangles > MAX_TRIANGLES {
                return Err(format!("more than {MAX_TRIANGLES} triangles"));
            }
            let name = model
                .resources
                .object
                .iter()
                .find(|o| o.id == item.objectid)
                .and_then(|o| o.name.clone())
                .unwrap_or_else(|| format!("object {}", item.objectid));
            bodies.push(Body { name, mesh });
        }
    }
    Ok(bodies)
}

/// Adds object `id` of `model`, moved by `at`, to `mesh`: its own triangles and those of
/// its components.
fn gather(
    model: &threemf::model::Model,
    id: usize,
    at: &Affine,
    depth: usize,
    mesh: &mut Mesh,
) -> Result<(), String> {
    if depth > MAX_NESTING {
        return Err(format!(
            "components nest deeper than {MAX_NESTING} (object {id} refers back to itself?)"
        ));
    }
    let Some(object) = model.resources.object.iter().find(|o| o.id == id) else {
        return Err(format!(
            "an item or component names object {id} that is not there"
        ));
    };
    if let Some(m) = &object.mesh {
        let base = mesh.vertices.len() as u32;
        let n = m.vertices.vertex.len();
        mesh.vertices.extend(
            m.vertices
                .vertex
                .iter()
                .map(|v| apply(at, DVec3::new(v.x, v.y, v.z))),
        );
        for tri in &m.triangles.triangle {
            let c = [tri.v1, tri.v2, tri.v3];
            if c.iter().any(|&i| i >= n) {
                return Err(format!(
                    "object {id}: a triangle names vertex {} of {n}",
                    c.iter().max().unwrap_or(&0)
                ));
            }
            mesh.triangles.push(c.map(|i| base + i as u32));
        }
        if mesh.triangles.len() > MAX_TRIANGLES {
            return Err(format!("more than {MAX_TRIANGLES} triangles"));
        }
    }
    if let Some(components) = &object.components {
        for c in &components.component {
            let inner = compose(&c.transform.unwrap_or(IDENTITY), at);
            gather(model, c.objectid, &inner, depth + 1, mesh)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transforms_compose_first_then_then() {
        // A turn of 90° about z (x → y), then a move by (10, 0, 0).
        let turn: Affine = [0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
        let shift: Affine = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 10.0, 0.0, 0.0];
        let p = DVec3::new(1.0, 0.0, 0.0);
        assert_eq!(apply(&turn, p), DVec3::new(0.0, 1.0, 0.0));
        assert_eq!(
            apply(&compose(&turn, &shift), p),
            DVec3::new(10.0, 1.0, 0.0)
        );
        assert_eq!(
            apply(&compose(&shift, &turn), p),
            DVec3::new(0.0, 11.0, 0.0)
        );
    }
}
