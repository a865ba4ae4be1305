//! The bodies stage: what each placed element that is not an outline on the sheet
//! becomes in 3D, at its place on the face (its point S(u,v), its normal N(u,v)), and how
//! it meets the piece. Reliefs are the sheet stage's; a bead is a ball sunk into the face
//! by its seat, joined to the metal after every cut (granulation is soldered onto the
//! finished sheet, so a piercing beside it never bites into it). Where the face
//! construction builds the piece, a bead is built on the face instead
//! ([`bead_on_face`]: the ring where it meets the face, and its ball).
//!
//! Uses [`crate::layout`] (the placed elements), [`crate::element`], [`crate::surface`]
//! and `solid` (meshes).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::{DVec2, DVec3};

use crate::element::{Bead, Element};
use crate::geom::Tolerance;
use crate::layout::Put;
use crate::mesh::Mesh;
use crate::surface::{SheetChart, Surface};

/// How a body meets the piece.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Joins {
    /// It is metal, joined to the piece once the piece's own cuts are made (a bead, a
    /// stone's setting).
    Metal,
    /// It is cut from the piece and every setting, last (a stone's seat, its light hole).
    Cut,
    /// It is a body apart, never joined (a stone).
    Apart,
}

/// One element's body, placed.
#[derive(Clone, Debug)]
pub(crate) struct Body {
    /// The closed, outward mesh.
    pub mesh: Mesh,
    /// How it meets the piece.
    pub joins: Joins,
    /// A stone's: what it is and where it stands.
    pub stone: Option<StonePlace>,
}

/// Where a stone stands.
#[derive(Clone, Debug)]
pub(crate) struct StonePlace {
    /// The stone and its setting.
    pub set: std::sync::Arc<crate::stone::Set>,
    /// Its girdle's middle, mm.
    pub centre: DVec3,
    /// The pattern that placed it.
    pub pattern: usize,
    /// Its size over its own (a bubble's stone is sized to its bubble).
    pub scale: f64,
    /// Its crown's way: the face's normal under it.
    pub up: DVec3,
}

/// The bodies of `puts` (elements the sheet stage does not draw) on `surface`, faceted to
/// `tol`; a cut through the piece (a light hole, an enamel recess) reaching `through_mm`
/// under the face, past its back everywhere.
pub(crate) fn of(
    puts: &[Put],
    surface: &dyn Surface,
    through_mm: f64,
    tol: Tolerance,
) -> Result<Vec<Body>, crate::stone::StoneError> {
    let chart = SheetChart::of(surface);
    let mut out = Vec::new();
    let mut cuts = Cuts::new();
    for put in puts {
        match &put.element {
            Element::Relief(_) => {}
            Element::Bead(b) => out.push(Body {
                mesh: bead(b, put, surface, chart, tol),
                joins: Joins::Metal,
                stone: None,
            }),
            Element::Stone(s) => {
                let on = (surface, chart, through_mm, tol);
                out.extend(stone(s, put, on, &mut cuts)?)
            }
            Element::Wire(w) => out.push(Body {
                mesh: wire(w, put, surface, chart, tol),
                joins: Joins::Metal,
                stone: None,
            }),
        }
    }
    out.extend(pave_beads(puts, surface, chart, tol));
    out.extend(channel_rails(puts, surface, chart, tol));
    Ok(out)
}

