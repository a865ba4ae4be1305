//! The finish: a solid as a file will hold it. Scaled for the casting's shrinkage, its
//! sealed cavities filled, rounded to the f32 coordinates STL and 3MF hold, and mended
//! where that rounding folds a sliver ([`mend`]); handed to [`crate::check`] for the
//! verdict.
//!
//! Uses [`crate::mesh`], [`crate::check`] and the kernel's solid ([`crate::solid::Kernel`]).

pub(crate) mod mend;

use crate::check::{self, MeshChecks};
use crate::mesh::Mesh;
use crate::solid::{Kernel, SolidError};

pub(crate) use mend::{check_mended, collapse_short_edges, flat_when_written, flip_flat_triangles};

/// Edges shorter than this, and vertices this close to collinear, are collapsed in the
/// finished solid, mm: a few times what f32 coordinates resolve across a piece (4 nm at
/// 50 mm).
pub(crate) const SLIVER_MM: f64 = 1e-5;

/// How thin a sliver that rounding to f32 tilted through a neighbour may be to be mended
/// (its short edge collapsed, or its long edge flipped), mm: far below what any printer
/// or casting resolves (25 µm, 10 µm).
pub(crate) const NEEDLE_MM: f64 = 5e-3;

/// A finished solid: the mesh to hand out, the same as a file will hold it, and the
/// checks of what the file holds.
#[derive(Clone, Debug)]
pub(crate) struct Finished {
    /// The solid to hand out (f64, mended where the written one needed it).
    pub mesh: Mesh,
    /// The solid rounded to f32, as written.
    pub written: Mesh,
    /// The checker's verdict on `written`.
    pub checks: MeshChecks,
}

/// The solid as a file will hold it, scaled by `shrinkage` (the casting shrinks back to
/// size), mended where rounding to f32 folds a sliver, and its checks.
pub(crate) fn finished(mut mesh: Mesh, shrinkage: f64) -> Finished {
    if shrinkage != 1.0 {
        for v in &mut mesh.vertices {
            *v *= shrinkage;
        }
    }
    // Edges the kernel's simplification left shorter than a sliver (it keeps a collapse
    // it judges unsafe) would be merged by rounding without regard to the surface: collapse
    // them first, where that keeps it manifold.
    mesh = collapse_short_edges(mesh, SLIVER_MM);
    let mut written = mesh.as_written();
    // A triangle a few µm tall, or a needle the simplification left, can fall flat when
    // its corners are rounded to f32: collapse the needle's short edge, flip a flat
    // triangle away across its long edge, in the rounded coordinates, and hand out those.
    if flat_when_written(&written) > 0 {
        written = flip_flat_triangles(collapse_short_edges(written, SLIVER_MM));
        mesh = written.clone();
    }
    // A sliver a few µm thin that rounding tilted through its neighbour: mend it (a flip
    // can leave its neighbour the next sliver to mend, so a few rounds).
    let (checks, mended) = check_mended(&written, NEEDLE_MM, 12);
    if let Some(m) = mended {
        written = m;
        mesh = written.clone();
    }
    Finished {
        mesh,
        written,
        checks,
    }
}

/// The kernel's solid [`finished`], its sealed cavities filled first
/// ([`fill_cavities`]): simplified to [`SLIVER_MM`] (slivers finer than a
/// file's f32 coordinates hold would fold over when written), or, where that fails the
/// check, as the kernel made it (its simplification can fold the surface where it
/// collapses an edge; the mending in [`finished`] then does the sliver's work). Refused
/// where the kernel's solid is valid but neither holds once rounded to f32.
pub(crate) fn finished_kernel(solid: &Kernel, shrinkage: f64) -> Result<Finished, SolidError> {
    let simplified = solid.simplify(SLIVER_MM)?.mesh();
    let d = finished(fill_cavities(simplified).0, shrinkage);
    if d.checks.is_valid() {
        return Ok(d);
    }
    let unsimplified = solid.mesh();
    let plain = finished(fill_cavities(unsimplified.clone()).0, shrinkage);
    if plain.checks.is_valid() {
        return Ok(plain);
    }
    // Valid as the kernel made it, in f64, but not in the f32 a file holds.
    if check::check(&unsimplified).is_valid() {
        let at = check::first_clash(&plain.written).map_or(String::new(), |c| {
            format!(" near ({:.2}, {:.2}, {:.2}) mm", c.x, c.y, c.z)
        });
        return Err(SolidError::Refused(format!(
            "the solid is valid as built, but its finest facets fold over{at} when rounded to the 32-bit coordinates an STL or 3MF file holds ({}); use a coarser build.tolerance_mm",
            plain.checks.problems()
        )));
    }
    Ok(d)
}

