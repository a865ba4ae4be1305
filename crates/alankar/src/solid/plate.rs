//! A plate's relief built directly, without a boolean: a pendant, tikka, plate or stud.
//! The plain plate's face is a triangulation of its outline (refined until it follows the
//! dome); its every edge and every motif outline are constraints of one triangulation,
//! each outline split where it crosses a facet edge, so every triangle lies within one
//! facet of the plain face. Faces outside a motif lie on the plain plate's facets, faces
//! inside it are lifted to its height (raised or sunk), walls join the two along each
//! outline, a piercing's wall runs straight down to the flat back (the plate's piercing
//! direction), the back is triangulated with the piercings' outlines, and the rim joins
//! the face to the back. The result is checked like any other solid; `None` where it
//! cannot be built so (motifs that overlap or touch, or that reach the rim), and the
//! caller falls back to the booleans.

use crate::hash::{HashMap, HashSet};

use glam::{DVec2, DVec3};
use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, Point2, PositionInTriangulation, Triangulation};

use super::band::{label_faces, region_lift, Region, Rise, OUTSIDE};
use super::relief::Lift;
use super::stand::{self, Stand, Standing};
use crate::geom::barycentric;
use crate::mesh::Mesh;
use crate::surface::{SheetChart, Surface};

type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

/// The plain plate a relief stands on: its face's triangulation in the plate's plane
/// (counter-clockwise, covering the outline), each point's height, and how a sheet point
/// (mm) maps into the plane. The back is the plane z = 0.
pub(crate) struct Plate<'a> {
    /// The face's points, plate mm.
    pub points: &'a [DVec2],
    /// The face's triangles, counter-clockwise.
    pub triangles: &'a [[u32; 3]],
    /// The face's height at each point, mm.
    pub heights: &'a [f64],
    /// The triangulation the face's triangles came from, if kept: its vertex k the point
    /// k, its outline a constraint, every triangle of the face one of its faces.
    pub base: Option<&'a Cdt>,
    /// A sheet point (mm) in the plate's plane.
    pub to_plate: &'a dyn Fn(DVec2) -> DVec2,
    /// A point of the plate's plane on the sheet (mm): `to_plate`'s inverse.
    pub to_sheet: &'a dyn Fn(DVec2) -> DVec2,
}

/// The bodies `standing` on the plate cut where they enter its face as its facets stand
/// (each point's height on its facet of the plain face); `None` where one does not meet
/// it in loops.
pub(crate) fn plate_stands(plate: &Plate, standing: &[Standing]) -> Option<Vec<Stand>> {
    let plain;
    let base = match plate.base {
        Some(base) => base,
        None => {
            plain = plain_face(plate)?.0;
            &plain
        }
    };
    let on_facets = |s: DVec2| {
        let q = (plate.to_plate)(s);
        let h = height_at(base, plate.points, plate.heights, q).unwrap_or(f64::NAN);
        DVec3::new(q.x, q.y, h)
    };
    standing
        .iter()
        .map(|s| stand::stand(s, &on_facets))
        .collect()
}

