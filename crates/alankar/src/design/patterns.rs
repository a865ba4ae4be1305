//! The `[[cluster]]` and `[[pattern]]` tables: their schema and their validation into
//! [`Cluster`]s and [`Pattern`]s, every key checked, every error naming it.

use std::collections::BTreeMap;
use std::f64::consts::FRAC_PI_2;
use std::sync::Arc;

use glam::DVec2;
use serde::Deserialize;

use super::{Check, DesignError, Operation};
use crate::cluster::{Arrangement, Cluster, Item, Ring};
use crate::element::{Bead, Element};
use crate::pattern::{self, Path, Sheet, Spacing};
use crate::units::{self, Profile, UnitError, UnitSpec};

/// One `[[cluster]]`: a named group of units (or of other clusters).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClusterFile {
    /// Its name, for patterns and other clusters.
    pub name: String,
    /// `"circular"` or `"rectangular"`.
    pub arrangement: String,
    /// The item: one unit …
    pub unit: Option<UnitSpec>,
    /// … or units placed in turn …
    pub units: Option<Vec<UnitSpec>>,
    /// … or another cluster, by name.
    pub cluster: Option<String>,
    /// Circular: positions on the first ring.
    pub count: Option<i64>,
    /// Circular: the first ring's radius, mm.
    pub radius_mm: Option<f64>,
    /// Circular: polar angle of the first position, degrees (default 90, straight up).
    pub start_deg: Option<f64>,
    /// Circular: `"out"` (default; each item's up points away from the centre) or `"up"`.
    pub face: Option<String>,
    /// Circular: a unit at the centre.
    pub centre: Option<UnitSpec>,
    /// Circular: a cluster at the centre, by name.
    pub centre_cluster: Option<String>,
    /// Circular: further rings.
    #[serde(default)]
    pub ring: Vec<RingFile>,
    /// Rectangular: rows.
    pub rows: Option<i64>,
    /// Rectangular: columns.
    pub columns: Option<i64>,
    /// Rectangular: column and row pitch, mm.
    pub pitch_mm: Option<[f64; 2]>,
    /// Rectangular: odd rows shifted half a pitch.
    pub stagger: Option<bool>,
    /// Rectangular: odd columns mirrored.
    pub mirror_columns: Option<bool>,
    /// Extra turn of every item, degrees.
    pub rotate_deg: Option<f64>,
}

/// One `[[cluster.ring]]`: a further ring of a circular cluster.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RingFile {
    /// Positions.
    pub count: i64,
    /// Radius, mm.
    pub radius_mm: f64,
    /// Its item (default: the cluster's).
    pub unit: Option<UnitSpec>,
    /// Its units in turn.
    pub units: Option<Vec<UnitSpec>>,
    /// Its cluster.
    pub cluster: Option<String>,
    /// First position's polar angle, degrees.
    pub start_deg: Option<f64>,
    /// `"out"` or `"up"`.
    pub face: Option<String>,
    /// Extra turn, degrees.
    pub rotate_deg: Option<f64>,
}

/// A curve of a `layout = "curve"` pattern, on the sheet (x around, y across, mm).
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum CurveFile {
    /// A straight line.
    Line {
        /// Start, mm.
        from_mm: [f64; 2],
        /// End, mm.
        to_mm: [f64; 2],
    },
    /// A circular arc.
    Arc {
        /// Centre, mm.
        centre_mm: [f64; 2],
        /// Radius, mm.
        radius_mm: f64,
        /// Start angle, degrees.
        start_deg: f64,
        /// End angle, degrees.
        end_deg: f64,
    },
    /// A sine wave round the whole piece.
    Wave {
        /// Amplitude, mm.
        amplitude_mm: f64,
        /// Whole waves round the piece.
        waves: i64,
        /// Phase, degrees.
        phase_deg: Option<f64>,
        /// The centre line's distance from the lower edge, mm (default: the middle).
        y_mm: Option<f64>,
    },
    /// A smooth curve through points.
    Spline {
        /// The points, mm.
        points_mm: Vec<[f64; 2]>,
    },
    /// A border parallel to an edge, round the whole piece.
    Border {
        /// `"lower"` or `"upper"`.
        edge: String,
        /// Distance from that edge, mm.
        offset_mm: f64,
    },
}

/// A pattern's element when it is not an outline.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum ElementFile {
    /// A bead (a sphere) sunk into the face.
    Bead {
        /// Diameter, mm.
        diameter_mm: f64,
        /// How deep it sits in the face, a share of its diameter (0.2 to 0.5, default
        /// 0.3).
        seat: Option<f64>,
    },
}