/// `mesh` with every sealed cavity filled: a connected piece whose signed volume is
/// negative (turned inside out, so it bounds a void in the piece around it) is dropped,
/// with the vertices only it used. Returns the mesh and the volume filled, mm³. (Where a
/// motif's foot spans a valley of the face, the kernel can seal a pocket a few µm deep
/// under it; a cast cannot hold a sealed void, and the solid must be one shell.)
pub(crate) fn fill_cavities(mesh: Mesh) -> (Mesh, f64) {
    let n = mesh.vertices.len();
    let piece = check::pieces(&mesh);
    // Each piece's signed volume, under its label (a vertex index).
    let mut volume = vec![0.0; n];
    let mut seen = vec![false; n];
    let mut count = 0;
    for t in 0..mesh.triangles.len() {
        let [a, b, c] = mesh.corners(t);
        let k = piece[mesh.triangles[t][0] as usize] as usize;
        count += usize::from(!std::mem::replace(&mut seen[k], true));
        volume[k] += a.dot(b.cross(c)) / 6.0;
    }
    let filled: f64 = volume.iter().filter(|&&v| v < 0.0).sum();
    if count < 2 || filled == 0.0 {
        return (mesh, 0.0);
    }
    (
        pieces_kept(&mesh, &piece, |k| volume[k as usize] >= 0.0),
        -filled,
    )
}

/// The triangles of `mesh` whose piece (its label in `piece`, [`check::pieces`]) `keep`
/// keeps, with the vertices they use.
fn pieces_kept(mesh: &Mesh, piece: &[u32], keep: impl Fn(u32) -> bool) -> Mesh {
    let mut at = vec![u32::MAX; mesh.vertices.len()];
    let mut out = Mesh::default();
    for t in &mesh.triangles {
        if !keep(piece[t[0] as usize]) {
            continue;
        }
        let t = t.map(|i| {
            if at[i as usize] == u32::MAX {
                at[i as usize] = out.vertices.len() as u32;
                out.vertices.push(mesh.vertices[i as usize]);
            }
            at[i as usize]
        });
        out.triangles.push(t);
    }
    out
}

/// `mesh` without its crumbs: the pieces besides the largest that fit in a cube of
/// `finest` mm, too small to stand as metal of their own — a cap at a bell's pole ringed
/// by piercings, a speck the kernel left where facets just meet. With how many went;
/// None when none is a crumb.
pub(crate) fn without_crumbs(mesh: &Mesh, finest: f64) -> Option<(Mesh, usize)> {
    let n = mesh.vertices.len();
    let piece = check::pieces(mesh);
    let mut volume = vec![0.0; n];
    let mut lo = vec![glam::DVec3::INFINITY; n];
    let mut hi = vec![glam::DVec3::NEG_INFINITY; n];
    for t in 0..mesh.triangles.len() {
        let [a, b, c] = mesh.corners(t);
        let k = piece[mesh.triangles[t][0] as usize] as usize;
        volume[k] += a.dot(b.cross(c)) / 6.0;
        for p in [a, b, c] {
            lo[k] = lo[k].min(p);
            hi[k] = hi[k].max(p);
        }
    }
    let main = (0..n).max_by(|&a, &b| volume[a].total_cmp(&volume[b]))?;
    let crumb = |k: usize| k != main && (hi[k] - lo[k]).max_element() < finest;
    let dropped = (0..n).filter(|&k| hi[k].x >= lo[k].x && crumb(k)).count();
    if dropped == 0 {
        return None;
    }
    Some((pieces_kept(mesh, &piece, |k| !crumb(k as usize)), dropped))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::check;
    use crate::mesh::tests::cuboid;
    use glam::DVec3;

    #[test]
    fn a_crumb_too_small_to_stand_goes_and_a_piece_that_could_stays() {
        // A 4 mm cube, a 0.2 mm cube beside it and a 2 mm one.
        let mut m = cuboid(DVec3::ZERO, DVec3::splat(4.0));
        m.append(&cuboid(DVec3::splat(5.0), DVec3::splat(5.2)));
        m.append(&cuboid(DVec3::splat(7.0), DVec3::splat(9.0)));
        let (kept, dropped) = without_crumbs(&m, 1.0).expect("a crumb");
        assert_eq!(dropped, 1);
        let c = check(&kept);
        assert!(c.is_valid(), "{}", c.problems());
        assert_eq!(c.shells, 2);
        assert!((c.volume_mm3 - 72.0).abs() < 1e-9, "{}", c.volume_mm3);
        // Nothing under 0.1 mm: nothing goes.
        assert!(without_crumbs(&m, 0.1).is_none());
    }

    #[test]
    fn a_sealed_cavity_is_filled_and_a_loose_piece_kept() {
        // A 4 mm cube with a 1 mm void inside (the inner cube turned inside out).
        let mut m = cuboid(DVec3::ZERO, DVec3::splat(4.0));
        let mut void = cuboid(DVec3::splat(1.5), DVec3::splat(2.5));
        for t in &mut void.triangles {
            t.swap(1, 2);
        }
        m.append(&void);
        let c = check(&m);
        assert_eq!(c.shells, 2);
        assert!((c.volume_mm3 - 63.0).abs() < 1e-12);
        let (filled, volume) = fill_cavities(m);
        assert!((volume - 1.0).abs() < 1e-12, "{volume}");
        let c = check(&filled);
        assert!(c.is_valid(), "{}", c.problems());
        assert_eq!(
            (c.shells, filled.vertices.len(), filled.triangles.len()),
            (1, 8, 12)
        );
        assert!((c.volume_mm3 - 64.0).abs() < 1e-12);
        // A loose piece outside is the design's to answer for: kept.
        let mut apart = cuboid(DVec3::ZERO, DVec3::ONE);
        apart.append(&cuboid(DVec3::splat(2.0), DVec3::splat(3.0)));
        let (kept, volume) = fill_cavities(apart);
        assert_eq!((volume, check(&kept).shells), (0.0, 2));
    }
}
