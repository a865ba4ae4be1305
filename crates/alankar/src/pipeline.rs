//! The build: a validated [`Design`] in, one checked solid and its report out.
//!
//! Uses every stage. Motifs that share an operation and a height are unioned in 2D on
//! the sheet (the unrolled surface) first, so each operation costs one 3D boolean.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

use crate::bodies::{self, Body};
use crate::design::Design;
use crate::finish::{self, Finished};
use crate::layout::Put;
use crate::mesh::Mesh;
pub use crate::report::Construction;
use crate::report::{Report, Timings};
use crate::sheet;
pub use crate::solid::SolidError;
use crate::solid::{self, extrude_parts, Kernel};
use crate::solid::{Region, Rise};
use crate::stone::SetStone;
use crate::surface::{SheetChart, Surface};

pub use crate::sheet::OVERLAP_MM;

/// A built piece.
#[derive(Clone, Debug)]
pub struct Built {
    /// The checked solid.
    pub mesh: Mesh,
    /// What was built, measured.
    pub report: Report,
    /// The stones, each a closed body apart from the metal, as the file holds them
    /// (scaled with the metal for the casting's shrinkage).
    pub stones: Vec<SetStone>,
}

impl Built {
    /// The piece drawn as `o` asks, its stones with it, each in its gem's colour.
    pub fn picture(
        &self,
        o: &crate::render::Options,
    ) -> Result<crate::render::Image, crate::render::RenderError> {
        if self.stones.is_empty() {
            return crate::render::render(&self.mesh, o);
        }
        let mut bodies = vec![(&self.mesh, o.finish)];
        bodies.extend(self.stones.iter().map(|s| {
            let finish = crate::render::Finish::Gem {
                colour: s.set.stone.colour(),
                faceted: s.set.stone.faceted(),
            };
            (&s.mesh, finish)
        }));
        crate::render::render_bodies(&bodies, o)
    }

    /// The stones as one mesh, each a closed shell of its own.
    pub fn stones_mesh(&self) -> Mesh {
        let mut all = Mesh::default();
        for s in &self.stones {
            all.append(&s.mesh);
        }
        all
    }
}

impl From<crate::stone::StoneError> for BuildError {
    fn from(e: crate::stone::StoneError) -> Self {
        BuildError::Design(e.to_string())
    }
}

/// Why a build failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    /// The design asks for something that cannot be made (bad input).
    #[error("{0}")]
    Design(String),
    /// An internal failure.
    #[error(transparent)]
    Solid(SolidError),
    /// Stopped on request ([`Cancel`]) before it was done.
    #[error("the build was stopped before it was done")]
    Cancelled,
}

/// A solid's failure as the build's: a refusal (the design asks for what cannot be made)
/// stays bad input wherever a `?` meets it; anything else is internal.
impl From<SolidError> for BuildError {
    fn from(e: SolidError) -> Self {
        match e {
            SolidError::Refused(m) => BuildError::Design(m),
            other => BuildError::Solid(other),
        }
    }
}

/// A request to stop a build early, shared between the build and whoever may no longer
/// want it (a server whose client went away, or whose time limit passed). The build looks
/// at it between stages and between the bodies of its groups; a boolean already handed to
/// the kernel runs to its end.
#[derive(Clone, Debug, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    /// A request not yet made.
    pub fn new() -> Self {
        Cancel::default()
    }

    /// Asks every build holding this (or a clone of it) to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether a stop was asked for.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// `Err(Cancelled)` once a stop was asked for.
    pub fn check(&self) -> Result<(), BuildError> {
        if self.is_cancelled() {
            Err(BuildError::Cancelled)
        } else {
            Ok(())
        }
    }
}

/// The chordal tolerance of a preview build, mm: coarser than a file's, fine enough to
/// judge a design by (the studio rebuilds at it on every edit).
pub const PREVIEW_TOLERANCE_MM: f64 = 0.03;

/// `design` to be built as a preview: at [`PREVIEW_TOLERANCE_MM`] where its own is finer.
/// The solid has the same motifs, pieces and holes; only its facets are coarser.
pub fn for_preview(mut design: Design) -> Design {
    if design.tolerance.mm() < PREVIEW_TOLERANCE_MM {
        if let Some(t) = crate::geom::Tolerance::new(PREVIEW_TOLERANCE_MM) {
            design.tolerance = t;
        }
    }
    design
}

/// Builds `design`.
pub fn build(design: &Design) -> Result<Built, BuildError> {
    build_with(design, true, &Cancel::new())
}