/// One `[[pattern]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PatternFile {
    /// The motif: a unit …
    pub unit: Option<UnitSpec>,
    /// … or a cluster, by name …
    pub cluster: Option<String>,
    /// … or an element that is not an outline: `{ bead = { diameter_mm, seat } }`.
    pub element: Option<ElementFile>,
    /// `"grid"`, `"circular"`, `"curve"` or `"bubbles"`.
    pub layout: String,
    /// Grid: copies around the piece (u).
    pub around: Option<i64>,
    /// Grid: rows across the piece (v).
    pub across: Option<i64>,
    /// Grid: distance kept from the long edges, mm.
    pub margin_mm: Option<f64>,
    /// Grid: pitch round the piece on the surface, mm (instead of `around`; the count is
    /// rounded so the copies close up evenly).
    pub pitch_around_mm: Option<f64>,
    /// Grid: pitch between rows, mm (rows centred across the piece at exactly this pitch;
    /// `across` defaults to as many as fit inside the margins).
    pub pitch_across_mm: Option<f64>,
    /// Grid: odd rows shifted half a pitch.
    pub stagger: Option<bool>,
    /// Grid: every copy moved this fraction of a pitch around (0..1).
    pub shift_around: Option<f64>,
    /// Circular: the centre on the sheet, mm (x around from the seam, y across). Bubbles:
    /// the centre of `orient = "out"` or `"around"` (default the sheet's middle).
    pub centre_mm: Option<[f64; 2]>,
    /// Circular or curve: how many copies.
    pub count: Option<i64>,
    /// Circular: radius, mm.
    pub radius_mm: Option<f64>,
    /// Circular: polar angle of the first copy, degrees.
    pub start_deg: Option<f64>,
    /// Circular: `"out"` or `"up"`.
    pub face: Option<String>,
    /// Curve: the curve.
    pub curve: Option<CurveFile>,
    /// Curve: arc-length pitch on the surface, mm (instead of count).
    pub spacing_mm: Option<f64>,
    /// Curve: `"tangent"` (default; each copy's up along the curve) or `"up"`. Bubbles:
    /// `"up"` (default), `"along"`, `"out"` from `centre_mm` or `"around"` it.
    pub orient: Option<String>,
    /// Bubbles: `"uniform"` (default) or `"curvature"` (smaller bubbles, and motifs, where
    /// the face bends most).
    pub bubble_field: Option<String>,
    /// Bubbles: the smallest spacing for `bubble_field = "curvature"`, mm (default half
    /// of spacing_mm).
    pub min_mm: Option<f64>,
    /// Bubbles: the seed (default 1).
    pub seed: Option<i64>,
    /// What to do with copies that run off the piece: `"error"`, `"clip"`, `"drop"` or
    /// `"fit"` (the default for a grid on a piece with an outline; `"error"` otherwise).
    pub off_edge: Option<String>,
    /// `"emboss"`, `"engrave"` or `"pierce"` (an outline's; a bead has none).
    pub operation: Option<String>,
    /// Emboss height, mm.
    pub height_mm: Option<f64>,
    /// Engrave depth, mm.
    pub depth_mm: Option<f64>,
    /// Rotation of every copy, degrees counter-clockwise.
    pub rotate_deg: Option<f64>,
    /// Draft of the motif walls, degrees (0 to 30): raised motifs narrow towards their
    /// top, recesses towards their floor.
    pub taper_deg: Option<f64>,
}

/// Which way bubble-packed motifs face: a direction field over the sheet, the motif's
/// up along it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Direction {
    /// Upright on the face (its up across a band, up a pendant).
    Up,
    /// A quarter turn: up along the band.
    Along,
    /// Away from a point on the sheet, mm (a sunburst).
    Out(DVec2),
    /// Round a point, counter-clockwise (a wreath).
    Around(DVec2),
}

impl Direction {
    /// The motif's rotation at sheet point `at`, radians counter-clockwise from upright;
    /// on a closed band (`period` round it, mm) the point is taken the short way round.
    pub fn angle_at(self, at: DVec2, period: Option<f64>) -> f64 {
        let from = |centre: DVec2| {
            let mut d = at - centre;
            if let Some(p) = period {
                d.x -= p * (d.x / p).round();
            }
            d
        };
        match self {
            Direction::Up => 0.0,
            Direction::Along => -FRAC_PI_2,
            Direction::Out(c) | Direction::Around(c) => {
                let d = from(c);
                if d.length() < 1e-9 {
                    return 0.0;
                }
                let theta = d.y.atan2(d.x);
                if matches!(self, Direction::Out(_)) {
                    theta - FRAC_PI_2
                } else {
                    theta
                }
            }
        }
    }
}

/// How a pattern's copies are laid out on the sheet.
#[derive(Clone, Debug, PartialEq)]
pub enum Layout {
    /// `around` × `across` over the parametric bounding box.
    Grid {
        /// Copies in u.
        around: usize,
        /// Copies in v.
        across: usize,
        /// Kept from the long edges, mm.
        margin_mm: f64,
        /// Every copy moved this fraction of a pitch around.
        shift: f64,
        /// Odd rows shifted half a pitch.
        stagger: bool,
    },
    /// On a circle about a point.
    Circular {
        /// Centre on the sheet, mm.
        centre: DVec2,
        /// Copies.
        count: usize,
        /// Radius, mm.
        radius_mm: f64,
        /// First copy's polar angle, radians.
        start: f64,
        /// Facing out from the centre.
        face_out: bool,
    },
    /// Along a curve.
    Curve {
        /// The curve.
        path: Path,
        /// How many.
        spacing: Spacing,
        /// Turned to the tangent.
        tangent: bool,
    },
    /// At the centres of bubbles packed on the face, each motif scaled to its bubble:
    /// packed when the pattern is laid out ([`crate::layout::copies`]), not when the
    /// design is read (the design's `copies` is the count expected before).
    Bubbles {
        /// What was asked.
        ask: crate::pack::piece::PieceBubbles,
        /// Which way the motifs face.
        direction: Direction,
    },
}

/// What happens to copies that would run off the piece.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum OffEdge {
    /// The design is refused, saying which copy.
    Error,
    /// The copy is cut to the piece.
    Clip,
    /// The copy is left out.
    Drop,
    /// The copy (all of a grid's cell, a whole cluster) is left out, and the report says
    /// how many: a grid on a shaped piece (a round pendant, a petalled tikka) fills its
    /// bounding box, so its corner cells fall off the outline. A grid's default there.
    Fit,
}

/// A validated pattern.
#[derive(Clone, Debug)]
pub struct Pattern {
    /// What it repeats: a unit or a cluster.
    pub item: Item,
    /// How it is named in messages: `heart 3 mm`, `cluster "rosette"`.
    pub what: String,
    /// The unit as written, when the item is a unit.
    pub unit: Option<UnitSpec>,
    /// The layout.
    pub layout: Layout,
    /// The operation.
    pub operation: Operation,
    /// Rotation of every copy, radians.
    pub angle: f64,
    /// Copies that run off the piece.
    pub off_edge: OffEdge,
    /// Draft of the walls, radians.
    pub taper: f64,
    /// How many copies the layout makes (each one item); for bubbles, the count
    /// expected before they are packed (the face's area over a bubble's hexagon).
    pub copies: usize,
}

