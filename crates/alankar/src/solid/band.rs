//! A band's relief built directly, without a boolean: a straight band, a ring or a shaped
//! bangle, whatever its [`Faces`]. The outer face is triangulated once, every motif
//! outline and every facet line of the plain band (a column across the face, a row round
//! it) a constraint of the triangulation, so every triangle lies
//! within one facet: the faces outside a motif lie on the plain band's facets, the faces
//! inside it are lifted to its height (raised or sunk), and walls join the two along
//! each outline. The bore is triangulated the
//! same way with the piercings' outlines, each piercing's wall runs from the outer face
//! to the bore, and the band's two edges join the face to the bore. One triangulation
//! of the sheet replaces the booleans of every operation; the result is checked like any
//! other solid, and the caller falls back to the booleans where this does not apply
//! (`None`: motifs overlapping across groups or touching, a motif on the seam all round,
//! or on an edge).

use crate::hash::HashMap;

use glam::{DVec2, DVec3};

use super::cap::{Ball, Caps};
use super::draft::Drafted;
use super::relief::{sharp_angle, Lift, Shape};
use super::stand::{self, Stand, Standing};

mod drafts;
mod edges;
mod sheet;
use crate::mesh::Mesh;
use crate::surface::{SheetChart, Surface};
use edges::{edges, meet_at_edges};
pub(super) use sheet::{label_faces, OUTSIDE};
use sheet::{Sheet, SNAP_MM};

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
    /// Width along the axis, mm (the band runs from z = 0 to this).
    pub width_mm: f64,
}

/// The facets of a band's two faces round its axis (z), on which [`band_relief`] builds:
/// each face a polygon round the axis at each of its rows across the sheet, every facet
/// the patch between two columns and two rows. A straight band has one row of facets
/// across; a shaped section (a ring's domed face and comfort bore) has many.
pub(crate) trait Faces {
    /// Facets round the face, and round the bore: a whole multiple of the face's.
    fn segments(&self) -> (usize, usize);
    /// The sheet heights of the face's rows on a sheet `width` mm across: 0 first and
    /// `width` last, increasing.
    fn face_rows(&self, width: f64) -> Vec<f64>;
    /// The sheet heights of the bore's rows, as [`Faces::face_rows`]: a point of the sheet
    /// lies on the bore where a radial cut through the face at that point meets it.
    fn bore_rows(&self, width: f64) -> Vec<f64>;
    /// The face's facet corner at turn `u` round the axis on row `row`.
    fn face_corner(&self, u: f64, row: usize) -> DVec3;
    /// The bore's facet corner at turn `u` on row `row`.
    fn bore_corner(&self, u: f64, row: usize) -> DVec3;
    /// The sheet height (of a sheet `width` mm across) at which a piercing's cut through
    /// the face at sheet height `y` reaches the bore, for a piercing whose middle stands
    /// at `mid`: `y` itself where cuts run level to the axis.
    fn through_height(&self, y: f64, _mid: f64, _width: f64) -> f64 {
        y
    }
    /// Where the faces close over the sheet's upper edge instead of meeting there (a
    /// bell's crown): the face's and the bore's profiles (r, z) on from their last rows to
    /// the axis, each ending on it; `None` for a band, whose upper edge joins its face to
    /// its bore.
    fn crown(&self) -> Option<(&[DVec2], &[DVec2])> {
        None
    }
    /// Whether the face's and the bore's edge rows are one ring of corners (a round
    /// section, its face and bore meeting with no flat between): then they are one
    /// ring of vertices, with no side between them.
    fn edges_meet(&self) -> bool {
        false
    }
}

impl Faces for Band {
    fn segments(&self) -> (usize, usize) {
        (self.segments, self.bore_segments)
    }

    fn face_rows(&self, width: f64) -> Vec<f64> {
        vec![0.0, width]
    }

    fn bore_rows(&self, width: f64) -> Vec<f64> {
        vec![0.0, width]
    }

    fn face_corner(&self, u: f64, row: usize) -> DVec3 {
        self.corner(self.face_corner_radius, u, row)
    }

    fn bore_corner(&self, u: f64, row: usize) -> DVec3 {
        self.corner(self.bore_corner_radius, u, row)
    }
}

