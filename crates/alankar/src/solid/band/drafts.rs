//! Tapered regions on a band's face: a raised motif whose walls draw in towards its top
//! (or a recess towards its floor) is its own triangulation of the sheet — the slope
//! from its outline, on the face, to its top `inset` in, followed to the tolerance
//! ([`drafted`]) — set into the face's, point for point along its outline: no wall, the
//! slope is the wall.

use crate::hash::{HashMap, HashSet};

use rayon::prelude::*;

use super::{Placed, Rise, Shape};
use crate::solid::draft::{drafted, Drafted};

/// Each tapered region of `placed` triangulated with its slope (`None` for the others),
/// its outline replaced by that triangulation's own boundary (with the points the
/// refinement added along it), so the face's triangulation meets it point for point.
/// `None` where a slope cannot be made so.
pub(super) fn drafts(placed: &mut [Placed]) -> Option<Vec<Option<Drafted>>> {
    // Region by region in parallel: each is its own triangulation.
    placed
        .par_iter_mut()
        .map(|p| {
            let Rise::Drafted {
                by,
                inset,
                max_edge,
                tol,
            } = p.rise
            else {
                return Some(None);
            };
            let d = drafted(&p.face, inset, (0.0, by), max_edge, tol).ok()?;
            p.face = boundary(&d)?;
            Some(Some(d))
        })
        .collect()
}

/// The loops of the edges one triangle each uses, in order, the interior on their left;
/// `None` where two loops share a point.
fn boundary(d: &Drafted) -> Option<Shape> {
    let edges = |t: &[u32; 3]| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])];
    let mut uses: HashMap<(u32, u32), u32> = HashMap::default();
    for (a, b) in d.triangles.iter().flat_map(edges) {
        *uses.entry((a.min(b), a.max(b))).or_default() += 1;
    }
    let mut next: HashMap<u32, u32> = HashMap::default();
    for (a, b) in d.triangles.iter().flat_map(edges) {
        if uses[&(a.min(b), a.max(b))] == 1 && next.insert(a, b).is_some() {
            return None;
        }
    }
    let mut starts: Vec<u32> = next.keys().copied().collect();
    starts.sort_unstable();
    let mut seen = HashSet::default();
    let mut loops = Vec::new();
    for s in starts {
        if seen.contains(&s) {
            continue;
        }
        let (mut ring, mut v) = (Vec::new(), s);
        loop {
            if !seen.insert(v) {
                return None;
            }
            ring.push(d.points[v as usize]);
            v = *next.get(&v)?;
            if v == s {
                break;
            }
        }
        loops.push(ring);
    }
    Some(loops)
}

/// The tapered region `d` set into the face: its points on its outline the face's own
/// vertices there (`on_face`), the others lifted by their height off the faceted face
/// (`facet`, the face's point on its facets) as `lift` lifts them off the true face.
pub(super) fn set_in(
    mesh: &mut crate::mesh::Mesh,
    d: &Drafted,
    lift: &crate::solid::relief::Lift,
    ways: (&dyn crate::surface::Surface, crate::surface::SheetChart),
    on_face: &HashMap<(u64, u64), u32>,
    facet: &dyn Fn(glam::DVec2) -> glam::DVec3,
) {
    let (surface, chart) = ways;
    let vertex: Vec<u32> = d
        .points
        .iter()
        .zip(&d.z)
        .map(|(&p, &z)| {
            if let Some(&v) = on_face.get(&(p.x.to_bits(), p.y.to_bits())) {
                return v;
            }
            let offset = lift.point(surface, chart, p, z) - surface.point(chart.to_uv(p));
            mesh.vertices.push(facet(p) + offset);
            mesh.vertices.len() as u32 - 1
        })
        .collect();
    mesh.triangles
        .extend(d.triangles.iter().map(|t| t.map(|i| vertex[i as usize])));
}