/// The beads holding each pavé of `puts` (its pattern's stones set `pave`), shared by
/// the stones round each gap ([`crate::stone::pave::beads`]): each a ball half sunk into
/// the face, metal joined to the piece, the stones' seats cut from it where it reaches
/// over their crowns.
fn pave_beads(puts: &[Put], surface: &dyn Surface, chart: SheetChart, tol: Tolerance) -> Vec<Body> {
    use crate::stone::pave::{beads, Seat};
    let period = surface.domain().periodic_u.then_some(chart.mm_per_u);
    let mut by_pattern: std::collections::BTreeMap<usize, Vec<Seat>> = Default::default();
    for put in puts {
        if let Element::Stone(s) = &put.element {
            if s.setting.kind == crate::stone::Kind::Pave {
                by_pattern.entry(put.pattern).or_default().push(Seat {
                    at: put.at,
                    radius: 0.5 * s.stone.width_mm.max(s.stone.length_mm) * put.scale,
                });
            }
        }
    }
    by_pattern
        .values()
        .flat_map(|seats| beads(seats, period))
        .map(|b| {
            let uv = chart.to_uv(b.at);
            let (p, n) = (surface.point(uv), surface.normal(uv));
            let e1 = n.any_orthonormal_vector();
            Body {
                mesh: raised_bead(p, [e1, n.cross(e1), n], b.radius, tol),
                joins: Joins::Metal,
                stone: None,
            }
        })
        .collect()
}

/// The frame of an element standing at `put` on the face: its point, and its right, up
/// and outward normal (its up the sheet's +y turned by its angle, laid on the face).
fn frame(put: &Put, surface: &dyn Surface, chart: SheetChart) -> (DVec3, [DVec3; 3]) {
    let uv = chart.to_uv(put.at);
    let (p, n) = (surface.point(uv), surface.normal(uv));
    let step = 0.01;
    let ahead =
        surface.point(chart.to_uv(put.at + step * DVec2::from_angle(put.angle + FRAC_PI_2)));
    let d = ahead - p;
    let up = (d - d.dot(n) * n)
        .try_normalize()
        .unwrap_or_else(|| n.any_orthonormal_vector());
    (p, [up.cross(n), up, n])
}

/// A stone in its setting at `put`: its collar (metal), its seat and light hole (cut)
/// and the stone (apart), the collar reaching down into the face wherever it curves
/// away under it, the light hole `through_mm` down, through the piece.
fn stone(
    s: &std::sync::Arc<crate::stone::Set>,
    put: &Put,
    (surface, chart, through_mm, tol): (&dyn Surface, SheetChart, f64, Tolerance),
    cuts: &mut Cuts,
) -> Result<Vec<Body>, crate::stone::StoneError> {
    let (p, [ex, ey, n]) = frame(put, surface, chart);
    let sink = sink_of(s, put, (surface, chart), (p, n));
    let through = through_mm / put.scale + 0.5;
    let made = s.bodies(sink, through, tol)?;
    let cut = cuts
        .entry((std::sync::Arc::as_ptr(s) as usize, through.to_bits()))
        .or_insert_with(|| one_cut(made.cut))
        .clone();
    let face = s.face_z();
    let place = |mut m: Mesh| {
        for v in &mut m.vertices {
            let q = *v * put.scale;
            *v = p + q.x * ex + q.y * ey + (q.z - face * put.scale) * n;
        }
        m
    };
    let centre = p - face * put.scale * n;
    let mut out = vec![Body {
        mesh: place(made.stone),
        joins: Joins::Apart,
        stone: Some(StonePlace {
            set: s.clone(),
            centre,
            pattern: put.pattern,
            scale: put.scale,
            up: n,
        }),
    }];
    out.extend(made.metal.into_iter().map(|m| Body {
        mesh: place(m),
        joins: Joins::Metal,
        stone: None,
    }));
    out.extend(cut.into_iter().map(|m| Body {
        mesh: place(m),
        joins: Joins::Cut,
        stone: None,
    }));
    Ok(out)
}

/// How far a setting at `put` (at `p`, normal `n`) reaches down under the face in its
/// stone's frame: as far as the face falls away under the collar's edge, below the plane
/// at its centre, and 0.1 mm more.
fn sink_of(
    s: &crate::stone::Set,
    put: &Put,
    (surface, chart): (&dyn Surface, SheetChart),
    (p, n): (DVec3, DVec3),
) -> f64 {
    let reach = s.reach_mm() * put.scale;
    let fall = (0..32)
        .map(|k| {
            let d = reach * DVec2::from_angle(TAU * k as f64 / 32.0);
            (surface.point(chart.to_uv(put.at + d)) - p).dot(n)
        })
        .fold(0.0f64, f64::min);
    (-fall + 0.1) / put.scale
}