impl Band {
    /// A facet corner `radius` from the axis at turn `u`, on the lower (row 0) or upper
    /// edge.
    fn corner(&self, radius: f64, u: f64, row: usize) -> DVec3 {
        let (s, c) = (std::f64::consts::TAU * u).sin_cos();
        DVec3::new(radius * c, radius * s, [0.0, self.width_mm][row.min(1)])
    }
}

/// What a region of the sheet does to the band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Rise {
    /// Raised (a positive height) or sunk (negative) this many mm along the surface's
    /// normals.
    By(f64),
    /// Cut through to the bore.
    Through,
    /// The face stops, and this ball rises from the outline (where it meets the face).
    Bead(Ball),
    /// The face stops, and the stand of this index (a body's part above the face) is
    /// set in along the outline, its rim.
    Stand(u32),
    /// Raised (or sunk) `by` mm as [`Rise::By`], its walls sloping from the outline on
    /// the face to its top (or floor) `inset` mm in, the slope followed within `tol` mm
    /// in triangles no longer than `max_edge`.
    Drafted {
        /// The height, mm.
        by: f64,
        /// How far in the top is, mm.
        inset: f64,
        /// The longest edge, mm.
        max_edge: f64,
        /// The tolerance, mm.
        tol: f64,
    },
}

/// A region of the sheet and what it does.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Region {
    /// The region: outer loop counter-clockwise, holes clockwise, sheet mm.
    pub shape: Shape,
    /// What it does.
    pub rise: Rise,
}

impl Region {
    /// Whether its walls slope ([`Rise::Drafted`]).
    pub(crate) fn is_tapered(&self) -> bool {
        matches!(self.rise, Rise::Drafted { .. })
    }
}

/// How close to the band's edges a region may come and still be built here, mm.
const EDGE_CLEARANCE_MM: f64 = 1e-3;

/// The band of `surface` (its outer face, `chart` its sheet) with `regions` raised, sunk
/// or cut through, as one closed mesh; `None` where it cannot be built this way (see the
/// module).
pub(crate) fn band_relief(
    faces: &dyn Faces,
    surface: &dyn Surface,
    chart: SheetChart,
    regions: &[Region],
) -> Option<Mesh> {
    band_relief_from(faces, surface, chart, regions, None, &[])
}

