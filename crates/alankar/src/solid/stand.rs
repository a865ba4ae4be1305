//! A body standing on the face (a wire), joined to it with no boolean. Each of the
//! body's vertices is found on the sheet with its height over the face; the body is cut
//! where it enters the face (its triangles split where an edge crosses height 0), the
//! part under the face dropped (it lies in the metal) and the part above kept. The cut's
//! edges (the rim) close in loops on the sheet — a rope's islands where a strand dips
//! under — and each loop is a region's outline, where the face stops; the face's own
//! vertices along the outline take the rim's place, and a kept triangle on the rim is
//! fanned to every vertex the face put between its two rim corners (where the outline
//! crosses a facet line).

use crate::hash::{HashMap, HashSet};

use glam::{DVec2, DVec3};

use super::band::{Region, Rise};
use crate::mesh::Mesh;
use crate::surface::{SheetChart, Surface};

/// How near the face a vertex may lie before it is taken to lie under it, mm: a cut
/// there would make an edge too short for a file's coordinates to keep.
const OFF_MM: f64 = 1e-2;

/// A body to stand on the face: its mesh, and where each of its vertices lies on the
/// sheet (found once: the face it is cut against changes, the sheet does not).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Standing {
    /// The closed body.
    pub body: Mesh,
    /// Each vertex's sheet point, with the surface's normal there.
    sheet: Vec<(DVec2, DVec3)>,
}

impl Standing {
    /// `body` found on the sheet of `surface`, each vertex from the sheet point `guess`
    /// of it (Gauss-Newton on the surface); `guess` one a vertex. A vertex far over the
    /// face at its guess (and every neighbour of it too) keeps its guess: it stands
    /// above the face wherever it lies, and no cut is made beside it.
    pub(crate) fn on_sheet(
        body: Mesh,
        guess: &[DVec2],
        surface: &dyn Surface,
        chart: SheetChart,
    ) -> Self {
        use rayon::prelude::*;
        // The surface at each distinct guess (a wire's station's, for its whole ring).
        let mut at: HashMap<(u64, u64), (DVec3, DVec3)> = HashMap::default();
        for g in guess {
            at.entry((g.x.to_bits(), g.y.to_bits())).or_insert_with(|| {
                let uv = chart.to_uv(*g);
                (surface.point(uv), surface.normal(uv))
            });
        }
        let curvature = 1.0 / surface.min_curvature_radius().max(1e-3);
        let far: Vec<bool> = body
            .vertices
            .iter()
            .zip(guess)
            .map(|(&x, g)| {
                let (p, n) = at[&(g.x.to_bits(), g.y.to_bits())];
                let off = x - p;
                let h = off.dot(n);
                // Off its guess sideways by `side`, the surface curves away from the
                // guess's tangent plane, and its normal turns, by some κ·side².
                h > FAR_MM + 4.0 * curvature * (off - h * n).length_squared()
            })
            .collect();
        let mut near = far.iter().map(|f| !f).collect::<Vec<bool>>();
        for t in &body.triangles {
            if t.iter().any(|&v| !far[v as usize]) {
                for &v in t {
                    near[v as usize] = true;
                }
            }
        }
        let sheet = (body.vertices.par_iter(), guess.par_iter(), near.par_iter())
            .into_par_iter()
            .with_min_len(256)
            .map(|(&x, &g, &near)| match near {
                true => on_sheet(x, g, (surface, chart)),
                false => (g, at[&(g.x.to_bits(), g.y.to_bits())].1),
            })
            .collect();
        Standing { body, sheet }
    }

    /// `body` over a plate's face, a height over its plane z = 0: each vertex over its
    /// own point of the plane, whose sheet point is `to_sheet`'s, straight up.
    pub(crate) fn over_plane(body: Mesh, to_sheet: &dyn Fn(DVec2) -> DVec2) -> Self {
        let sheet = body
            .vertices
            .iter()
            .map(|x| (to_sheet(x.truncate()), DVec3::Z))
            .collect();
        Standing { body, sheet }
    }
}