impl Pattern {
    /// How many units the pattern places (copies × units per item); for bubbles, as
    /// many as expected.
    pub fn count(&self) -> usize {
        self.copies.saturating_mul(self.item.count())
    }
}

/// A user sketch solved with the unit's parameters, as a unit.
fn sketch_profile(
    c: &Check,
    key: &str,
    spec: &UnitSpec,
    sketch: &crate::sketch::Sketch,
) -> Result<Arc<Profile>, DesignError> {
    let size = spec.size_mm;
    if !(size.is_finite() && (units::SIZE_RANGE_MM.0..=units::SIZE_RANGE_MM.1).contains(&size)) {
        return Err(c.bad(
            &format!("{key}.size_mm"),
            size,
            &format!(
                "must be a number from {} to {} mm",
                units::SIZE_RANGE_MM.0,
                units::SIZE_RANGE_MM.1
            ),
        ));
    }
    let mut params = spec.params.clone();
    if sketch.parameters().contains_key("size_mm") {
        params.insert("size_mm".into(), size);
    }
    let solved = sketch.solve(&params).map_err(|e| {
        c.bad(
            key,
            format!("{:?}", spec.name),
            &format!("the sketch does not solve: {e}"),
        )
    })?;
    let mut profile = solved.profile;
    profile.name = spec.name.clone();
    Ok(Arc::new(profile))
}

/// Maps a unit's error to the key it came from.
pub(super) fn unit_error(c: &Check, key: &str, spec: &UnitSpec, e: UnitError) -> DesignError {
    match e {
        UnitError::Unknown(n) => c.bad(
            &format!("{key}.name"),
            format!("{n:?}"),
            &format!("known units: {}", units::names().join(", ")),
        ),
        UnitError::Size(s) => c.bad(
            &format!("{key}.size_mm"),
            s,
            &format!(
                "must be a number from {} to {} mm",
                units::SIZE_RANGE_MM.0,
                units::SIZE_RANGE_MM.1
            ),
        ),
        UnitError::UnknownParam {
            param,
            allowed,
            unit,
        } => c.bad(
            &format!("{key}.{param}"),
            spec.params.get(&param).copied().unwrap_or(f64::NAN),
            &format!("{unit} has no such parameter; {allowed}"),
        ),
        UnitError::Range {
            param,
            value,
            min,
            max,
            meaning,
            ..
        } => c.bad(
            &format!("{key}.{param}"),
            value,
            &format!("must be a number from {min} to {max} ({meaning})"),
        ),
        UnitError::Shape { unit, reason } => c.bad(key, &spec.name, &format!("{unit}: {reason}")),
    }
}

/// A unit of the library or of the design's sketches, by its spec.
pub(super) fn unit_profile(
    c: &Check,
    key: &str,
    spec: &UnitSpec,
) -> Result<Arc<Profile>, DesignError> {
    if let Some(sketch) = c.sketches.get(&spec.name) {
        return sketch_profile(c, key, spec, sketch);
    }
    let p = units::profile(spec).map_err(|e| unit_error(c, key, spec, e))?;
    Ok(Arc::new(p))
}

/// A unit of the library or of the design's sketches, by its spec, as a relief element.
pub(super) fn unit_item(c: &Check, key: &str, spec: &UnitSpec) -> Result<Item, DesignError> {
    Ok(Item::Element(Element::Relief(unit_profile(c, key, spec)?)))
}

fn whole(c: &Check, key: &str, v: Option<i64>, max: usize) -> Result<usize, DesignError> {
    match v {
        None => Err(c.bad(key, "missing", &format!("a whole number from 1 to {max}"))),
        Some(n) if n < 1 || n as u64 > max as u64 => {
            Err(c.bad(key, n, &format!("a whole number from 1 to {max}")))
        }
        Some(n) => Ok(n as usize),
    }
}

fn degrees(c: &Check, key: &str, v: Option<f64>, default: f64) -> Result<f64, DesignError> {
    let d = v.unwrap_or(default);
    if d.is_finite() && d.abs() <= 360.0 {
        Ok(d.to_radians())
    } else {
        Err(c.bad(key, d, "must be a number from -360 to 360 degrees"))
    }
}

fn face(c: &Check, key: &str, v: &Option<String>) -> Result<bool, DesignError> {
    match v.as_deref() {
        None | Some("out") => Ok(true),
        Some("up") => Ok(false),
        Some(o) => Err(c.bad(key, format!("{o:?}"), "allowed: \"out\", \"up\"")),
    }
}

fn point(c: &Check, key: &str, p: [f64; 2], limit: f64) -> Result<DVec2, DesignError> {
    if p.iter().all(|v| v.is_finite() && v.abs() <= limit) {
        Ok(DVec2::new(p[0], p[1]))
    } else {
        Err(c.bad(
            key,
            format!("[{}, {}]", p[0], p[1]),
            &format!("two numbers, each from -{limit} to {limit} mm"),
        ))
    }
}

/// Keys that only one layout or arrangement takes, refused elsewhere.
fn only_for(
    c: &Check,
    prefix: &str,
    given: &[(&str, bool)],
    allowed: &[&str],
    what: &str,
) -> Result<(), DesignError> {
    for (k, is) in given {
        if *is && !allowed.contains(k) {
            return Err(c.bad(
                &format!("{prefix}.{k}"),
                "given",
                &format!("{what} takes {}", allowed.join(", ")),
            ));
        }
    }
    Ok(())
}

/// Resolves every `[[cluster]]` (in any order, nesting allowed, cycles refused).
pub(super) fn clusters(
    c: &Check,
    files: &[ClusterFile],
) -> Result<BTreeMap<String, Arc<Cluster>>, DesignError> {
    let mut index = BTreeMap::new();
    for (i, f) in files.iter().enumerate() {
        if f.name.trim().is_empty() {
            return Err(c.bad(&format!("cluster[{i}].name"), "\"\"", "a name"));
        }
        if index.insert(f.name.clone(), i).is_some() {
            return Err(c.bad(
                &format!("cluster[{i}].name"),
                format!("{:?}", f.name),
                "each cluster needs its own name",
            ));
        }
    }
    let mut r = Resolver {
        c,
        files,
        index: &index,
        stack: Vec::new(),
        done: BTreeMap::new(),
    };
    for i in 0..files.len() {
        r.resolve(i)?;
    }
    Ok(r.done)
}