/// [`band_relief`] with the sheet cut at `seam` where one is given: the regions then lie
/// in the window from it, a period long, and may run onto its two ends (pieces of one
/// region cut there, as [`crate::sheet::for_face`] cuts them), each point on one end matched by
/// one at the same height on the other; with no seam, the regions must leave a gap round
/// the sheet for one.
pub(crate) fn band_relief_from(
    faces: &dyn Faces,
    surface: &dyn Surface,
    chart: SheetChart,
    regions: &[Region],
    seam: Option<f64>,
    standing: &[Standing],
) -> Option<Mesh> {
    let grid = Grid::of(faces, chart, regions, seam)?;
    let face = |u: f64, row: usize| faces.face_corner(u, row);
    let stands = grid.stands(standing, chart, &face)?;
    let cut = (!stands.is_empty()).then(|| stand::with_stands(regions, &stands));
    let regions = cut.as_deref().unwrap_or(regions);
    let mut placed = grid.place(faces, regions)?;
    if seam.is_some() && !grid.seam_matched(&placed) {
        return None;
    }
    let slopes = drafts::drafts(&mut placed, &|q| grid.on_lines(q))?;
    let on_face: Vec<Outline> = placed.iter().map(|p| (&p.face, p.lo, p.hi)).collect();
    let on_bore: Vec<Outline> = placed
        .iter()
        .filter_map(|p| p.bore.as_ref().map(|b| (b, p.lo, p.hi)))
        .collect();
    let (outer, bore) = rayon::join(
        || Sheet::triangulated(&grid.columns, &grid.face_rows, &on_face),
        || Sheet::triangulated(&grid.fine, &grid.bore_rows, &on_bore),
    );
    let (outer, bore) = (outer?, bore?);

    let mut mesh = Mesh::default();
    let bore_corner = |u: f64, row: usize| faces.bore_corner(u, row);
    let facets = |columns, rows, corner| Facets {
        columns,
        rows,
        corner,
        chart,
    };
    let foot_base = mesh.vertices.len() as u32;
    let foot = outer.vertices(&mut mesh, grid.x_end, |p| {
        facets(&grid.columns, &grid.face_rows, &face).point(p)
    });
    let mut inner = bore.vertices(&mut mesh, grid.x_end, |p| {
        facets(&grid.fine, &grid.bore_rows, &bore_corner).point(p)
    });
    if faces.edges_meet() {
        meet_at_edges(&outer, &foot, &bore, &mut inner, grid.width)?;
    }
    let mut raised = Raised::of(&placed, surface, chart, &outer, (&foot, foot_base));
    raised.face(&mut mesh, &slopes)?;
    if slopes.iter().any(Option::is_some) {
        let facet = |p: DVec2| facets(&grid.columns, &grid.face_rows, &face).point(p);
        let on = (surface, chart, &facet as &dyn Fn(DVec2) -> DVec3);
        set_tapered(&mut mesh, &slopes, &raised, (&outer, &foot), on);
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
    let mut caps = Caps::default();
    let mut stood = vec![Vec::new(); stands.len()];
    for &(a, b, region) in &outer.walls {
        let (fa, fb) = (foot[a as usize], foot[b as usize]);
        match placed[region as usize].rise {
            Rise::Bead(ball) => {
                caps.wall(&mut mesh, &ball, region, (a, b), (fa, fb));
                continue;
            }
            Rise::Stand(k) => {
                let (pa, pb) = (outer.points[a as usize], outer.points[b as usize]);
                stood.get_mut(k as usize)?.push((pa, pb, fa, fb));
                continue;
            }
            _ => {}
        }
        // A tapered region's slope is its wall.
        if slopes[region as usize].is_some() {
            continue;
        }
        let (ta, tb) = if raised.lifts[region as usize].is_some() {
            (
                raised.top(&mut mesh, a, region)?,
                raised.top(&mut mesh, b, region)?,
            )
        } else {
            let at = |v: u32| {
                let p = grid.carried(faces, &placed[region as usize], outer.points[v as usize]);
                bore_at.get(&(p.x.to_bits(), p.y.to_bits())).copied()
            };
            (at(a)?, at(b)?)
        };
        mesh.triangles.push([fa, fb, tb]);
        mesh.triangles.push([fa, tb, ta]);
    }
    grid.set_in(&mut mesh, &stands, &stood)?;
    if !faces.edges_meet() {
        edges(
            &mut mesh,
            faces,
            (&outer, &foot),
            (&bore, &inner),
            &grid,
            chart,
        )?;
    }
    Some(mesh.compacted())
}

/// Each tapered region's own triangulation (of `slopes`, lifted as `raised` lifts it)
/// set into the face (`outer`'s points at their `foot` vertices) along its outline, on
/// the facets `facet` finds a sheet point on.
fn set_tapered(
    mesh: &mut Mesh,
    slopes: &[Option<Drafted>],
    raised: &Raised,
    (outer, foot): (&Sheet, &[u32]),
    (surface, chart, facet): (&dyn Surface, SheetChart, &dyn Fn(DVec2) -> DVec3),
) {
    let on_face: HashMap<(u64, u64), u32> = outer
        .points
        .iter()
        .zip(foot)
        .map(|(p, &v)| ((p.x.to_bits(), p.y.to_bits()), v))
        .collect();
    for (d, lift) in slopes.iter().zip(&raised.lifts) {
        if let (Some(d), Some((lift, _))) = (d, lift) {
            drafts::set_in(mesh, d, lift, (surface, chart), &on_face, facet);
        }
    }
}

/// The facet lines of a band's two faces on its sheet: columns round (the face's every
/// m-th of the bore's `fine`, from the seam at `x0` to `x_end`) and rows across.
struct Grid {
    x0: f64,
    x_end: f64,
    width: f64,
    columns: Vec<f64>,
    fine: Vec<f64>,
    face_rows: Vec<f64>,
    bore_rows: Vec<f64>,
}

/// A region's split outline on a sheet, with its bounds.
pub(super) type Outline<'a> = (&'a Shape, DVec2, DVec2);

/// A region moved by whole turns into the sheet's window and split where it crosses a
/// facet line: on the face, and for a piercing carried onto the bore's sheet along its cut.
struct Placed {
    face: Shape,
    bore: Option<Shape>,
    rise: Rise,
    lo: DVec2,
    hi: DVec2,
    /// The sheet height of its middle, from which a piercing is cut.
    mid: f64,
}