/// A channel's stone on the face, for its rails.
struct InChannel {
    pattern: usize,
    centre: DVec3,
    size: f64,
    /// Along its row, across it, and its normal.
    along: DVec3,
    normal: DVec3,
    /// Each rail's section at the stone's middle (+across, −across), and how far the
    /// stone reaches along the row from its middle.
    sections: [[DVec3; 4]; 2],
    reach: f64,
}

/// The rails of each channel among `puts`: two along each row (towards each stone's
/// nearest neighbour, or along its width alone), their inner faces a lip in over the
/// girdles, from under the face (as a collar reaches) to a third of the crown over the
/// girdle, running from each stone's middle to the next's along the row, so the row is
/// one channel, and on to the end of a stone with no neighbour beyond it.
fn channel_rails(
    puts: &[Put],
    surface: &dyn Surface,
    chart: SheetChart,
    tol: Tolerance,
) -> Vec<Body> {
    let channel: Vec<&Put> = puts
        .iter()
        .filter(|p| matches!(&p.element, Element::Stone(s) if s.setting.kind == crate::stone::Kind::Channel))
        .collect();
    let placed: Vec<(DVec3, [DVec3; 3])> =
        channel.iter().map(|p| frame(p, surface, chart)).collect();
    let mut stones = Vec::new();
    for (i, put) in channel.iter().enumerate() {
        let Element::Stone(s) = &put.element else {
            continue;
        };
        let (p, [ex, ey, n]) = placed[i];
        // Its row: towards its nearest neighbour of the pattern, in the face's plane.
        let nearest = placed
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != i && channel[j].pattern == put.pattern)
            .map(|(_, q)| q.0 - p)
            .min_by(|a, b| a.length().total_cmp(&b.length()));
        let along = nearest
            .map(|d| d - d.dot(n) * n)
            .and_then(|d| d.try_normalize())
            .unwrap_or(ex);
        let across = n.cross(along);
        let girdle = s.stone.girdle(tol);
        let extent = |dir: DVec3| {
            girdle
                .iter()
                .map(|g| put.scale * (g.x * ex + g.y * ey).dot(dir))
                .fold(0.0f64, f64::max)
        };
        let sink = sink_of(s, put, (surface, chart), (p, n));
        let face = s.face_z();
        let (zb, zt) = (face - sink, 0.5 * s.stone.girdle_mm() + s.setting.over_mm);
        let at = |y: f64, z: f64| p + y * across + put.scale * (z - face) * n;
        let inner = extent(across) - crate::stone::Setting::lip_mm(&s.stone) * put.scale;
        let outer = inner + s.setting.wall_mm * put.scale;
        let side = |a: f64, b: f64| [at(a, zb), at(b, zb), at(b, zt), at(a, zt)];
        stones.push(InChannel {
            pattern: put.pattern,
            centre: p,
            size: s.stone.width_mm.max(s.stone.length_mm) * put.scale,
            along,
            normal: n,
            sections: [side(inner, outer), side(-outer, -inner)],
            reach: extent(along).max(extent(-along)),
        });
    }
    let mut out = Vec::new();
    let mut push = |mesh: Mesh| {
        out.push(Body {
            mesh,
            joins: Joins::Metal,
            stone: None,
        })
    };
    // Each pair along a row: the rails bridged middle to middle.
    let mut ends = vec![[false; 2]; stones.len()];
    for (i, a) in stones.iter().enumerate() {
        for (j, b) in stones.iter().enumerate().skip(i + 1) {
            let d = b.centre - a.centre;
            let flat = d - d.dot(a.normal) * a.normal;
            let ahead = flat.dot(a.along);
            if a.pattern != b.pattern
                || d.length() > 0.75 * (a.size + b.size)
                || ahead.abs() < 0.9 * flat.length()
            {
                continue;
            }
            ends[i][usize::from(ahead < 0.0)] = true;
            ends[j][usize::from(d.dot(b.along) > 0.0)] = true;
            for sa in &a.sections {
                let sb = b
                    .sections
                    .iter()
                    .min_by(|x, y| x[0].distance(sa[0]).total_cmp(&y[0].distance(sa[0])));
                if let Some(sb) = sb {
                    // Corner to corner: each of this section's to the nearest of that's.
                    let matched = sa.map(|q| {
                        *sb.iter()
                            .min_by(|x, y| x.distance(q).total_cmp(&y.distance(q)))
                            .unwrap_or(&q)
                    });
                    // A little past each middle, so the blocks meeting there overlap
                    // rather than touch face to face.
                    let u = d.normalize() * 0.05 * a.size;
                    push(block(&sa.map(|q| q - u), &matched.map(|q| q + u)));
                }
            }
        }
    }
    // Where a stone has no neighbour ahead (or behind), its rails run on to its end.
    for (a, met) in stones.iter().zip(&ends) {
        for (k, way) in [1.0, -1.0].into_iter().enumerate() {
            if !met[k] {
                for sec in &a.sections {
                    let end = sec.map(|q| q + way * a.reach * a.along);
                    push(block(sec, &end));
                }
            }
        }
    }
    out
}

