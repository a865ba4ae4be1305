//! Constrained sketches: a jeweller's own profile from points, lines, circles and arcs
//! under geometric and dimensional constraints, solved numerically, with the diagnostics
//! a CAD sketcher gives (degrees of freedom and what can still move; redundant and
//! conflicting constraints by name; where an outline is open).
//!
//! Uses [`crate::units`] (a solved sketch is a [`Profile`]) and `geom`. Library
//! units built of arcs have sketches here too ([`LIBRARY`]), which re-solve to the
//! library's closed forms.

mod analysis;
mod dual;
mod equations;
mod expr;
mod shape;
mod solve;
pub mod svg;

use std::collections::BTreeMap;

use glam::DVec2;
use serde::Deserialize;

use equations::Vars;
pub use expr::eval;

use crate::input::InputError;
use crate::units::Profile;

/// Library sketches: (unit name, sketch text).
pub const LIBRARY: &[(&str, &str)] = &[
    ("jau", include_str!("library/jau.toml")),
    ("gole-trikon", include_str!("library/gole-trikon.toml")),
    ("tikhi-choki", include_str!("library/tikhi-choki.toml")),
    ("khanch-koyali", include_str!("library/khanch-koyali.toml")),
];

/// A dimension's value: a number, or an expression over the sketch's parameters.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum Value {
    /// A number, mm or degrees.
    Number(f64),
    /// An expression such as `"size_mm / 2"`.
    Expr(String),
}

/// A line segment between two named points.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LineFile {
    /// Its name.
    pub name: String,
    /// Start point.
    pub from: String,
    /// End point.
    pub to: String,
    /// A helper line, not part of the outline.
    #[serde(default)]
    pub construction: bool,
}

/// A circular arc, counter-clockwise from `start` to `end` about `centre`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ArcFile {
    /// Its name.
    pub name: String,
    /// Centre point.
    pub centre: String,
    /// Start point.
    pub start: String,
    /// End point.
    pub end: String,
    /// A helper arc, not part of the outline.
    #[serde(default)]
    pub construction: bool,
}

/// A full circle.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CircleFile {
    /// Its name.
    pub name: String,
    /// Centre point.
    pub centre: String,
    /// Radius as drawn, mm.
    pub radius: f64,
    /// A helper circle, not the outline.
    #[serde(default)]
    pub construction: bool,
}

/// One constraint.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ConstraintFile {
    /// What it says: `coincident`, `tangent`, `distance`, … (see [`KINDS`]).
    pub kind: String,
    /// The entities it applies to, by name.
    pub on: Vec<String>,
    /// The dimension, for dimensional constraints.
    pub value: Option<Value>,
    /// For `fix`: where (default: where the point is drawn).
    pub at: Option<[f64; 2]>,
}

/// A sketch file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SketchFile {
    /// The profile's name.
    pub name: Option<String>,
    /// The symmetry class it claims (checked): `one-axis`, `two-axes`, `rotational-N`,
    /// `n-sphenoid`, `asymmetric`, …
    pub symmetry: Option<String>,
    /// Named parameters and their defaults.
    #[serde(default)]
    pub parameters: BTreeMap<String, f64>,
    /// Points as drawn: `name = [x, y]`, mm.
    pub points: BTreeMap<String, [f64; 2]>,
    /// Lines.
    #[serde(default, rename = "line")]
    pub lines: Vec<LineFile>,
    /// Arcs.
    #[serde(default, rename = "arc")]
    pub arcs: Vec<ArcFile>,
    /// Circles.
    #[serde(default, rename = "circle")]
    pub circles: Vec<CircleFile>,
    /// Constraints.
    #[serde(default, rename = "constraint")]
    pub constraints: Vec<ConstraintFile>,
}

