//! The bubbles' centres joined by a Delaunay triangulation, and its quality.
//!
//! The centres are triangulated in the face's chart (constrained by the boundary
//! bubbles' chains; with copies across periodic seams) — the sphere's by stereographic
//! projection, its one hole fanned shut — then
//! edges are flipped until every interior edge is Delaunay in 3D (its two opposite angles,
//! measured on the surface's triangles, sum to at most π) — the metric taken into account.

use crate::hash::HashMap;

use glam::{DVec2, DVec3};
use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation as _};

use super::{Bubble, Domain, Entity};

/// A triangulation of the bubbles' centres.
#[derive(Clone, Debug, Default)]
pub struct Triangulation {
    /// The centres, mm.
    pub points: Vec<DVec3>,
    /// Triangles, wound with the face's normal.
    pub triangles: Vec<[u32; 3]>,
    /// Whether each point is on the domain's boundary (a vertex or a curve).
    pub boundary: Vec<bool>,
    /// Each point's bubble diameter, mm.
    pub diameter: Vec<f64>,
}

/// The triangulation's quality figures.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// Bubbles.
    pub bubbles: usize,
    /// Triangles.
    pub triangles: usize,
    /// Interior points by valence: `valence[k]` points have k neighbours.
    pub valence: Vec<usize>,
    /// Interior points with six neighbours, %.
    pub valence6_percent: f64,
    /// The smallest angle of any triangle, degrees.
    pub min_angle_deg: f64,
    /// The mean of each triangle's smallest angle, degrees.
    pub mean_min_angle_deg: f64,
    /// Triangles whose smallest angle is at least 50°, %.
    pub min_angle_50_percent: f64,
    /// The mean radius ratio 2r/R (1 for an equilateral triangle).
    pub mean_radius_ratio: f64,
    /// Edge length over the local spacing (the mean of its ends' diameters): mean.
    pub edge_over_h_mean: f64,
    /// Its coefficient of variation.
    pub edge_over_h_cv: f64,
}

/// A drawing of a triangulation in picture units (y down).
struct Picture {
    width: f64,
    height: f64,
    front: Vec<[DVec2; 3]>,
    /// Interior points of valence other than 6, and whether each is a 5 (or fewer).
    defects: Vec<(DVec2, bool)>,
}

/// The circle through three points in space: centre and radius.
pub(crate) fn circumcircle(a: DVec3, b: DVec3, c: DVec3) -> (DVec3, f64) {
    let (ab, ac) = (b - a, c - a);
    let n = ab.cross(ac);
    let den = 2.0 * n.length_squared();
    if den <= 0.0 {
        return ((a + b + c) / 3.0, f64::INFINITY);
    }
    let centre = a + (ac.length_squared() * n.cross(ab) + ab.length_squared() * ac.cross(n)) / den;
    (centre, centre.distance(a))
}

fn angle(at: DVec3, p: DVec3, q: DVec3) -> f64 {
    let (u, v) = (p - at, q - at);
    u.cross(v).length().atan2(u.dot(v))
}

impl Triangulation {
    /// Each undirected edge once (low index first).
    pub fn edges(&self) -> Vec<(u32, u32)> {
        let mut e: Vec<(u32, u32)> = self
            .triangles
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .map(|(a, b)| (a.min(b), a.max(b)))
            .collect();
        e.sort_unstable();
        e.dedup();
        e
    }