/// The plate with `regions` (sheet mm) raised, sunk or pierced, and `stands` (bodies cut
/// at its face, [`plate_stands`]) set into it, as one closed mesh; `None` where it cannot
/// be built this way (see the module; tapered walls are the booleans' still on a plate).
pub(crate) fn plate_relief(
    plate: &Plate,
    surface: &dyn Surface,
    chart: SheetChart,
    regions: &[Region],
    stands: &[Stand],
) -> Option<Mesh> {
    let n = plate.points.len();
    if plate.heights.len() != n || n < 3 || regions.iter().any(Region::is_tapered) {
        return None;
    }
    let (base, rim) = plain_face(plate)?;
    let cut = (!stands.is_empty()).then(|| stand::with_stands(regions, stands));
    let regions = cut.as_deref().unwrap_or(regions);
    // The regions in the plate's plane, snapped onto the facets' corners.
    let near = Near::of(plate.points).with_edges(plate.triangles);
    let shapes: Vec<Vec<Vec<DVec2>>> = regions
        .iter()
        .map(|r| {
            r.shape
                .iter()
                .map(|ring| {
                    let ring: Vec<DVec2> = ring.iter().map(|&p| (plate.to_plate)(p)).collect();
                    near.snapped(&ring)
                })
                .collect()
        })
        .collect();
    let (cdt, outline_edges) = with_outlines(&base, &shapes)?;
    let outline: HashSet<(u32, u32)> = outline_edges
        .iter()
        .map(|&(a, b)| (a.min(b), a.max(b)))
        .collect();
    let bounded: Vec<(&Vec<Vec<DVec2>>, DVec2, DVec2)> = shapes
        .iter()
        .map(|s| {
            let (lo, hi) = s
                .iter()
                .flatten()
                .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(*p), hi.max(*p))
                });
            (s, lo, hi)
        })
        .collect();
    let labels = label_faces(&cdt, &bounded, &outline);
    let points: Vec<DVec2> = cdt
        .vertices()
        .map(|v| DVec2::new(v.position().x, v.position().y))
        .collect();
    // Where an outline crossed a facet's edge a hair from its corner, the point made
    // there would merge with the corner in a file's f32: the booleans' to do.
    let made = Near::of(&points);
    if (n..points.len()).any(|v| made.within(points[v], SNAP_MM, v)) {
        return None;
    }
    let height = heights(&base, &points, plate.heights)?;
    let faces = on_plate(&cdt, &labels, &rim, &height)?;
    let mut mesh = Mesh {
        vertices: points
            .iter()
            .zip(&height)
            .map(|(p, &h)| DVec3::new(p.x, p.y, if h.is_nan() { 0.0 } else { h }))
            .collect(),
        ..Default::default()
    };
    let mut relief = Relief {
        plate,
        surface,
        chart,
        regions,
        points: &points,
        lifts: regions
            .iter()
            .map(|r| region_lift(&r.shape, r.rise, surface, chart))
            .collect(),
        top: vec![u32::MAX; points.len()],
    };
    for &(t, label) in &faces {
        if label == OUTSIDE {
            mesh.triangles.push(t);
        } else if relief.lifts[label as usize].is_some() {
            let mut tri = [0; 3];
            for k in 0..3 {
                tri[k] = relief.top(&mut mesh, t[k], label)?;
            }
            mesh.triangles.push(tri);
        }
    }
    let (through, stood) = relief.walls(&mut mesh, &cdt, &labels, &outline_edges, stands.len())?;
    with_back(&mut mesh, &points, &rim, &through)?;
    for (stand, walls) in stands.iter().zip(&stood) {
        stand::set_in(&mut mesh, stand, walls, &|s, _| {
            near.on((plate.to_plate)(s))
        })?;
    }
    Some(mesh.compacted())
}

/// A plate's regions as its relief lifts them.
struct Relief<'a> {
    plate: &'a Plate<'a>,
    surface: &'a dyn Surface,
    chart: SheetChart,
    regions: &'a [Region],
    /// The face's points, plate mm.
    points: &'a [DVec2],
    /// Each region's lift and height (none for a piercing, a bead or a stand).
    lifts: Vec<Option<(Lift, f64)>>,
    /// Each face point's top vertex, once made (`u32::MAX` before).
    top: Vec<u32>,
}

