//! A band's face triangulated once: every region's outline and every facet line of the
//! plain band a constraint (spade's constrained Delaunay), each triangle labelled with
//! the region it lies in.

use glam::DVec2;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use super::*;

/// How near a column an outline point is moved onto it, mm: far below the tolerance,
/// far above what rounding to f32 merges.
pub(super) const SNAP_MM: f64 = 1e-4;

/// Labels a face outside every region.
pub(crate) const OUTSIDE: u32 = u32::MAX;

/// One face of the band triangulated with its regions' outlines as constraints.
pub(super) struct Sheet {
    pub(super) points: Vec<DVec2>,
    /// Counter-clockwise on the sheet.
    pub(super) triangles: Vec<[u32; 3]>,
    /// Each triangle's region (an index into the regions given), or [`OUTSIDE`].
    pub(super) labels: Vec<u32>,
    /// Each outline edge (a, b) with its region on the left, and the region.
    pub(super) walls: Vec<(u32, u32, u32)>,
}

pub(super) type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

impl Sheet {
    /// The face between its two edges at the first and last of `rows`, the regions'
    /// outlines (each already split where it crosses a facet line: [`split`]; with its
    /// bounds) and the facet lines (`columns` and `rows`) triangulated.
    pub(super) fn triangulated(
        columns: &[f64],
        rows: &[f64],
        regions: &[Outline<'_>],
    ) -> Option<Sheet> {
        let mut vertices: Vec<Point2<f64>> = Vec::new();
        // The points on each column, by height, and on each row, by x.
        let mut on_column: Vec<Vec<(f64, usize)>> = vec![Vec::new(); columns.len()];
        let mut on_row: Vec<Vec<(f64, usize)>> = vec![Vec::new(); rows.len()];
        for (j, &y) in rows.iter().enumerate() {
            for (k, &x) in columns.iter().enumerate() {
                on_column[k].push((y, vertices.len()));
                on_row[j].push((x, vertices.len()));
                vertices.push(Point2::new(x, y));
            }
        }
        let mut edges = Vec::new();
        // Outline edges in order (the mesh is the same on every run), and as a set.
        let mut outline_edges = Vec::new();
        let mut outline = crate::hash::HashSet::default();
        // The facet line a value lies on, if any.
        let line_at = |lines: &[f64], x: f64| {
            let k = lines.partition_point(|&c| c < x);
            (lines.get(k) == Some(&x)).then_some(k)
        };
        for (shape, _, _) in regions {
            for ring in shape.iter() {
                let first = vertices.len();
                for p in ring {
                    if let Some(c) = line_at(columns, p.x) {
                        on_column[c].push((p.y, vertices.len()));
                    }
                    if let Some(r) = line_at(rows, p.y) {
                        on_row[r].push((p.x, vertices.len()));
                    }
                    vertices.push(Point2::new(p.x, p.y));
                }
                let last = vertices.len();
                for i in first..last {
                    let j = if i + 1 == last { first } else { i + 1 };
                    // Along the seam, where the region's other piece goes on: the
                    // column's own edge, no outline.
                    let (a, b) = (ring[i - first], ring[j - first]);
                    if on_seam(columns, a, b) {
                        continue;
                    }
                    edges.push([i, j]);
                    outline_edges.push((i as u32, j as u32));
                    outline.insert((i.min(j) as u32, i.max(j) as u32));
                }
            }
        }
        for row in &mut on_row {
            row.sort_by(|p, q| p.0.total_cmp(&q.0));
            for w in row.windows(2) {
                if w[0].0 == w[1].0 {
                    return None;
                }
                edges.push([w[0].1, w[1].1]);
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
    pub(super) fn vertices(
        &self,
        mesh: &mut Mesh,
        x_end: f64,
        place: impl Fn(DVec2) -> DVec3,
    ) -> Vec<u32> {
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
    pub(super) fn row(&self, y: f64, vertex: &[u32], x_end: f64) -> Vec<(f64, u32)> {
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
pub(crate) fn label_faces(
    cdt: &Cdt,
    regions: &[Outline<'_>],
    outline: &crate::hash::HashSet<(u32, u32)>,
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
    let mut columns: HashMap<i64, Vec<u32>> = HashMap::default();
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