/// The `[[cluster]]`s resolved so far, and the chain being resolved (to refuse a cluster
/// that contains itself).
struct Resolver<'a, 'c> {
    c: &'a Check<'c>,
    files: &'a [ClusterFile],
    index: &'a BTreeMap<String, usize>,
    stack: Vec<usize>,
    done: BTreeMap<String, Arc<Cluster>>,
}

impl Resolver<'_, '_> {
    /// Cluster `i`, resolved with every cluster it names.
    fn resolve(&mut self, i: usize) -> Result<Arc<Cluster>, DesignError> {
        let (c, files) = (self.c, self.files);
        let f = &files[i];
        if let Some(d) = self.done.get(&f.name) {
            return Ok(d.clone());
        }
        if self.stack.contains(&i) {
            let chain: Vec<&str> = self.stack.iter().map(|&k| files[k].name.as_str()).collect();
            return Err(c.bad(
                &format!("cluster[{i}]"),
                format!("{:?}", f.name),
                &format!(
                    "a cluster cannot contain itself ({} → {})",
                    chain.join(" → "),
                    f.name
                ),
            ));
        }
        self.stack.push(i);
        let key = format!("cluster[{i}]");
        let rotate = degrees(c, &format!("{key}.rotate_deg"), f.rotate_deg, 0.0)?;
        let arrangement = match f.arrangement.as_str() {
            "circular" => self.circular(&key, f, rotate)?,
            "rectangular" => self.rectangular(&key, f, rotate)?,
            other => {
                return Err(c.bad(
                    &format!("{key}.arrangement"),
                    format!("{other:?}"),
                    "allowed: \"circular\", \"rectangular\"",
                ))
            }
        };
        self.stack.pop();
        let cluster = Arc::new(Cluster {
            name: f.name.clone(),
            arrangement,
        });
        if cluster.count() > c.limits.motifs {
            return Err(c.bad(
                &key,
                format!("{:?} with {} units", f.name, cluster.count()),
                &format!(
                    "a design may place at most {} motifs in all (raise it with --max-motifs)",
                    c.limits.motifs
                ),
            ));
        }
        self.done.insert(f.name.clone(), cluster.clone());
        Ok(cluster)
    }

    /// The cluster named `name` (at key `k`), resolved.
    fn by_name(&mut self, k: &str, name: &str) -> Result<Item, DesignError> {
        let j = *self.index.get(name).ok_or_else(|| {
            self.c.bad(
                k,
                format!("{name:?}"),
                &format!(
                    "known clusters: {}",
                    self.index.keys().cloned().collect::<Vec<_>>().join(", ")
                ),
            )
        })?;
        Ok(Item::Cluster(self.resolve(j)?))
    }

    /// The items at key `k`: one unit, units placed in turn, or a cluster (none, where
    /// they are not `needed`).
    fn items(
        &mut self,
        k: &str,
        unit: &Option<UnitSpec>,
        units: &Option<Vec<UnitSpec>>,
        cluster: &Option<String>,
        needed: bool,
    ) -> Result<Vec<Item>, DesignError> {
        let c = self.c;
        match (unit, units, cluster) {
            (Some(u), None, None) => Ok(vec![unit_item(c, &format!("{k}.unit"), u)?]),
            (None, Some(list), None) if !list.is_empty() && list.len() <= 64 => list
                .iter()
                .enumerate()
                .map(|(j, u)| unit_item(c, &format!("{k}.units[{j}]"), u))
                .collect(),
            (None, None, Some(name)) => Ok(vec![self.by_name(&format!("{k}.cluster"), name)?]),
            (None, None, None) if !needed => Ok(vec![]),
            _ => Err(c.bad(
                k,
                "its items",
                "give exactly one of unit, units (a list of 1 to 64 units, placed in turn) or cluster",
            )),
        }
    }

    /// A circular cluster: its first ring, further rings, and what stands at its centre.
    fn circular(
        &mut self,
        key: &str,
        f: &ClusterFile,
        rotate: f64,
    ) -> Result<Arrangement, DesignError> {
        let c = self.c;
        only_for(
            c,
            key,
            &[
                ("rows", f.rows.is_some()),
                ("columns", f.columns.is_some()),
                ("pitch_mm", f.pitch_mm.is_some()),
                ("stagger", f.stagger.is_some()),
                ("mirror_columns", f.mirror_columns.is_some()),
            ],
            &[],
            "a circular cluster takes count, radius_mm, start_deg, face, centre, ring; not",
        )?;
        let base = self.items(key, &f.unit, &f.units, &f.cluster, false)?;
        let mut rings = Vec::new();
        if f.count.is_some() || f.radius_mm.is_some() {
            if base.is_empty() {
                return Err(c.bad(key, "no unit", "a ring needs unit, units or cluster"));
            }
            rings.push(Ring {
                count: whole(c, &format!("{key}.count"), f.count, 360)?,
                radius_mm: c.in_range(
                    &format!("{key}.radius_mm"),
                    f.radius_mm.unwrap_or(f64::NAN),
                    0.0,
                    500.0,
                )?,
                items: base.clone(),
                start: degrees(c, &format!("{key}.start_deg"), f.start_deg, 90.0)?,
                face_out: face(c, &format!("{key}.face"), &f.face)?,
                rotate,
            });
        }
        for (r, rf) in f.ring.iter().enumerate() {
            let k = format!("{key}.ring[{r}]");
            let mut its = self.items(&k, &rf.unit, &rf.units, &rf.cluster, false)?;
            if its.is_empty() {
                its = base.clone();
            }
            if its.is_empty() {
                return Err(c.bad(&k, "no unit", "a ring needs unit, units or cluster"));
            }
            rings.push(Ring {
                count: whole(c, &format!("{k}.count"), Some(rf.count), 360)?,
                radius_mm: c.in_range(&format!("{k}.radius_mm"), rf.radius_mm, 0.0, 500.0)?,
                items: its,
                start: degrees(c, &format!("{k}.start_deg"), rf.start_deg, 90.0)?,
                face_out: face(c, &format!("{k}.face"), &rf.face)?,
                rotate: degrees(c, &format!("{k}.rotate_deg"), rf.rotate_deg, 0.0)?,
            });
        }
        let centre = match (&f.centre, &f.centre_cluster) {
            (Some(u), None) => Some(unit_item(c, &format!("{key}.centre"), u)?),
            (None, Some(n)) => Some(self.by_name(&format!("{key}.centre_cluster"), n)?),
            (None, None) => None,
            _ => {
                return Err(c.bad(
                    &format!("{key}.centre"),
                    "given with centre_cluster",
                    "give one of centre or centre_cluster",
                ))
            }
        };
        if rings.is_empty() {
            return Err(c.bad(
                &format!("{key}.count"),
                "missing",
                "a circular cluster needs count and radius_mm, or [[cluster.ring]] tables",
            ));
        }
        Ok(Arrangement::Circular { rings, centre })
    }

