//! The bodies a relief built on its face still needs (a bail, a post, the ornament's
//! wires and settings) joined to it by the kernel, and the stones' seats cut from it.

use super::{as_one, finish, meeting, solid, Body, Finished, Kernel, Mesh};
use crate::bodies::Joins;

/// A piece's relief built on its face: the mesh, the bodies the kernel must still join
/// to it (the piece's own: a pendant's bail, a stud's post), the bodies the ornament's
/// elements made that the face could not take (a wire, a raised bead, a stone with its
/// setting and seat), and how many shapes the 2D unions left.
pub(super) struct OnFace {
    pub mesh: Mesh,
    pub others: Vec<Mesh>,
    pub bodies: Vec<Body>,
    pub shapes: usize,
}

/// A relief built on its face with the bodies that must meet it (a bail, a post, the
/// ornament's wires and settings) joined by the kernel and the stones' seats cut from it
/// last, finished (its mesh taken where there are none); `None` where the kernel refuses
/// them.
pub(super) fn joined(built: &mut OnFace, shrinkage: f64) -> Option<Finished> {
    let meets = |joins| meeting(&built.bodies, joins).next().is_some();
    if built.others.is_empty() && !meets(Joins::Metal) && !meets(Joins::Cut) {
        return Some(finish::finished(std::mem::take(&mut built.mesh), shrinkage));
    }
    let mesh = &built.mesh;
    // The ornament's bodies as one, and the seats as one (those apart put together
    // without a boolean): each change below imports the piece's end again, and the nine
    // wires on a tikka's face had taken nine of them, each of half the piece (the build
    // 240-290 ms, now 150).
    let ornament = as_one(meeting(&built.bodies, Joins::Metal), "the ornament").ok()?;
    let seats = as_one(meeting(&built.bodies, Joins::Cut), "a stone's seat").ok()?;
    // Each body by the kernel on the end of the piece it meets, the ornament's with its
    // seats; the whole where that cannot be, or its solid fails the check.
    let at_ends = built
        .others
        .iter()
        .try_fold(mesh.clone(), |m, o| solid::union_at_end(&m, o))
        .and_then(|m| match (&ornament, &seats) {
            (None, None) => Some(m),
            (o, s) => solid::changed_at_end(&m, o.as_ref(), s.as_ref()),
        });
    if let Some(m) = at_ends {
        let d = finish::finished(m.clone(), shrinkage);
        if d.checks.is_valid() {
            return Some(d);
        }
        // Slivers where the bodies met (a polki's collet on a ring): the kernel's
        // simplification of this solid, not the whole union made again.
        let d = finish::finished_kernel(&Kernel::import(&m, "the piece").ok()?, shrinkage);
        if let Some(d) = d.ok().filter(|d| d.checks.is_valid()) {
            return Some(d);
        }
    }
    let mut bodies = vec![Kernel::import(mesh, "the piece").ok()?];
    for o in &built.others {
        bodies.push(Kernel::import(o, "the plain piece").ok()?);
    }
    bodies.extend(ornament);
    let mut solid = Kernel::union_all(bodies).ok()??;
    if let Some(s) = &seats {
        solid = solid.difference(s).ok()?;
    }
    // The union of a relief with a loop or a post leaves few slivers, where they meet: as
    // the kernel made it, it is finished and checked as any face-built relief is (its
    // kernel simplification took a third of the build), and simplified only where that
    // fails.
    let plain = finish::finished(finish::fill_cavities(solid.mesh()).0, shrinkage);
    if plain.checks.is_valid() {
        return Some(plain);
    }
    finish::finished_kernel(&solid, shrinkage).ok()
}