/// Builds `design`, or stops with [`BuildError::Cancelled`] soon after `cancel` asks.
pub fn build_until(design: &Design, cancel: &Cancel) -> Result<Built, BuildError> {
    build_with(design, true, cancel)
}

/// Builds `design` by the booleans alone, never on a band's face directly (to compare
/// the two constructions).
pub fn build_by_booleans(design: &Design) -> Result<Built, BuildError> {
    build_with(design, false, &Cancel::new())
}

/// How much finer a build is made again where the kernel's solid crossed itself.
const FINER: f64 = 0.9;

/// Builds `design`; where the solid the boolean kernel made crosses itself (a
/// coincidence of its facets at this tolerance, not a sharp tip: those are refused by
/// [`Suspect`]), once more at [`FINER`] times the tolerance (still within the one the
/// design asks for), saying so.
fn build_with(design: &Design, on_face: bool, cancel: &Cancel) -> Result<Built, BuildError> {
    let crossed = |e: &BuildError| matches!(e, BuildError::Solid(SolidError::Invalid(m)) if m.contains("self-intersecting"));
    match build_at(design, on_face, cancel) {
        Err(e) if crossed(&e) => {
            let Some(tol) = crate::geom::Tolerance::new(FINER * design.tolerance.mm()) else {
                return Err(e);
            };
            let finer = Design {
                tolerance: tol,
                ..design.clone()
            };
            let mut b = build_at(&finer, on_face, cancel)?;
            b.report.warnings.push(format!(
                "built at tolerance_mm = {:.4}: at {:.4} the boolean kernel's solid crossed itself ({e})",
                tol.mm(),
                design.tolerance.mm()
            ));
            Ok(b)
        }
        r => r,
    }
}

fn build_at(design: &Design, on_face: bool, cancel: &Cancel) -> Result<Built, BuildError> {
    let t0 = Instant::now();
    let mut timings = Timings::default();
    let tol = design.tolerance;
    cancel.check()?;
    let laid = sheet::lay_out(design, tol).map_err(BuildError::Design)?;
    cancel.check()?;
    let mut features = laid.features.clone();
    let mut warnings = laid.warnings.clone();
    warnings.extend(crate::manufacture::warnings(design, &design.process));
    timings.layout_ms = ms(t0);

    // A band's relief is built directly on its face where it can be (one
    // triangulation, no boolean), by the booleans where not, or where that fails the
    // check.
    let t = Instant::now();
    let mut construction = Construction::Booleans;
    let mut done = None;
    let mut stones = Vec::new();
    if let Some(mut built) = on_face
        .then(|| self::on_face(design, &laid, &mut timings))
        .flatten()
    {
        timings.relief_ms = ms(t) - timings.union_2d_ms;
        let t = Instant::now();
        let d = joined(&mut built, design.shrinkage);
        timings.check_ms = ms(t);
        if let Some(d) = d.filter(|d| d.checks.is_valid()) {
            construction = Construction::Face;
            stones = set_stones(&built.bodies, design.shrinkage);
            features.merged = laid_outlines(&laid).saturating_sub(built.shapes);
            done = Some(d);
        }
    }
    let Finished {
        mesh,
        written,
        checks,
    } = match done {
        Some(d) => d,
        None => {
            cancel.check()?;
            let bodies = bodies_of(design, &laid)?;
            stones = set_stones(&bodies, design.shrinkage);
            let (solid, shapes, suspects) =
                by_booleans(design, &laid, &bodies, &mut timings, cancel)?;
            features.merged = laid_outlines(&laid).saturating_sub(shapes);
            cancel.check()?;
            let t = Instant::now();
            let d = finish::finished_kernel(&solid, design.shrinkage)?;
            timings.check_ms += ms(t);
            // A solid that crosses itself where a body's sharp tip crossed its own walls
            // is refused with where and why.
            if d.checks.self_intersections > 0 {
                if let Some(why) = suspects.iter().find_map(Suspect::crossing) {
                    return Err(BuildError::Design(why));
                }
            }
            d
        }
    };
    let mut checks = solid::ensure_valid(checks)?;
    let (mut mesh, mut written) = (mesh, written);
    if checks.shells != 1 {
        let parts = crate::check::shell_bounds(&written);
        if let Some(why) = post_cut_off(design, &parts[1..]) {
            return Err(BuildError::Design(why));
        }
        // Crumbs too small to stand as metal (under the process's thinnest wall) go.
        let finest = design.process.min_wall_mm;
        if let Some((kept, n)) = finish::without_crumbs(&written, finest) {
            written = kept;
            mesh = written.clone();
            checks = crate::check::check(&written);
            let (crumbs, were) = if n == 1 {
                ("crumb", "was")
            } else {
                ("crumbs", "were")
            };
            warnings.push(format!(
                "{n} loose {crumbs} of metal smaller every way than {finest:.2} mm (too small to stand; where piercings cut the piece through round it) {were} left out"
            ));
        }
    }
    if checks.shells != 1 {
        let parts = crate::check::shell_bounds(&written);
        let loose: Vec<String> = parts[1..]
            .iter()
            .take(3)
            .map(|(_, lo, hi)| {
                let c = 0.5 * (*lo + *hi);
                format!(
                    "{:.2} mm across at ({:.2}, {:.2}, {:.2})",
                    (*hi - *lo).max_element(),
                    c.x,
                    c.y,
                    c.z
                )
            })
            .collect();
        return Err(BuildError::Design(format!(
            "the solid falls apart into {} pieces (a pierced pattern cuts the piece through, or a motif or loop does not meet it); loose: {}; use smaller or fewer pierced motifs, or move them onto the piece",
            checks.shells,
            loose.join("; ")
        )));
    }
    timings.total_ms = ms(t0);
    let mut report = Report::new(design, &written, checks, features, warnings, timings);
    report.construction = construction;
    with_stones(&mut report, design, &mesh, &stones)?;
    Ok(Built {
        mesh,
        report,
        stones,
    })
}