    /// A rectangular cluster: rows × columns at a pitch, staggered or mirrored.
    fn rectangular(
        &mut self,
        key: &str,
        f: &ClusterFile,
        rotate: f64,
    ) -> Result<Arrangement, DesignError> {
        let c = self.c;
        only_for(
            c,
            key,
            &[
                ("count", f.count.is_some()),
                ("radius_mm", f.radius_mm.is_some()),
                ("start_deg", f.start_deg.is_some()),
                ("face", f.face.is_some()),
                ("centre", f.centre.is_some()),
                ("centre_cluster", f.centre_cluster.is_some()),
                ("ring", !f.ring.is_empty()),
            ],
            &[],
            "a rectangular cluster takes rows, columns, pitch_mm, stagger, mirror_columns; not",
        )?;
        let pitch = f.pitch_mm.ok_or_else(|| {
            c.bad(
                &format!("{key}.pitch_mm"),
                "missing",
                "[column pitch, row pitch] in mm",
            )
        })?;
        if !pitch
            .iter()
            .all(|p| p.is_finite() && (0.0..=500.0).contains(p))
        {
            return Err(c.bad(
                &format!("{key}.pitch_mm"),
                format!("[{}, {}]", pitch[0], pitch[1]),
                "two numbers from 0 to 500 mm",
            ));
        }
        Ok(Arrangement::Rectangular {
            rows: whole(c, &format!("{key}.rows"), f.rows, 1000)?,
            columns: whole(c, &format!("{key}.columns"), f.columns, 1000)?,
            pitch_mm: DVec2::new(pitch[0], pitch[1]),
            stagger: f.stagger.unwrap_or(false),
            mirror_columns: f.mirror_columns.unwrap_or(false),
            items: self.items(key, &f.unit, &f.units, &f.cluster, true)?,
            rotate,
        })
    }
}

/// What pattern `i` repeats: its unit, cluster or element, and how messages name it.
fn item_of(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    clusters: &BTreeMap<String, Arc<Cluster>>,
) -> Result<(Item, String), DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    match (&pf.unit, &pf.cluster, &pf.element) {
        (Some(u), None, None) => Ok((
            unit_item(c, &key("unit"), u)?,
            format!("{} {} mm", u.name, u.size_mm),
        )),
        (None, Some(name), None) => {
            let cl = clusters.get(name).ok_or_else(|| {
                c.bad(
                    &key("cluster"),
                    format!("{name:?}"),
                    &if clusters.is_empty() {
                        "no [[cluster]] is defined".to_string()
                    } else {
                        format!(
                            "known clusters: {}",
                            clusters.keys().cloned().collect::<Vec<_>>().join(", ")
                        )
                    },
                )
            })?;
            Ok((Item::Cluster(cl.clone()), format!("cluster {name:?}")))
        }
        (None, None, Some(e)) => {
            let e = element(c, &key("element"), e)?;
            let what = e.name();
            Ok((Item::Element(e), what))
        }
        (None, None, None) => Err(c.bad(
            &key("unit"),
            "missing",
            "give unit = { name = …, size_mm = … }, cluster = \"name\" or element = { bead = { diameter_mm = … } }",
        )),
        (u, cl, _) => {
            let given: Vec<&str> = [
                ("unit", u.is_some()),
                ("cluster", cl.is_some()),
                ("element", pf.element.is_some()),
            ]
            .iter()
            .filter(|(_, g)| *g)
            .map(|(k, _)| *k)
            .collect();
            Err(c.bad(
                &key(given[1]),
                format!("given with {}", given[0]),
                "give one of unit, cluster or element",
            ))
        }
    }
}

/// An element that is not an outline, validated.
fn element(c: &Check, key: &str, e: &ElementFile) -> Result<Element, DesignError> {
    match e {
        ElementFile::Bead { diameter_mm, seat } => {
            let (lo, hi) = Bead::DIAMETER_RANGE_MM;
            let d = c.in_range(&format!("{key}.bead.diameter_mm"), *diameter_mm, lo, hi)?;
            let (lo, hi) = Bead::SEAT_RANGE;
            let seat = seat.unwrap_or(Bead::DEFAULT_SEAT);
            if !(seat.is_finite() && (lo..=hi).contains(&seat)) {
                return Err(c.bad(
                    &format!("{key}.bead.seat"),
                    seat,
                    &format!("how deep the bead sits in the face, a share of its diameter from {lo} to {hi}"),
                ));
            }
            Ok(Element::Bead(Bead {
                diameter_mm: d,
                seat,
            }))
        }
    }
}

