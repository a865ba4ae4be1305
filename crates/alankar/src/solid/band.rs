//! A straight band's relief built directly, without a boolean. The outer face is
//! triangulated once, every motif outline and every facet line of the plain band (a
//! column across the face) a constraint of the triangulation, so every triangle lies
//! within one facet: the faces outside a motif lie on the plain band's facets, the faces
//! inside it are lifted to its height (raised or sunk), and walls join the two along
//! each outline. The bore is triangulated the
//! same way with the piercings' outlines, each piercing's wall runs from the outer face
//! to the bore, and the band's two edges join the face to the bore. One triangulation
//! of the sheet replaces the booleans of every operation; the result is checked like any
//! other solid, and the caller falls back to the booleans where this does not apply
//! (`None`: motifs overlapping across groups or touching, a motif on the seam all round,
//! or on an edge).

use std::collections::HashMap;

use glam::{DVec2, DVec3};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use super::mesh::Mesh;
use super::relief::{sharp_angle, Lift, Shape};
use crate::surface::{SheetChart, Surface};

/// The plain band a relief stands on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// Radius of the outer face, mm.
    pub outer_radius: f64,
    /// Radius of the bore's corners, mm: no facet of the bore comes closer to the axis
    /// than this times cos(π / `segments`).
    pub bore_corner_radius: f64,
    /// Facets round the band, on its face and in its bore alike.
    pub segments: usize,
}

/// What a region of the sheet does to the band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rise {
    /// Raised (a positive height) or sunk (negative) this many mm along the surface's
    /// normals.
    By(f64),
    /// Cut through to the bore.
    Through,
}

/// A region of the sheet and what it does.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// The region: outer loop counter-clockwise, holes clockwise, sheet mm.
    pub shape: Shape,
    /// What it does.
    pub rise: Rise,
}

/// How close to the band's edges a region may come and still be built here, mm.
const EDGE_CLEARANCE_MM: f64 = 1e-3;