    /// The quality figures.
    pub fn metrics(&self) -> Metrics {
        let n = self.points.len();
        let edges = self.edges();
        let mut degree = vec![0usize; n];
        let mut ratios = Vec::with_capacity(edges.len());
        for &(a, b) in &edges {
            degree[a as usize] += 1;
            degree[b as usize] += 1;
            let h = 0.5 * (self.diameter[a as usize] + self.diameter[b as usize]);
            ratios.push(self.points[a as usize].distance(self.points[b as usize]) / h);
        }
        let mut valence = vec![0usize; 13];
        let mut interior = 0usize;
        for i in 0..n {
            if !self.boundary[i] {
                interior += 1;
                valence[degree[i].min(12)] += 1;
            }
        }
        let mut min_angle = f64::INFINITY;
        let (mut sum_min, mut good, mut sum_ratio) = (0.0, 0usize, 0.0);
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.points[i as usize]);
            let m = angle(a, b, c)
                .min(angle(b, c, a))
                .min(angle(c, a, b))
                .to_degrees();
            min_angle = min_angle.min(m);
            sum_min += m;
            if m >= 50.0 {
                good += 1;
            }
            let (la, lb, lc) = (b.distance(c), c.distance(a), a.distance(b));
            let area = 0.5 * (b - a).cross(c - a).length();
            let r_in = 2.0 * area / (la + lb + lc);
            let r_out = la * lb * lc / (4.0 * area).max(1e-300);
            sum_ratio += 2.0 * r_in / r_out;
        }
        let nt = self.triangles.len().max(1) as f64;
        let mean = ratios.iter().sum::<f64>() / ratios.len().max(1) as f64;
        let var =
            ratios.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / ratios.len().max(1) as f64;
        Metrics {
            bubbles: n,
            triangles: self.triangles.len(),
            valence6_percent: 100.0 * valence[6] as f64 / interior.max(1) as f64,
            valence,
            min_angle_deg: min_angle,
            mean_min_angle_deg: sum_min / nt,
            min_angle_50_percent: 100.0 * good as f64 / nt,
            mean_radius_ratio: sum_ratio / nt,
            edge_over_h_mean: mean,
            edge_over_h_cv: var.sqrt() / mean.max(1e-300),
        }
    }

    /// A triangulation made elsewhere (a peer mesher's), its boundary the points on
    /// edges only one triangle uses, each point's spacing by `diameter`.
    pub fn from_mesh(
        points: Vec<DVec3>,
        triangles: Vec<[u32; 3]>,
        diameter: impl Fn(DVec3) -> f64,
    ) -> Self {
        let mut uses: HashMap<(u32, u32), u32> = HashMap::default();
        for t in &triangles {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *uses.entry((a.min(b), a.max(b))).or_default() += 1;
            }
        }
        let mut boundary = vec![false; points.len()];
        for (&(a, b), &n) in &uses {
            if n == 1 {
                boundary[a as usize] = true;
                boundary[b as usize] = true;
            }
        }
        Self {
            diameter: points.iter().map(|&p| diameter(p)).collect(),
            points,
            triangles,
            boundary,
        }
    }

    /// Reads a Wavefront OBJ's vertices and triangles.
    pub fn read_obj(text: &str) -> Option<(Vec<DVec3>, Vec<[u32; 3]>)> {
        let (mut v, mut f) = (Vec::new(), Vec::new());
        for line in text.lines() {
            let mut it = line.split_whitespace();
            match it.next() {
                Some("v") => {
                    let c: Vec<f64> = it.take(3).filter_map(|x| x.parse().ok()).collect();
                    if c.len() != 3 {
                        return None;
                    }
                    v.push(DVec3::new(c[0], c[1], c[2]));
                }
                Some("f") => {
                    let c: Vec<u32> = it
                        .take(3)
                        .filter_map(|x| x.split('/').next()?.parse::<u32>().ok())
                        .collect();
                    if c.len() != 3 || c.iter().any(|&i| i == 0 || i as usize > v.len()) {
                        return None;
                    }
                    f.push([c[0] - 1, c[1] - 1, c[2] - 1]);
                }
                _ => {}
            }
        }
        Some((v, f))
    }

    /// The drawing both pictures share, seen from +z (the face's normal side) and
    /// `across` units wide with a 10-unit border: its height, the triangles facing the
    /// viewer, and the interior points of valence other than 6 with whether each is
    /// under-connected (a 5).
    fn picture(&self, across: f64) -> Picture {
        let (lo, hi) = self
            .points
            .iter()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(l, h), p| {
                (l.min(p.truncate()), h.max(p.truncate()))
            });
        let size = (hi - lo).max(DVec2::splat(1e-9));
        let scale = (across - 20.0) / size.max_element();
        let at = |p: DVec3| {
            let q = (p.truncate() - lo) * scale;
            DVec2::new(q.x + 10.0, size.y * scale - q.y + 10.0)
        };
        let mut facing = vec![false; self.points.len()];
        let mut front = Vec::new();
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.points[i as usize]);
            // Only the side facing +z, for a closed surface.
            if (b - a).cross(c - a).z > 0.0 {
                for &i in t {
                    facing[i as usize] = true;
                }
                front.push([a, b, c].map(at));
            }
        }
        let mut degree = vec![0usize; self.points.len()];
        for (a, b) in self.edges() {
            degree[a as usize] += 1;
            degree[b as usize] += 1;
        }
        let defects = (0..self.points.len())
            .filter(|&i| !self.boundary[i] && facing[i] && degree[i] != 6)
            .map(|i| (at(self.points[i]), degree[i] < 6))
            .collect();
        Picture {
            width: size.x * scale + 20.0,
            height: size.y * scale + 20.0,
            front,
            defects,
        }
    }

    /// The triangulation drawn from the face's normal side (+z), its interior points of
    /// valence 5 (red) and 7 (blue) marked, as SVG.
    pub fn svg(&self) -> String {
        let pic = self.picture(820.0);
        let mut s = crate::units::svg::document(pic.width, pic.height);
        s.push_str("<g fill=\"none\" stroke=\"#555\" stroke-width=\"0.4\">\n");
        for [a, b, c] in &pic.front {
            s.push_str(&format!(
                "<path d=\"M{:.2} {:.2}L{:.2} {:.2}L{:.2} {:.2}Z\"/>\n",
                a.x, a.y, b.x, b.y, c.x, c.y
            ));
        }
        s.push_str("</g>\n");
        for (q, five) in &pic.defects {
            let colour = if *five { "#c0392b" } else { "#2471a3" };
            s.push_str(&format!(
                "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"2.2\" fill=\"{colour}\"/>\n",
                q.x, q.y
            ));
        }
        s.push_str("</svg>\n");
        s
    }

    /// The triangulation drawn as [`Triangulation::svg`] draws it, as a PNG `width` pixels
    /// wide.
    pub fn png(&self, width: u32) -> Result<Vec<u8>, String> {
        use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Stroke, Transform};
        let pic = self.picture(width as f64);
        let mut pix = Pixmap::new(width, pic.height.ceil() as u32).ok_or("a picture of no size")?;
        pix.fill(Color::WHITE);
        let mut pb = PathBuilder::new();
        for [a, b, c] in &pic.front {
            pb.move_to(a.x as f32, a.y as f32);
            pb.line_to(b.x as f32, b.y as f32);
            pb.line_to(c.x as f32, c.y as f32);
            pb.close();
        }
        let mut paint = Paint::default();
        paint.set_color_rgba8(85, 85, 85, 255);
        paint.anti_alias = true;
        if let Some(path) = pb.finish() {
            let stroke = Stroke {
                width: 0.6,
                ..Stroke::default()
            };
            pix.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
        }
        for (q, five) in &pic.defects {
            if let Some(dot) = PathBuilder::from_circle(q.x as f32, q.y as f32, 2.5) {
                if *five {
                    paint.set_color_rgba8(192, 57, 43, 255);
                } else {
                    paint.set_color_rgba8(36, 113, 163, 255);
                }
                pix.fill_path(&dot, &paint, FillRule::Winding, Transform::identity(), None);
            }
        }
        pix.encode_png().map_err(|e| e.to_string())
    }

    /// The triangulation as a Wavefront OBJ.
    pub fn obj(&self) -> String {
        let mut s = String::from("# alankar pack: bubble centres, Delaunay triangulated\n");
        for p in &self.points {
            s.push_str(&format!("v {} {} {}\n", p.x, p.y, p.z));
        }
        for t in &self.triangles {
            s.push_str(&format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1));
        }
        s
    }
}