/// Validates one `[[pattern]]` (all but its operation) on `sheet`.
pub(super) fn pattern(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    clusters: &BTreeMap<String, Arc<Cluster>>,
    sheet: &Sheet,
    operation: Operation,
    piece: &crate::piece::Piece,
) -> Result<Pattern, DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    let (item, what) = item_of(c, i, pf, clusters)?;
    let given = given_keys(pf);
    let Some((_, keys)) = LAYOUT_KEYS.iter().find(|(l, _)| *l == pf.layout) else {
        return Err(c.bad(
            &key("layout"),
            format!("{:?}", pf.layout),
            "allowed: \"grid\", \"circular\", \"curve\", \"bubbles\"",
        ));
    };
    only_for(
        c,
        &format!("pattern[{i}]"),
        &given,
        keys,
        &format!("layout = {:?}", pf.layout),
    )?;
    let (layout, copies) = match pf.layout.as_str() {
        "grid" => grid_layout(c, i, pf, sheet)?,
        "circular" => circular_layout(c, i, pf, sheet)?,
        "curve" => curve_layout(c, i, pf, sheet)?,
        _ => bubbles_layout(c, i, pf, sheet, piece)?,
    };
    let off_edge = off_edge_of(c, i, pf, &layout, piece)?;
    Ok(Pattern {
        unit: pf.unit.clone(),
        item,
        what,
        layout,
        operation,
        angle: degrees(c, &key("rotate_deg"), pf.rotate_deg, 0.0)?,
        off_edge,
        copies,
        taper: match pf.taper_deg {
            None => 0.0,
            Some(t) if t.is_finite() && (0.0..=30.0).contains(&t) => t.to_radians(),
            Some(t) => return Err(c.bad(&key("taper_deg"), t, "a draft from 0 to 30 degrees")),
        },
    })
}

/// The keys each layout takes.
const LAYOUT_KEYS: [(&str, &[&str]); 4] = [
    (
        "grid",
        &[
            "around",
            "across",
            "margin_mm",
            "pitch_around_mm",
            "pitch_across_mm",
            "shift_around",
            "stagger",
        ],
    ),
    (
        "circular",
        &["centre_mm", "count", "radius_mm", "start_deg", "face"],
    ),
    ("curve", &["curve", "count", "spacing_mm", "orient"]),
    (
        "bubbles",
        &[
            "spacing_mm",
            "margin_mm",
            "bubble_field",
            "min_mm",
            "seed",
            "orient",
            "centre_mm",
        ],
    ),
];

/// Which of the layouts' keys pattern `pf` gives.
fn given_keys(pf: &PatternFile) -> [(&'static str, bool); 18] {
    [
        ("around", pf.around.is_some()),
        ("across", pf.across.is_some()),
        ("margin_mm", pf.margin_mm.is_some()),
        ("pitch_around_mm", pf.pitch_around_mm.is_some()),
        ("pitch_across_mm", pf.pitch_across_mm.is_some()),
        ("stagger", pf.stagger.is_some()),
        ("shift_around", pf.shift_around.is_some()),
        ("centre_mm", pf.centre_mm.is_some()),
        ("count", pf.count.is_some()),
        ("radius_mm", pf.radius_mm.is_some()),
        ("start_deg", pf.start_deg.is_some()),
        ("face", pf.face.is_some()),
        ("curve", pf.curve.is_some()),
        ("spacing_mm", pf.spacing_mm.is_some()),
        ("orient", pf.orient.is_some()),
        ("bubble_field", pf.bubble_field.is_some()),
        ("min_mm", pf.min_mm.is_some()),
        ("seed", pf.seed.is_some()),
    ]
}

/// What pattern `i` does with copies off the piece: as given, or by default what
/// `layout` on `piece` calls for (a grid on a shaped outline keeps the cells that fit).
fn off_edge_of(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    layout: &Layout,
    piece: &crate::piece::Piece,
) -> Result<OffEdge, DesignError> {
    Ok(match pf.off_edge.as_deref() {
        // A grid on a shaped outline keeps the cells that fit.
        None if matches!(layout, Layout::Grid { .. }) && piece.sheet_domain().is_some() => {
            OffEdge::Fit
        }
        None | Some("error") => OffEdge::Error,
        Some("clip") => OffEdge::Clip,
        Some("drop") => OffEdge::Drop,
        Some("fit") => OffEdge::Fit,
        Some(o) => {
            return Err(c.bad(
                &format!("pattern[{i}].off_edge"),
                format!("{o:?}"),
                "allowed: \"error\", \"clip\", \"drop\", \"fit\"",
            ))
        }
    })
}

/// A grid: `around` × `across` copies (or by pitch), with its margin, shift and stagger; and how many copies it makes.
fn grid_layout(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    sheet: &Sheet,
) -> Result<(Layout, usize), DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    let (length, width) = (sheet.size.x, sheet.size.y);
    let around = match (pf.around, pf.pitch_around_mm) {
        (_, None) => whole(c, &key("around"), pf.around, c.limits.motifs)?,
        (None, Some(p)) => {
            let p = c.in_range(&key("pitch_around_mm"), p, 0.05, length)?;
            ((length / p).round() as usize).clamp(1, c.limits.motifs)
        }
        (Some(_), Some(_)) => {
            return Err(c.bad(
                &key("around"),
                "given with pitch_around_mm",
                "give one of around or pitch_around_mm",
            ))
        }
    };
    let mut margin = c.in_range(
        &key("margin_mm"),
        pf.margin_mm.unwrap_or(0.0),
        0.0,
        width / 2.0 - 0.01,
    )?;
    let across = match pf.pitch_across_mm {
        None => whole(c, &key("across"), pf.across, c.limits.motifs)?,
        Some(p) => {
            let p = c.in_range(&key("pitch_across_mm"), p, 0.05, width)?;
            let fit = (((width - 2.0 * margin) / p).floor() as usize).max(1);
            let n = match pf.across {
                None => fit,
                Some(_) => whole(c, &key("across"), pf.across, fit)?,
            };
            // Rows at exactly the pitch, centred: the margin that gives it.
            margin = (width - n as f64 * p) / 2.0;
            n
        }
    };
    let stagger = pf.stagger.unwrap_or(false);
    // A sheet with ends lays its staggered (odd) rows one copy short.
    let short_rows = if stagger && !sheet.periodic_x {
        across / 2
    } else {
        0
    };
    let copies = around.saturating_mul(across) - short_rows.min(around * across);
    Ok((
        Layout::Grid {
            around,
            across,
            margin_mm: margin,
            shift: c.fraction(&key("shift_around"), pf.shift_around.unwrap_or(0.0))?,
            stagger,
        },
        copies,
    ))
}