/// The band of `surface` (its outer face, `chart` its sheet) with `regions` raised, sunk
/// or cut through, as one closed mesh; `None` where it cannot be built this way (see the
/// module).
pub fn band_relief(
    band: &Band,
    surface: &dyn Surface,
    chart: SheetChart,
    regions: &[Region],
) -> Option<Mesh> {
    let period = chart.mm_per_u;
    let width = chart.mm_per_v;
    let n = band.segments.max(3);
    let step = period / n as f64;
    let bounds: Vec<(DVec2, DVec2)> = regions
        .iter()
        .map(|r| loop_bounds(r.shape.first().map_or(&[][..], |l| l.as_slice())))
        .collect();
    let x0 = if regions.is_empty() {
        0.0
    } else {
        crate::geom::periodic_gap(bounds.iter().map(|(lo, hi)| (lo.x, hi.x)), period)?
    };
    let x_end = x0 + period;
    // Every region moved by whole turns into the window x0 .. x0 + period.
    let mut placed = Vec::with_capacity(regions.len());
    for (r, (lo, hi)) in regions.iter().zip(&bounds) {
        let shift = -((lo.x - x0) / period).floor() * period;
        let (lo, hi) = (*lo + DVec2::new(shift, 0.0), *hi + DVec2::new(shift, 0.0));
        if !(lo.x > x0 && hi.x < x_end)
            || lo.y < EDGE_CLEARANCE_MM
            || hi.y > width - EDGE_CLEARANCE_MM
        {
            return None;
        }
        let shape: Shape = r
            .shape
            .iter()
            .map(|ring| ring.iter().map(|p| *p + DVec2::new(shift, 0.0)).collect())
            .collect();
        placed.push((shape, r.rise, lo, hi));
    }
    let through: Vec<usize> = (0..placed.len())
        .filter(|&i| placed[i].1 == Rise::Through)
        .collect();
    // Columns a facet apart round the band, the first and last on the seam.
    let mut columns: Vec<f64> = (0..n).map(|k| x0 + k as f64 * step).collect();
    columns.push(x_end);
    let all: Vec<usize> = (0..placed.len()).collect();
    let regions_of = |which: &[usize]| -> Vec<(&Shape, DVec2, DVec2)> {
        which
            .iter()
            .map(|&i| (&placed[i].0, placed[i].2, placed[i].3))
            .collect()
    };
    let (outer, bore) = rayon::join(
        || Sheet::triangulated(&columns, width, &regions_of(&all)),
        || Sheet::triangulated(&columns, width, &regions_of(&through)),
    );
    let (outer, bore) = (outer?, bore?);
    // Bore labels count among the piercings only: map them back to region indices.
    let bore_region = |l: u32| {
        if l == OUTSIDE {
            OUTSIDE
        } else {
            through[l as usize] as u32
        }
    };

    let mut mesh = Mesh::default();
    // Each point on the chord between the columns either side of it, on a polygon of
    // `radius` (the face's, or the bore's corners').
    let columns = &columns;
    let on_facets = |radius: f64| {
        move |p: DVec2| {
            let k = ((p.x - x0) / step).floor().clamp(0.0, n as f64 - 1.0);
            let z = surface.point(chart.to_uv(p)).z;
            let at = |x: f64| {
                let (s, c) = (std::f64::consts::TAU * chart.to_uv(DVec2::new(x, 0.0)).x).sin_cos();
                DVec3::new(radius * c, radius * s, z)
            };
            let (a, b) = (columns[k as usize], columns[k as usize + 1]);
            if p.x == a {
                at(a)
            } else {
                at(a).lerp(at(b), (p.x - a) / (b - a))
            }
        }
    };
    let foot = outer.vertices(&mut mesh, x_end, on_facets(band.outer_radius));
    let inner = bore.vertices(&mut mesh, x_end, on_facets(band.bore_corner_radius));
    // Each raised or sunk region's own lift, and its top vertices made as faces need them.
    let lifts: Vec<Option<(Lift, f64)>> = placed
        .iter()
        .map(|(shape, rise, _, _)| match rise {
            Rise::By(h) => Some((
                Lift::of(shape, surface, chart, false, sharp_angle(surface, h.abs())),
                *h,
            )),
            Rise::Through => None,
        })
        .collect();
    let mut top = vec![u32::MAX; outer.points.len()];
    let mut top_of = |mesh: &mut Mesh, v: u32, region: u32| -> Option<u32> {
        let (lift, h) = lifts[region as usize].as_ref()?;
        if top[v as usize] == u32::MAX {
            mesh.vertices
                .push(lift.point(surface, chart, outer.points[v as usize], *h));
            top[v as usize] = mesh.vertices.len() as u32 - 1;
        }
        Some(top[v as usize])
    };
    // The outer face: outside every region on the surface, inside a region at its height.
    for (t, &label) in outer.triangles.iter().zip(&outer.labels) {
        if label == OUTSIDE {
            mesh.triangles.push(t.map(|v| foot[v as usize]));
        } else if lifts[label as usize].is_some() {
            let mut tri = [0; 3];
            for k in 0..3 {
                tri[k] = top_of(&mut mesh, t[k], label)?;
            }
            mesh.triangles.push(tri);
        }
    }
    // The bore, facing the axis, outside the piercings.
    for (t, &label) in bore.triangles.iter().zip(&bore.labels) {
        if bore_region(label) == OUTSIDE {
            mesh.triangles.push([
                inner[t[0] as usize],
                inner[t[2] as usize],
                inner[t[1] as usize],
            ]);
        }
    }
    // Walls along every outline, from the face to the region's height or to the bore.
    let bore_at: HashMap<(u64, u64), u32> = bore
        .points
        .iter()
        .enumerate()
        .map(|(i, p)| ((p.x.to_bits(), p.y.to_bits()), inner[i]))
        .collect();
    for &(a, b, region) in &outer.walls {
        let (fa, fb) = (foot[a as usize], foot[b as usize]);
        let (ta, tb) = if lifts[region as usize].is_some() {
            (top_of(&mut mesh, a, region)?, top_of(&mut mesh, b, region)?)
        } else {
            let at = |v: u32| {
                let p = outer.points[v as usize];
                bore_at.get(&(p.x.to_bits(), p.y.to_bits())).copied()
            };
            (at(a)?, at(b)?)
        };
        mesh.triangles.push([fa, fb, tb]);
        mesh.triangles.push([fa, tb, ta]);
    }
    // The band's two edges: the face's boundary row zipped to the bore's.
    for (y, upper) in [(0.0, false), (width, true)] {
        let o = outer.row(y, &foot, x_end);
        let i = bore.row(y, &inner, x_end);
        zip_rings(&o, &i, upper, &mut mesh.triangles);
    }
    Some(mesh.compacted())
}

