//! Tapered regions on a band's face: a raised motif whose walls draw in towards its top
//! (or a recess towards its floor) is its own triangulation of the sheet — the slope
//! from its outline, on the face, to its top `inset` in, followed to the tolerance
//! ([`drafted`]) — set into the face's, point for point along its outline: no wall, the
//! slope is the wall.

use crate::hash::{HashMap, HashSet};

use rayon::prelude::*;

use glam::DVec2;

use super::{Placed, Rise, Shape};
use crate::solid::draft::{drafted, Drafted};

/// Each tapered region of `placed` triangulated with its slope (`None` for the others),
/// its outline replaced by that triangulation's own boundary (with the points the
/// refinement added along it), so the face's triangulation meets it point for point.
/// A region that is another's outline moved (a grid's repeats), tapered alike, takes that
/// one's triangulation moved with it: the slope depends on the distance to the outline
/// alone; its points a hair off a facet line (`on_lines`: the point there, moved onto
/// it) are put back on it, as its own outline's are. `None` where a slope cannot be made
/// so.
pub(super) fn drafts(
    placed: &mut [Placed],
    on_lines: &(dyn Fn(DVec2) -> DVec2 + Sync),
) -> Option<Vec<Option<Drafted>>> {
    // Each region's model (itself or an earlier one it is a move of), by its place among
    // the models, and the move.
    let mut models: Vec<usize> = Vec::new();
    let of: Vec<Option<(usize, DVec2)>> = (0..placed.len())
        .map(|i| {
            if !matches!(placed[i].rise, Rise::Drafted { .. }) {
                return None;
            }
            let moved = models.iter().enumerate().find_map(|(m, &k)| {
                let model = &placed[k];
                (model.rise == placed[i].rise)
                    .then(|| moved_by(&model.face, &placed[i].face))
                    .flatten()
                    .map(|t| (m, t))
            });
            Some(moved.unwrap_or_else(|| {
                models.push(i);
                (models.len() - 1, DVec2::ZERO)
            }))
        })
        .collect();
    // Model by model in parallel: each is its own triangulation.
    let made: Vec<(Drafted, Shape)> = models
        .par_iter()
        .map(|&k| {
            let Rise::Drafted {
                by,
                inset,
                max_edge,
                tol,
            } = placed[k].rise
            else {
                return None;
            };
            let d = drafted(&placed[k].face, inset, (0.0, by), max_edge, tol).ok()?;
            let outline = boundary(&d)?;
            Some((d, outline))
        })
        .collect::<Option<_>>()?;
    Some(
        placed
            .iter_mut()
            .zip(&of)
            .map(|(p, of)| {
                let &(m, t) = of.as_ref()?;
                let (d, outline) = &made[m];
                if t == DVec2::ZERO {
                    p.face = outline.clone();
                    return Some(d.clone());
                }
                let moved = |q: DVec2| on_lines(q + t);
                p.face = outline
                    .iter()
                    .map(|ring| ring.iter().map(|&q| moved(q)).collect())
                    .collect();
                let mut d = d.clone();
                for q in &mut d.points {
                    *q = moved(*q);
                }
                Some(d)
            })
            .collect(),
    )
}

/// The move `t` that takes outline `a` onto `b` (every point of `b` a point of `a` + `t`
/// within a billionth of a mm per mm of its coordinates, ring for ring, each ring perhaps
/// starting at another of its points), if `b` is `a` moved.
fn moved_by(a: &Shape, b: &Shape) -> Option<DVec2> {
    if a.len() != b.len()
        || a.iter()
            .zip(b)
            .any(|(x, y)| x.len() != y.len() || x.is_empty())
    {
        return None;
    }
    let low = |s: &Shape| s.iter().flatten().fold(DVec2::INFINITY, |m, p| m.min(*p));
    let t = low(b) - low(a);
    let close =
        |p: DVec2, q: DVec2| (p - q).abs().max_element() <= 1e-9 * (1.0 + q.abs().max_element());
    for (ra, rb) in a.iter().zip(b) {
        let k = rb.iter().position(|&q| close(ra[0] + t, q))?;
        if (0..ra.len()).any(|i| !close(ra[i] + t, rb[(i + k) % rb.len()])) {
            return None;
        }
    }
    Some(t)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A notched outline (reflex corners, so the slope needs refining).
    fn notched(at: DVec2) -> Vec<DVec2> {
        [
            (0.0, 0.0),
            (4.0, 0.0),
            (4.0, 3.0),
            (2.5, 3.0),
            (2.0, 1.5),
            (1.5, 3.0),
            (0.0, 3.0),
        ]
        .iter()
        .map(|&(x, y)| DVec2::new(x, y) + at)
        .collect()
    }

    fn placed(ring: Vec<DVec2>) -> Placed {
        let (lo, hi) = crate::geom::bounds(&ring);
        Placed {
            face: vec![ring],
            bore: None,
            rise: Rise::Drafted {
                by: 0.5,
                inset: 0.4,
                max_edge: 0.5,
                tol: 0.005,
            },
            lo,
            hi,
            mid: 0.5 * (lo.y + hi.y),
        }
    }

    /// The volume under a drafted region's slope and top, mm³.
    fn volume(d: &Drafted) -> f64 {
        d.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| d.points[i as usize]);
                let z: f64 = t.iter().map(|&i| d.z[i as usize]).sum();
                0.5 * (b - a).perp_dot(c - a) * z / 3.0
            })
            .sum()
    }

    #[test]
    fn a_region_that_is_another_moved_takes_its_slope_moved() {
        let t = DVec2::new(7.25, 0.0);
        let mut start_elsewhere = notched(t);
        start_elsewhere.rotate_left(3);
        let mut turned = notched(DVec2::new(0.0, 6.0));
        for p in &mut turned {
            *p = DVec2::new(-p.y, p.x);
        }
        let mut regions = vec![
            placed(notched(DVec2::ZERO)),
            placed(start_elsewhere),
            placed(turned),
        ];
        let alone: Vec<Drafted> = regions
            .iter()
            .map(|p| drafted(&p.face, 0.4, (0.0, 0.5), 0.5, 0.005).unwrap())
            .collect();
        assert_eq!(moved_by(&regions[0].face, &regions[1].face), Some(t));
        assert_eq!(moved_by(&regions[0].face, &regions[2].face), None);
        let d = drafts(&mut regions, &|q| q).unwrap();
        let d: Vec<Drafted> = d.into_iter().map(Option::unwrap).collect();
        // The moved one is the first moved, triangle for triangle.
        assert_eq!(d[1].triangles, d[0].triangles);
        assert_eq!(d[1].z, d[0].z);
        for (p, q) in d[1].points.iter().zip(&d[0].points) {
            assert!((*p - *q - t).length() < 1e-12);
        }
        assert!(
            d[0].points.len() > 3 * 7,
            "refined: {} points",
            d[0].points.len()
        );
        // Each slope as its own drafting would make it, within the tolerance over the area.
        let area = 4.0 * 3.0 - 0.5 * 1.0 * 1.5;
        for (k, (d, a)) in d.iter().zip(&alone).enumerate() {
            assert!(
                (volume(d) - volume(a)).abs() < 0.005 * area,
                "region {k}: {} against {}",
                volume(d),
                volume(a)
            );
        }
        // Each region's outline is its slope's boundary, its first point among them.
        assert!(d[1].points.contains(&regions[1].face[0][0]));
        assert!(regions[1].face[0].len() >= 7);
    }
}