/// Triangulates the bubbles' centres on `domain`'s face.
pub fn triangulate(domain: &Domain, bubbles: &[Bubble]) -> Triangulation {
    let face = domain.face.as_ref();
    if face.closes_at_chart_ends() {
        return triangulate_sphere(bubbles, face);
    }
    let (lo, hi) = face.chart_box();
    let (px, py) = face.periods();
    let periodic = px.is_some() || py.is_some();
    // Across a seam the triangles kept come from two copies of the points (those whose
    // centroid falls in the period): the copies must be triangulated alike. A regular
    // packing is full of cocircular quads, whose diagonal the two copies (shifted by a
    // rounded period) may choose differently, leaving a hole and an overlap at the seam;
    // a fixed tiny offset of each face point, the same in every copy, decides every tie
    // the same way (the flips in 3D that follow make the mesh Delaunay again).
    let tie = if periodic {
        let span = hi - lo;
        1e-7 * (span.x * span.y / bubbles.len().max(1) as f64).sqrt()
    } else {
        0.0
    };
    let mut rng = super::Rng::new(0x5EA7);
    let chart: Vec<DVec2> = bubbles
        .iter()
        .map(|b| {
            let jitter = DVec2::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5);
            // Face bubbles only: a boundary row stays straight in the chart (jittered it
            // would close slivers along the rim).
            let tie = if b.entity == Entity::Face { tie } else { 0.0 };
            face.to_chart(b.state) + tie * jitter
        })
        .collect();
    let hmax = bubbles.iter().map(|b| b.diameter).fold(0.0, f64::max);
    let margin = 4.0 * hmax;
    // Copies across periodic seams, each remembering its original.
    let mut pts: Vec<(DVec2, u32)> = chart
        .iter()
        .enumerate()
        .map(|(i, &c)| (c, i as u32))
        .collect();
    let shifts_x: Vec<f64> = px.map_or(vec![0.0], |p| vec![0.0, -p, p]);
    let shifts_y: Vec<f64> = py.map_or(vec![0.0], |p| vec![0.0, -p, p]);
    for (i, &c) in chart.iter().enumerate() {
        for &sx in &shifts_x {
            for &sy in &shifts_y {
                if sx == 0.0 && sy == 0.0 {
                    continue;
                }
                let q = c + DVec2::new(sx, sy);
                if q.x > lo.x - margin
                    && q.x < hi.x + margin
                    && q.y > lo.y - margin
                    && q.y < hi.y + margin
                {
                    pts.push((q, i as u32));
                }
            }
        }
    }
    let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::new();
    let mut handle_of = Vec::with_capacity(pts.len());
    let mut original = Vec::with_capacity(pts.len());
    for (q, i) in &pts {
        match cdt.insert(Point2::new(q.x, q.y)) {
            Ok(h) => {
                if h.index() == original.len() {
                    original.push(*i);
                }
                handle_of.push(Some(h));
            }
            Err(_) => handle_of.push(None),
        }
    }
    // Boundary chains as constraints (a domain without seams: a disk, a square, an
    // outline), so no triangle crosses the boundary.
    if !periodic {
        constrain_boundary(&mut cdt, domain, bubbles, &handle_of);
    }
    let inside_box = |c: DVec2| {
        px.is_none_or(|p| c.x >= lo.x && c.x < lo.x + p)
            && py.is_none_or(|p| c.y >= lo.y && c.y < lo.y + p)
    };
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut seen = crate::hash::HashSet::default();
    for f in cdt.inner_faces() {
        let v = f.vertices();
        let cs = v.map(|h| {
            let p = h.position();
            DVec2::new(p.x, p.y)
        });
        let centroid = (cs[0] + cs[1] + cs[2]) / 3.0;
        if !inside_box(centroid) || face.chart_to_state(centroid).is_none() {
            continue;
        }
        let t = v.map(|h| original[h.fix().index()]);
        if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
            continue;
        }
        let mut key = t;
        key.sort_unstable();
        if seen.insert(key) {
            triangles.push(t);
        }
    }
    finish(triangles, bubbles, face, false)
}