impl Grid {
    /// The grid of `faces` on a sheet of `chart`, its seam at `seam` or else in a gap
    /// between `regions`; `None` where there is no gap, or the faces' rows do not span
    /// the sheet.
    fn of(
        faces: &dyn Faces,
        chart: SheetChart,
        regions: &[Region],
        seam: Option<f64>,
    ) -> Option<Grid> {
        let (period, width) = (chart.mm_per_u, chart.mm_per_v);
        let x0 = if let Some(x0) = seam {
            x0
        } else if regions.is_empty() {
            0.0
        } else {
            let spans = regions.iter().map(|r| {
                let (lo, hi) = crate::geom::bounds(r.shape.first().map_or(&[][..], |l| l));
                (lo.x, hi.x)
            });
            crate::geom::periodic_gap(spans, period)?
        };
        let x_end = x0 + period;
        let (n, nb) = faces.segments();
        let n = n.max(3);
        let m = (nb.max(n) / n).max(1);
        let nb = n * m;
        let mut fine: Vec<f64> = (0..nb)
            .map(|k| x0 + k as f64 * (period / nb as f64))
            .collect();
        fine.push(x_end);
        let columns = fine.iter().step_by(m).copied().collect();
        let (face_rows, bore_rows) = (faces.face_rows(width), faces.bore_rows(width));
        let spans_sheet = |rows: &[f64]| {
            rows.len() >= 2
                && rows[0] == 0.0
                && rows[rows.len() - 1] == width
                && rows.windows(2).all(|w| w[0] < w[1])
        };
        (spans_sheet(&face_rows) && spans_sheet(&bore_rows)).then_some(Grid {
            x0,
            x_end,
            width,
            columns,
            fine,
            face_rows,
            bore_rows,
        })
    }

    /// The bodies `standing` on the face cut where they enter it as its facets stand
    /// (`corner`'s, at this grid's columns: their loops on the surface found its seam's
    /// gap); `None` where one does not meet it in loops.
    fn stands(
        &self,
        standing: &[Standing],
        chart: SheetChart,
        corner: &dyn Fn(f64, usize) -> DVec3,
    ) -> Option<Vec<Stand>> {
        let facets = Facets {
            columns: &self.columns,
            rows: &self.face_rows,
            corner,
            chart,
        };
        let on_facets = |p: DVec2| facets.point(p + self.turns(p.x));
        standing
            .iter()
            .map(|s| stand::stand(s, &on_facets))
            .collect()
    }

    /// Each of `stands` set into `mesh` along its regions' walls (`walls`, by stand),
    /// each loop's points moved as [`Grid::place`] moved its region (by whole turns) and
    /// onto a facet line a hair off it, as [`split`] moves it.
    fn set_in(
        &self,
        mesh: &mut Mesh,
        stands: &[Stand],
        walls: &[Vec<(DVec2, DVec2, u32, u32)>],
    ) -> Option<()> {
        for (stand, walls) in stands.iter().zip(walls) {
            let placed = |p: DVec2, l: usize| {
                let (lo, _) = crate::geom::bounds(&stand.shapes[stand.shape_of[l]][0]);
                snapped(p + self.turns(lo.x), &self.columns, &self.face_rows)
            };
            stand::set_in(mesh, stand, walls, &placed)?;
        }
        Some(())
    }

    /// The whole turns along the sheet that move sheet x `x` into the window x0 .. x_end.
    fn turns(&self, x: f64) -> DVec2 {
        let period = self.x_end - self.x0;
        DVec2::new(-((x - self.x0) / period).floor() * period, 0.0)
    }

