//! The bodies a relief built on its face still needs (a bail, a post, the ornament's
//! wires and settings) joined to it by the kernel, and the stones' seats cut from it.

use super::{finish, solid, Body, Finished, Kernel, Mesh};

/// A piece's relief built on its face: the mesh, the bodies the kernel must still join
/// to it (the piece's own: a pendant's bail, a stud's post; and the ornament's: a wire, a
/// raised bead), and how many shapes the 2D unions left.
pub(super) struct OnFace {
    pub mesh: Mesh,
    pub others: Vec<Mesh>,
    pub ornament: Vec<Mesh>,
    /// Cut from the piece once every body is joined: the stones' seats.
    pub seats: Vec<Mesh>,
    /// The bodies the ornament's elements made (its stones among them).
    pub stones: Vec<Body>,
    pub shapes: usize,
}

/// A relief built on its face with the bodies that must meet it (a bail, a post, the
/// ornament's wires and settings) joined by the kernel and the stones' seats cut from it
/// last, finished (its mesh taken where there are none); `None` where the kernel refuses
/// them.
pub(super) fn joined(built: &mut OnFace, shrinkage: f64) -> Option<Finished> {
    if built.others.is_empty() && built.ornament.is_empty() && built.seats.is_empty() {
        return Some(finish::finished(std::mem::take(&mut built.mesh), shrinkage));
    }
    let mesh = &built.mesh;
    // The ornament's bodies as one, and the seats as one (those apart put together
    // without a boolean): each change below imports the piece's end again, and the nine
    // wires on a tikka's face had taken nine of them, each of half the piece (the build
    // 240-290 ms, now 150).
    let ornament = as_one(&built.ornament, "the ornament")?;
    let seats = as_one(&built.seats, "a stone's seat")?;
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

/// `meshes` as one solid of the kernel (`what` they are, for its messages); `None`
/// inside for none, `None` outside where the kernel refuses them.
fn as_one(meshes: &[Mesh], what: &str) -> Option<Option<Kernel>> {
    let bodies = meshes
        .iter()
        .map(|o| Kernel::import(o, what))
        .collect::<Result<Vec<_>, _>>()
        .ok()?;
    Kernel::union_all(bodies).ok()
}
