//! The ornament's bodies that stand on a band's or a plate's face ([`solid::stand`]),
//! no boolean joining them: its wires, and the kernel's beads (a granulation pyramid's
//! four made one first).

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
    let found_on =
        |body, guess: &[glam::DVec2]| solid::Standing::on_sheet(body, guess, surface, chart);
    let (found, mut rest) = bodies_standing(rest, (surface, chart), &found_on, design.tolerance);
    let (mut stood, mut stands, mut taken) = (Vec::new(), Vec::new(), Vec::new());
    for (standing, puts) in found {
        let Some((standing, shapes, puts)) =
            cut_on_surface(standing, puts, (surface, chart), &mut rest)
        else {
            continue;
        };
        stood.extend(solid::regions_of(stands.len(), shapes));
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
pub(super) fn cut_on_surface(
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

/// A body found on the sheet from a guess of each vertex's sheet point.
pub(super) type FoundOn<'a> = dyn Fn(Mesh, &[glam::DVec2]) -> solid::Standing + 'a;

/// The bodies of `puts` that can stand on the face, each found on the sheet by
/// `found_on` with the elements it is of: the wires, one body each, and the kernel's
/// beads (a granulation pyramid's, crowded granulation's), those whose boxes meet made
/// one solid by the kernel (a pyramid's four); with the elements left for the kernel.
pub(super) fn bodies_standing(
    puts: Vec<Put>,
    (surface, chart): (&dyn Surface, SheetChart),
    found_on: &FoundOn,
    tol: crate::geom::Tolerance,
) -> (Vec<(solid::Standing, Vec<Put>)>, Vec<Put>) {
    use crate::element::Element;
    let (mut found, mut left) = (Vec::new(), Vec::new());
    let mut beads = Vec::new();
    for put in puts {
        match put.element {
            Element::Wire(_) => match bodies::wire_to_stand(&put, surface, chart, tol) {
                Some((body, guess)) => found.push((found_on(body, &guess), vec![put])),
                None => left.push(put),
            },
            Element::Bead(_) => beads.push(put),
            _ => left.push(put),
        }
    }
    let meshes: Vec<Mesh> = beads
        .iter()
        .map(|p| bodies::bead_mesh(p, surface, chart, tol))
        .collect();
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
        found.push((found_on(body, &guess), puts));
    }
    (found, left)
}

/// A plate's relief ([`solid::plate_relief`]) with `regions`, and the elements of `rest`
/// that can stand on it standing there ([`stands_on_plate`]); with the elements left for
/// the kernel. Where they cannot all stand, built without them, theirs then the
/// kernel's.
pub(super) fn plate(
    plate: &solid::Plate,
    (surface, chart): (&dyn Surface, SheetChart),
    regions: &[Region],
    rest: Vec<Put>,
    tol: crate::geom::Tolerance,
) -> Option<(Mesh, Vec<Put>)> {
    // A plate's face is a height over its plane: each vertex over its own point.
    let found_on = |body, _: &[glam::DVec2]| solid::Standing::over_plane(body, plate.to_sheet);
    let (found, mut rest) = bodies_standing(rest, (surface, chart), &found_on, tol);
    let (stands, taken) = stands_on_plate(plate, found, &mut rest);
    let relief =
        |stands: &[solid::Stand]| solid::plate_relief(plate, surface, chart, regions, stands);
    let mesh = match relief(&stands) {
        Some(mesh) => mesh,
        None if stands.is_empty() => return None,
        None => {
            rest.extend(taken);
            relief(&[])?
        }
    };
    Some((mesh, rest))
}

/// The bodies `found` standing on a plate, cut at its face ([`solid::plate_stands`]);
/// with the elements they are of. The elements of those that cannot stand go to `left`:
/// those whose footprints meet ([`solid::meeting`]: a wire's figure touching the border
/// wire), one solid only the kernel makes, and those whose own footprint folds on itself
/// (a wire's sweep round a sharp point).
fn stands_on_plate(
    plate: &solid::Plate,
    found: Vec<(solid::Standing, Vec<Put>)>,
    left: &mut Vec<Put>,
) -> (Vec<solid::Stand>, Vec<Put>) {
    let (standing, mut puts): (Vec<_>, Vec<_>) = found.into_iter().unzip();
    let Some(stands) = solid::plate_stands(plate, &standing) else {
        left.extend(puts.into_iter().flatten());
        return (Vec::new(), Vec::new());
    };
    let (groups, tangled) = solid::meeting(&stands);
    let mut stands: Vec<Option<solid::Stand>> = stands.into_iter().map(Some).collect();
    let (mut kept, mut taken) = (Vec::new(), Vec::new());
    for group in groups {
        if let ([one], false) = (&group[..], tangled[group[0]]) {
            kept.extend(stands[*one].take());
            taken.append(&mut puts[*one]);
        } else {
            for i in group {
                left.append(&mut puts[i]);
            }
        }
    }
    (kept, taken)
}