    /// Every region in the window x0 .. x_end, split at the facet lines; `None` where one
    /// runs onto an edge, or along a facet line.
    fn place(&self, faces: &dyn Faces, regions: &[Region]) -> Option<Vec<Placed>> {
        let mut placed = Vec::with_capacity(regions.len());
        for r in regions {
            let (lo, _) = crate::geom::bounds(r.shape.first().map_or(&[][..], |l| l));
            let shift = self.turns(lo.x);
            let moved: Shape = r
                .shape
                .iter()
                .map(|ring| ring.iter().map(|p| *p + shift).collect())
                .collect();
            let (lo, hi) = crate::geom::bounds(moved.first().map_or(&[][..], |l| l));
            // A piece cut at the seam runs onto it; one that is a wall's own shape (a
            // taper's, a bead's) or cut through to the bore from its own middle does not
            // take the cut.
            let on_seam = lo.x == self.x0 || hi.x == self.x_end;
            if !(lo.x >= self.x0 && hi.x <= self.x_end)
                || (on_seam && !matches!(r.rise, Rise::By(_)))
                || lo.y < EDGE_CLEARANCE_MM
                || hi.y > self.width - EDGE_CLEARANCE_MM
            {
                return None;
            }
            let mid = 0.5 * (lo.y + hi.y);
            let mut p = Placed {
                face: Vec::new(),
                bore: None,
                rise: r.rise,
                lo,
                hi,
                mid,
            };
            if r.rise == Rise::Through {
                // Split at the bore's columns, the face's rows and where the cut reaches
                // the bore's rows, and carried point for point onto the bore's sheet.
                let height = |y: f64| faces.through_height(y, mid, self.width);
                let mut ys = self.face_rows.clone();
                ys.extend(self.bore_rows.iter().filter_map(|&b| {
                    let (mut a, mut c) = (lo.y, hi.y);
                    if !(height(a) < b && b < height(c)) {
                        return None;
                    }
                    for _ in 0..60 {
                        let m = 0.5 * (a + c);
                        if height(m) < b {
                            a = m;
                        } else {
                            c = m;
                        }
                    }
                    // Where the bore's row lies level with one of the face's (a bell's
                    // walls, cut along the normal), the face's row itself.
                    let y = 0.5 * (a + c);
                    let level = self.face_rows.iter().any(|&f| (f - y).abs() < 1e-9);
                    (!level).then_some(y)
                }));
                ys.sort_by(f64::total_cmp);
                ys.dedup();
                p.face = moved
                    .iter()
                    .map(|ring| split(ring, &self.fine, &ys))
                    .collect::<Option<_>>()?;
                let bore = p
                    .face
                    .iter()
                    .map(|ring| ring.iter().map(|&q| self.carried(faces, &p, q)).collect())
                    .collect();
                p.bore = Some(bore);
            } else {
                p.face = moved
                    .iter()
                    .map(|ring| split(ring, &self.columns, &self.face_rows))
                    .collect::<Option<_>>()?;
            }
            placed.push(p);
        }
        Some(placed)
    }

    /// `q` put back on the face's facet column or row it lies a hair (a billionth of a
    /// mm per mm) off.
    fn on_lines(&self, q: DVec2) -> DVec2 {
        let tight = |lines: &[f64], x: f64| {
            let c = snap(lines, x);
            if (c - x).abs() <= 1e-9 * (1.0 + x.abs()) {
                c
            } else {
                x
            }
        };
        DVec2::new(tight(&self.columns, q.x), tight(&self.face_rows, q.y))
    }

    /// Whether every point of the placed outlines on the seam's near end has one at the
    /// same height on its far end, and the reverse (a corner the cut left a hair off
    /// the seam, moved onto it, would have none).
    fn seam_matched(&self, placed: &[Placed]) -> bool {
        let at = |x: f64| {
            let mut ys: Vec<u64> = placed
                .iter()
                .flat_map(|p| p.face.iter().flatten())
                .filter(|q| q.x == x)
                .map(|q| q.y.to_bits())
                .collect();
            ys.sort_unstable();
            ys
        };
        at(self.x0) == at(self.x_end)
    }

    /// Where the cut of piercing `p` through the face at sheet point `q` meets the bore,
    /// as a point of the bore's sheet (on a bore row where it comes within a snap of one).
    fn carried(&self, faces: &dyn Faces, p: &Placed, q: DVec2) -> DVec2 {
        let y = faces.through_height(q.y, p.mid, self.width);
        let rows = &self.bore_rows;
        DVec2::new(q.x, if rows.len() > 2 { snap(rows, y) } else { y })
    }
}

/// Whether the edge from `a` to `b` runs along the sheet's first or last of the sorted
/// `columns` (its seam): where a region cut there ([`band_relief_from`]) meets its other
/// piece, not a wall.
pub(super) fn on_seam(columns: &[f64], a: DVec2, b: DVec2) -> bool {
    a.x == b.x && (Some(&a.x) == columns.first() || Some(&a.x) == columns.last())
}