/// How far over the face at its guess a vertex stands to be taken as above it without
/// finding it on the sheet, mm (more the farther it lies to the side): far more than the
/// facets stand off the surface or [`OFF_MM`].
const FAR_MM: f64 = 0.1;

/// The longest edge of a rim, mm: far longer than a wire's cut makes one (its steps are
/// a fraction of its width), far shorter than a turn round a band.
const LONGEST_RIM_MM: f64 = 5.0;

/// A body's part above the face, to be set into it along its rim.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Stand {
    /// The part above the face; its rim vertices among its vertices.
    pub mesh: Mesh,
    /// Each rim vertex's sheet point and the loop it is on.
    pub rim: HashMap<u32, (DVec2, usize)>,
    /// The rim's edges as the kept triangles run them.
    pub edges: HashSet<(u32, u32)>,
    /// The regions the rim's loops bound on the sheet (each an outline counter-clockwise
    /// and its holes clockwise: a closed wire's ring), and each loop's region.
    pub shapes: Vec<Vec<Vec<DVec2>>>,
    /// Each loop's region in `shapes`.
    pub shape_of: Vec<usize>,
}

/// Where `x` lies on the sheet, found from the sheet point `guess` near it by
/// Gauss-Newton on the surface, with the surface's normal there.
fn on_sheet(
    x: DVec3,
    guess: DVec2,
    (surface, chart): (&dyn Surface, SheetChart),
) -> (DVec2, DVec3) {
    let mut uv = chart.to_uv(guess);
    for _ in 0..8 {
        let (su, sv) = surface.partials(uv);
        let r = x - surface.point(uv);
        let (a, b, c) = (su.dot(su), su.dot(sv), sv.dot(sv));
        let det = a * c - b * b;
        if det.abs() < 1e-30 {
            break;
        }
        let (ru, rv) = (su.dot(r), sv.dot(r));
        let d = DVec2::new(c * ru - b * rv, a * rv - b * ru) / det;
        uv += d;
        if d.length_squared() < 1e-28 {
            break;
        }
    }
    (chart.to_sheet(uv), surface.normal(uv))
}

/// The part of `standing` above the face whose point at a sheet point is `face`'s (the
/// face as built: its facets stand a few µm off the surface), each vertex's height
/// taken along the surface's normal, with its rim; `None` where nothing of it is under
/// the face (it would not meet it), or its rim does not close in simple loops.
pub(crate) fn stand(standing: &Standing, face: &dyn Fn(DVec2) -> DVec3) -> Option<Stand> {
    let body = &standing.body;
    let at: Vec<(DVec2, f64)> = body
        .vertices
        .iter()
        .zip(&standing.sheet)
        .map(|(&x, &(s, up))| {
            let h = (x - face(s)).dot(up);
            (s, if h.abs() < OFF_MM { -OFF_MM } else { h })
        })
        .collect();
    if at.len() != body.vertices.len() || at.iter().all(|a| a.1 > 0.0) {
        return None;
    }
    let mut vertices = body.vertices.clone();
    let mut rim: HashMap<u32, (DVec2, usize)> = HashMap::default();
    let mut crossings: HashMap<(u32, u32), u32> = HashMap::default();
    let mut crossing = |vertices: &mut Vec<DVec3>, a: u32, b: u32| -> u32 {
        let edge = (a.min(b), a.max(b));
        *crossings.entry(edge).or_insert_with(|| {
            let ((sa, ha), (sb, hb)) = (at[edge.0 as usize], at[edge.1 as usize]);
            let s = sa.lerp(sb, ha / (ha - hb));
            vertices.push(face(s));
            let i = vertices.len() as u32 - 1;
            rim.insert(i, (s, usize::MAX));
            i
        })
    };
    let mut kept = Vec::new();
    let mut edges: HashSet<(u32, u32)> = HashSet::default();
    for t in &body.triangles {
        let above = t.map(|i| at[i as usize].1 > 0.0);
        let n = above.iter().filter(|&&p| p).count();
        if n == 3 {
            kept.push(*t);
        } else if n > 0 {
            // The corner alone on its side, and the two edges from it that cross.
            let k = (0..3).find(|&k| above[k] == (n == 1)).unwrap_or(0);
            let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            let (ab, ac) = (crossing(&mut vertices, a, b), crossing(&mut vertices, a, c));
            if n == 1 {
                kept.push([a, ab, ac]);
                edges.insert((ab, ac));
            } else {
                kept.extend([[ab, b, c], [ab, c, ac]]);
                edges.insert((ac, ab));
            }
        }
    }
    if kept.is_empty() {
        return None;
    }
    let loops = loops_of(&edges, &mut rim)?;
    let (shapes, shape_of) = shapes_of(loops);
    // Only the vertices the kept part uses, renumbered.
    let mut index = vec![u32::MAX; vertices.len()];
    let mut mesh = Mesh::default();
    for t in &mut kept {
        for v in t.iter_mut() {
            if index[*v as usize] == u32::MAX {
                index[*v as usize] = mesh.vertices.len() as u32;
                mesh.vertices.push(vertices[*v as usize]);
            }
            *v = index[*v as usize];
        }
    }
    mesh.triangles = kept;
    let at = |v: u32| index[v as usize];
    Some(Stand {
        mesh,
        rim: rim.into_iter().map(|(v, r)| (at(v), r)).collect(),
        edges: edges.into_iter().map(|(a, b)| (at(a), at(b))).collect(),
        shapes,
        shape_of,
    })
}