/// The bodies of the elements of `laid` that are not outlines (beads, stones).
fn bodies_of(design: &Design, laid: &sheet::Laid) -> Result<Vec<Body>, BuildError> {
    let surface = design.piece.surface();
    let through = design.piece.pierce_depth_mm();
    Ok(bodies::of(
        &laid.others,
        &surface,
        through,
        design.tolerance,
    )?)
}

/// Where a stud's post came away from its plate (a loose piece reaching down behind the
/// plate, where the post stands), why, naming the pierced patterns that cut it off.
fn post_cut_off(design: &Design, loose: &[(usize, glam::DVec3, glam::DVec3)]) -> Option<String> {
    let crate::piece::Piece::Pendant(p) = &design.piece else {
        return None;
    };
    if p.post_mm <= 0.0 || !loose.iter().any(|(_, lo, _)| lo.z < -0.5 * p.post_mm) {
        return None;
    }
    let pierced: Vec<String> = design
        .patterns
        .iter()
        .enumerate()
        .filter(|(_, q)| matches!(q.operation, crate::design::Operation::Pierce))
        .map(|(i, _)| format!("pattern[{i}]"))
        .collect();
    let by = match pierced.len() {
        0 => "the ornament".to_string(),
        1 => pierced[0].clone(),
        _ => format!("one of {}", pierced.join(", ")),
    };
    Some(format!(
        "the stud's post is cut off by {by}: it pierces the plate where the post stands (behind its middle); move the pierced motifs off the middle, or leave the middle unpierced"
    ))
}

fn laid_outlines(laid: &sheet::Laid) -> usize {
    laid.groups
        .values()
        .map(|g| g.outlines.len())
        .sum::<usize>()
        - laid.filled
}

/// Whether wires of `puts` the face could not take (see [`standing::bodies_standing`]) send the
/// build to the kernel alone: a wire round a bangle or a ring. Running all round, it can
/// only be joined to the whole of the face-built band, which takes as long as the
/// booleans' whole build (the 2-6 bangle's ropes and pyramids, 1.6 s either way), and
/// where that join failed the build would run twice; on a plate or a bell the face path
/// is faster (a milgrain pendant's rope, 180 against 390 ms).
fn by_kernel_only(design: &Design, puts: &[Put]) -> bool {
    use crate::piece::Piece;
    let band = matches!(
        design.piece,
        Piece::Bangle(_) | Piece::Ring(_) | Piece::ShapedBangle(_)
    );
    band && puts
        .iter()
        .any(|p| matches!(p.element, crate::element::Element::Wire(_)))
}

