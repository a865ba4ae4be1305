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
    /// Radius of the corners of the face's facets, mm (the plain face is this polygon).
    pub face_corner_radius: f64,
    /// Radius of the bore's corners, mm: no facet of the bore comes closer to the axis
    /// than this times cos(π / `segments`).
    pub bore_corner_radius: f64,
    /// Facets round the face.
    pub segments: usize,
    /// Facets round the bore: a whole multiple of `segments` (a circumscribed bore needs
    /// more facets than the face to keep the weight true).
    pub bore_segments: usize,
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
    let bounds: Vec<(DVec2, DVec2)> = regions
        .iter()
        .map(|r| crate::geom::bounds(r.shape.first().map_or(&[][..], |l| l.as_slice())))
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
    // Columns a facet apart round the bore and the face, the first and last on the seam;
    // the face's are every m-th of the bore's.
    let nb = band.bore_segments.max(n);
    let m = (nb / n).max(1);
    let nb = n * m;
    let mut fine: Vec<f64> = (0..nb)
        .map(|k| x0 + k as f64 * (period / nb as f64))
        .collect();
    fine.push(x_end);
    let columns: Vec<f64> = fine.iter().step_by(m).copied().collect();
    let all: Vec<usize> = (0..placed.len()).collect();
    // A piercing's outline is split at the bore's columns on both sheets (its walls join
    // the two point for point); the others at the face's.
    let regions_of = |which: &[usize]| -> Vec<(&Shape, DVec2, DVec2, &[f64])> {
        which
            .iter()
            .map(|&i| {
                let splits = if placed[i].1 == Rise::Through {
                    &fine[..]
                } else {
                    &columns[..]
                };
                (&placed[i].0, placed[i].2, placed[i].3, splits)
            })
            .collect()
    };
    let (outer, bore) = rayon::join(
        || Sheet::triangulated(&columns, width, &regions_of(&all)),
        || Sheet::triangulated(&fine, width, &regions_of(&through)),
    );
    let (outer, bore) = (outer?, bore?);

    let mut mesh = Mesh::default();
    let facets = |radius: f64, columns| Facets {
        radius,
        columns,
        surface,
        chart,
    };
    let foot = outer.vertices(&mut mesh, x_end, |p| {
        facets(band.face_corner_radius, &columns).point(p)
    });
    let inner = bore.vertices(&mut mesh, x_end, |p| {
        facets(band.bore_corner_radius, &fine).point(p)
    });
    // Each raised or sunk region's own lift, and its top vertices made as faces need them.
    let lifts: Vec<Option<(Lift, f64)>> = placed
        .iter()
        .map(|(shape, rise, _, _)| match rise {
            Rise::By(h) => Some((
                Lift::of(
                    shape,
                    surface,
                    chart,
                    false,
                    sharp_angle(surface, h.abs()),
                    (h.min(0.0), h.max(0.0)),
                ),
                *h,
            )),
            Rise::Through => None,
        })
        .collect();
    let mut top = vec![u32::MAX; outer.points.len()];
    let mut top_of = |mesh: &mut Mesh, v: u32, region: u32| -> Option<u32> {
        let (lift, h) = lifts[region as usize].as_ref()?;
        if top[v as usize] == u32::MAX {
            // The lift's own offset from the true face, from the point on the facets: every
            // top and floor stands its height off the faceted face.
            let p = outer.points[v as usize];
            let offset = lift.point(surface, chart, p, *h) - surface.point(chart.to_uv(p));
            let at = mesh.vertices[foot[v as usize] as usize] + offset;
            mesh.vertices.push(at);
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
        if label == OUTSIDE {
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

/// A polygon round the band: corners of `radius` at `columns` (sheet x, seam to seam).
struct Facets<'a> {
    radius: f64,
    columns: &'a [f64],
    surface: &'a dyn Surface,
    chart: SheetChart,
}

impl Facets<'_> {
    /// Sheet point `p` on the chord between the columns either side of it.
    fn point(&self, p: DVec2) -> DVec3 {
        let c = self.columns;
        let k = c.partition_point(|&x| x <= p.x).clamp(1, c.len() - 1) - 1;
        let z = self.surface.point(self.chart.to_uv(p)).z;
        let at = |x: f64| {
            let u = self.chart.to_uv(DVec2::new(x, 0.0)).x;
            let (s, co) = (std::f64::consts::TAU * u).sin_cos();
            DVec3::new(self.radius * co, self.radius * s, z)
        };
        let (a, b) = (c[k], c[k + 1]);
        if p.x == a {
            at(a)
        } else {
            at(a).lerp(at(b), (p.x - a) / (b - a))
        }
    }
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
        regions: &[(&Shape, DVec2, DVec2, &[f64])],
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
        // The column a point lies on, if any.
        let column_at = |x: f64| {
            let k = columns.partition_point(|&c| c < x);
            (columns.get(k) == Some(&x)).then_some(k)
        };
        for &(shape, _, _, splits) in regions {
            for ring in shape.iter() {
                let first = vertices.len();
                // A point a hair from a column is moved onto it: a crossing there would
                // leave an edge too short to survive rounding.
                let ring: Vec<DVec2> = ring
                    .iter()
                    .map(|&p| {
                        let k = splits.partition_point(|&x| x < p.x);
                        let near = [k.saturating_sub(1), k.min(splits.len() - 1)]
                            .into_iter()
                            .map(|k| splits[k])
                            .find(|&x| (x - p.x).abs() < SNAP_MM);
                        DVec2::new(near.unwrap_or(p.x), p.y)
                    })
                    .collect();
                let m = ring.len();
                for i in 0..m {
                    let (a, b) = (ring[i], ring[(i + 1) % m]);
                    let k = splits.partition_point(|&x| x < a.x);
                    if splits.get(k) == Some(&a.x) && b.x == a.x {
                        // Along a facet line: the booleans' to resolve.
                        return None;
                    }
                    if let Some(c) = column_at(a.x) {
                        on_column[c].push((a.y, vertices.len()));
                    }
                    vertices.push(Point2::new(a.x, a.y));
                    // Where a→b crosses a split column strictly between its ends, in order.
                    let mut cross = |k: usize, vertices: &mut Vec<Point2<f64>>| {
                        let x = splits[k];
                        let y = a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x);
                        if let Some(c) = column_at(x) {
                            on_column[c].push((y, vertices.len()));
                        }
                        vertices.push(Point2::new(x, y));
                    };
                    if b.x > a.x {
                        let mut k = splits.partition_point(|&x| x <= a.x);
                        while k < splits.len() && splits[k] < b.x {
                            cross(k, &mut vertices);
                            k += 1;
                        }
                    } else {
                        let mut k = splits.partition_point(|&x| x < a.x);
                        while k > 0 && splits[k - 1] > b.x {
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
    regions: &[(&Shape, DVec2, DVec2, &[f64])],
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
    for (i, (_, lo, hi, _)) in regions.iter().enumerate() {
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
                    let (shape, lo, hi, _) = regions[i as usize];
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
        let band = b.face_band(Tolerance::default());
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
        let plain = if regions.is_empty() {
            b.exact_volume()
        } else {
            built(&[]).0.volume()
        };
        (mesh, plain)
    }

    #[test]
    fn a_plain_band_has_the_true_volume_in_few_facets() {
        let (mesh, plain) = built(&[]);
        let rel = (mesh.volume() - plain) / plain;
        assert!(
            rel.abs() <= crate::piece::VOLUME_REL_TOL,
            "volume off by {rel}"
        );
        let (b, band) = reference();
        // Every corner and every flat within the tolerance of the true faces; the bore
        // never smaller than nominal.
        let tol = Tolerance::default().mm();
        let half = std::f64::consts::PI / band.segments as f64;
        assert!(band.face_corner_radius - b.outer_radius() <= tol);
        assert!(b.outer_radius() - band.face_corner_radius * half.cos() <= tol);
        let bore_half = std::f64::consts::PI / band.bore_segments as f64;
        assert!(band.bore_corner_radius * bore_half.cos() >= b.inner_radius());
        assert_eq!(band.bore_segments % band.segments, 0);
        assert!(band.segments < b.segments(Tolerance::default()));
        // The face's and the bore's facets one quad each; each edge a zip of the two.
        let (n, nb) = (band.segments, band.bore_segments);
        assert_eq!(mesh.triangles.len(), 2 * n + 2 * nb + 2 * (n + nb));
    }

    #[test]
    fn raised_sunk_and_pierced_squares_change_the_volume_by_their_slabs() {
        let (_, band) = reference();
        // The radius of a circle of the bore polygon's area (the face's polygon has the
        // true face's).
        let (b, _) = reference();
        let ratio = |n: usize| {
            let n = n as f64;
            (n * (std::f64::consts::TAU / n).sin() / std::f64::consts::TAU).sqrt()
        };
        let r = band.bore_corner_radius * ratio(band.bore_segments);
        let rr = b.outer_radius();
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
            // Facets within the tolerance of the true faces over the square's area.
            let allowance = 16.0 * Tolerance::default().mm();
            assert!(
                (got - change).abs() < allowance,
                "{rise:?}: volume changed by {got:.4} mm³, the slab is {change:.4} mm³"
            );
        }
    }

    #[test]
    fn many_squares_each_add_the_same_and_wrap_round_the_seam() {
        let period = std::f64::consts::TAU * reference().0.outer_radius();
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
        // Each square sits differently on the facets: within the tolerance over its area.
        let allowance = 9.0 * Tolerance::default().mm();
        assert!((got - each).abs() < allowance, "{got} vs {each}");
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