/// The rim's `edges` chained into loops on the sheet, each counter-clockwise, every rim
/// vertex marked with its loop in `rim`; `None` where a vertex starts or ends other
/// than one edge.
fn loops_of(
    edges: &HashSet<(u32, u32)>,
    rim: &mut HashMap<u32, (DVec2, usize)>,
) -> Option<Vec<Vec<DVec2>>> {
    let mut next: HashMap<u32, u32> = HashMap::default();
    for &(a, b) in edges {
        if next.insert(a, b).is_some() {
            return None;
        }
    }
    let mut loops = Vec::new();
    let mut starts: Vec<u32> = next.keys().copied().collect();
    starts.sort_unstable();
    for start in starts {
        if rim.get(&start)?.1 != usize::MAX {
            continue;
        }
        let mut ring = Vec::new();
        let mut v = start;
        loop {
            let r = rim.get_mut(&v)?;
            if r.1 != usize::MAX {
                return None;
            }
            r.1 = loops.len();
            ring.push(r.0);
            v = *next.get(&v)?;
            if v == start {
                break;
            }
        }
        // A loop that runs all round a band comes back a turn along the sheet: no
        // outline of a region (the booleans' to join).
        let closes = |i: usize| ring[i].distance(ring[(i + 1) % ring.len()]) < LONGEST_RIM_MM;
        if ring.len() < 3 || !(0..ring.len()).all(closes) {
            return None;
        }
        if crate::geom::signed_area(&ring) < 0.0 {
            ring.reverse();
        }
        loops.push(ring);
    }
    Some(loops)
}

/// `regions` with the stands' regions in place of those of their bodies on the surface
/// (the `k`-th stand's [`Rise::Stand`] of `k`).
pub(crate) fn with_stands(regions: &[Region], stands: &[Stand]) -> Vec<Region> {
    let others = regions.iter().filter(|r| !matches!(r.rise, Rise::Stand(_)));
    let loops = stands
        .iter()
        .enumerate()
        .flat_map(|(k, s)| regions_of(k, s.shapes.iter().cloned()));
    others.cloned().chain(loops).collect()
}

/// The `k`-th stand's regions, of its `shapes`.
pub(crate) fn regions_of(
    k: usize,
    shapes: impl IntoIterator<Item = Vec<Vec<DVec2>>>,
) -> impl Iterator<Item = Region> {
    shapes.into_iter().map(move |shape| Region {
        shape,
        rise: Rise::Stand(k as u32),
    })
}