/// A circle of copies, by default round the piece's middle; and how many.
fn circular_layout(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    sheet: &Sheet,
) -> Result<(Layout, usize), DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    // By default round the piece's middle: a plate's centre; on a band, where the
    // seam crosses its middle line (any point round a band is as central).
    let middle = if sheet.periodic_x {
        [0.0, sheet.size.y / 2.0]
    } else {
        [sheet.size.x / 2.0, sheet.size.y / 2.0]
    };
    let centre = point(
        c,
        &key("centre_mm"),
        pf.centre_mm.unwrap_or(middle),
        10_000.0,
    )?;
    let count = whole(c, &key("count"), pf.count, c.limits.motifs)?;
    let radius = c.in_range(
        &key("radius_mm"),
        pf.radius_mm.unwrap_or(f64::NAN),
        0.0,
        1000.0,
    )?;
    Ok((
        Layout::Circular {
            centre,
            count,
            radius_mm: radius,
            start: degrees(c, &key("start_deg"), pf.start_deg, 90.0)?,
            face_out: face(c, &key("face"), &pf.face)?,
        },
        count,
    ))
}

/// Copies along a curve, by count or arc-length spacing; and how many.
fn curve_layout(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    sheet: &Sheet,
) -> Result<(Layout, usize), DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    let flat = |a: DVec2, b: DVec2| a.distance(b);
    let cf = pf.curve.as_ref().ok_or_else(|| {
        c.bad(
            &key("curve"),
            "missing",
            "curve = { kind = \"line\" | \"arc\" | \"wave\" | \"spline\" | \"border\", … }",
        )
    })?;
    let path = curve(c, &key("curve"), cf, sheet)?;
    let spacing = match (pf.count, pf.spacing_mm) {
        (Some(_), None) => Spacing::Count(whole(c, &key("count"), pf.count, c.limits.motifs)?),
        (None, Some(s)) => Spacing::Pitch(c.in_range(&key("spacing_mm"), s, 0.05, 10_000.0)?),
        _ => {
            return Err(c.bad(
                &key("count"),
                "count and spacing_mm",
                "give one of count or spacing_mm",
            ))
        }
    };
    let tangent = match pf.orient.as_deref() {
        None | Some("tangent") => true,
        Some("up") => false,
        Some(o) => {
            return Err(c.bad(
                &key("orient"),
                format!("{o:?}"),
                "allowed: \"tangent\", \"up\"",
            ))
        }
    };
    let copies = match spacing {
        Spacing::Count(n) => n,
        Spacing::Pitch(p) => {
            let length = pattern::path_length(&path, &flat);
            let n = length / p;
            if n > c.limits.motifs as f64 {
                return Err(c.bad(
                    &key("spacing_mm"),
                    p,
                    &format!("the curve is {length:.1} mm long: that would be {n:.0} copies, more than the limit of {} (raise it with --max-motifs)", c.limits.motifs),
                ));
            }
            (if path.wraps() { n.round() } else { n.floor() }).max(1.0) as usize
        }
    };
    Ok((
        Layout::Curve {
            path,
            spacing,
            tangent,
        },
        copies,
    ))
}

/// Which way pattern `i`'s bubble-packed motifs face, and round which centre.
fn bubble_direction(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    sheet: &Sheet,
) -> Result<Direction, DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    let direction = match pf.orient.as_deref() {
        None | Some("up") => Direction::Up,
        Some("along") => Direction::Along,
        Some(o @ ("out" | "around")) => {
            let centre = point(
                c,
                &key("centre_mm"),
                pf.centre_mm
                    .unwrap_or([sheet.size.x / 2.0, sheet.size.y / 2.0]),
                10_000.0,
            )?;
            if o == "out" {
                Direction::Out(centre)
            } else {
                Direction::Around(centre)
            }
        }
        Some(o) => {
            return Err(c.bad(
                &key("orient"),
                format!("{o:?}"),
                "allowed for bubbles: \"up\", \"along\", \"out\", \"around\"",
            ))
        }
    };
    if pf.centre_mm.is_some() && !matches!(direction, Direction::Out(_) | Direction::Around(_)) {
        return Err(c.bad(
            &key("centre_mm"),
            "given",
            "centre_mm is for orient = \"out\" or \"around\"",
        ));
    }
    Ok(direction)
}