/// How near a column an outline point is moved onto it, mm: far below the tolerance,
/// far above what rounding to f32 merges.
const SNAP_MM: f64 = 1e-4;

/// Labels a face outside every region.
const OUTSIDE: u32 = u32::MAX;

/// One face of the band triangulated with its regions' outlines as constraints.
struct Sheet {
    points: Vec<DVec2>,
    /// Counter-clockwise on the sheet.
    triangles: Vec<[u32; 3]>,
    /// Each triangle's region (an index into the regions given), or [`OUTSIDE`].
    labels: Vec<u32>,
    /// Each outline edge (a, b) with its region on the left, and the region.
    walls: Vec<(u32, u32, u32)>,
}

type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

impl Sheet {
    /// The face between its two edges at y = 0 and `width`, the regions' outlines and
    /// the `columns` (each outline split where it crosses one) triangulated.
    fn triangulated(
        columns: &[f64],
        width: f64,
        regions: &[(&Shape, DVec2, DVec2)],
    ) -> Option<Sheet> {
        let mut vertices: Vec<Point2<f64>> = Vec::new();
        // The points on each column, by height.
        let mut on_column: Vec<Vec<(f64, usize)>> = vec![Vec::new(); columns.len()];
        for y in [0.0, width] {
            for (k, &x) in columns.iter().enumerate() {
                on_column[k].push((y, vertices.len()));
                vertices.push(Point2::new(x, y));
            }
        }
        let mut edges = Vec::new();
        // Outline edges in order (the mesh is the same on every run), and as a set.
        let mut outline_edges = Vec::new();
        let mut outline = std::collections::HashSet::new();
        for (shape, _, _) in regions {
            for ring in shape.iter() {
                let first = vertices.len();
                // A point a hair from a column is moved onto it: a crossing there would
                // leave an edge too short to survive rounding.
                let ring: Vec<DVec2> = ring
                    .iter()
                    .map(|&p| {
                        let k = columns.partition_point(|&x| x < p.x);
                        let near = [k.saturating_sub(1), k.min(columns.len() - 1)]
                            .into_iter()
                            .map(|k| columns[k])
                            .find(|&x| (x - p.x).abs() < SNAP_MM);
                        DVec2::new(near.unwrap_or(p.x), p.y)
                    })
                    .collect();
                let m = ring.len();
                for i in 0..m {
                    let (a, b) = (ring[i], ring[(i + 1) % m]);
                    let k = columns.partition_point(|&x| x < a.x);
                    if columns.get(k) == Some(&a.x) {
                        if b.x == a.x {
                            // Along a facet line: the booleans' to resolve.
                            return None;
                        }
                        on_column[k].push((a.y, vertices.len()));
                    }
                    vertices.push(Point2::new(a.x, a.y));
                    // Where a→b crosses a column strictly between its ends, in order.
                    let crossing = |k: usize| {
                        let x = columns[k];
                        (x, a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x))
                    };
                    let mut cross = |k: usize, vertices: &mut Vec<Point2<f64>>| {
                        let (x, y) = crossing(k);
                        on_column[k].push((y, vertices.len()));
                        vertices.push(Point2::new(x, y));
                    };
                    if b.x > a.x {
                        let mut k = columns.partition_point(|&x| x <= a.x);
                        while k < columns.len() && columns[k] < b.x {
                            cross(k, &mut vertices);
                            k += 1;
                        }
                    } else {
                        let mut k = columns.partition_point(|&x| x < a.x);
                        while k > 0 && columns[k - 1] > b.x {
                            cross(k - 1, &mut vertices);
                            k -= 1;
                        }
                    }
                }
                let last = vertices.len();
                for i in first..last {
                    let j = if i + 1 == last { first } else { i + 1 };
                    edges.push([i, j]);
                    outline_edges.push((i as u32, j as u32));
                    outline.insert((i.min(j) as u32, i.max(j) as u32));
                }
            }
        }
        for column in &mut on_column {
            column.sort_by(|p, q| p.0.total_cmp(&q.0));
            for w in column.windows(2) {
                if w[0].0 == w[1].0 {
                    return None;
                }
                edges.push([w[0].1, w[1].1]);
            }
        }
        let given = vertices.len();
        let mut conflicts = 0usize;
        let cdt = Cdt::try_bulk_load_cdt(vertices, edges, |_| conflicts += 1).ok()?;
        // Crossing outlines (regions that overlap) or a shared point (regions that touch)
        // are the booleans' to resolve.
        if conflicts > 0 || cdt.num_vertices() != given {
            return None;
        }
        let labels_by_face = label_faces(&cdt, regions, &outline);
        let points: Vec<DVec2> = cdt
            .vertices()
            .map(|v| DVec2::new(v.position().x, v.position().y))
            .collect();
        let mut triangles = Vec::with_capacity(cdt.num_inner_faces());
        let mut labels = Vec::with_capacity(cdt.num_inner_faces());
        for f in cdt.inner_faces() {
            triangles.push(f.vertices().map(|v| v.fix().index() as u32));
            labels.push(labels_by_face[f.fix().index()]);
        }
        let mut walls = Vec::new();
        let handles: Vec<_> = cdt.vertices().map(|v| v.fix()).collect();
        for &(i, j) in &outline_edges {
            let d = cdt.get_edge_from_neighbors(handles[i as usize], handles[j as usize])?;
            let side = |h: spade::handles::DirectedEdgeHandle<'_, _, _, _, _>| {
                h.face().as_inner().map(|f| labels_by_face[f.fix().index()])
            };
            let (left, right) = (side(d)?, side(d.rev())?);
            let (from, to, region) = match (left, right) {
                (l, OUTSIDE) if l != OUTSIDE => (i, j, l),
                (OUTSIDE, r) if r != OUTSIDE => (j, i, r),
                // Nested or touching regions.
                _ => return None,
            };
            walls.push((from, to, region));
        }
        Some(Sheet {
            points,
            triangles,
            labels,
            walls,
        })
    }

    /// The sheet's points made vertices of `mesh` by `place`: the seam's far column the
    /// same vertices as its near one. Returns each point's vertex.
    fn vertices(&self, mesh: &mut Mesh, x_end: f64, place: impl Fn(DVec2) -> DVec3) -> Vec<u32> {
        let base = mesh.vertices.len() as u32;
        mesh.vertices.extend(self.points.iter().map(|&p| place(p)));
        let x0 = self
            .points
            .iter()
            .map(|p| p.x)
            .fold(f64::INFINITY, f64::min);
        let near: HashMap<u64, u32> = self
            .points
            .iter()
            .enumerate()
            .filter(|(_, p)| p.x == x0)
            .map(|(i, p)| (p.y.to_bits(), base + i as u32))
            .collect();
        self.points
            .iter()
            .enumerate()
            .map(|(i, p)| {
                if p.x == x_end {
                    near.get(&p.y.to_bits()).copied().unwrap_or(base + i as u32)
                } else {
                    base + i as u32
                }
            })
            .collect()
    }

    /// The vertices of the boundary row at `y`, in order round the band, closed (the
    /// first again at the end).
    fn row(&self, y: f64, vertex: &[u32], x_end: f64) -> Vec<(f64, u32)> {
        let mut row: Vec<(f64, u32)> = self
            .points
            .iter()
            .enumerate()
            .filter(|(_, p)| p.y == y && p.x != x_end)
            .map(|(i, p)| (p.x, vertex[i]))
            .collect();
        row.sort_by(|a, b| a.0.total_cmp(&b.0));
        if let Some(&(_, v)) = row.first() {
            row.push((x_end, v));
        }
        row
    }
}