/// The counter-clockwise `loops` as regions: a loop inside an odd number of others a
/// hole (turned clockwise) of the smallest holding it, any other an outline; with each
/// loop's region.
fn shapes_of(loops: Vec<Vec<DVec2>>) -> (Vec<Vec<Vec<DVec2>>>, Vec<usize>) {
    let bounds: Vec<_> = loops.iter().map(|l| crate::geom::bounds(l)).collect();
    let area: Vec<f64> = loops.iter().map(|l| crate::geom::signed_area(l)).collect();
    let holding = |i: usize| -> Vec<usize> {
        let p = loops[i][0];
        (0..loops.len())
            .filter(|&j| {
                let (lo, hi) = bounds[j];
                j != i
                    && p.cmpge(lo).all()
                    && p.cmple(hi).all()
                    && crate::geom::inside_loops(p, std::slice::from_ref(&loops[j]))
            })
            .collect()
    };
    let held: Vec<Vec<usize>> = (0..loops.len()).map(holding).collect();
    let mut shape_of = vec![usize::MAX; loops.len()];
    let mut shapes: Vec<Vec<Vec<DVec2>>> = Vec::new();
    for (i, h) in held.iter().enumerate() {
        if h.len() % 2 == 0 {
            shape_of[i] = shapes.len();
            shapes.push(vec![loops[i].clone()]);
        }
    }
    for (i, h) in held.iter().enumerate() {
        if h.len() % 2 == 1 {
            let parent = h
                .iter()
                .copied()
                .min_by(|&a, &b| area[a].total_cmp(&area[b]))
                .unwrap_or(i);
            let k = shape_of[parent];
            let mut hole = loops[i].clone();
            hole.reverse();
            shape_of[i] = k;
            if let Some(shape) = shapes.get_mut(k) {
                shape.push(hole);
            }
        }
    }
    (shapes, shape_of)
}

/// Sets `stand` into `mesh` along its rim: `walls` are its regions' outline edges as the
/// face made them (sheet points from and to, and the face's vertices there), each rim
/// point where `placed` puts it on the sheet with its loop (the face moves a region by
/// whole turns, and a point a hair off a facet line onto it). `None` where a rim vertex
/// is not one of the face's, or the face's outline does not run from one rim corner to
/// the next.
pub(crate) fn set_in(
    mesh: &mut Mesh,
    stand: &Stand,
    walls: &[(DVec2, DVec2, u32, u32)],
    placed: &dyn Fn(DVec2, usize) -> DVec2,
) -> Option<()> {
    let key = |p: DVec2| (p.x.to_bits(), p.y.to_bits());
    let mut foot: HashMap<(u64, u64), u32> = HashMap::default();
    let mut next: HashMap<(u64, u64), (DVec2, u32)> = HashMap::default();
    for &(a, b, fa, fb) in walls {
        foot.insert(key(a), fa);
        foot.insert(key(b), fb);
        next.insert(key(a), (b, fb));
    }
    let placed = |v: u32| -> Option<DVec2> {
        let (s, l) = *stand.rim.get(&v)?;
        Some(placed(s, l))
    };
    // The face's vertices from rim vertex `a` to `b` along the outline, both left out.
    let between = |a: u32, b: u32| -> Option<Vec<u32>> {
        let (from, to) = (placed(a)?, placed(b)?);
        // Two rim corners moved onto one point: no edge of the face between them.
        if key(from) == key(to) {
            return None;
        }
        let walk = |from: DVec2, to: DVec2| -> Option<Vec<u32>> {
            let mut out = Vec::new();
            let mut p = from;
            for _ in 0..256 {
                let &(q, f) = next.get(&key(p))?;
                if key(q) == key(to) {
                    return Some(out);
                }
                out.push(f);
                p = q;
            }
            None
        };
        // The outline runs one way round: the short way from one corner to the other
        // is the edge's.
        let back = walk(to, from).map(|mut v| {
            v.reverse();
            v
        });
        match (walk(from, to), back) {
            (Some(a), Some(b)) => Some(if a.len() <= b.len() { a } else { b }),
            (a, b) => a.or(b),
        }
    };
    let mut index = Vec::with_capacity(stand.mesh.vertices.len());
    for (v, &x) in stand.mesh.vertices.iter().enumerate() {
        index.push(match stand.rim.get(&(v as u32)) {
            Some(_) => *foot.get(&key(placed(v as u32)?))?,
            None => {
                mesh.vertices.push(x);
                mesh.vertices.len() as u32 - 1
            }
        });
    }
    for t in &stand.mesh.triangles {
        let on_rim = (0..3).find(|&k| stand.edges.contains(&(t[k], t[(k + 1) % 3])));
        let Some(k) = on_rim else {
            mesh.triangles.push(t.map(|v| index[v as usize]));
            continue;
        };
        let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
        let mut run = vec![index[a as usize]];
        run.extend(between(a, b)?);
        run.push(index[b as usize]);
        // Where the face bends between two rim corners (over a ridge of its facets) by
        // more than a vertex may lie under it, the body's triangles there pass under it.
        let (pa, pb) = (
            mesh.vertices[run[0] as usize],
            mesh.vertices[index[b as usize] as usize],
        );
        // (Each lies along the outline between the two, so beside their chord.)
        let along = (pb - pa).normalize_or_zero();
        let off_chord = |v: &u32| {
            (mesh.vertices[*v as usize] - pa)
                .reject_from_normalized(along)
                .length()
        };
        if run[1..run.len() - 1].iter().any(|v| off_chord(v) > OFF_MM) {
            return None;
        }
        for w in run.windows(2) {
            mesh.triangles.push([w[0], w[1], index[c as usize]]);
        }
    }
    Some(())
}