/// Each of `domain`'s edges, its bubbles chained end to end (from vertex to vertex, or
/// round a closed edge), as constraints of `cdt` (`handle_of` each bubble's vertex).
fn constrain_boundary(
    cdt: &mut ConstrainedDelaunayTriangulation<Point2<f64>>,
    domain: &Domain,
    bubbles: &[Bubble],
    handle_of: &[Option<FixedVertexHandle>],
) {
    let mut k = domain.vertices.len();
    for (e, edge) in domain.edges.iter().enumerate() {
        let start = k;
        while k < bubbles.len() && bubbles[k].entity == Entity::Edge(e) {
            k += 1;
        }
        let mut chain: Vec<usize> = (start..k).collect();
        if let Some((a, b)) = edge.ends {
            chain.insert(0, a);
            chain.push(b);
        } else if let Some(&first) = chain.first() {
            chain.push(first);
        }
        for w in chain.windows(2) {
            if let (Some(a), Some(b)) = (handle_of[w[0]], handle_of[w[1]]) {
                if a != b && cdt.can_add_constraint(a, b) {
                    cdt.add_constraint(a, b);
                }
            }
        }
    }
}

/// Wound with the face's normal (a chart may mirror it), the hole round the sphere's
/// projection centre fanned shut when `cap`, flipped Delaunay in 3D.
fn finish(
    mut triangles: Vec<[u32; 3]>,
    bubbles: &[Bubble],
    face: &dyn super::Face,
    cap: bool,
) -> Triangulation {
    let points: Vec<DVec3> = bubbles.iter().map(|b| b.point).collect();
    for t in &mut triangles {
        let [a, b, c] = t.map(|i| points[i as usize]);
        let n = face.normal(bubbles[t[0] as usize].state);
        if (b - a).cross(c - a).dot(n) < 0.0 {
            t.swap(1, 2);
        }
    }
    if cap {
        cap_holes(&mut triangles);
    }
    flip_to_delaunay(&mut triangles, &points);
    Triangulation {
        points,
        triangles,
        boundary: bubbles.iter().map(|b| b.entity != Entity::Face).collect(),
        diameter: bubbles.iter().map(|b| b.diameter).collect(),
    }
}