impl Relief<'_> {
    /// The top vertex over the face's vertex `v` (the foot under it) in `region`, made
    /// the first time it is asked for; `None` where the region is not lifted.
    fn top(&mut self, mesh: &mut Mesh, v: u32, region: u32) -> Option<u32> {
        let (lift, h) = self.lifts[region as usize].as_ref()?;
        if self.top[v as usize] == u32::MAX {
            let s = (self.plate.to_sheet)(self.points[v as usize]);
            let (surface, chart) = (self.surface, self.chart);
            let offset = lift.point(surface, chart, s, *h) - surface.point(chart.to_uv(s));
            mesh.vertices.push(mesh.vertices[v as usize] + offset);
            self.top[v as usize] = mesh.vertices.len() as u32 - 1;
        }
        Some(self.top[v as usize])
    }

    /// Walls along every outline: to the region's height or a bead's ball; with the
    /// piercings' outline edges (each piercing on its left, its wall down to the back
    /// still to make) and each of `stands` stands' (its region on their left: sheet
    /// points from and to, and the face's vertices there).
    #[allow(clippy::type_complexity)]
    fn walls(
        &mut self,
        mesh: &mut Mesh,
        cdt: &Cdt,
        labels: &[u32],
        outline_edges: &[(u32, u32)],
        stands: usize,
    ) -> Option<(Vec<(u32, u32)>, Vec<Vec<(DVec2, DVec2, u32, u32)>>)> {
        let (mut through, mut caps) = (Vec::new(), super::cap::Caps::default());
        let mut stood = vec![Vec::new(); stands];
        for &(a, b) in outline_edges {
            let left = side_label(cdt, labels, a, b)?;
            let right = side_label(cdt, labels, b, a)?;
            let (from, to, region) = match (left, right) {
                (l, OUTSIDE) if l != OUTSIDE => (a, b, l),
                (OUTSIDE, r) if r != OUTSIDE => (b, a, r),
                _ => return None,
            };
            match &self.regions[region as usize].rise {
                Rise::Bead(ball) => caps.wall(mesh, ball, region, (from, to), (from, to)),
                Rise::Stand(k) => {
                    let (pa, pb) = (self.points[from as usize], self.points[to as usize]);
                    stood.get_mut(*k as usize)?.push((pa, pb, from, to));
                }
                _ if self.lifts[region as usize].is_some() => {
                    let (ta, tb) = (self.top(mesh, from, region)?, self.top(mesh, to, region)?);
                    mesh.triangles.push([from, to, tb]);
                    mesh.triangles.push([from, tb, ta]);
                }
                _ => through.push((from, to)),
            }
        }
        Some((through, stood))
    }
}

/// The plain face triangulated again with its every edge a constraint (so its facets are
/// found by point location), and its rim: the edges of one triangle, interior on the
/// left. The face's own triangulation, where kept, with its edges made constraints (a
/// quarter of the time of triangulating its points and edges again).
fn plain_face(plate: &Plate) -> Option<(Cdt, Vec<(u32, u32)>)> {
    let mut uses: HashMap<(u32, u32), u32> = HashMap::default();
    for t in plate.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *uses.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    let rim: Vec<(u32, u32)> = plate
        .triangles
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .filter(|&(a, b)| uses[&(a.min(b), a.max(b))] == 1)
        .collect();
    let mut edges: Vec<[usize; 2]> = uses
        .keys()
        .map(|&(a, b)| [a as usize, b as usize])
        .collect();
    edges.sort_unstable();
    if let Some(base) = plate.base.and_then(|cdt| constrained(cdt, &edges)) {
        return Some((base, rim));
    }
    let base = loaded(plate.points.iter().map(|&p| pt(p)).collect(), edges)?;
    Some((base, rim))
}

/// `cdt` with each of `edges` (by vertex) made a constraint; `None` where one is not an
/// edge of it.
fn constrained(cdt: &Cdt, edges: &[[usize; 2]]) -> Option<Cdt> {
    let mut cdt = cdt.clone();
    for &[a, b] in edges {
        let (a, b) = (
            FixedVertexHandle::from_index(a),
            FixedVertexHandle::from_index(b),
        );
        cdt.get_edge_from_neighbors(a, b)?;
        cdt.add_constraint(a, b);
    }
    Some(cdt)
}

fn pt(p: DVec2) -> Point2<f64> {
    Point2::new(p.x, p.y)
}

/// `base` with every ring of `shapes` added, its edges split where they cross the
/// facets' edges; and the outlines' edges, in order, each shape on its left. `None`
/// where outlines touch or cross (a point of one on another).
fn with_outlines(base: &Cdt, shapes: &[Vec<Vec<DVec2>>]) -> Option<(Cdt, Vec<(u32, u32)>)> {
    let mut cdt = base.clone();
    let mut edges: Vec<(u32, u32)> = Vec::new();
    for ring in shapes.iter().flatten() {
        let handles: Vec<FixedVertexHandle> = ring
            .iter()
            .map(|&p| cdt.insert(pt(p)).ok())
            .collect::<Option<_>>()?;
        for i in 0..handles.len() {
            let (a, b) = (handles[i], handles[(i + 1) % handles.len()]);
            if a == b {
                return None;
            }
            for e in cdt.add_constraint_and_split(a, b, |p| p) {
                let d = cdt.directed_edge(e);
                edges.push((d.from().fix().index() as u32, d.to().fix().index() as u32));
            }
        }
    }
    let set: HashSet<(u32, u32)> = edges.iter().map(|&(a, b)| (a.min(b), a.max(b))).collect();
    // An edge twice, or a later ring's point on an earlier ring's edge (splitting it).
    let handle = |i: u32| FixedVertexHandle::from_index(i as usize);
    if set.len() != edges.len()
        || edges
            .iter()
            .any(|&(a, b)| cdt.get_edge_from_neighbors(handle(a), handle(b)).is_none())
    {
        return None;
    }
    Some((cdt, edges))
}