/// A piece's relief built on its face ([`solid::band_relief`]): a straight band, a ring or
/// a shaped bangle with flat edges, or a pendant's (tikka's, plate's, stud's) domed face
/// ([`solid::plate_relief`]: its bail or post then joined by the kernel); with the
/// shapes the 2D unions left. `None` for any other piece, a drafted group, a group that
/// runs all round a band's seam, or what the face cannot take.
fn on_face(design: &Design, laid: &sheet::Laid, timings: &mut Timings) -> Option<OnFace> {
    use crate::piece::Piece;
    enum Plain<'a> {
        Band(Box<dyn solid::Faces>, Vec<Mesh>),
        Plate(&'a crate::piece::Pendant),
    }
    let plain = match &design.piece {
        Piece::Bangle(band) => Plain::Band(Box::new(band.face_band(design.tolerance)), Vec::new()),
        Piece::Ring(ring) | Piece::ShapedBangle(ring) => {
            Plain::Band(Box::new(ring.faces(design.tolerance)?), Vec::new())
        }
        // A bell's sheet runs round it like a band's; its crown closes over the top, its
        // loop is joined by the kernel.
        Piece::Jhumka(bell) => Plain::Band(
            Box::new(bell.faces(design.tolerance)?),
            bell.loop_mesh(design.tolerance).into_iter().collect(),
        ),
        Piece::Pendant(p) => Plain::Plate(p),
        _ => return None,
    };
    let surface = design.piece.surface();
    let chart = SheetChart::of(&surface);
    let tol = design.tolerance;
    let t = Instant::now();
    // A band's sheet is closed round its circumference (its seam); a plate's is not.
    let period = matches!(plain, Plain::Band(..)).then_some(chart.mm_per_u);
    let mut regions = Vec::new();
    let (groups, seam) = sheet::for_face(laid, period, design.tolerance.mm())?;
    for group in groups {
        let (low, high) = group.key.offsets_mm();
        // A tapered group's walls slope in by its insets (its top's, or its floor's).
        let (top, floor) = group.key.insets_mm();
        let tapered = |by: f64, inset: f64| Rise::Drafted {
            by,
            inset,
            max_edge: tol
                .max_edge_on_curvature((surface.min_curvature_radius() + by.min(0.0)).max(1.0)),
            tol: tol.mm(),
        };
        let rise = match group.operation {
            crate::design::Operation::Pierce if top > 0.0 || floor > 0.0 => return None,
            crate::design::Operation::Pierce => Rise::Through,
            _ if group.key.cuts && floor > 0.0 => tapered(low, floor),
            _ if group.key.cuts => Rise::By(low),
            _ if top > 0.0 => tapered(high, top),
            _ => Rise::By(high),
        };
        regions.extend(group.shapes.into_iter().map(|shape| Region { shape, rise }));
    }
    let shapes = regions.len();
    // Beads stand on the face itself, each clear of those before it; any other body is
    // joined by the kernel.
    let (beads, rest) = bodies::beads_on_face(&laid.others, &surface, chart, tol);
    regions.extend(beads.into_iter().map(|(ring, ball)| Region {
        shape: vec![ring],
        rise: Rise::Bead(ball),
    }));
    timings.union_2d_ms = ms(t);
    let (mesh, others, rest) = match plain {
        Plain::Band(faces, others) => {
            let on = (&surface as &dyn Surface, chart);
            let (mesh, rest) = standing::band(design, faces.as_ref(), on, &regions, rest, seam)?;
            (mesh, others, rest)
        }
        Plain::Plate(p) => {
            let face = p.face(tol).ok()?;
            let (lo, hi) = p.bounds();
            let size = hi - lo;
            let plate = solid::Plate {
                points: &face.points,
                triangles: &face.triangles,
                heights: &face.heights,
                base: Some(&face.cdt),
                to_plate: &|s| lo + chart.to_uv(s) * size,
                to_sheet: &|q| chart.to_sheet((q - lo) / size),
            };
            let mut others = p.loop_meshes(tol);
            others.extend(p.post_mesh(tol));
            let on = (&surface as &dyn Surface, chart);
            let (mesh, rest) = standing::plate(&plate, on, &regions, rest, tol)?;
            (mesh, others, rest)
        }
    };
    let rest = bodies::of(
        &rest,
        &surface,
        design.piece.pierce_depth_mm(),
        design.tolerance,
    )
    .ok()?;
    Some(OnFace {
        mesh,
        others,
        bodies: rest,
        shapes,
    })
}

/// The meshes of `bodies` that meet the piece as `joins` says: joined to the metal once
/// its cuts are made, or cut from it last.
fn meeting(bodies: &[Body], joins: bodies::Joins) -> impl Iterator<Item = &Mesh> {
    bodies
        .iter()
        .filter(move |b| b.joins == joins)
        .map(|b| &b.mesh)
}