/// The sphere: its centres projected stereographically from a direction no bubble sits
/// on (circles stay circles, so the plane's Delaunay triangulation is the sphere's), the
/// one hole round that direction fanned shut, then flipped Delaunay in 3D.
fn triangulate_sphere(bubbles: &[Bubble], face: &dyn super::Face) -> Triangulation {
    let points: Vec<DVec3> = bubbles.iter().map(|b| b.point).collect();
    let centre = points.iter().fold(DVec3::ZERO, |a, p| a + *p) / points.len().max(1) as f64;
    let radius =
        points.iter().map(|p| p.distance(centre)).sum::<f64>() / points.len().max(1) as f64;
    // The direction farthest from every centre among a few candidates.
    let pole = [
        DVec3::new(0.1234, 0.5678, 0.8139),
        DVec3::new(-0.6, 0.3, -0.742),
        DVec3::new(0.7, -0.7, 0.141),
    ]
    .iter()
    .map(|d| d.normalize())
    .max_by(|a, b| {
        let near = |d: &DVec3| {
            points
                .iter()
                .map(|p| ((*p - centre) / radius).distance(*d))
                .fold(f64::INFINITY, f64::min)
        };
        near(a).total_cmp(&near(b))
    })
    .unwrap_or(DVec3::Z);
    let e1 = pole.any_orthonormal_vector();
    let e2 = pole.cross(e1);
    let mut dt = spade::DelaunayTriangulation::<Point2<f64>>::new();
    let mut original = Vec::new();
    for (i, p) in points.iter().enumerate() {
        let q = (*p - centre) / radius;
        let (x, y, z) = (q.dot(e1), q.dot(e2), q.dot(pole));
        let s = 1.0 / (1.0 - z).max(1e-12);
        if let Ok(h) = dt.insert(Point2::new(x * s, y * s)) {
            if h.index() == original.len() {
                original.push(i as u32);
            }
        }
    }
    let triangles: Vec<[u32; 3]> = dt
        .inner_faces()
        .map(|f| f.vertices().map(|v| original[v.fix().index()]))
        .collect();
    finish(triangles, bubbles, face, true)
}

/// Closes each loop of boundary edges (the hole round the sphere's projection centre)
/// with a fan from its first vertex; the flips then make it Delaunay.
fn cap_holes(triangles: &mut Vec<[u32; 3]>) {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::default();
    for t in triangles.iter() {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            *directed.entry((a, b)).or_default() += 1;
        }
    }
    // Boundary edges run a → b with no b → a; the hole's loop runs b → a.
    let mut next: HashMap<u32, u32> = HashMap::default();
    for &(a, b) in directed.keys() {
        if !directed.contains_key(&(b, a)) {
            next.insert(b, a);
        }
    }
    let mut done = crate::hash::HashSet::default();
    let mut starts: Vec<u32> = next.keys().copied().collect();
    starts.sort_unstable();
    for start in starts {
        if done.contains(&start) {
            continue;
        }
        let mut ring = vec![start];
        done.insert(start);
        let mut at = start;
        while let Some(&n) = next.get(&at) {
            if n == start || ring.len() > next.len() {
                break;
            }
            ring.push(n);
            done.insert(n);
            at = n;
        }
        for k in 1..ring.len().saturating_sub(1) {
            triangles.push([ring[0], ring[k], ring[k + 1]]);
        }
    }
}

