//! Constrained sketches: a jeweller's own profile from points, lines, circles and arcs
//! under geometric and dimensional constraints, solved numerically, with the diagnostics
//! a CAD sketcher gives (degrees of freedom and what can still move; redundant and
//! conflicting constraints by name; where an outline is open).
//!
//! Uses [`crate::units`] (a solved sketch is a [`Profile`]) and [`crate::geom`]. Library
//! units built of arcs have sketches here too ([`LIBRARY`]), which re-solve to the
//! library's closed forms.

mod dual;
mod expr;
mod solve;
pub mod svg;

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use glam::DVec2;
use serde::Deserialize;

pub use expr::eval;
use solve::{Equation, Residual};

use crate::geom::Tolerance;
use crate::units::{Profile, Segment, Symmetry};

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
pub struct LineFile {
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
pub struct ArcFile {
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
pub struct CircleFile {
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
pub struct ConstraintFile {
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
pub struct SketchFile {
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
    /// Not TOML, or a key the schema does not have.
    #[error("{file}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// The parser's account.
        message: String,
    },
    /// A value or a reference that is not allowed.
    #[error("{file}: {key} = {value}: {allowed}")]
    Invalid {
        /// The file.
        file: String,
        /// The key.
        key: String,
        /// The value.
        value: String,
        /// What is allowed.
        allowed: String,
    },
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
        let raw: SketchFile = toml::from_str(text).map_err(|e| SketchError::Parse {
            file: file.into(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let bad = |key: String, value: String, allowed: &str| SketchError::Invalid {
            file: file.into(),
            key,
            value,
            allowed: allowed.into(),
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
        SketchError::Invalid {
            file: self.file.clone(),
            key: key.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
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
        // Unknowns: point coordinates, then one radius per arc and per circle.
        let np = self.raw.points.len();
        let mut x: Vec<f64> = self
            .raw
            .points
            .values()
            .flat_map(|p| [p[0], p[1]])
            .collect();
        let drawn = |i: usize| DVec2::new(x[2 * i], x[2 * i + 1]);
        let arc_r0: Vec<f64> = self
            .raw
            .arcs
            .iter()
            .map(|a| drawn(self.point_index[&a.start]).distance(drawn(self.point_index[&a.centre])))
            .collect();
        x.extend(arc_r0);
        x.extend(self.raw.circles.iter().map(|c| c.radius));
        let pt = |i: usize| DVec2::new(x[2 * i], x[2 * i + 1]);
        let arc_r = |i: usize| 2 * np + i;
        let circle_r = |i: usize| 2 * np + self.raw.arcs.len() + i;
        let xs = |i: usize| [2 * i, 2 * i + 1];

        // Points made one by coincident constraints (for shared-end tangency and loops).
        let mut parent: Vec<usize> = (0..np).collect();
        fn find(p: &mut [usize], i: usize) -> usize {
            let mut r = i;
            while p[r] != r {
                r = p[r];
            }
            let mut j = i;
            while p[j] != r {
                let next = p[j];
                p[j] = r;
                j = next;
            }
            r
        }
        for c in &self.raw.constraints {
            if c.kind == "coincident" && c.on.len() == 2 {
                if let (Some(&a), Some(&b)) = (
                    self.point_index.get(&c.on[0]),
                    self.point_index.get(&c.on[1]),
                ) {
                    let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
                    parent[ra] = rb;
                }
            }
        }
        let class: Vec<usize> = (0..np).map(|i| find(&mut parent, i)).collect();

        let line_pts = |i: usize| {
            (
                self.point_index[&self.raw.lines[i].from],
                self.point_index[&self.raw.lines[i].to],
            )
        };
        // (centre point, radius unknown, end points)
        let curve = |e: Entity| -> Option<(usize, usize, Vec<usize>)> {
            match e {
                Entity::Arc(i) => {
                    let a = &self.raw.arcs[i];
                    Some((
                        self.point_index[&a.centre],
                        arc_r(i),
                        vec![self.point_index[&a.start], self.point_index[&a.end]],
                    ))
                }
                Entity::Circle(i) => Some((
                    self.point_index[&self.raw.circles[i].centre],
                    circle_r(i),
                    vec![],
                )),
                _ => None,
            }
        };

        let mut eqs: Vec<Equation> = Vec::new();
        let mut marks: Vec<(Vec<usize>, String)> = Vec::new();
        let lin = |owner: usize, terms: &[(usize, f64)], k: f64| Equation {
            owner,
            vars: terms.iter().map(|t| t.0).collect(),
            residual: Residual::Linear {
                coeffs: terms.iter().map(|t| t.1).collect(),
                k,
            },
        };
        let signed = |p: DVec2, a: DVec2, b: DVec2| (b - a).perp_dot(p - a) / (b - a).length();
        for (ci, c) in self.raw.constraints.iter().enumerate() {
            let key = format!("constraint[{ci}]");
            let on: Vec<Entity> =
                c.on.iter()
                    .enumerate()
                    .map(|(j, n)| self.entity(&format!("{key}.on[{j}]"), n))
                    .collect::<Result<_, _>>()?;
            let allowed = KINDS.iter().find(|(k, _)| *k == c.kind).map_or("", |k| k.1);
            let wrong = || {
                self.bad(
                    &format!("{key}.on"),
                    format!(
                        "[{}]",
                        on.iter()
                            .map(|e| entity_kind(*e))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                    &format!("{} takes {allowed}", c.kind),
                )
            };
            let value = || -> Result<f64, SketchError> {
                match &c.value {
                    Some(Value::Number(v)) if v.is_finite() => Ok(*v),
                    Some(Value::Number(v)) => {
                        Err(self.bad(&format!("{key}.value"), v, "a finite number"))
                    }
                    Some(Value::Expr(e)) => eval(e, &params)
                        .map_err(|m| self.bad(&format!("{key}.value"), format!("{e:?}"), &m)),
                    None => Err(self.bad(
                        &format!("{key}.value"),
                        "missing",
                        &format!("{} needs a value", c.kind),
                    )),
                }
            };
            if c.value.is_some()
                && !matches!(
                    c.kind.as_str(),
                    "distance" | "length" | "radius" | "diameter" | "angle"
                )
            {
                return Err(self.bad(
                    &format!("{key}.value"),
                    "given",
                    &format!("{} takes no value", c.kind),
                ));
            }
            let pts_marked: Vec<usize>;
            let before = eqs.len();
            let on = on.clone();
            match (c.kind.as_str(), on.as_slice()) {
                ("coincident", [Entity::Point(p), Entity::Point(q)]) => {
                    eqs.push(lin(ci, &[(xs(*p)[0], 1.0), (xs(*q)[0], -1.0)], 0.0));
                    eqs.push(lin(ci, &[(xs(*p)[1], 1.0), (xs(*q)[1], -1.0)], 0.0));
                    pts_marked = vec![*p];
                }
                ("point_on_line", [Entity::Point(p), Entity::Line(l)]) => {
                    let (a, b) = line_pts(*l);
                    eqs.push(Equation {
                        owner: ci,
                        vars: [xs(*p), xs(a), xs(b)].concat(),
                        residual: Residual::FromLine { side: 1.0, d: 0.0 },
                    });
                    pts_marked = vec![*p];
                }
                (
                    "point_on_circle",
                    [Entity::Point(p), e @ (Entity::Arc(_) | Entity::Circle(_))],
                ) => {
                    let Some((cp, r, _)) = curve(*e) else {
                        return Err(wrong());
                    };
                    eqs.push(Equation {
                        owner: ci,
                        vars: [xs(*p).as_slice(), &xs(cp), &[r]].concat(),
                        residual: Residual::OnCircle,
                    });
                    pts_marked = vec![*p];
                }
                ("collinear", [Entity::Line(l1), Entity::Line(l2)]) => {
                    let (a, b) = line_pts(*l1);
                    let (c2, d2) = line_pts(*l2);
                    for p in [c2, d2] {
                        eqs.push(Equation {
                            owner: ci,
                            vars: [xs(p), xs(a), xs(b)].concat(),
                            residual: Residual::FromLine { side: 1.0, d: 0.0 },
                        });
                    }
                    pts_marked = vec![a, b, c2, d2];
                }
                (
                    "concentric",
                    [e1 @ (Entity::Arc(_) | Entity::Circle(_)), e2 @ (Entity::Arc(_) | Entity::Circle(_))],
                ) => {
                    let (Some((p, _, _)), Some((q, _, _))) = (curve(*e1), curve(*e2)) else {
                        return Err(wrong());
                    };
                    eqs.push(lin(ci, &[(xs(p)[0], 1.0), (xs(q)[0], -1.0)], 0.0));
                    eqs.push(lin(ci, &[(xs(p)[1], 1.0), (xs(q)[1], -1.0)], 0.0));
                    pts_marked = vec![p];
                }
                ("equal_length", [Entity::Line(l1), Entity::Line(l2)]) => {
                    let (a, b) = line_pts(*l1);
                    let (c2, d2) = line_pts(*l2);
                    eqs.push(Equation {
                        owner: ci,
                        vars: [xs(a), xs(b), xs(c2), xs(d2)].concat(),
                        residual: Residual::EqualLength,
                    });
                    pts_marked = vec![a, b, c2, d2];
                }
                (
                    "equal_radius",
                    [e1 @ (Entity::Arc(_) | Entity::Circle(_)), e2 @ (Entity::Arc(_) | Entity::Circle(_))],
                ) => {
                    let (Some((p, r1, _)), Some((q, r2, _))) = (curve(*e1), curve(*e2)) else {
                        return Err(wrong());
                    };
                    eqs.push(lin(ci, &[(r1, 1.0), (r2, -1.0)], 0.0));
                    pts_marked = vec![p, q];
                }
                ("midpoint", [Entity::Point(p), Entity::Line(l)]) => {
                    let (a, b) = line_pts(*l);
                    for k in 0..2 {
                        eqs.push(lin(
                            ci,
                            &[(xs(*p)[k], 1.0), (xs(a)[k], -0.5), (xs(b)[k], -0.5)],
                            0.0,
                        ));
                    }
                    pts_marked = vec![*p];
                }
                ("tangent", [Entity::Line(l), e @ (Entity::Arc(_) | Entity::Circle(_))])
                | ("tangent", [e @ (Entity::Arc(_) | Entity::Circle(_)), Entity::Line(l)]) => {
                    let (a, b) = line_pts(*l);
                    let Some((cp, r, ends)) = curve(*e) else {
                        return Err(wrong());
                    };
                    let shared = [a, b]
                        .into_iter()
                        .find(|p| ends.iter().any(|q| class[*q] == class[*p]));
                    match shared {
                        Some(p) => {
                            // The radius to the shared end is perpendicular to the line.
                            eqs.push(Equation {
                                owner: ci,
                                vars: [xs(cp), xs(p), xs(a), xs(b)].concat(),
                                residual: Residual::Angle { cos: 0.0, sin: 1.0 },
                            });
                            pts_marked = vec![p];
                        }
                        None => {
                            let side = signed(pt(cp), pt(a), pt(b)).signum();
                            let side = if side == 0.0 { 1.0 } else { side };
                            eqs.push(Equation {
                                owner: ci,
                                vars: [xs(cp).as_slice(), &xs(a), &xs(b), &[r]].concat(),
                                residual: Residual::LineTangent { side },
                            });
                            pts_marked = vec![a, b];
                        }
                    }
                }
                (
                    "tangent",
                    [e1 @ (Entity::Arc(_) | Entity::Circle(_)), e2 @ (Entity::Arc(_) | Entity::Circle(_))],
                ) => {
                    let (Some((c1, r1, ends1)), Some((c2, r2, ends2))) = (curve(*e1), curve(*e2))
                    else {
                        return Err(wrong());
                    };
                    let shared = ends1
                        .iter()
                        .copied()
                        .find(|p| ends2.iter().any(|q| class[*q] == class[*p]));
                    match shared {
                        Some(p) => {
                            // Both centres on one line through the shared end.
                            eqs.push(Equation {
                                owner: ci,
                                vars: [xs(c1), xs(p), xs(c2), xs(p)].concat(),
                                residual: Residual::Angle { cos: 1.0, sin: 0.0 },
                            });
                            pts_marked = vec![p];
                        }
                        None => {
                            let d = pt(c1).distance(pt(c2));
                            let (ra, rb) = (x[r1], x[r2]);
                            let external = (d - (ra + rb)).abs() <= (d - (ra - rb).abs()).abs();
                            let order = if ra >= rb { 1.0 } else { -1.0 };
                            eqs.push(Equation {
                                owner: ci,
                                vars: [xs(c1).as_slice(), &xs(c2), &[r1, r2]].concat(),
                                residual: Residual::CentreDistance {
                                    s: if external { 1.0 } else { -1.0 },
                                    order,
                                },
                            });
                            pts_marked = vec![c1, c2];
                        }
                    }
                }
                (
                    "horizontal" | "vertical",
                    [Entity::Line(_)] | [Entity::Point(_), Entity::Point(_)],
                ) => {
                    let (a, b) = match on.as_slice() {
                        [Entity::Line(l)] => line_pts(*l),
                        [Entity::Point(p), Entity::Point(q)] => (*p, *q),
                        _ => return Err(wrong()),
                    };
                    let k = usize::from(c.kind == "horizontal");
                    eqs.push(lin(ci, &[(xs(a)[k], 1.0), (xs(b)[k], -1.0)], 0.0));
                    pts_marked = vec![a, b];
                }
                ("parallel" | "perpendicular", [Entity::Line(l1), Entity::Line(l2)]) => {
                    let (a, b) = line_pts(*l1);
                    let (c2, d2) = line_pts(*l2);
                    let (cos, sin) = if c.kind == "parallel" {
                        (1.0, 0.0)
                    } else {
                        (0.0, 1.0)
                    };
                    eqs.push(Equation {
                        owner: ci,
                        vars: [xs(a), xs(b), xs(c2), xs(d2)].concat(),
                        residual: Residual::Angle { cos, sin },
                    });
                    pts_marked = vec![a, b, c2, d2];
                }
                ("symmetric", [Entity::Point(p), Entity::Point(q), Entity::Line(l)]) => {
                    let (a, b) = line_pts(*l);
                    eqs.push(Equation {
                        owner: ci,
                        vars: [xs(*p), xs(*q), xs(a), xs(b)].concat(),
                        residual: Residual::MidOnLine,
                    });
                    eqs.push(Equation {
                        owner: ci,
                        vars: [xs(*p), xs(*q), xs(a), xs(b)].concat(),
                        residual: Residual::Angle { cos: 0.0, sin: 1.0 },
                    });
                    pts_marked = vec![*p, *q];
                }
                ("distance", [Entity::Point(p), Entity::Point(q)]) => {
                    let d = value()?;
                    eqs.push(Equation {
                        owner: ci,
                        vars: [xs(*p), xs(*q)].concat(),
                        residual: Residual::Distance { d },
                    });
                    pts_marked = vec![*p, *q];
                }
                ("distance", [Entity::Point(p), Entity::Line(l)])
                | ("distance", [Entity::Line(l), Entity::Point(p)]) => {
                    let d = value()?;
                    let (a, b) = line_pts(*l);
                    let side = signed(pt(*p), pt(a), pt(b)).signum();
                    let side = if side == 0.0 { 1.0 } else { side };
                    eqs.push(Equation {
                        owner: ci,
                        vars: [xs(*p), xs(a), xs(b)].concat(),
                        residual: Residual::FromLine { side, d },
                    });
                    pts_marked = vec![*p];
                }
                ("length", [Entity::Line(l)]) => {
                    let d = value()?;
                    let (a, b) = line_pts(*l);
                    eqs.push(Equation {
                        owner: ci,
                        vars: [xs(a), xs(b)].concat(),
                        residual: Residual::Distance { d },
                    });
                    pts_marked = vec![a, b];
                }
                ("radius" | "diameter", [e @ (Entity::Arc(_) | Entity::Circle(_))]) => {
                    let v = value()?;
                    let v = if c.kind == "diameter" { v / 2.0 } else { v };
                    let Some((cp, r, _)) = curve(*e) else {
                        return Err(wrong());
                    };
                    eqs.push(lin(ci, &[(r, 1.0)], -v));
                    pts_marked = vec![cp];
                }
                ("angle", [Entity::Line(l1), Entity::Line(l2)]) => {
                    let t = value()?.to_radians();
                    let (a, b) = line_pts(*l1);
                    let (c2, d2) = line_pts(*l2);
                    eqs.push(Equation {
                        owner: ci,
                        vars: [xs(a), xs(b), xs(c2), xs(d2)].concat(),
                        residual: Residual::Angle {
                            cos: t.cos(),
                            sin: t.sin(),
                        },
                    });
                    pts_marked = vec![a, b, c2, d2];
                }
                ("fix", [Entity::Point(p)]) => {
                    let at = match c.at {
                        Some(a) if a.iter().all(|v| v.is_finite()) => DVec2::new(a[0], a[1]),
                        Some(a) => {
                            return Err(self.bad(
                                &format!("{key}.at"),
                                format!("{a:?}"),
                                "two finite numbers",
                            ))
                        }
                        None => pt(*p),
                    };
                    eqs.push(lin(ci, &[(xs(*p)[0], 1.0)], -at.x));
                    eqs.push(lin(ci, &[(xs(*p)[1], 1.0)], -at.y));
                    pts_marked = vec![*p];
                }
                _ => return Err(wrong()),
            }
            debug_assert!(eqs.len() > before);
            marks.push((pts_marked, mark_label(&c.kind, &c.value)));
        }
        let nc = self.raw.constraints.len();
        for (i, a) in self.raw.arcs.iter().enumerate() {
            let cp = self.point_index[&a.centre];
            for p in [&a.start, &a.end] {
                eqs.push(Equation {
                    owner: nc + i,
                    vars: [xs(self.point_index[p]).as_slice(), &xs(cp), &[arc_r(i)]].concat(),
                    residual: Residual::OnCircle,
                });
            }
        }
        if eqs.len() > 5000 {
            return Err(self.bad(
                "constraint",
                format!("{} equations", eqs.len()),
                "at most 5000 scalar equations",
            ));
        }

        let out = solve::solve(&eqs, &x, 200);
        let analysis = solve::analyse(&eqs, &out.x);
        let x = out.x.clone();
        let pt = |i: usize| DVec2::new(x[2 * i], x[2 * i + 1]);
        let names: Vec<&String> = self.raw.points.keys().collect();
        let mut movable = Vec::new();
        for (i, n) in names.iter().enumerate() {
            if analysis.free[2 * i] || analysis.free[2 * i + 1] {
                movable.push((*n).clone());
            }
        }
        for (i, a) in self.raw.arcs.iter().enumerate() {
            if analysis.free[arc_r(i)] {
                movable.push(format!("{}.radius", a.name));
            }
        }
        for (i, c) in self.raw.circles.iter().enumerate() {
            if analysis.free[circle_r(i)] {
                movable.push(format!("{}.radius", c.name));
            }
        }
        let owners = |list: &[usize]| {
            let mut v: Vec<usize> = list.iter().map(|&e| eqs[e].owner).collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let (mut redundant, mut conflicting) = (Vec::new(), Vec::new());
        let holds = |e: usize| {
            let local: Vec<dual::Dual> = eqs[e]
                .vars
                .iter()
                .map(|&k| dual::Dual::constant(x[k]))
                .collect();
            eqs[e].residual.eval(&local).v.abs() <= solve::TOLERANCE
        };
        for (e, with) in &analysis.dependent {
            let group = owners(with);
            let own = eqs[*e].owner;
            let text = format!(
                "{} (implied by {})",
                self.describe(own),
                group
                    .iter()
                    .filter(|&&g| g != own)
                    .map(|&g| self.describe(g))
                    .collect::<Vec<_>>()
                    .join("; ")
            );
            let all: Vec<usize> = with.iter().copied().chain([*e]).collect();
            if out.converged && all.iter().all(|&k| holds(k)) {
                if !redundant.contains(&text) {
                    redundant.push(text);
                }
            } else {
                for g in owners(&all) {
                    let d = self.describe(g);
                    if !conflicting.contains(&d) {
                        conflicting.push(d);
                    }
                }
            }
        }
        if !out.converged {
            for (e, eq) in eqs.iter().enumerate() {
                if !holds(e) {
                    let d = self.describe(eq.owner);
                    if !conflicting.contains(&d) {
                        conflicting.push(d);
                    }
                }
            }
        }
        let dof = x.len() - analysis.rank;
        let status = if !out.converged {
            "inconsistent"
        } else if !redundant.is_empty() {
            "over-constrained"
        } else if dof > 0 {
            "under-constrained"
        } else {
            "well-constrained"
        };
        let report = SolveReport {
            status: status.into(),
            unknowns: x.len(),
            equations: eqs.len(),
            dof,
            movable,
            redundant,
            conflicting,
            residual: out.residual,
            iterations: out.iterations,
        };
        let fail = |message: String, report: &SolveReport| SketchError::Unsolvable {
            file: self.file.clone(),
            message,
            report: Box::new(report.clone()),
        };
        if !out.converged {
            return Err(fail(
                format!(
                    "the constraints cannot all hold (largest residual {:.3e} mm after {} iterations); conflicting: {}",
                    out.residual,
                    out.iterations,
                    report.conflicting.join("; ")
                ),
                &report,
            ));
        }

        // The solved geometry.
        let lines: Vec<(String, DVec2, DVec2, bool)> = self
            .raw
            .lines
            .iter()
            .map(|l| {
                (
                    l.name.clone(),
                    pt(self.point_index[&l.from]),
                    pt(self.point_index[&l.to]),
                    l.construction,
                )
            })
            .collect();
        let mut arcs: Vec<(String, DVec2, f64, f64, f64, bool)> = Vec::new();
        for (i, a) in self.raw.arcs.iter().enumerate() {
            let c = pt(self.point_index[&a.centre]);
            let (s, e) = (
                pt(self.point_index[&a.start]) - c,
                pt(self.point_index[&a.end]) - c,
            );
            let start = s.to_angle();
            let mut sweep = (e.to_angle() - start).rem_euclid(TAU);
            if sweep < 1e-12 {
                sweep = TAU;
            }
            arcs.push((a.name.clone(), c, x[arc_r(i)], start, sweep, a.construction));
        }
        for (i, c) in self.raw.circles.iter().enumerate() {
            arcs.push((
                c.name.clone(),
                pt(self.point_index[&c.centre]),
                x[circle_r(i)],
                0.0,
                TAU,
                c.construction,
            ));
        }
        let segments = self.outline(&x, &class, &report, &fail)?;
        let name = self.raw.name.clone().unwrap_or_else(|| "sketch".into());
        let raw_profile = Profile {
            name,
            segments,
            symmetry: Symmetry::Asymmetric,
        };
        let (lo, hi) = raw_profile.bounds();
        let claim = match &self.raw.symmetry {
            Some(c) => Some(symmetry_class(c).ok_or_else(|| {
                self.bad("symmetry", format!("{c:?}"), "one-axis, two-axes, rotational-N, c-sphenoid, n-sphenoid, conjoined, circular, asymmetric")
            })?),
            None => None,
        };
        // Centred on its bounds; a shape that turns onto itself, on the point it turns about
        // (its centroid).
        let offset = match claim {
            Some(Symmetry::Rotational(_) | Symmetry::NSphenoid) => {
                let o = raw_profile.outline(
                    Tolerance::new(
                        ((hi - lo).max_element() * 1e-4)
                            .clamp(Tolerance::MIN_MM, Tolerance::MAX_MM),
                    )
                    .unwrap_or_default(),
                );
                -centroid(&o.points)
            }
            _ => -0.5 * (lo + hi),
        };
        let mut profile = raw_profile.transformed(crate::units::Similarity {
            scale: 1.0,
            angle: 0.0,
            offset,
        });
        if profile.area() < 0.0 {
            profile.segments = reverse(&profile.segments);
        }
        let size = (hi - lo).max_element();
        let tol = Tolerance::new((size * 1e-3).clamp(Tolerance::MIN_MM, Tolerance::MAX_MM))
            .unwrap_or_default();
        if !profile.outline(tol).is_simple() {
            return Err(fail("the solved outline crosses itself".into(), &report));
        }
        if let Some(claim) = claim {
            profile.symmetry = claim;
            let r = profile.symmetry_residual();
            if r > 1e-6 * size.max(1.0) {
                return Err(fail(
                    format!(
                        "the solved outline is not {} (residual {r:.3e} mm)",
                        profile.symmetry
                    ),
                    &report,
                ));
            }
        }
        let marks = marks
            .into_iter()
            .map(|(ps, label)| {
                let at = ps.iter().map(|&p| pt(p)).fold(DVec2::ZERO, |a, b| a + b)
                    / ps.len().max(1) as f64;
                (at, label)
            })
            .collect();
        let points = names
            .iter()
            .enumerate()
            .map(|(i, n)| ((*n).clone(), pt(i)))
            .collect();
        Ok(Solved {
            profile,
            report,
            points,
            lines,
            arcs,
            marks,
            offset,
        })
    }

    /// The outline: every non-construction line and arc, walked end to end into one loop
    /// (or a single non-construction circle).
    fn outline(
        &self,
        x: &[f64],
        class: &[usize],
        report: &SolveReport,
        fail: &dyn Fn(String, &SolveReport) -> SketchError,
    ) -> Result<Vec<Segment>, SketchError> {
        let pt = |i: usize| DVec2::new(x[2 * i], x[2 * i + 1]);
        let np = self.raw.points.len();
        let circles: Vec<&CircleFile> = self
            .raw
            .circles
            .iter()
            .filter(|c| !c.construction)
            .collect();
        // (from class, to class, segment forward)
        let mut edges: Vec<(usize, usize, Segment)> = Vec::new();
        for l in self.raw.lines.iter().filter(|l| !l.construction) {
            let (a, b) = (self.point_index[&l.from], self.point_index[&l.to]);
            edges.push((
                class[a],
                class[b],
                Segment::Line {
                    from: pt(a),
                    to: pt(b),
                },
            ));
        }
        for (i, a) in self.raw.arcs.iter().enumerate() {
            if a.construction {
                continue;
            }
            let c = pt(self.point_index[&a.centre]);
            let (s, e) = (self.point_index[&a.start], self.point_index[&a.end]);
            let start = (pt(s) - c).to_angle();
            let sweep = ((pt(e) - c).to_angle() - start).rem_euclid(TAU);
            edges.push((
                class[s],
                class[e],
                Segment::Arc {
                    centre: c,
                    radius: x[2 * np + i],
                    start,
                    sweep,
                },
            ));
        }
        if edges.is_empty() {
            return match circles.as_slice() {
                [c] => {
                    let i = self.raw.circles.iter().position(|k| k.name == c.name).unwrap_or(0);
                    Ok(vec![Segment::Arc { centre: pt(self.point_index[&c.centre]), radius: x[2 * np + self.raw.arcs.len() + i], start: 0.0, sweep: TAU }])
                }
                _ => Err(fail("the sketch has no outline: draw lines and arcs (not construction) that close into a loop, or one circle".into(), report)),
            };
        }
        if !circles.is_empty() {
            return Err(fail(format!("circle {:?} cannot be part of an outline of lines and arcs; mark it construction = true", circles[0].name), report));
        }
        let names: Vec<&String> = self.raw.points.keys().collect();
        let mut degree: BTreeMap<usize, usize> = BTreeMap::new();
        for (a, b, _) in &edges {
            *degree.entry(*a).or_default() += 1;
            *degree.entry(*b).or_default() += 1;
        }
        for (&p, &d) in &degree {
            if d != 2 {
                let q = pt(p);
                let what = if d == 1 {
                    "ends one curve and starts none: the outline is open there"
                } else {
                    "joins more than two curves: the outline branches there"
                };
                return Err(fail(
                    format!("point {:?} at ({:.4}, {:.4}) {what}", names[p], q.x, q.y),
                    report,
                ));
            }
        }
        let mut used = vec![false; edges.len()];
        let mut loop_ = Vec::with_capacity(edges.len());
        let (first_from, mut at, s0) = (edges[0].0, edges[0].1, edges[0].2.clone());
        used[0] = true;
        loop_.push(s0);
        while at != first_from {
            let Some(k) =
                (0..edges.len()).find(|&k| !used[k] && (edges[k].0 == at || edges[k].1 == at))
            else {
                break;
            };
            used[k] = true;
            let (a, b, s) = &edges[k];
            if *a == at {
                loop_.push(s.clone());
                at = *b;
            } else {
                loop_.push(reverse(std::slice::from_ref(s)).remove(0));
                at = *a;
            }
        }
        if used.iter().any(|u| !u) {
            return Err(fail(format!("the outline falls into separate loops ({} of {} curves in the first); a profile is one loop", loop_.len(), edges.len()), report));
        }
        Ok(loop_)
    }
}

/// The area centroid of a polygon.
fn centroid(points: &[DVec2]) -> DVec2 {
    let n = points.len();
    let (mut a, mut c) = (0.0, DVec2::ZERO);
    for i in 0..n {
        let (p, q) = (points[i], points[(i + 1) % n]);
        let w = p.perp_dot(q);
        a += w;
        c += (p + q) * w;
    }
    if a.abs() > 0.0 {
        c / (3.0 * a)
    } else {
        DVec2::ZERO
    }
}

/// The segments traversed the other way.
fn reverse(segments: &[Segment]) -> Vec<Segment> {
    segments
        .iter()
        .rev()
        .map(|s| match s {
            Segment::Line { from, to } => Segment::Line {
                from: *to,
                to: *from,
            },
            Segment::Arc {
                centre,
                radius,
                start,
                sweep,
            } => Segment::Arc {
                centre: *centre,
                radius: *radius,
                start: start + sweep,
                sweep: -sweep,
            },
            other => other.clone(),
        })
        .collect()
}

fn symmetry_class(s: &str) -> Option<Symmetry> {
    Some(match s {
        "one-axis" => Symmetry::OneAxis,
        "two-axes" => Symmetry::TwoAxes,
        "c-sphenoid" => Symmetry::CSphenoid { axis: 0.0 },
        "n-sphenoid" => Symmetry::NSphenoid,
        "conjoined" => Symmetry::Conjoined,
        "circular" => Symmetry::Circular,
        "asymmetric" => Symmetry::Asymmetric,
        r => Symmetry::Rotational(
            r.strip_prefix("rotational-")?
                .parse()
                .ok()
                .filter(|n| *n >= 2)?,
        ),
    })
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