/// Each of `points` (the plain face's first, with their `plain` heights) on its plain
/// facet: an outline's point, or where it crossed a facet's edge, on the facet's plane
/// (NaN off the plate).
fn heights(base: &Cdt, points: &[DVec2], plain: &[f64]) -> Option<Vec<f64>> {
    let n = plain.len();
    let mut height: Vec<f64> = vec![f64::NAN; points.len()];
    height[..n].copy_from_slice(plain);
    for v in n..points.len() {
        height[v] = height_at(base, &points[..n], plain, points[v])?;
    }
    Some(height)
}

/// The plain face's height at `p` on its facet (`points` and `plain` the base's points
/// and heights): NaN off the plate; `None` on a facet too thin to place it in.
fn height_at(base: &Cdt, points: &[DVec2], plain: &[f64], p: DVec2) -> Option<f64> {
    let (a, b) = match base.locate(pt(p)) {
        PositionInTriangulation::OnFace(g) => {
            let corners = base.face(g).vertices().map(|v| v.fix().index());
            let [a, b, c] = corners.map(|i| points[i]);
            let [ha, hb, hc] = corners.map(|i| plain[i]);
            let (wb, wc) = barycentric(p, a, b, c)?;
            return Some(ha + wb * (hb - ha) + wc * (hc - ha));
        }
        PositionInTriangulation::OnEdge(e) => {
            let [a, b] = base.directed_edge(e).vertices().map(|v| v.fix().index());
            (a, b)
        }
        PositionInTriangulation::OnVertex(u) => (u.index(), u.index()),
        _ => return Some(f64::NAN),
    };
    let (pa, pb) = (points[a], points[b]);
    let s = if a == b {
        0.0
    } else {
        ((p - pa).dot(pb - pa) / pa.distance_squared(pb)).clamp(0.0, 1.0)
    };
    Some(plain[a] + s * (plain[b] - plain[a]))
}

/// The faces of `cdt` on the plate, with their labels: those reached from inside the rim
/// without crossing it (the rest fill the hull of an outline that is not convex, or are
/// slivers along a rim that turns by a hair). `None` where a region lies off the plate.
fn on_plate(
    cdt: &Cdt,
    labels: &[u32],
    rim: &[(u32, u32)],
    height: &[f64],
) -> Option<Vec<([u32; 3], u32)>> {
    let rim_set: HashSet<(u32, u32)> = rim.iter().map(|&(a, b)| (a.min(b), a.max(b))).collect();
    let on = reached(cdt, rim, &rim_set)?;
    let mut faces = Vec::with_capacity(cdt.num_inner_faces());
    for f in cdt.inner_faces() {
        let t = f.vertices().map(|v| v.fix().index() as u32);
        let label = labels[f.fix().index()];
        if !on[f.fix().index()] {
            if label != OUTSIDE {
                return None;
            }
            continue;
        }
        if t.iter().any(|&v| height[v as usize].is_nan()) {
            return None;
        }
        faces.push((t, label));
    }
    Some(faces)
}