/// `meshes` as one solid of the kernel (`what` they are, for its messages); `None` for
/// none. Only those that share a point ([`crate::check::apart::meeting_groups`]) are
/// unioned by it; the rest, and those unions, are put together as one mesh and taken in
/// by the kernel once (a pavé's 180 beads and 90 seats are all apart: their unions had
/// taken a third of its build).
fn as_one<'a>(
    meshes: impl Iterator<Item = &'a Mesh>,
    what: &str,
) -> Result<Option<Kernel>, SolidError> {
    let meshes: Vec<&Mesh> = meshes.collect();
    if meshes.is_empty() {
        return Ok(None);
    }
    let mut apart = Mesh::default();
    for group in crate::check::apart::meeting_groups(&meshes) {
        if let [one] = group[..] {
            apart.append(meshes[one]);
            continue;
        }
        let bodies = group
            .iter()
            .map(|&i| Kernel::import(meshes[i], what))
            .collect::<Result<Vec<_>, _>>()?;
        if let Some(u) = Kernel::union_all(bodies)? {
            apart.append(&u.mesh());
        }
    }
    Kernel::import(&apart, what).map(Some)
}

/// The relief made by the boolean kernel: each group unioned in 2D on the sheet,
/// extruded onto the surface, unioned with the plain piece or cut from it; with the
/// shapes the 2D unions left.
fn by_booleans(
    design: &Design,
    laid: &sheet::Laid,
    bodies: &[Body],
    timings: &mut Timings,
    cancel: &Cancel,
) -> Result<(Kernel, usize, Vec<Suspect>), BuildError> {
    let tol = design.tolerance;
    let base = design.piece.base_meshes(tol)?;
    let surface = design.piece.surface();
    let chart = SheetChart::of(&surface);
    let periodic = surface.domain().periodic_u;
    let circumference = chart.mm_per_u;
    // Each group: 2D union on the sheet, extruded onto the surface.
    let t = Instant::now();
    let max_edge =
        |h_low: f64| tol.max_edge_on_curvature((surface.min_curvature_radius() + h_low).max(1.0));
    let mut embossed = Vec::new();
    let mut cutters = Vec::new();
    let mut on = Surfaced {
        surface: &surface,
        chart,
        cancel,
        union_2d_ms: 0.0,
        shapes_made: 0,
        suspects: Vec::new(),
    };
    // Halves all round the sheet whose joined body may cross itself where the normals
    // meet (a cut through a bell's top) come in batches too.
    let near_focus = |key: &sheet::GroupKey| solid::near_focus(&surface, key.offsets_mm());
    let period = periodic.then_some(circumference);
    for group in sheet::for_kernel(laid, period, tol.mm(), near_focus) {
        cancel.check()?;
        let (h_low, h_high) = group.key.offsets_mm();
        let spec = solid::Body {
            h_low,
            h_high,
            max_edge: max_edge(h_low),
            through: matches!(group.operation, crate::design::Operation::Pierce),
            inset: group.key.insets_mm(),
            tolerance: tol.mm(),
        };
        let cuts = group.key.cuts;
        if let Some(body) = on.group_body(group, &spec)? {
            if cuts {
                cutters.push(body);
            } else {
                embossed.push(body);
            }
        }
    }
    let (union_2d_ms, shapes_made, suspects) = (on.union_2d_ms, on.shapes_made, on.suspects);
    timings.union_2d_ms = union_2d_ms;
    timings.relief_ms = ms(t) - union_2d_ms;

    let t = Instant::now();
    for (k, part) in base.iter().enumerate() {
        embossed.insert(k, Kernel::import(part, "the plain piece")?);
    }
    cancel.check()?;
    let mut solid =
        Kernel::union_all(embossed)?.ok_or_else(|| SolidError::Internal("no base".into()))?;
    cancel.check()?;
    if let Some(c) = Kernel::union_all(cutters)? {
        solid = solid.difference(&c)?;
    }
    // Beads and settings are joined once every cut is made, and stones' seats cut last,
    // through the piece and the settings alike.
    let mut joined = vec![solid];
    for b in meeting(bodies, bodies::Joins::Metal) {
        joined.push(Kernel::import(b, "a bead or a setting")?);
    }
    let mut solid =
        Kernel::union_all(joined)?.ok_or_else(|| SolidError::Internal("no solid".into()))?;
    if let Some(c) = as_one(meeting(bodies, bodies::Joins::Cut), "a stone's seat")? {
        solid = solid.difference(&c)?;
    }
    timings.boolean_ms = ms(t);

    Ok((solid, shapes_made, suspects))
}