/// How near two stands' footprints may come and still be set in apart, mm: what the
/// face's triangulation snaps an outline's point by, twice.
const APART_MM: f64 = 2e-4;

/// `stands` in groups by index whose footprints meet: an edge of one within
/// [`APART_MM`] of an edge of another, or one lying in another's region (their bodies
/// overlap where they enter the face, one solid only the kernel can make); each stand in
/// one group, in order. With which stands' own loops come that near themselves other
/// than at a corner (a wire's sweep folded round a sharp point): none a region.
pub(crate) fn meeting(stands: &[Stand]) -> (Vec<Vec<usize>>, Vec<bool>) {
    // Every rim edge on a grid of cells, with its stand, ring, place in the ring and
    // the ring's length; pairs in a cell compared.
    let edges: Vec<(usize, usize, usize, usize, DVec2, DVec2)> = stands
        .iter()
        .enumerate()
        .flat_map(|(k, s)| {
            s.shapes
                .iter()
                .flatten()
                .enumerate()
                .flat_map(move |(r, ring)| {
                    let m = ring.len();
                    (0..m).map(move |i| (k, r, i, m, ring[i], ring[(i + 1) % m]))
                })
        })
        .collect();
    let cell = edges.iter().map(|e| e.4.distance(e.5)).fold(0.05, f64::max);
    let key = |p: DVec2| ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64);
    let mut cells: HashMap<(i64, i64), Vec<usize>> = HashMap::default();
    for (i, &(.., a, b)) in edges.iter().enumerate() {
        let (lo, hi) = (key(a.min(b) - APART_MM), key(a.max(b) + APART_MM));
        for x in lo.0..=hi.0 {
            for y in lo.1..=hi.1 {
                cells.entry((x, y)).or_default().push(i);
            }
        }
    }
    let mut tangled = vec![false; stands.len()];
    let mut root: Vec<usize> = (0..stands.len()).collect();
    use crate::mesh::find;
    let join = |root: &mut Vec<usize>, a: usize, b: usize| {
        let (a, b) = (find(root, a), find(root, b));
        root[a.max(b)] = a.min(b);
    };
    for list in cells.values() {
        for (n, &i) in list.iter().enumerate() {
            for &j in &list[n + 1..] {
                let ((ki, ri, ei, m, a, b), (kj, rj, ej, _, c, d)) = (edges[i], edges[j]);
                let near = || crate::geom::segment_distance(a, b, c, d) < APART_MM;
                if ki != kj {
                    if find(&mut root, ki) != find(&mut root, kj) && near() {
                        join(&mut root, ki, kj);
                    }
                    continue;
                }
                // Edges of one ring side by side share a corner.
                let beside = ri == rj && ((ei + 1) % m == ej || (ej + 1) % m == ei);
                if !tangled[ki] && !beside && near() {
                    tangled[ki] = true;
                }
            }
        }
    }
    // One footprint wholly in another's region.
    let bounds: Vec<Option<(DVec2, DVec2)>> = stands
        .iter()
        .map(|s| {
            let all: Vec<DVec2> = s.shapes.iter().flatten().flatten().copied().collect();
            (!all.is_empty()).then(|| crate::geom::bounds(&all))
        })
        .collect();
    for (i, s) in stands.iter().enumerate() {
        let Some(&p) = s
            .shapes
            .first()
            .and_then(|sh| sh.first())
            .and_then(|r| r.first())
        else {
            continue;
        };
        for (j, other) in stands.iter().enumerate() {
            let Some((lo, hi)) = bounds[j] else { continue };
            if i != j
                && p.cmpge(lo).all()
                && p.cmple(hi).all()
                && other
                    .shapes
                    .iter()
                    .any(|shape| crate::geom::inside_loops(p, shape))
            {
                join(&mut root, i, j);
            }
        }
    }
    (crate::mesh::groups(&mut root), tangled)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(lo: (f64, f64), side: f64) -> Vec<DVec2> {
        let lo = DVec2::new(lo.0, lo.1);
        [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .map(|(x, y)| lo + side * DVec2::new(x, y))
            .to_vec()
    }

    fn footprint(shapes: Vec<Vec<Vec<DVec2>>>) -> Stand {
        Stand {
            shapes,
            ..Default::default()
        }
    }

    #[test]
    fn stands_meet_where_their_footprints_cross_touch_or_hold_one_another() {
        let stands = [
            // 0: a 2 mm square; 1: one crossing its right edge; 2: one 0.1 µm clear of
            // 1's right edge (nearer than the face's snap keeps apart); 3: one 0.5 mm
            // clear of everything; 4: a ring (a square with a square hole) round 3, its
            // hole 0.5 mm clear of it; 5: a square inside 0's outline.
            footprint(vec![vec![square((0.0, 0.0), 2.0)]]),
            footprint(vec![vec![square((1.5, 0.5), 1.0)]]),
            footprint(vec![vec![square((2.5 + 1e-4, 0.5), 1.0)]]),
            footprint(vec![vec![square((10.0, 10.0), 1.0)]]),
            footprint(vec![vec![
                square((9.0, 9.0), 3.0),
                square((9.5, 9.5), 2.0).into_iter().rev().collect(),
            ]]),
            footprint(vec![vec![square((0.5, 0.5), 0.5)]]),
        ];
        let (groups, tangled) = meeting(&stands);
        assert_eq!(groups, vec![vec![0, 1, 2, 5], vec![3], vec![4]]);
        assert!(tangled.iter().all(|t| !t));
    }

    #[test]
    fn a_footprint_folded_on_itself_is_tangled() {
        // A bow tie (its two halves crossing at its middle), and a long thin loop whose
        // two sides come 0.1 µm apart (a sweep's fold round a sharp point).
        let bow = vec![(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)];
        let pinched = vec![
            (0.0, 3.0),
            (1.0, 3.0),
            (2.0, 3.5),
            (1.0, 3.0001),
            (0.0, 3.1),
        ];
        let ring = |p: Vec<(f64, f64)>| p.into_iter().map(|(x, y)| DVec2::new(x, y)).collect();
        let stands = [
            footprint(vec![vec![ring(bow)]]),
            footprint(vec![vec![ring(pinched)]]),
            footprint(vec![vec![square((5.0, 5.0), 1.0)]]),
        ];
        let (groups, tangled) = meeting(&stands);
        assert_eq!(groups.len(), 3);
        assert_eq!(tangled, vec![true, true, false]);
    }
}