/// The constraint kinds, with the entities each takes.
pub const KINDS: &[(&str, &str)] = &[
    ("coincident", "point, point"),
    ("point_on_line", "point, line"),
    ("point_on_circle", "point, circle or arc"),
    ("collinear", "line, line"),
    ("concentric", "circle or arc, circle or arc"),
    ("equal_length", "line, line"),
    ("equal_radius", "circle or arc, circle or arc"),
    ("midpoint", "point, line"),
    ("tangent", "line, arc or circle; or arc/circle, arc/circle"),
    ("horizontal", "line; or point, point"),
    ("vertical", "line; or point, point"),
    ("parallel", "line, line"),
    ("perpendicular", "line, line"),
    ("symmetric", "point, point, line (the axis)"),
    ("distance", "point, point; or point, line — with value"),
    ("length", "line — with value"),
    ("radius", "circle or arc — with value"),
    ("diameter", "circle or arc — with value"),
    (
        "angle",
        "line, line — with value in degrees, from the first to the second",
    ),
    ("fix", "point — at its drawn place, or at = [x, y]"),
];

/// Why a sketch could not be read or solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SketchError {
    /// Not TOML, a key the schema does not have, or a value or a reference that is not
    /// allowed: the input error every file gets.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The constraints cannot all hold, or the outline is not one simple closed loop.
    #[error("{file}: {message}")]
    Unsolvable {
        /// The file.
        file: String,
        /// What is wrong, naming constraints and points.
        message: String,
        /// The solve report.
        report: Box<SolveReport>,
    },
}

/// What the solver found, for people.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SolveReport {
    /// `well-constrained`, `under-constrained`, `over-constrained` (redundant but
    /// consistent) or `inconsistent`.
    pub status: String,
    /// Unknowns (point coordinates and radii).
    pub unknowns: usize,
    /// Scalar equations (constraints and the arcs' own).
    pub equations: usize,
    /// Degrees of freedom left: unknowns − rank.
    pub dof: usize,
    /// What can still move (points and radii).
    pub movable: Vec<String>,
    /// Constraints implied by others.
    pub redundant: Vec<String>,
    /// Constraints that cannot hold together.
    pub conflicting: Vec<String>,
    /// Largest residual, mm (or the sine of an angle error).
    pub residual: f64,
    /// Solver iterations.
    pub iterations: usize,
}

/// A parsed sketch, ready to solve with any parameter values.
#[derive(Clone, Debug)]
pub struct Sketch {
    file: String,
    raw: SketchFile,
    point_index: BTreeMap<String, usize>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Entity {
    Point(usize),
    Line(usize),
    Arc(usize),
    Circle(usize),
}

/// A solved sketch.
#[derive(Clone, Debug)]
pub struct Solved {
    /// The outline, counter-clockwise, centred on its bounds.
    pub profile: Profile,
    /// The solver's report.
    pub report: SolveReport,
    /// Every point where it was solved (before centring), mm.
    pub points: BTreeMap<String, DVec2>,
    /// Lines as solved: (name, from, to, construction).
    pub lines: Vec<(String, DVec2, DVec2, bool)>,
    /// Arcs and circles as solved: (name, centre, radius, start angle, sweep, construction).
    pub arcs: Vec<(String, DVec2, f64, f64, f64, bool)>,
    /// Where each constraint is drawn and its mark: (position, label).
    pub marks: Vec<(DVec2, String)>,
    /// The offset that centred the profile: profile = solved + offset.
    pub offset: DVec2,
}

fn entity_kind(e: Entity) -> &'static str {
    match e {
        Entity::Point(_) => "point",
        Entity::Line(_) => "line",
        Entity::Arc(_) => "arc",
        Entity::Circle(_) => "circle",
    }
}

