//! The ornament's bodies that stand on a band's face ([`solid::stand`]), no boolean
//! joining them: its wires, and the kernel's beads (a granulation pyramid's four made
//! one first).

use super::{bodies, by_kernel_only, Design, Kernel, Mesh, Put, Region, Rise};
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
    let (mut stood, mut stands, mut taken, rest) = wires_standing(rest, (surface, chart), tol);
    let (beads, mut rest) = beads_standing(rest, (surface, chart), tol);
    for ((standing, shapes), puts) in beads {
        let k = stands.len() as u32;
        stood.extend(shapes.into_iter().map(|shape| Region {
            shape,
            rise: Rise::Stand(k),
        }));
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

/// The wires of `puts` to stand on a band's face ([`solid::stand`]): the regions their
/// loops bound on the surface (the seam's gap found among them; the face cuts each wire
/// again as its facets stand), their bodies, the wires those are of, and the elements
/// left for the kernel (every other, and a wire that does not meet the face in loops).
fn wires_standing(
    puts: Vec<Put>,
    (surface, chart): (&dyn Surface, SheetChart),
    tol: crate::geom::Tolerance,
) -> (Vec<Region>, Vec<solid::Standing>, Vec<Put>, Vec<Put>) {
    let on_surface = |s: glam::DVec2| surface.point(chart.to_uv(s));
    let (mut regions, mut stands, mut wires, mut left) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for put in puts {
        let standing = bodies::wire_standing(&put, surface, chart, tol);
        let stand = standing
            .as_ref()
            .and_then(|s| solid::stand(s, surface, chart, &on_surface));
        match standing.zip(stand) {
            Some((standing, stand)) => {
                let k = stands.len() as u32;
                regions.extend(stand.shapes.into_iter().map(|shape| Region {
                    shape,
                    rise: Rise::Stand(k),
                }));
                stands.push(standing);
                wires.push(put);
            }
            None => left.push(put),
        }
    }
    (regions, stands, wires, left)
}

/// The kernel's beads of `puts` (a granulation pyramid's, crowded granulation's) to
/// stand on a band's face: those whose boxes meet made one solid by the kernel (a
/// pyramid's four), each standing where it dips into the face ([`solid::stand`]) with the
/// regions its loops bound there and the beads it is of; with the elements left (every
/// other, and beads that do not reach the face).
#[allow(clippy::type_complexity)]
pub(super) fn beads_standing(
    puts: Vec<Put>,
    (surface, chart): (&dyn Surface, SheetChart),
    tol: crate::geom::Tolerance,
) -> (
    Vec<((solid::Standing, Vec<solid::Shape>), Vec<Put>)>,
    Vec<Put>,
) {
    let on_surface = |s: glam::DVec2| surface.point(chart.to_uv(s));
    let (beads, mut left): (Vec<Put>, Vec<Put>) = puts
        .into_iter()
        .partition(|p| matches!(p.element, crate::element::Element::Bead(_)));
    let meshes: Vec<Mesh> = beads
        .iter()
        .map(|p| bodies::bead_mesh(p, surface, chart, tol))
        .collect();
    let mut out = Vec::new();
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
        let at = beads[group[0]].at;
        let standing = one.map(|body| solid::Standing {
            guess: vec![at; body.vertices.len()],
            body,
        });
        let stand = standing
            .as_ref()
            .and_then(|s| solid::stand(s, surface, chart, &on_surface));
        let puts = group.iter().map(|&i| beads[i].clone()).collect::<Vec<_>>();
        match standing.zip(stand) {
            Some((standing, stand)) => out.push(((standing, stand.shapes), puts)),
            None => left.extend(puts),
        }
    }
    (out, left)
}