/// The closed block between two quads (each a section's corners in turn, alike), turned
/// outward.
fn block(a: &[DVec3; 4], b: &[DVec3; 4]) -> Mesh {
    let mut m = Mesh::default();
    m.vertices.extend_from_slice(a);
    m.vertices.extend_from_slice(b);
    m.triangles
        .extend([[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7]]);
    for k in 0..4u32 {
        let j = (k + 1) % 4;
        m.triangles.push([k, j, 4 + j]);
        m.triangles.push([k, 4 + j, 4 + k]);
    }
    if m.volume() < 0.0 {
        for t in &mut m.triangles {
            t.swap(1, 2);
        }
    }
    m
}

/// Each set's cuts in its stone's frame, made one solid ([`one_cut`]) once for every
/// stone of that set and depth: by the set's address and the light hole's depth's bits.
type Cuts = std::collections::HashMap<(usize, u64), Vec<Mesh>>;

/// A stone's cuts (its seat, its opening, its light hole) as one solid, so the kernel
/// unions each stone's once, not once a stone; as they were if the kernel fails them.
fn one_cut(cut: Vec<Mesh>) -> Vec<Mesh> {
    use crate::solid::Kernel;
    let one = cut
        .iter()
        .map(|m| Kernel::import(m, "a stone's seat"))
        .collect::<Result<Vec<_>, _>>()
        .and_then(Kernel::union_all);
    match one {
        Ok(Some(k)) => vec![k.mesh()],
        _ => cut,
    }
}

/// A bead at its place: its centre on the normal through the face point, as far above
/// the face as its seat leaves it.
fn bead(b: &Bead, put: &Put, surface: &dyn Surface, chart: SheetChart, tol: Tolerance) -> Mesh {
    let uv = chart.to_uv(put.at);
    let (p, n) = (surface.point(uv), surface.normal(uv));
    let radius = 0.5 * b.diameter_mm * put.scale;
    let centre = p + b.centre_mm() * put.scale * n;
    let e1 = n.any_orthonormal_vector();
    sphere(centre, [e1, n.cross(e1), n], radius, tol)
}

/// A wire at its place, swept on the face along its line taken onto the sheet
/// ([`wire_to_sheet`]).
fn wire(
    w: &crate::wire::Wire,
    put: &Put,
    surface: &dyn Surface,
    chart: SheetChart,
    tol: Tolerance,
) -> Mesh {
    w.sweep(&wire_on_face(w, put, surface, chart), tol)
}