/// Bubbles packed on the face (packed by the layout stage; here the ask is checked and its count estimated).
fn bubbles_layout(
    c: &Check,
    i: usize,
    pf: &PatternFile,
    sheet: &Sheet,
    piece: &crate::piece::Piece,
) -> Result<(Layout, usize), DesignError> {
    let key = |k: &str| format!("pattern[{i}].{k}");
    let short = sheet.size.x.min(sheet.size.y);
    let spacing = c.in_range(
        &key("spacing_mm"),
        pf.spacing_mm.ok_or_else(|| {
            c.bad(
                &key("spacing_mm"),
                "missing",
                "the bubbles' centre-to-centre spacing in mm",
            )
        })?,
        0.3,
        short / 2.0,
    )?;
    let adaptive = match pf.bubble_field.as_deref() {
        None | Some("uniform") => false,
        Some("curvature") => true,
        Some(other) => {
            return Err(c.bad(
                &key("bubble_field"),
                format!("{other:?}"),
                "allowed: \"uniform\", \"curvature\"",
            ))
        }
    };
    if pf.min_mm.is_some() && !adaptive {
        return Err(c.bad(
            &key("min_mm"),
            "given",
            "min_mm is for bubble_field = \"curvature\"",
        ));
    }
    // Only a curvature field has a smallest spacing; its default stays within
    // range for fine spacings (0.3 mm bubbles get 0.2, not an error about a key
    // never given).
    let min_mm = if adaptive {
        c.in_range(
            &key("min_mm"),
            pf.min_mm.unwrap_or((spacing / 2.0).max(0.2).min(spacing)),
            0.2,
            spacing,
        )?
    } else {
        spacing
    };
    let margin_mm = c.in_range(
        &key("margin_mm"),
        pf.margin_mm.unwrap_or(0.6 * spacing),
        0.0,
        short / 2.0 - 0.01,
    )?;
    let seed = match pf.seed {
        None => 1,
        Some(s) if s >= 0 => s as u64,
        Some(s) => return Err(c.bad(&key("seed"), s, "a whole number ≥ 0")),
    };
    // The count before the work: the face's area over a hexagon of the smallest
    // spacing.
    let estimate = crate::pack::expected_count(
        sheet.size.x * sheet.size.y,
        if adaptive { min_mm } else { spacing },
    );
    if estimate > c.limits.motifs as f64 {
        return Err(c.bad(
            &key("spacing_mm"),
            spacing,
            &format!("about {estimate:.0} bubbles, more than the limit of {} motifs: use a larger spacing (or raise the limit with --max-motifs)", c.limits.motifs),
        ));
    }
    let ask = crate::pack::piece::PieceBubbles {
        spacing_mm: spacing,
        adaptive,
        min_mm,
        margin_mm,
        seed,
    };
    let direction = bubble_direction(c, i, pf, sheet)?;
    // The face as a packing domain (its margins checked); the packing itself is
    // the layout's work.
    crate::pack::piece::domain_of(piece, &ask).map_err(|why| match pf.margin_mm {
        Some(_) => c.bad(&key("margin_mm"), margin_mm, &why),
        // The margin by default is 0.6 × the spacing: the spacing moved it.
        None => c.bad(
            &key("spacing_mm"),
            spacing,
            &format!("{why} (the margin by default is 0.6 × spacing_mm)"),
        ),
    })?;
    Ok((
        Layout::Bubbles { ask, direction },
        estimate.round() as usize,
    ))
}

fn curve(c: &Check, key: &str, cf: &CurveFile, sheet: &Sheet) -> Result<Path, DesignError> {
    const FAR: f64 = 10_000.0;
    let width = sheet.size.y;
    Ok(match cf {
        CurveFile::Line { from_mm, to_mm } => {
            let (from, to) = (
                point(c, &format!("{key}.from_mm"), *from_mm, FAR)?,
                point(c, &format!("{key}.to_mm"), *to_mm, FAR)?,
            );
            if from.distance(to) < 0.01 {
                return Err(c.bad(
                    &format!("{key}.to_mm"),
                    format!("[{}, {}]", to.x, to.y),
                    "the line needs two distinct ends",
                ));
            }
            Path::Line { from, to }
        }
        CurveFile::Arc {
            centre_mm,
            radius_mm,
            start_deg,
            end_deg,
        } => Path::Arc {
            centre: point(c, &format!("{key}.centre_mm"), *centre_mm, FAR)?,
            radius: c.in_range(&format!("{key}.radius_mm"), *radius_mm, 0.01, FAR)?,
            start: degrees(c, &format!("{key}.start_deg"), Some(*start_deg), 0.0)?,
            end: degrees(c, &format!("{key}.end_deg"), Some(*end_deg), 0.0)?,
        },
        CurveFile::Wave {
            amplitude_mm,
            waves,
            phase_deg,
            y_mm,
        } => {
            if !sheet.periodic_x {
                return Err(c.bad(
                    key,
                    "\"wave\"",
                    "a wave runs round a piece that closes on itself (a bangle)",
                ));
            }
            Path::Wave {
                y: c.in_range(
                    &format!("{key}.y_mm"),
                    y_mm.unwrap_or(width / 2.0),
                    0.0,
                    width,
                )?,
                amplitude: c.in_range(&format!("{key}.amplitude_mm"), *amplitude_mm, 0.0, width)?,
                waves: whole(c, &format!("{key}.waves"), Some(*waves), 1000)? as u32,
                phase: degrees(c, &format!("{key}.phase_deg"), *phase_deg, 0.0)?,
                length: sheet.size.x,
            }
        }
        CurveFile::Spline { points_mm } => {
            if !(2..=1000).contains(&points_mm.len()) {
                return Err(c.bad(
                    &format!("{key}.points_mm"),
                    format!("{} points", points_mm.len()),
                    "from 2 to 1000 points",
                ));
            }
            let points = points_mm
                .iter()
                .enumerate()
                .map(|(j, p)| point(c, &format!("{key}.points_mm[{j}]"), *p, FAR))
                .collect::<Result<Vec<_>, _>>()?;
            Path::Spline { points }
        }
        CurveFile::Border { edge, offset_mm } => {
            if !sheet.periodic_x {
                return Err(c.bad(
                    key,
                    "\"border\"",
                    "a border runs round a piece that closes on itself (a bangle)",
                ));
            }
            let off = c.in_range(&format!("{key}.offset_mm"), *offset_mm, 0.0, width)?;
            let y = match edge.as_str() {
                "lower" => off,
                "upper" => width - off,
                o => {
                    return Err(c.bad(
                        &format!("{key}.edge"),
                        format!("{o:?}"),
                        "allowed: \"lower\", \"upper\"",
                    ))
                }
            };
            Path::Border {
                y,
                length: sheet.size.x,
            }
        }
    })
}