/// The back added to `mesh` (whose first vertices are the face's `points`): flat at
/// z = 0, facing down, triangulated with the rim and the piercings' outlines (`through`,
/// the face's edges with the piercing on their left); each piercing's wall down to it,
/// and the rim's wall from the face's edge to the back's.
fn with_back(
    mesh: &mut Mesh,
    points: &[DVec2],
    rim: &[(u32, u32)],
    through: &[(u32, u32)],
) -> Option<()> {
    let mut back_points: Vec<DVec2> = Vec::new();
    let mut index: HashMap<(u64, u64), usize> = HashMap::default();
    let mut at = |v: u32| -> usize {
        let p = points[v as usize];
        *index
            .entry((p.x.to_bits(), p.y.to_bits()))
            .or_insert_with(|| {
                back_points.push(p);
                back_points.len() - 1
            })
    };
    let rim_back: Vec<[usize; 2]> = rim.iter().map(|&(a, b)| [at(a), at(b)]).collect();
    let through_back: Vec<[usize; 2]> = through.iter().map(|&(a, b)| [at(a), at(b)]).collect();
    let edges: Vec<[usize; 2]> = rim_back.iter().chain(&through_back).copied().collect();
    let back = loaded(back_points.iter().map(|&p| pt(p)).collect(), edges.clone())?;
    let first = mesh.vertices.len() as u32;
    mesh.vertices
        .extend(back_points.iter().map(|p| DVec3::new(p.x, p.y, 0.0)));
    // The back's faces inside the rim and outside every piercing.
    let barrier: HashSet<(u32, u32)> = edges
        .iter()
        .map(|&[a, b]| (a.min(b) as u32, a.max(b) as u32))
        .collect();
    let starts: Vec<(u32, u32)> = rim_back
        .iter()
        .map(|&[a, b]| (a as u32, b as u32))
        .collect();
    let kept = reached(&back, &starts, &barrier)?;
    for f in back.inner_faces() {
        if kept[f.fix().index()] {
            let t = f.vertices().map(|v| first + v.fix().index() as u32);
            mesh.triangles.push([t[0], t[2], t[1]]);
        }
    }
    // Each piercing's wall (the piercing on the left of (a, b)) and the rim's (the plate
    // on the left): the face's edge down to the back's.
    for (&(a, b), &[i, j]) in through.iter().zip(&through_back) {
        let (ba, bb) = (first + i as u32, first + j as u32);
        mesh.triangles.push([a, b, bb]);
        mesh.triangles.push([a, bb, ba]);
    }
    for (&(a, b), &[i, j]) in rim.iter().zip(&rim_back) {
        let (ba, bb) = (first + i as u32, first + j as u32);
        mesh.triangles.push([ba, bb, b]);
        mesh.triangles.push([ba, b, a]);
    }
    Some(())
}

/// How near a facet's corner an outline's point or edge is moved onto it, mm: far below
/// the tolerance, far above what rounding to f32 merges.
const SNAP_MM: f64 = 1e-4;

/// Points bucketed on a grid, for what lies near a point or an edge.
struct Near<'a> {
    points: &'a [DVec2],
    cell: f64,
    buckets: HashMap<(i64, i64), Vec<usize>>,
    /// The facets' edges at each point (each edge once, at its lower end), and the
    /// longest, where asked for ([`Near::with_edges`]).
    edges: Vec<Vec<usize>>,
    longest: f64,
}

impl<'a> Near<'a> {
    fn of(points: &'a [DVec2]) -> Self {
        let (lo, hi) = points
            .iter()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
        let area = ((hi - lo).x * (hi - lo).y).max(1e-6);
        let cell = (area / points.len().max(1) as f64).sqrt().max(1e-3);
        let mut buckets: HashMap<(i64, i64), Vec<usize>> = HashMap::default();
        for (i, p) in points.iter().enumerate() {
            buckets.entry(Self::key(*p, cell)).or_default().push(i);
        }
        Near {
            points,
            cell,
            buckets,
            edges: Vec::new(),
            longest: 0.0,
        }
    }

    /// The same, knowing the facets' edges, so a ring's corner a hair from one is moved
    /// clear of it ([`Near::snapped`]).
    fn with_edges(mut self, triangles: &[[u32; 3]]) -> Self {
        self.edges = vec![Vec::new(); self.points.len()];
        for t in triangles {
            for k in 0..3 {
                let (a, b) = (t[k] as usize, t[(k + 1) % 3] as usize);
                let (a, b) = (a.min(b), a.max(b));
                if !self.edges[a].contains(&b) {
                    self.edges[a].push(b);
                    self.longest = self.longest.max(self.points[a].distance(self.points[b]));
                }
            }
        }
        self
    }