/// Where a point of wire `w`'s line at `put` lands on the face ([`wire_to_sheet`]): its
/// point and outward normal there.
fn wire_on_face<'a>(
    w: &crate::wire::Wire,
    put: &Put,
    surface: &'a dyn Surface,
    chart: SheetChart,
) -> impl Fn(DVec2) -> (DVec3, DVec3) + 'a {
    let to_sheet = wire_to_sheet(w, put, surface, chart);
    move |q: DVec2| {
        let uv = chart.to_uv(to_sheet(q));
        (surface.point(uv), surface.normal(uv))
    }
}

/// The ball of bead `put` (of a [`Element::Bead`]; an empty mesh for any other).
pub(crate) fn bead_mesh(
    put: &Put,
    surface: &dyn Surface,
    chart: SheetChart,
    tol: Tolerance,
) -> Mesh {
    match &put.element {
        Element::Bead(b) => bead(b, put, surface, chart, tol),
        _ => Mesh::default(),
    }
}

/// A wire at its place to stand on the face ([`crate::solid::stand`]): its sweep, with
/// the sheet point of the station each vertex was made at (a guess of where it lies on
/// the sheet); `None` for any other element.
pub(crate) fn wire_to_stand(
    put: &Put,
    surface: &dyn Surface,
    chart: SheetChart,
    tol: Tolerance,
) -> Option<(Mesh, Vec<DVec2>)> {
    let Element::Wire(w) = &put.element else {
        return None;
    };
    let (body, station) = w.sweep_stations(&wire_on_face(w, put, surface, chart), tol);
    let to_sheet = wire_to_sheet(w, put, surface, chart);
    let guess: Vec<DVec2> = station
        .iter()
        .map(|&i| to_sheet(w.line[i as usize]))
        .collect();
    Some((body, guess))
}

/// Where a point of wire `w`'s line at `put` lands on the sheet: as it is, for a wire
/// along a whole curve; about the place, turned and sized as the layout put it (true size
/// by the surface's stretch there), for a figure.
pub(crate) fn wire_to_sheet(
    w: &crate::wire::Wire,
    put: &Put,
    surface: &dyn Surface,
    chart: SheetChart,
) -> impl Fn(DVec2) -> DVec2 {
    let stretch = chart.stretch(surface, put.at);
    let turn = DVec2::from_angle(put.angle);
    let (along, at, scale, mirror) = (w.along, put.at, put.scale, put.mirror);
    move |q: DVec2| {
        if along {
            return q;
        }
        let q = if mirror { DVec2::new(-q.x, q.y) } else { q };
        at + stretch * scale * turn.rotate(q)
    }
}

/// A bead a setter raises from the metal, centred at `centre` on the face (its normal
/// `frame[2]`): the ball of `radius` above a flat foot half its radius under the face,
/// faceted to `tol` (the part under the foot is metal already, and it is cut to its
/// stones' crowns: no granule's exact volume to keep).
fn raised_bead(centre: DVec3, frame: [DVec3; 3], radius: f64, tol: Tolerance) -> Mesh {
    let foot = 2.0 * PI / 3.0;
    let m = tol.arc_segments(radius, foot).max(3);
    let n = tol.arc_segments(radius, TAU).max(8);
    let mut section = vec![DVec2::new(0.0, -0.5 * radius)];
    section.extend((0..=m).map(|k| {
        let a = foot * (1.0 - k as f64 / m as f64);
        DVec2::new(radius * a.sin(), radius * a.cos())
    }));
    let mut mesh = crate::piece::revolve(&section, n);
    for v in &mut mesh.vertices {
        *v = centre + v.x * frame[0] + v.y * frame[1] + v.z * frame[2];
    }
    mesh
}

/// A closed sphere about `centre`, of `radius`, its poles along `frame[2]`, faceted to
/// `tol` and scaled so its volume is the exact sphere's (a bead weighs what it should).
pub(crate) fn sphere(centre: DVec3, frame: [DVec3; 3], radius: f64, tol: Tolerance) -> Mesh {
    let (mut mesh, k) = faceted_sphere(radius, tol);
    for v in &mut mesh.vertices {
        let q = k * *v;
        *v = centre + q.x * frame[0] + q.y * frame[1] + q.z * frame[2];
    }
    mesh
}