impl Sketch {
    /// Parses sketch text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Sketch, SketchError> {
        let raw: SketchFile = toml::from_str(text).map_err(|e| InputError::Parse {
            file: file.into(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let bad = |key: String, value: String, allowed: &str| {
            SketchError::from(InputError::Invalid {
                file: file.into(),
                key,
                value,
                allowed: allowed.into(),
            })
        };
        if raw.points.is_empty() || raw.points.len() > 2000 {
            return Err(bad(
                "points".into(),
                format!("{} points", raw.points.len()),
                "from 1 to 2000 points",
            ));
        }
        let mut point_index = BTreeMap::new();
        for (i, (name, p)) in raw.points.iter().enumerate() {
            if !p.iter().all(|v| v.is_finite() && v.abs() < 1e4) {
                return Err(bad(
                    format!("points.{name}"),
                    format!("{p:?}"),
                    "two numbers, each within ±10000 mm",
                ));
            }
            point_index.insert(name.clone(), i);
        }
        for (k, v) in &raw.parameters {
            if !v.is_finite() {
                return Err(bad(
                    format!("parameters.{k}"),
                    v.to_string(),
                    "a finite number",
                ));
            }
        }
        let s = Sketch {
            file: file.into(),
            raw,
            point_index,
        };
        // Every reference resolves and every name is unique.
        let mut names = BTreeMap::new();
        for n in s.raw.points.keys() {
            names.insert(n.clone(), ());
        }
        for n in s
            .raw
            .lines
            .iter()
            .map(|l| &l.name)
            .chain(s.raw.arcs.iter().map(|a| &a.name))
            .chain(s.raw.circles.iter().map(|c| &c.name))
        {
            if names.insert(n.clone(), ()).is_some() {
                return Err(bad(
                    n.clone(),
                    "a second entity".into(),
                    "each point, line, arc and circle needs its own name",
                ));
            }
        }
        for (i, l) in s.raw.lines.iter().enumerate() {
            s.point(&format!("line[{i}].from"), &l.from)?;
            s.point(&format!("line[{i}].to"), &l.to)?;
            if l.from == l.to {
                return Err(bad(
                    format!("line[{i}].to"),
                    format!("{:?}", l.to),
                    "a line needs two different points",
                ));
            }
        }
        for (i, a) in s.raw.arcs.iter().enumerate() {
            for (k, p) in [("centre", &a.centre), ("start", &a.start), ("end", &a.end)] {
                s.point(&format!("arc[{i}].{k}"), p)?;
            }
            if a.start == a.end || a.start == a.centre || a.end == a.centre {
                return Err(bad(format!("arc[{i}]"), format!("{:?}", a.name), "an arc needs a centre, a start and an end, all different points (a whole circle is a [[circle]])"));
            }
        }
        for (i, c) in s.raw.circles.iter().enumerate() {
            s.point(&format!("circle[{i}].centre"), &c.centre)?;
            if !(c.radius.is_finite() && c.radius > 0.0) {
                return Err(bad(
                    format!("circle[{i}].radius"),
                    c.radius.to_string(),
                    "a positive number of mm",
                ));
            }
        }
        for (i, c) in s.raw.constraints.iter().enumerate() {
            if !KINDS.iter().any(|(k, _)| *k == c.kind) {
                let kinds: Vec<&str> = KINDS.iter().map(|(k, _)| *k).collect();
                return Err(bad(
                    format!("constraint[{i}].kind"),
                    format!("{:?}", c.kind),
                    &format!("allowed: {}", kinds.join(", ")),
                ));
            }
            for (j, n) in c.on.iter().enumerate() {
                s.entity(&format!("constraint[{i}].on[{j}]"), n)?;
            }
        }
        Ok(s)
    }

    /// The sketch's parameters and their defaults.
    pub fn parameters(&self) -> &BTreeMap<String, f64> {
        &self.raw.parameters
    }

    fn bad(&self, key: &str, value: impl std::fmt::Display, allowed: &str) -> SketchError {
        InputError::Invalid {
            file: self.file.clone(),
            key: key.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
        .into()
    }

    fn point(&self, key: &str, name: &str) -> Result<usize, SketchError> {
        self.point_index.get(name).copied().ok_or_else(|| {
            self.bad(
                key,
                format!("{name:?}"),
                &format!(
                    "a point: {}",
                    self.raw
                        .points
                        .keys()
                        .cloned()
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })
    }

    fn entity(&self, key: &str, name: &str) -> Result<Entity, SketchError> {
        if let Some(&i) = self.point_index.get(name) {
            return Ok(Entity::Point(i));
        }
        if let Some(i) = self.raw.lines.iter().position(|l| l.name == name) {
            return Ok(Entity::Line(i));
        }
        if let Some(i) = self.raw.arcs.iter().position(|a| a.name == name) {
            return Ok(Entity::Arc(i));
        }
        if let Some(i) = self.raw.circles.iter().position(|c| c.name == name) {
            return Ok(Entity::Circle(i));
        }
        Err(self.bad(
            key,
            format!("{name:?}"),
            "the name of a point, line, arc or circle of this sketch",
        ))
    }

    fn describe(&self, owner: usize) -> String {
        let nc = self.raw.constraints.len();
        if owner < nc {
            let c = &self.raw.constraints[owner];
            let value = match &c.value {
                Some(Value::Number(v)) => format!(" = {v}"),
                Some(Value::Expr(e)) => format!(" = {e}"),
                None => String::new(),
            };
            format!("constraint[{owner}] {} {}{value}", c.kind, c.on.join(" "))
        } else {
            format!(
                "arc {:?} (its ends on its circle)",
                self.raw.arcs[(owner - nc).min(self.raw.arcs.len().saturating_sub(1))].name
            )
        }
    }

    /// Solves with `overrides` on top of the default parameters.
    pub fn solve(&self, overrides: &BTreeMap<String, f64>) -> Result<Solved, SketchError> {
        let params = self.parameters_with(overrides)?;
        let x0 = self.unknowns();
        let class = self.classes();
        let (eqs, marks) = self.equations(&Vars::new(self, &x0, &class), &params)?;
        if eqs.len() > 5000 {
            return Err(self.bad(
                "constraint",
                format!("{} equations", eqs.len()),
                "at most 5000 scalar equations",
            ));
        }
        let out = solve::solve(&eqs, &x0, 200);
        let analysis = solve::analyse(&eqs, &out.x);
        let v = Vars::new(self, &out.x, &class);
        let report = self.report(&v, &eqs, &out, &analysis);
        if !out.converged {
            return Err(self.unsolvable(
                format!(
                    "the constraints cannot all hold (largest residual {:.3e} mm after {} iterations); conflicting: {}",
                    out.residual,
                    out.iterations,
                    report.conflicting.join("; ")
                ),
                &report,
            ));
        }
        self.solved(&v, report, marks)
    }

    /// The sketch's parameters with `overrides` (each one it has, finite) on top.
    fn parameters_with(
        &self,
        overrides: &BTreeMap<String, f64>,
    ) -> Result<BTreeMap<String, f64>, SketchError> {
        let mut params = self.raw.parameters.clone();
        for (k, v) in overrides {
            if !params.contains_key(k) {
                return Err(self.bad(
                    &format!("parameter {k}"),
                    v,
                    &format!(
                        "parameters of this sketch: {}",
                        params.keys().cloned().collect::<Vec<_>>().join(", ")
                    ),
                ));
            }
            if !v.is_finite() {
                return Err(self.bad(&format!("parameter {k}"), v, "a finite number"));
            }
            params.insert(k.clone(), *v);
        }
        Ok(params)
    }

    /// A sketch that does not solve into a profile: why, with the solver's report.
    fn unsolvable(&self, message: String, report: &SolveReport) -> SketchError {
        SketchError::Unsolvable {
            file: self.file.clone(),
            message,
            report: Box::new(report.clone()),
        }
    }
}

fn mark_label(kind: &str, value: &Option<Value>) -> String {
    let v = match value {
        Some(Value::Number(v)) => format!("{v}"),
        Some(Value::Expr(e)) => e.clone(),
        None => String::new(),
    };
    match kind {
        "coincident" => "•".into(),
        "point_on_line" | "point_on_circle" => "on".into(),
        "collinear" => "col".into(),
        "concentric" => "◎".into(),
        "equal_length" | "equal_radius" => "=".into(),
        "midpoint" => "mid".into(),
        "tangent" => "T".into(),
        "horizontal" => "H".into(),
        "vertical" => "V".into(),
        "parallel" => "∥".into(),
        "perpendicular" => "⊥".into(),
        "symmetric" => "sym".into(),
        "distance" | "length" => format!("↔ {v}"),
        "radius" => format!("R {v}"),
        "diameter" => format!("⌀ {v}"),
        "angle" => format!("∠ {v}°"),
        "fix" => "fix".into(),
        other => other.into(),
    }
}

/// The library sketch of unit `name`, if it has one.
pub fn library(name: &str) -> Option<Sketch> {
    LIBRARY
        .iter()
        .find(|(n, _)| *n == name)
        .and_then(|(n, text)| Sketch::parse(text, &format!("library sketch {n}")).ok())
}

#[cfg(test)]
mod tests;
