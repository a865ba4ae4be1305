//! Writing solids to files, atomically: a temporary file beside the target, renamed
//! over it only when complete, so a failed build leaves what was there untouched.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::solid::Mesh;

/// Why a file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The output's extension names no format we write.
    #[error("{path}: cannot write .{ext} files; allowed: .stl")]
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
}

/// Checks that `path` names a format we write, before any work is done.
pub fn check_mesh_path(path: &Path) -> Result<(), ExportError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    if ext == "stl" {
        Ok(())
    } else {
        Err(ExportError::Format {
            path: path.display().to_string(),
            ext,
        })
    }
}

/// Writes `mesh` to `path` in the format its extension names.
pub fn write_mesh(path: &Path, mesh: &Mesh) -> Result<(), ExportError> {
    check_mesh_path(path)?;
    write_atomically(path, |w| write_stl(w, mesh))
}

/// Writes `bytes` to `path` atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), ExportError> {
    write_atomically(path, |w| w.write_all(bytes))
}

/// A binary STL of `mesh`, millimetres, facet normals from the corners.
pub fn write_stl(w: &mut dyn Write, mesh: &Mesh) -> std::io::Result<()> {
    let triangles = mesh.triangles.iter().map(|t| {
        let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
        let n = (b - a).cross(c - a).normalize_or_zero();
        let v = |p: glam::DVec3| stl_io::Vertex::new([p.x as f32, p.y as f32, p.z as f32]);
        stl_io::Triangle {
            normal: stl_io::Normal::new([n.x as f32, n.y as f32, n.z as f32]),
            vertices: [v(a), v(b), v(c)],
        }
    });
    let mut w = w;
    stl_io::write_stl(&mut w, triangles)
}

fn write_atomically(
    path: &Path,
    body: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), ExportError> {
    let io = |source| ExportError::Io {
        path: path.display().to_string(),
        source,
    };
    let tmp = temp_beside(path);
    let result = (|| {
        let f = File::create(&tmp)?;
        let mut w = BufWriter::new(f);
        body(&mut w)?;
        let f = w.into_inner().map_err(|e| e.into_error())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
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
mod tests {
    use super::*;
    use crate::solid::check;

    #[test]
    fn stl_round_trips_and_writes_atomically() {
        let dir = std::env::temp_dir().join(format!("alankar-export-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("box.stl");
        let mesh = crate::solid::Mesh {
            vertices: (0..8)
                .map(|i| {
                    glam::DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64)
                })
                .collect(),
            triangles: vec![
                [0, 2, 3],
                [0, 3, 1],
                [4, 5, 7],
                [4, 7, 6],
                [0, 1, 5],
                [0, 5, 4],
                [2, 6, 7],
                [2, 7, 3],
                [0, 4, 6],
                [0, 6, 2],
                [1, 3, 7],
                [1, 7, 5],
            ],
        };
        write_mesh(&path, &mesh).unwrap();
        let mut f = File::open(&path).unwrap();
        let read = stl_io::read_stl(&mut f).unwrap();
        let back = crate::solid::Mesh {
            vertices: read
                .vertices
                .iter()
                .map(|v| glam::DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64))
                .collect(),
            triangles: read
                .faces
                .iter()
                .map(|f| f.vertices.map(|i| i as u32))
                .collect(),
        };
        assert!(check(&back).is_valid());
        assert!((back.volume() - 1.0).abs() < 1e-6);
        assert!(write_mesh(&dir.join("box.obj"), &mesh).is_err());
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left.len(), 1, "{left:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