/// The sphere of `radius` about the origin faceted to `tol` (its poles on z), and the
/// scale that gives it the exact sphere's volume.
fn faceted_sphere(radius: f64, tol: Tolerance) -> (Mesh, f64) {
    // Chords at half the tolerance: scaled to the exact volume, the vertices stand out
    // by about two thirds of their chords' sag, and the facets' middles stay in by a third
    // of it, so both lie within the tolerance.
    let (m, n) = sphere_steps(radius, tol);
    let section: Vec<DVec2> = (0..=m)
        .map(|k| {
            let a = PI * k as f64 / m as f64;
            DVec2::new(radius * a.sin(), -radius * a.cos())
        })
        .collect();
    let mesh = crate::piece::revolve(&section, n);
    let exact = 4.0 / 3.0 * PI * radius.powi(3);
    let k = (exact / mesh.volume()).cbrt();
    (mesh, k)
}

/// A sphere's steps pole to pole and round, at half the tolerance.
fn sphere_steps(radius: f64, tol: Tolerance) -> (usize, usize) {
    let half = Tolerance::new(0.5 * tol.mm()).unwrap_or(tol);
    (
        half.arc_segments(radius, PI).max(4),
        half.arc_segments(radius, TAU).max(8),
    )
}

/// How far apart two beads' rings on the face must keep, mm: nearer, their outlines
/// would meet in the face's triangulation.
const RING_GAP_MM: f64 = 0.01;

/// The beads of `puts` that stand on the face itself ([`bead_on_face`]: each ring with
/// its ball), and the elements left for the kernel: every other body, a bead that does
/// not meet the face in a ring, and one whose ring comes within [`RING_GAP_MM`] of a ring
/// kept before it (granulation crowded where a figure turns back on itself: the kernel
/// joins that ball over its neighbour) or of a raised bead's disc (a pyramid's three).
pub(crate) fn beads_on_face(
    puts: &[Put],
    surface: &dyn Surface,
    chart: SheetChart,
    tol: Tolerance,
) -> (Vec<(Vec<DVec2>, crate::solid::Ball)>, Vec<Put>) {
    use rayon::prelude::*;
    // Each bead's ring on the face with its ball and how far the ring reaches from its
    // place.
    let reach = |ring: &[DVec2], at: DVec2| ring.iter().map(|p| p.distance(at)).fold(0.0, f64::max);
    let balls: Vec<_> = puts
        .par_iter()
        .map(|put| match &put.element {
            Element::Bead(b) => bead_on_face(b, put, surface, chart, tol).map(|(ring, ball)| {
                let r = reach(&ring, put.at);
                (ring, ball, r)
            }),
            _ => None,
        })
        .collect();
    // A raised bead (a pyramid's top) rests on those under it: they are the kernel's
    // too, as it joins them (a sphere the kernel joins over a ball built on the face
    // met it in slivers that crossed). Its disc about its place is kept from the
    // start, as a ring on the face is once kept.
    let raised = puts.iter().filter_map(|put| match &put.element {
        Element::Bead(b) if b.raised_mm > 0.0 => Some((put.at, 0.5 * b.diameter_mm * put.scale)),
        _ => None,
    });
    let raised: Vec<(DVec2, f64)> = raised.collect();
    // The discs kept, by grid cell of their middles; a cell as wide as any two of them
    // and the gap, so a disc near enough to cross another is in a cell next to its.
    let widest = balls.iter().flatten().map(|b| b.2);
    let cell = 2.0 * widest.chain(raised.iter().map(|d| d.1)).fold(0.0, f64::max) + RING_GAP_MM;
    let key = |p: DVec2| ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64);
    let mut kept: crate::hash::HashMap<(i64, i64), Vec<(DVec2, f64)>> = Default::default();
    for &(at, r) in &raised {
        kept.entry(key(at)).or_default().push((at, r));
    }
    let (mut on_face, mut rest) = (Vec::new(), Vec::new());
    for (put, ball) in puts.iter().zip(balls) {
        let Some((ring, ball, r)) = ball else {
            rest.push(put.clone());
            continue;
        };
        let (i, j) = key(put.at);
        let crowded = (i - 1..=i + 1)
            .flat_map(|x| (j - 1..=j + 1).map(move |y| (x, y)))
            .filter_map(|c| kept.get(&c))
            .flatten()
            .any(|&(q, rq)| q.distance(put.at) < r + rq + RING_GAP_MM);
        if crowded {
            rest.push(put.clone());
        } else {
            kept.entry((i, j)).or_default().push((put.at, r));
            on_face.push((ring, ball));
        }
    }
    (on_face, rest)
}