/// Flips interior edges until each is Delaunay in 3D: the angles opposite it in its two
/// triangles sum to at most π. Lawson's algorithm: a stack of edges to check, each flip
/// pushing the four edges round it (a flip that would fold or duplicate an edge is
/// skipped).
fn flip_to_delaunay(triangles: &mut [[u32; 3]], points: &[DVec3]) {
    let key = |a: u32, b: u32| (a.min(b), a.max(b));
    let mut by_edge: HashMap<(u32, u32), [u32; 2]> =
        HashMap::with_capacity_and_hasher(triangles.len() * 2, Default::default());
    // Edges in more than two triangles (where a cap or a seam met badly) are never flipped.
    let mut crowded = crate::hash::HashSet::default();
    for (k, t) in triangles.iter().enumerate() {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            let e = by_edge.entry(key(a, b)).or_insert([u32::MAX; 2]);
            if e[0] == u32::MAX {
                e[0] = k as u32;
            } else if e[1] == u32::MAX {
                e[1] = k as u32;
            } else {
                crowded.insert(key(a, b));
            }
        }
    }
    // In a fixed order, so a packing is the same every run.
    let mut stack: Vec<(u32, u32)> = by_edge.keys().copied().collect();
    stack.sort_unstable_by(|a, b| b.cmp(a));
    let third = |t: [u32; 3], from: u32, to: u32| -> Option<u32> {
        (0..3).find_map(|k| (t[k] == from && t[(k + 1) % 3] == to).then_some(t[(k + 2) % 3]))
    };
    let mut budget = 50 * triangles.len() + 1000;
    while let Some((a, b)) = stack.pop() {
        budget -= 1;
        if budget == 0 {
            return;
        }
        let Some(&[t1, t2]) = by_edge.get(&(a, b)) else {
            continue;
        };
        if t2 == u32::MAX || crowded.contains(&(a, b)) {
            continue;
        }
        let (t1, t2) = (t1 as usize, t2 as usize);
        let (p, q, c) = match third(triangles[t1], a, b) {
            Some(c) => (a, b, c),
            None => match third(triangles[t1], b, a) {
                Some(c) => (b, a, c),
                None => continue,
            },
        };
        let Some(d) = third(triangles[t2], q, p) else {
            continue;
        };
        if c == d || by_edge.contains_key(&key(c, d)) {
            continue;
        }
        // Every edge round the quad must be an ordinary one (two triangles at most).
        if [key(p, d), key(d, q), key(q, c), key(c, p)]
            .iter()
            .any(|e| crowded.contains(e))
        {
            continue;
        }
        let [pp, qp, cp, dp] = [p, q, c, d].map(|i| points[i as usize]);
        if angle(cp, pp, qp) + angle(dp, qp, pp) <= std::f64::consts::PI + 1e-12 {
            continue;
        }
        // The new triangles must keep the old ones' side (no fold).
        let n_old = (qp - pp).cross(cp - pp) + (pp - qp).cross(dp - qp);
        let (n1, n2) = ((dp - pp).cross(cp - pp), (qp - dp).cross(cp - dp));
        if n1.dot(n_old) <= 0.0 || n2.dot(n_old) <= 0.0 {
            continue;
        }
        triangles[t1] = [p, d, c];
        triangles[t2] = [d, q, c];
        by_edge.remove(&key(p, q));
        by_edge.insert(key(c, d), [t1 as u32, t2 as u32]);
        // p–d moved from t2 to t1; q–c from t1 to t2.
        let mut swap = |e: (u32, u32), from: usize, to: usize| {
            if let Some(v) = by_edge.get_mut(&e) {
                for x in v.iter_mut() {
                    if *x == from as u32 {
                        *x = to as u32;
                    }
                }
            }
        };
        swap(key(p, d), t2, t1);
        swap(key(q, c), t1, t2);
        for e in [key(p, d), key(d, q), key(q, c), key(c, p)] {
            stack.push(e);
        }
    }
}