/// Each face's region: the faces between `outline` edges flood-filled, each patch labelled by
/// the region its first face's centre lies in.
fn label_faces(
    cdt: &Cdt,
    regions: &[(&Shape, DVec2, DVec2)],
    outline: &std::collections::HashSet<(u32, u32)>,
) -> Vec<u32> {
    const UNSET: u32 = u32::MAX - 1;
    let mut label = vec![UNSET; cdt.num_all_faces()];
    // Regions by column of their boxes, for the look-up.
    let x0 = regions.iter().map(|r| r.1.x).fold(f64::INFINITY, f64::min);
    let span = regions
        .iter()
        .map(|r| r.2.x - r.1.x)
        .fold(0.0, f64::max)
        .max(1e-6);
    let mut columns: HashMap<i64, Vec<u32>> = HashMap::new();
    for (i, (_, lo, hi)) in regions.iter().enumerate() {
        let (c0, c1) = (
            ((lo.x - x0) / span).floor() as i64,
            ((hi.x - x0) / span).floor() as i64,
        );
        for c in c0..=c1 {
            columns.entry(c).or_default().push(i as u32);
        }
    }
    let region_at = |p: DVec2| -> u32 {
        let c = ((p.x - x0) / span).floor() as i64;
        columns
            .get(&c)
            .and_then(|list| {
                list.iter().copied().find(|&i| {
                    let (shape, lo, hi) = regions[i as usize];
                    p.cmpge(lo).all() && p.cmple(hi).all() && crate::geom::inside_loops(p, shape)
                })
            })
            .unwrap_or(OUTSIDE)
    };
    let mut stack = Vec::new();
    for f in cdt.inner_faces() {
        if label[f.fix().index()] != UNSET {
            continue;
        }
        let [a, b, c] = f.positions();
        let centre = DVec2::new((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0);
        let region = if regions.is_empty() {
            OUTSIDE
        } else {
            region_at(centre)
        };
        label[f.fix().index()] = region;
        stack.push(f.fix());
        while let Some(g) = stack.pop() {
            for e in cdt.face(g).adjacent_edges() {
                let [a, b] = e.vertices().map(|v| v.fix().index() as u32);
                if outline.contains(&(a.min(b), a.max(b))) {
                    continue;
                }
                if let Some(h) = e.rev().face().as_inner() {
                    if label[h.fix().index()] == UNSET {
                        label[h.fix().index()] = region;
                        stack.push(h.fix());
                    }
                }
            }
        }
    }
    label
}

/// The side between two rings round the band at one edge — `outer` (the face's boundary)
/// and `inner` (the bore's), each closed and in order round the band — triangulated by
/// advancing along whichever ring comes next; facing −z at the lower edge, +z at the
/// upper.
fn zip_rings(outer: &[(f64, u32)], inner: &[(f64, u32)], upper: bool, out: &mut Vec<[u32; 3]>) {
    let (mut a, mut b) = (0, 0);
    while a + 1 < outer.len() || b + 1 < inner.len() {
        let along_outer =
            b + 1 >= inner.len() || (a + 1 < outer.len() && outer[a + 1].0 <= inner[b + 1].0);
        let t = if along_outer {
            a += 1;
            [outer[a].1, outer[a - 1].1, inner[b].1]
        } else {
            b += 1;
            [outer[a].1, inner[b - 1].1, inner[b].1]
        };
        out.push(if upper { [t[0], t[2], t[1]] } else { t });
    }
}

fn loop_bounds(ring: &[DVec2]) -> (DVec2, DVec2) {
    ring.iter()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Tolerance;
    use crate::piece::Bangle;
    use crate::solid::check::check;

    /// The reference bangle's band (2-6, 12 × 1.6 mm).
    fn reference() -> (Bangle, Band) {
        let b = Bangle {
            inner_diameter_mm: 60.325,
            width_mm: 12.0,
            thickness_mm: 1.6,
        };
        let n = b.segments(Tolerance::default());
        let band = Band {
            outer_radius: b.outer_radius(),
            bore_corner_radius: b.bore_corner_radius(n),
            segments: n,
        };
        (b, band)
    }

    fn square(c: DVec2, half: f64) -> Vec<DVec2> {
        [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .iter()
            .map(|&(x, y)| c + half * DVec2::new(x, y))
            .collect()
    }

    fn built(regions: &[Region]) -> (Mesh, f64) {
        let (b, band) = reference();
        let surface = b.surface();
        let mesh = band_relief(&band, &surface, SheetChart::of(&surface), regions)
            .expect("builds on the face");
        let c = check(&mesh);
        assert!(c.is_valid(), "{}", c.problems());
        assert_eq!(c.shells, 1);
        (mesh, b.base_mesh(Tolerance::default()).volume())
    }

    #[test]
    fn a_plain_band_is_the_plain_bands_facets() {
        let (mesh, plain) = built(&[]);
        assert!(((mesh.volume() - plain) / plain).abs() < 1e-9);
        let (_, band) = reference();
        // Each facet of the face and of the bore one quad; each edge one quad per facet.
        assert_eq!(mesh.triangles.len(), 8 * band.segments);
    }

    #[test]
    fn raised_sunk_and_pierced_squares_change_the_volume_by_their_slabs() {
        let (_, band) = reference();
        let (rr, r) = (
            band.outer_radius,
            band.bore_corner_radius * (std::f64::consts::PI / band.segments as f64).cos(),
        );
        // A 4 × 4 mm square with a 2 × 2 hole, on the sheet: 12 mm² of face (pierced
        // without its hole, which would fall out: 16 mm²).
        let mut hole = square(DVec2::new(50.0, 6.0), 1.0);
        hole.reverse();
        let outer = square(DVec2::new(50.0, 6.0), 2.0);
        // Between radii a and b over sheet area A of a cylinder of radius R: A(b² − a²)/2R.
        let slab = |area: f64, a: f64, b: f64| area * (b * b - a * a) / (2.0 * rr);
        for (shape, rise, change) in [
            (
                vec![outer.clone(), hole.clone()],
                Rise::By(0.5),
                slab(12.0, rr, rr + 0.5),
            ),
            (
                vec![outer.clone(), hole],
                Rise::By(-0.4),
                -slab(12.0, rr - 0.4, rr),
            ),
            (vec![outer], Rise::Through, -slab(16.0, r, rr)),
        ] {
            let (mesh, plain) = built(&[Region { shape, rise }]);
            let got = mesh.volume() - plain;
            assert!(
                ((got - change) / change).abs() < 2e-3,
                "{rise:?}: volume changed by {got:.4} mm³, the slab is {change:.4} mm³"
            );
        }
    }

    #[test]
    fn many_squares_each_add_the_same_and_wrap_round_the_seam() {
        let (_, band) = reference();
        let period = std::f64::consts::TAU * band.outer_radius;
        // 24 squares round the band, one across x = 0 (it wraps to the far end).
        let regions: Vec<Region> = (0..24)
            .map(|k| Region {
                shape: vec![square(DVec2::new(k as f64 * period / 24.0, 4.0), 1.5)],
                rise: Rise::By(0.3),
            })
            .collect();
        let (one, plain) = built(&regions[1..2]);
        let (all, _) = built(&regions);
        let each = one.volume() - plain;
        let got = (all.volume() - plain) / 24.0;
        assert!(((got - each) / each).abs() < 1e-3, "{got} vs {each}");
    }

    #[test]
    fn what_the_face_cannot_take_is_left_to_the_booleans() {
        let (b, band) = reference();
        let surface = b.surface();
        let chart = SheetChart::of(&surface);
        let raised = |shape: Vec<DVec2>| Region {
            shape: vec![shape],
            rise: Rise::By(0.3),
        };
        let cases = [
            // Over the band's edge.
            vec![raised(square(DVec2::new(30.0, 0.5), 1.0))],
            // Two regions overlapping.
            vec![
                raised(square(DVec2::new(30.0, 6.0), 1.0)),
                raised(square(DVec2::new(31.0, 6.5), 1.0)),
            ],
            // One inside another.
            vec![
                raised(square(DVec2::new(30.0, 6.0), 2.0)),
                raised(square(DVec2::new(30.0, 6.0), 1.0)),
            ],
            // A border all round: no seam to start from.
            vec![raised(vec![
                DVec2::new(-1.0, 5.0),
                DVec2::new(chart.mm_per_u + 1.0, 5.0),
                DVec2::new(chart.mm_per_u + 1.0, 6.0),
                DVec2::new(-1.0, 6.0),
            ])],
        ];
        for (i, regions) in cases.iter().enumerate() {
            assert!(
                band_relief(&band, &surface, chart, regions).is_none(),
                "case {i} was built"
            );
        }
    }
}