/// `x` moved onto the nearest of the sorted `lines` within [`SNAP_MM`] of it.
fn snap(lines: &[f64], x: f64) -> f64 {
    let k = lines.partition_point(|&c| c < x);
    [k.saturating_sub(1), k.min(lines.len() - 1)]
        .into_iter()
        .map(|k| lines[k])
        .find(|&c| (c - x).abs() < SNAP_MM)
        .unwrap_or(x)
}

/// `p` moved onto the sorted `xs` (columns) and, where there are rows between the
/// edges, `ys` within [`SNAP_MM`] of them ([`snap`]).
fn snapped(p: DVec2, xs: &[f64], ys: &[f64]) -> DVec2 {
    let y = if ys.len() > 2 { snap(ys, p.y) } else { p.y };
    DVec2::new(snap(xs, p.x), y)
}

/// The closed `ring` with a point added wherever an edge crosses one of the sorted `xs`
/// (columns) or `ys` (rows) strictly between its ends, each point a hair from a line
/// first moved onto it (a crossing there would leave an edge too short to survive
/// rounding); `None` where an edge runs along a line.
fn split(ring: &[DVec2], xs: &[f64], ys: &[f64]) -> Option<Vec<DVec2>> {
    let on = |lines: &[f64], x: f64| lines.binary_search_by(|c| c.total_cmp(&x)).is_ok();
    let seam = |a: DVec2, b: DVec2| on_seam(xs, a, b);
    let ring: Vec<DVec2> = ring.iter().map(|&p| snapped(p, xs, ys)).collect();
    let m = ring.len();
    let mut out = Vec::with_capacity(2 * m);
    let mut cuts: Vec<(f64, DVec2)> = Vec::new();
    for i in 0..m {
        let (a, b) = (ring[i], ring[(i + 1) % m]);
        if (on(xs, a.x) && b.x == a.x && !seam(a, b)) || (on(ys, a.y) && b.y == a.y) {
            // Along a facet line: the booleans' to resolve.
            return None;
        }
        out.push(a);
        cuts.clear();
        crossings(xs, a.x, b.x, &mut |k, t| {
            let x = xs[k];
            let y = a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x);
            cuts.push((t, DVec2::new(x, y)));
        });
        crossings(ys, a.y, b.y, &mut |k, t| {
            let y = ys[k];
            let x = a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y);
            cuts.push((t, DVec2::new(x, y)));
        });
        cuts.sort_by(|p, q| p.0.total_cmp(&q.0));
        out.extend(cuts.iter().map(|c| c.1));
    }
    Some(out)
}

/// The raised and sunk regions' tops over the face's sheet `outer` (its points made
/// the vertices `foot`): each region's own lift, and its top vertices made as faces need
/// them.
struct Raised<'a> {
    lifts: Vec<Option<(Lift, f64)>>,
    top: Vec<u32>,
    surface: &'a dyn Surface,
    chart: SheetChart,
    outer: &'a Sheet,
    foot: &'a [u32],
    /// The vertex of the sheet's first point: `foot[v] - foot_base` is a point of it.
    foot_base: u32,
}

