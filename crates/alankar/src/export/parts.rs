//! An assembly's parts written: each distinct mesh once, each part where its pose puts
//! it (a 3MF's build items), or all of them placed in one mesh (an STL, an OBJ).

use std::path::Path;

use super::{
    refuse_invalid, three_mf_parts, write_atomically, write_format, ExportError, Format, Meta, Part,
};

/// Each distinct mesh of `parts` one object, by the first part of it (parts that share a
/// mesh, of one material, share it: an assembly's thousand links are one object placed
/// a thousand times), and each part's object.
pub(super) fn objects_of(parts: &[Part]) -> (Vec<usize>, Vec<usize>) {
    let mut objects: Vec<usize> = Vec::new();
    let mut object_of: Vec<usize> = Vec::with_capacity(parts.len());
    for p in parts {
        let alike = |f: &usize| {
            let q = &parts[*f];
            std::ptr::eq(q.mesh, p.mesh) && q.material == p.material && q.colour == p.colour
        };
        match objects.iter().position(alike) {
            Some(o) => object_of.push(o),
            None => {
                objects.push(object_of.len());
                object_of.push(objects.len() - 1);
            }
        }
    }
    (objects, object_of)
}

/// Each part where its build item puts it, as a reader of the file has it: the same
/// transform applied to its mesh.
pub(super) fn placed(parts: &[Part]) -> Vec<crate::import::Body> {
    parts
        .iter()
        .map(|p| {
            let mut mesh = p.mesh.clone();
            if let Some(m) = &p.transform {
                for v in &mut mesh.vertices {
                    *v = crate::import::apply(m, *v);
                }
            }
            crate::import::Body {
                name: p.name.to_string(),
                mesh,
            }
        })
        .collect()
}

/// A pose as a 3MF build item's transform: its row-vector affine (m00 m01 m02 m10 … m32,
/// a point p going to p·M).
pub fn row_affine(pose: &glam::DAffine3) -> [f64; 12] {
    let (m, t) = (pose.matrix3, pose.translation);
    [
        m.x_axis.x, m.x_axis.y, m.x_axis.z, m.y_axis.x, m.y_axis.y, m.y_axis.z, m.z_axis.x,
        m.z_axis.y, m.z_axis.z, t.x, t.y, t.z,
    ]
}

/// Writes the parts of an assembly, each where its transform puts it, to `path` in
/// `format`, atomically: in a 3MF each distinct mesh once, an object, and each part a
/// build item placing it; in an STL or an OBJ every part placed, one mesh of as many
/// shells. Refused, writing nothing, unless each distinct part is a valid solid and, in
/// an STL or an OBJ, the whole as written is one (no two parts meet).
pub fn write_parts(
    path: &Path,
    format: Format,
    parts: &[Part],
    meta: &Meta,
) -> Result<(), ExportError> {
    let name = path.display().to_string();
    let (objects, _) = objects_of(parts);
    for p in objects.iter().map(|&k| &parts[k]) {
        let what = format!("{name} ({})", p.name);
        refuse_invalid(&what, p.mesh, &crate::check::check(p.mesh))?;
    }
    if format == Format::ThreeMf {
        let bytes = three_mf_parts(parts, meta).map_err(|cause| ExportError::Io {
            path: name.clone(),
            cause: std::io::Error::other(cause),
        })?;
        return write_atomically(path, |w| w.write_all(&bytes));
    }
    let whole = crate::import::merged(&placed(parts));
    let written = whole.as_written();
    refuse_invalid(&name, &written, &crate::check::check(&written))?;
    write_atomically(path, |w| write_format(w, format, &whole, meta))
}
