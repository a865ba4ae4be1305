//! The ornament's bodies that stand on a band's face ([`solid::stand`]), no boolean
//! joining them: its wires, and the kernel's beads (a granulation pyramid's four made
//! one first).

use super::{bodies, by_kernel_only, Design, Kernel, Mesh, Put, Region};
use crate::solid;
use crate::surface::{SheetChart, Surface};

/// A band's relief built on its face ([`solid::band_relief_from`], its sheet cut at
/// `seam`) with `regions`, and the elements of `rest` that can stand on it standing
/// there, on a bangle or a ring; with the elements left for the kernel. Where they cannot
/// all stand (no seam between them), built without them, theirs then the kernel's as any
/// other body's; but a wire round a bangle or a ring the booleans' ([`by_kernel_only`]).
pub(super) fn band(
    design: &Design,
    faces: &dyn solid::Faces,
    (surface, chart): (&dyn Surface, SheetChart),
    regions: &[Region],
    rest: Vec<Put>,
    seam: Option<f64>,
) -> Option<(Mesh, Vec<Put>)> {
    // Only on a bangle or a ring: a bell's sheet has left no seam for a filigree
    // jhumka's ropes and figures (the wires' cut on the surface, 170 ms, then lost).
    use crate::piece::Piece;
    if !matches!(
        design.piece,
        Piece::Bangle(_) | Piece::Ring(_) | Piece::ShapedBangle(_)
    ) {
        return Some((
            solid::band_relief_from(faces, surface, chart, regions, seam, &[])?,
            rest,
        ));
    }
    let tol = design.tolerance;
    let (wires, rest) = wires_standing(rest, (surface, chart), tol);
    let (beads, mut rest) = beads_standing(rest, (surface, chart), tol);
    let (mut stood, mut stands, mut taken) = (Vec::new(), Vec::new(), Vec::new());
    for (k, (standing, shapes, puts)) in wires.into_iter().chain(beads).enumerate() {
        stood.extend(solid::regions_of(k, shapes));
        stands.push(standing);
        taken.extend(puts);
    }
    let wires: Vec<Put> = taken
        .iter()
        .filter(|p| matches!(p.element, crate::element::Element::Wire(_)))
        .cloned()
        .collect();
    let all = [regions, &stood].concat();
    let build = |regions: &[Region], stands: &[solid::Standing]| {
        solid::band_relief_from(faces, surface, chart, regions, seam, stands)
    };
    let mesh = match build(&all, &stands) {
        Some(mesh) => mesh,
        None if stands.is_empty() || by_kernel_only(design, &wires) => return None,
        None => {
            rest.extend(taken);
            build(regions, &[])?
        }
    };
    Some((mesh, rest))
}

/// A body standing on a band's face, of the elements `puts`: where it is on the sheet,
/// the regions its loops bound on the surface (the seam's gap found among them; the
/// face cuts it again as its facets stand), and the elements it is of.
type Stood = (solid::Standing, Vec<solid::Shape>, Vec<Put>);

/// `standing` (of `puts`) cut on the surface: its regions there, or `puts` back in
/// `left` where it does not meet the face in loops.
fn cut_on_surface(
    standing: solid::Standing,
    puts: Vec<Put>,
    (surface, chart): (&dyn Surface, SheetChart),
    left: &mut Vec<Put>,
) -> Option<Stood> {
    let on_surface = |s: glam::DVec2| surface.point(chart.to_uv(s));
    match solid::stand(&standing, &on_surface) {
        Some(stand) => Some((standing, stand.shapes, puts)),
        None => {
            left.extend(puts);
            None
        }
    }
}

/// The wires of `puts` standing on a band's face, one body each; with the elements left
/// for the kernel (every other, and a wire that does not meet the face in loops).
fn wires_standing(
    puts: Vec<Put>,
    on: (&dyn Surface, SheetChart),
    tol: crate::geom::Tolerance,
) -> (Vec<Stood>, Vec<Put>) {
    let (mut stood, mut left) = (Vec::new(), Vec::new());
    for put in puts {
        match bodies::wire_standing(&put, on.0, on.1, tol) {
            Some(standing) => stood.extend(cut_on_surface(standing, vec![put], on, &mut left)),
            None => left.push(put),
        }
    }
    (stood, left)
}

/// The kernel's beads of `puts` (a granulation pyramid's, crowded granulation's)
/// standing on a band's face: those whose boxes meet made one solid by the kernel (a
/// pyramid's four); with the elements left (every other, and beads that do not reach the
/// face).
pub(super) fn beads_standing(
    puts: Vec<Put>,
    (surface, chart): (&dyn Surface, SheetChart),
    tol: crate::geom::Tolerance,
) -> (Vec<Stood>, Vec<Put>) {
    let (beads, mut left): (Vec<Put>, Vec<Put>) = puts
        .into_iter()
        .partition(|p| matches!(p.element, crate::element::Element::Bead(_)));
    let meshes: Vec<Mesh> = beads
        .iter()
        .map(|p| bodies::bead_mesh(p, surface, chart, tol))
        .collect();
    let mut stood = Vec::new();
    for group in crate::mesh::touching(&meshes) {
        let one = if group.len() == 1 {
            Some(meshes[group[0]].clone())
        } else {
            let parts: Option<Vec<Kernel>> = group
                .iter()
                .map(|&i| Kernel::import(&meshes[i], "a bead").ok())
                .collect();
            parts
                .and_then(|p| Kernel::union_all(p).ok().flatten())
                .map(|k| k.mesh())
        };
        let puts: Vec<Put> = group.iter().map(|&i| beads[i].clone()).collect();
        let Some(body) = one else {
            left.extend(puts);
            continue;
        };
        let guess = vec![puts[0].at; body.vertices.len()];
        let standing = solid::Standing::on_sheet(body, &guess, surface, chart);
        stood.extend(cut_on_surface(standing, puts, (surface, chart), &mut left));
    }
    (stood, left)
}