impl<'a> Raised<'a> {
    fn of(
        placed: &[Placed],
        surface: &'a dyn Surface,
        chart: SheetChart,
        outer: &'a Sheet,
        (foot, foot_base): (&'a [u32], u32),
    ) -> Self {
        let lifts = placed
            .iter()
            .map(|p| region_lift(&p.face, p.rise, surface, chart))
            .collect();
        Raised {
            lifts,
            top: vec![u32::MAX; foot.len()],
            surface,
            chart,
            outer,
            foot,
            foot_base,
        }
    }

    /// The top vertex over the face's point `v` in `region`, made the first time it is
    /// asked for (over a point of the seam, once for both its ends); `None` for a
    /// piercing.
    fn top(&mut self, mesh: &mut Mesh, v: u32, region: u32) -> Option<u32> {
        let (lift, h) = self.lifts[region as usize].as_ref()?;
        // The seam's far end is its near end's vertex, which is a point of the sheet
        // itself (`Sheet::vertices`): the top is kept by that point.
        let v = self.foot[v as usize] - self.foot_base;
        if self.top[v as usize] == u32::MAX {
            // The lift's own offset from the true face, from the point on the facets: every
            // top and floor stands its height off the faceted face.
            let p = self.outer.points[v as usize];
            let offset = lift.point(self.surface, self.chart, p, *h)
                - self.surface.point(self.chart.to_uv(p));
            let at = mesh.vertices[self.foot[v as usize] as usize] + offset;
            mesh.vertices.push(at);
            self.top[v as usize] = mesh.vertices.len() as u32 - 1;
        }
        Some(self.top[v as usize])
    }

    /// The outer face: outside every region on the surface, inside a region at its height.
    /// A tapered region (`slopes`) is left for its own triangulation.
    fn face(&mut self, mesh: &mut Mesh, slopes: &[Option<Drafted>]) -> Option<()> {
        let outer = self.outer;
        for (t, &label) in outer.triangles.iter().zip(&outer.labels) {
            if label == OUTSIDE {
                mesh.triangles.push(t.map(|v| self.foot[v as usize]));
            } else if slopes[label as usize].is_some() {
                continue;
            } else if self.lifts[label as usize].is_some() {
                let mut tri = [0; 3];
                for k in 0..3 {
                    tri[k] = self.top(mesh, t[k], label)?;
                }
                mesh.triangles.push(tri);
            }
        }
        Some(())
    }
}

/// How a raised or sunk region's points are lifted off the face, and its height; `None`
/// for a piercing.
pub(super) fn region_lift(
    shape: &Shape,
    rise: Rise,
    surface: &dyn Surface,
    chart: SheetChart,
) -> Option<(Lift, f64)> {
    let h = match rise {
        Rise::By(h) | Rise::Drafted { by: h, .. } => h,
        Rise::Through | Rise::Bead(_) | Rise::Stand(_) => return None,
    };
    let sharp = sharp_angle(surface, h.abs());
    Some((
        Lift::of(
            shape,
            surface,
            chart,
            false,
            sharp,
            (h.min(0.0), h.max(0.0)),
        ),
        h,
    ))
}

/// A band's face as facets: `corner(u, row)` at each of the `columns` (sheet x, seam
/// to seam) and `rows` (sheet y, edge to edge).
struct Facets<'a> {
    columns: &'a [f64],
    rows: &'a [f64],
    corner: &'a dyn Fn(f64, usize) -> DVec3,
    chart: SheetChart,
}

impl Facets<'_> {
    /// Sheet point `p` on the facet between the columns and the rows either side of it.
    fn point(&self, p: DVec2) -> DVec3 {
        let cell = |lines: &[f64], x: f64| {
            let k = lines.partition_point(|&c| c <= x).clamp(1, lines.len() - 1) - 1;
            let (a, b) = (lines[k], lines[k + 1]);
            (k, if x == a { 0.0 } else { (x - a) / (b - a) })
        };
        let ((k, s), (j, t)) = (cell(self.columns, p.x), cell(self.rows, p.y));
        let u = |k: usize| self.chart.to_uv(DVec2::new(self.columns[k], 0.0)).x;
        let at = |k: usize, j: usize| (self.corner)(u(k), j);
        let low = if s == 0.0 {
            at(k, j)
        } else {
            at(k, j).lerp(at(k + 1, j), s)
        };
        if t == 0.0 {
            return low;
        }
        let high = if s == 0.0 {
            at(k, j + 1)
        } else {
            at(k, j + 1).lerp(at(k + 1, j + 1), s)
        };
        low.lerp(high, t)
    }
}

/// Calls `at(k, t)` for each of the sorted `splits[k]` strictly between `a` and `b`, in
/// order from `a`, `t` its fraction of the way.
fn crossings(splits: &[f64], a: f64, b: f64, at: &mut dyn FnMut(usize, f64)) {
    if b > a {
        let mut k = splits.partition_point(|&x| x <= a);
        while k < splits.len() && splits[k] < b {
            at(k, (splits[k] - a) / (b - a));
            k += 1;
        }
    } else if b < a {
        let mut k = splits.partition_point(|&x| x < a);
        while k > 0 && splits[k - 1] > b {
            at(k - 1, (splits[k - 1] - a) / (b - a));
            k -= 1;
        }
    }
}

#[cfg(test)]
mod tests;