    /// `p` moved to [`SNAP_MM`] from each facet edge it lies nearer than that to, away
    /// from it (its crossing with the edge would make a point a hair from it: the two
    /// would merge in a file's f32).
    fn clear_of_edges(&self, mut p: DVec2) -> DVec2 {
        if self.edges.is_empty() {
            return p;
        }
        let reach = self.longest + SNAP_MM;
        let near: Vec<usize> = self.in_box(p - reach, p + reach).collect();
        for a in near {
            for &b in &self.edges[a] {
                let (pa, pb) = (self.points[a], self.points[b]);
                let d = pb - pa;
                let len = d.length();
                if len == 0.0 {
                    continue;
                }
                let t = (p - pa).dot(d) / (len * len);
                let off = d.perp_dot(p - pa) / len;
                if t > 0.0 && t < 1.0 && off.abs() < SNAP_MM {
                    let side = if off < 0.0 { -1.0 } else { 1.0 };
                    p += d.perp() / len * (side * 2.0 * SNAP_MM - off);
                }
            }
        }
        p
    }

    fn key(p: DVec2, cell: f64) -> (i64, i64) {
        ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64)
    }

    /// The points whose cells meet the box (lo, hi).
    fn in_box(&self, lo: DVec2, hi: DVec2) -> impl Iterator<Item = usize> + '_ {
        let (a, b) = (Self::key(lo, self.cell), Self::key(hi, self.cell));
        (a.0..=b.0)
            .flat_map(move |i| (a.1..=b.1).map(move |j| (i, j)))
            .filter_map(|k| self.buckets.get(&k))
            .flatten()
            .copied()
    }

    /// Whether a point other than `except` lies within `d` of `p`.
    fn within(&self, p: DVec2, d: f64, except: usize) -> bool {
        self.in_box(p - d, p + d)
            .any(|i| i != except && self.points[i].distance(p) < d)
    }

    /// `p` moved onto a point within [`SNAP_MM`] of it, or else that far from a facet
    /// edge it lies nearer to ([`Near::snapped`]'s move of a ring's point).
    fn on(&self, p: DVec2) -> DVec2 {
        self.in_box(p - SNAP_MM, p + SNAP_MM)
            .map(|i| self.points[i])
            .find(|q| q.distance(p) < SNAP_MM)
            .unwrap_or_else(|| self.clear_of_edges(p))
    }

    /// `ring` with each point within [`SNAP_MM`] of a point moved onto it (or else moved
    /// that far from a facet edge it lies nearer to), and each point within that of an
    /// edge put into the edge, in order along it.
    fn snapped(&self, ring: &[DVec2]) -> Vec<DVec2> {
        let ring: Vec<DVec2> = ring.iter().map(|&p| self.on(p)).collect();
        let mut out = Vec::with_capacity(ring.len());
        for (k, &p) in ring.iter().enumerate() {
            let q = ring[(k + 1) % ring.len()];
            out.push(p);
            let d = q - p;
            let len2 = d.length_squared();
            if len2 == 0.0 {
                continue;
            }
            let mut between: Vec<(f64, DVec2)> = self
                .in_box(p.min(q) - SNAP_MM, p.max(q) + SNAP_MM)
                .map(|i| self.points[i])
                .filter_map(|v| {
                    let t = (v - p).dot(d) / len2;
                    let off = (v - p).perp_dot(d).abs() / len2.sqrt();
                    (t > 0.0 && t < 1.0 && off < SNAP_MM && v != p && v != q).then_some((t, v))
                })
                .collect();
            between.sort_by(|a, b| a.0.total_cmp(&b.0));
            out.extend(between.into_iter().map(|(_, v)| v));
        }
        out.dedup();
        if out.len() > 1 && out.first() == out.last() {
            out.pop();
        }
        out
    }
}

/// The points triangulated with `edges` as constraints; `None` where two constraints
/// cross or two points coincide.
fn loaded(points: Vec<Point2<f64>>, edges: Vec<[usize; 2]>) -> Option<Cdt> {
    let given = points.len();
    let mut conflicts = 0usize;
    let cdt = Cdt::try_bulk_load_cdt(points, edges, |_| conflicts += 1).ok()?;
    (conflicts == 0 && cdt.num_vertices() == given).then_some(cdt)
}

/// The label of the face left of the directed edge (a, b) of `cdt`.
fn side_label(cdt: &Cdt, labels: &[u32], a: u32, b: u32) -> Option<u32> {
    let handle = |i: u32| FixedVertexHandle::from_index(i as usize);
    let d = cdt.get_edge_from_neighbors(handle(a), handle(b))?;
    d.face().as_inner().map(|f| labels[f.fix().index()])
}