/// The boolean construction's state while it makes each group's bodies on the surface.
struct Surfaced<'a> {
    surface: &'a dyn Surface,
    chart: SheetChart,
    cancel: &'a Cancel,
    union_2d_ms: f64,
    shapes_made: usize,
    suspects: Vec<Suspect>,
}

impl Surfaced<'_> {
    /// One group's bodies (`spec`), its shapes on the sheet extruded onto the surface,
    /// joined into one kernel solid: a pattern all round a closed sheet in its two halves
    /// joined edge to edge where that body does not cross itself, any other in its
    /// batches. Bodies of sharp tips are kept as [`Suspect`]s.
    fn group_body(
        &mut self,
        group: sheet::KernelGroup,
        spec: &solid::Body,
    ) -> Result<Option<Kernel>, BuildError> {
        self.union_2d_ms += group.union_ms;
        let span = (spec.h_low, spec.h_high);
        // The bodies of a group with sharp tips are kept, to name where their walls
        // cross if the solid fails its check.
        let mut sharp = false;
        let mut parts = Vec::new();
        let batches = match group.shapes {
            sheet::KernelShapes::Halves { halves, batches } => {
                parts = solid::extrude_wrapped(
                    &halves,
                    0.5 * self.chart.mm_per_u,
                    self.surface,
                    self.chart,
                    spec,
                )?;
                // The joined body runs along the normals all round, so where it reaches
                // near where they meet its walls may cross: then the group's batches go
                // to the kernel as shapes of their own, each cut as it can be.
                match batches {
                    Some(b) if !parts.iter().all(|p| crate::check::clashes(p).is_empty()) => {
                        parts.clear();
                        b
                    }
                    _ => {
                        self.shapes_made += halves[0].len() + halves[1].len();
                        sharp = solid::has_sharp_tips(halves.iter().flatten(), self.surface, span);
                        Vec::new()
                    }
                }
            }
            sheet::KernelShapes::Batches(b) => b,
        };
        for shapes in batches {
            self.cancel.check()?;
            self.shapes_made += shapes.len();
            sharp |= solid::has_sharp_tips(&shapes, self.surface, span);
            parts.extend(extrude_parts(&shapes, self.surface, self.chart, spec)?);
        }
        self.cancel.check()?;
        let mut bodies = Vec::with_capacity(parts.len());
        for part in &parts {
            bodies.push(Kernel::import(part, "a motif body")?);
        }
        if sharp {
            self.suspects.push(Suspect {
                operation: group.operation,
                span,
                tapered: group.key.insets_mm() != (0.0, 0.0),
                parts,
            });
        }
        Ok(Kernel::union_all(bodies)?)
    }
}

/// A group's bodies with tips or notches sharp for their height on their face
/// ([`solid::has_sharp_tips`]), kept to say why, if the solid fails its check.
struct Suspect {
    operation: crate::design::Operation,
    span: (f64, f64),
    tapered: bool,
    parts: Vec<Mesh>,
}

impl Suspect {
    /// Where the bodies' walls cross themselves, as a refusal naming what to change: a
    /// tip too sharp for its height on a face this curved (normals twist where the
    /// curvatures round and along the piece differ), which the construction cannot follow.
    fn crossing(&self) -> Option<String> {
        use crate::design::Operation;
        use rayon::prelude::*;
        let at = self
            .parts
            .par_iter()
            .find_map_any(crate::check::first_clash)?;
        let (what, key) = match self.operation {
            Operation::Emboss { .. } => ("relief", "height_mm"),
            Operation::Engrave { .. } => ("engraving", "depth_mm"),
            Operation::Pierce => ("piercing", "thickness_mm"),
        };
        Some(format!(
            "the {what}'s walls ({:.2} mm) cross each other near ({:.2}, {:.2}, {:.2}) mm, where a motif's tip or notch is too sharp for a wall that tall on a face curved this tightly; use a lower {key}{}, or larger or blunter motifs",
            self.span.1.max(-self.span.0),
            at.x,
            at.y,
            at.z,
            if self.tapered { ", a smaller taper_deg" } else { "" }
        ))
    }
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

mod join;
use join::{joined, OnFace};
mod stones;
use stones::{set_stones, with_stones};

#[cfg(test)]
mod tests;
#[cfg(test)]
mod wire_tests;

mod standing;