/// A bead to be built on the face itself (`solid::cap`): where its ball meets the face,
/// as an outline on the sheet (counter-clockwise, as many points as its sphere has
/// round), and the ball (the faceted sphere's, of the exact sphere's volume, as
/// [`sphere`] makes it). `None` where the ball does not meet the face in a ring about
/// its place.
pub(crate) fn bead_on_face(
    b: &Bead,
    put: &Put,
    surface: &dyn Surface,
    chart: SheetChart,
    tol: Tolerance,
) -> Option<(Vec<DVec2>, crate::solid::Ball)> {
    if b.raised_mm > 0.0 {
        // Off the face: the kernel joins it to what it rests on.
        return None;
    }
    let uv = chart.to_uv(put.at);
    let (p, up) = (surface.point(uv), surface.normal(uv));
    let plain = 0.5 * b.diameter_mm * put.scale;
    let (_, k) = faceted_sphere(plain, tol);
    let (m, around) = sphere_steps(plain, tol);
    let radius = plain * k;
    let lift = b.centre_mm() * put.scale;
    let centre = p + lift * up;
    // Along each way out on the sheet, where the face leaves the ball (by bisection:
    // inside it at the place, outside a diameter away).
    let ring: Vec<DVec2> = (0..around)
        .map(|i| {
            let d = DVec2::from_angle(TAU * i as f64 / around as f64);
            let outside =
                |s: f64| surface.point(chart.to_uv(put.at + s * d)).distance(centre) > radius;
            let (mut lo, mut hi) = (0.0, 2.0 * radius);
            if !outside(hi) {
                return None;
            }
            for _ in 0..48 {
                let mid = 0.5 * (lo + hi);
                if outside(mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            Some(put.at + 0.5 * (lo + hi) * d)
        })
        .collect::<Option<_>>()?;
    // From the top down to the face, in the sphere's own steps.
    let angle = (-lift / radius).clamp(-1.0, 1.0).acos();
    let levels = ((m as f64 * angle / PI).ceil() as usize).max(2);
    let ring = if crate::geom::signed_area(&ring) < 0.0 {
        ring.into_iter().rev().collect()
    } else {
        ring
    };
    Some((
        ring,
        crate::solid::Ball {
            centre,
            radius,
            up,
            levels,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sphere_is_closed_and_weighs_the_exact_sphere() {
        let tol = Tolerance::new(0.01).unwrap();
        let c = DVec3::new(1.0, 2.0, 3.0);
        let n = DVec3::new(0.0, 0.6, 0.8);
        let e1 = n.any_orthonormal_vector();
        let s = sphere(c, [e1, n.cross(e1), n], 0.75, tol);
        let checks = crate::check::check(&s);
        assert!(checks.is_valid() && checks.shells == 1, "{checks:?}");
        let exact = 4.0 / 3.0 * PI * 0.75f64.powi(3);
        assert!((s.volume() - exact).abs() < 1e-9 * exact);
        // Every vertex, and every facet's middle, within the tolerance of the true
        // sphere.
        for v in &s.vertices {
            assert!(((*v - c).length() - 0.75).abs() < 0.01, "{v}");
        }
        for t in 0..s.triangles.len() {
            let [a, b, d] = s.corners(t);
            let m = (a + b + d) / 3.0;
            assert!(((m - c).length() - 0.75).abs() < 0.01, "{m}");
        }
    }
}