/// The faces of `cdt` reached from the left of the directed edges `starts` without
/// crossing an edge of `barrier` (vertex pairs, low first): the inside of a closed rim.
fn reached(cdt: &Cdt, starts: &[(u32, u32)], barrier: &HashSet<(u32, u32)>) -> Option<Vec<bool>> {
    let handle = |i: u32| FixedVertexHandle::from_index(i as usize);
    let mut on = vec![false; cdt.num_all_faces()];
    let mut stack = Vec::new();
    for &(a, b) in starts {
        let f = cdt
            .get_edge_from_neighbors(handle(a), handle(b))?
            .face()
            .as_inner()?;
        if !on[f.fix().index()] {
            on[f.fix().index()] = true;
            stack.push(f.fix());
        }
    }
    while let Some(g) = stack.pop() {
        for e in cdt.face(g).adjacent_edges() {
            let [a, b] = e.vertices().map(|v| v.fix().index() as u32);
            if barrier.contains(&(a.min(b), a.max(b))) {
                continue;
            }
            if let Some(h) = e.rev().face().as_inner() {
                if !on[h.fix().index()] {
                    on[h.fix().index()] = true;
                    stack.push(h.fix());
                }
            }
        }
    }
    Some(on)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::check;
    use crate::geom::{Outline, Tolerance};
    use crate::piece::Pendant;

    fn square(lo: DVec2, side: f64) -> Vec<DVec2> {
        vec![
            lo,
            lo + DVec2::new(side, 0.0),
            lo + DVec2::splat(side),
            lo + DVec2::new(0.0, side),
        ]
    }

    /// A flat square plate 10 × 10 × 1 mm with squares raised, sunk and pierced: each
    /// changes the volume by its slab, exactly, and the solid is one valid shell.
    #[test]
    fn a_flat_plate_gains_and_loses_each_square_slab_exactly() {
        let p = Pendant {
            outline: Outline::new(square(DVec2::splat(-5.0), 10.0)),
            thickness_mm: 1.0,
            dome_mm: 0.0,
            bail_mm: 0.0,
            bail_wire_mm: 0.8,
            loops_at_ends: false,
            post_mm: 0.0,
            pole: None,
        };
        let surface = p.surface();
        let chart = SheetChart::of(&surface);
        let (points, triangles) = p.face_triangulation(Tolerance::default()).unwrap();
        let field = p.field();
        let heights: Vec<f64> = points.iter().map(|&q| field.height(q)).collect();
        let (lo, hi) = p.bounds();
        let size = hi - lo;
        let plate = Plate {
            points: &points,
            triangles: &triangles,
            heights: &heights,
            base: None,
            to_plate: &|s| lo + chart.to_uv(s) * size,
            to_sheet: &|q| chart.to_sheet((q - lo) / size),
        };
        let region = |at: DVec2, side: f64, rise: Rise| Region {
            shape: vec![square(at, side)],
            rise,
        };
        let regions = [
            region(DVec2::new(1.0, 1.0), 2.0, Rise::By(0.5)),
            region(DVec2::new(6.0, 6.0), 2.0, Rise::Through),
            region(DVec2::new(1.0, 6.0), 3.0, Rise::By(-0.3)),
            // Straddling the plain face's own diagonal: split where it crosses it.
            region(DVec2::new(4.5, 4.0), 1.5, Rise::By(0.2)),
        ];
        let m = plate_relief(&plate, &surface, chart, &regions, &[]).expect("built on the face");
        let c = check(&m.as_written());
        assert!(c.is_valid() && c.shells == 1, "{}", c.problems());
        let want = 100.0 + 4.0 * 0.5 - 4.0 * 1.0 - 9.0 * 0.3 + 2.25 * 0.2;
        assert!((m.volume() - want).abs() < 1e-9, "{} vs {want}", m.volume());
        // Overlapping squares are the booleans' to join.
        let overlapping = [
            region(DVec2::new(1.0, 1.0), 2.0, Rise::By(0.5)),
            region(DVec2::new(2.0, 2.0), 2.0, Rise::By(0.5)),
        ];
        assert!(plate_relief(&plate, &surface, chart, &overlapping, &[]).is_none());
        // As is a square over the rim.
        let over = [region(DVec2::new(9.0, 4.0), 2.0, Rise::By(0.5))];
        assert!(plate_relief(&plate, &surface, chart, &over, &[]).is_none());
    }
}
