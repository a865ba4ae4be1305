//! A sketch's equations: its unknowns (point coordinates, then a radius per arc and per
//! circle), the points its coincident constraints make one, and each constraint as the
//! scalar equations the solver takes (exact Jacobians by dual numbers, in
//! [`super::solve`]).

use std::collections::BTreeMap;

use glam::DVec2;

use super::solve::{Equation, Residual};
use super::{entity_kind, eval, mark_label, ConstraintFile, Entity, Sketch, SketchError, Value};

/// The unknowns as the equations name them, at their current values `x`, with the
/// classes of points made one by coincident constraints.
pub(super) struct Vars<'a> {
    sketch: &'a Sketch,
    /// The values.
    pub x: &'a [f64],
    /// Each point's class (its representative among coincident points).
    pub class: &'a [usize],
}

/// A linear equation Σ coeff·x + k = 0 of constraint `owner`.
fn lin(owner: usize, terms: &[(usize, f64)], k: f64) -> Equation {
    Equation {
        owner,
        vars: terms.iter().map(|t| t.0).collect(),
        residual: Residual::Linear {
            coeffs: terms.iter().map(|t| t.1).collect(),
            k,
        },
    }
}

/// The signed distance of `p` from the line through `a` and `b` (positive to its left).
fn signed(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    (b - a).perp_dot(p - a) / (b - a).length()
}

impl<'a> Vars<'a> {
    /// The unknowns `x` of `sketch` and its classes of coincident points.
    pub(super) fn new(sketch: &'a Sketch, x: &'a [f64], class: &'a [usize]) -> Self {
        Self { sketch, x, class }
    }

    /// Point `i`'s coordinates' unknowns.
    pub(super) fn xs(&self, i: usize) -> [usize; 2] {
        [2 * i, 2 * i + 1]
    }

    /// Arc `i`'s radius unknown.
    pub(super) fn arc_r(&self, i: usize) -> usize {
        2 * self.sketch.raw.points.len() + i
    }

    /// Circle `i`'s radius unknown.
    pub(super) fn circle_r(&self, i: usize) -> usize {
        2 * self.sketch.raw.points.len() + self.sketch.raw.arcs.len() + i
    }

    /// Point `i` where it is.
    pub(super) fn pt(&self, i: usize) -> DVec2 {
        DVec2::new(self.x[2 * i], self.x[2 * i + 1])
    }

    /// Line `i`'s end points.
    pub(super) fn line_pts(&self, i: usize) -> (usize, usize) {
        let s = self.sketch;
        (
            s.point_index[&s.raw.lines[i].from],
            s.point_index[&s.raw.lines[i].to],
        )
    }

    /// An arc's or circle's centre point, radius unknown and end points.
    fn curve(&self, e: Entity) -> Option<(usize, usize, Vec<usize>)> {
        let s = self.sketch;
        match e {
            Entity::Arc(i) => {
                let a = &s.raw.arcs[i];
                Some((
                    s.point_index[&a.centre],
                    self.arc_r(i),
                    vec![s.point_index[&a.start], s.point_index[&a.end]],
                ))
            }
            Entity::Circle(i) => Some((
                s.point_index[&s.raw.circles[i].centre],
                self.circle_r(i),
                vec![],
            )),
            _ => None,
        }
    }
}

/// A constraint's equations and the points its mark is drawn between.
type Made = Option<(Vec<Equation>, Vec<usize>)>;

impl Sketch {
    /// The unknowns where the sketch draws them: point coordinates, then each arc's
    /// radius (to its start) and each circle's.
    pub(super) fn unknowns(&self) -> Vec<f64> {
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
        x
    }

    /// Each point's class: points made one by coincident constraints share one (for
    /// tangency at a shared end, and for walking the outline's loop).
    pub(super) fn classes(&self) -> Vec<usize> {
        let np = self.raw.points.len();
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
        (0..np).map(|i| find(&mut parent, i)).collect()
    }

    /// Every constraint's equations, then each arc's own (its ends on its circle), with
    /// each constraint's mark (the points it is drawn between, its label).
    #[allow(clippy::type_complexity)]
    pub(super) fn equations(
        &self,
        v: &Vars,
        params: &BTreeMap<String, f64>,
    ) -> Result<(Vec<Equation>, Vec<(Vec<usize>, String)>), SketchError> {
        let mut eqs: Vec<Equation> = Vec::new();
        let mut marks: Vec<(Vec<usize>, String)> = Vec::new();
        for (ci, c) in self.raw.constraints.iter().enumerate() {
            let key = format!("constraint[{ci}]");
            let on: Vec<Entity> =
                c.on.iter()
                    .enumerate()
                    .map(|(j, n)| self.entity(&format!("{key}.on[{j}]"), n))
                    .collect::<Result<_, _>>()?;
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
            let made = match self.placing(v, ci, &key, c, &on)? {
                Some(m) => Some(m),
                None => match self.relating(v, ci, c, &on)? {
                    Some(m) => Some(m),
                    None => match self.tangent(v, ci, c, &on)? {
                        Some(m) => Some(m),
                        None => self.measuring(v, ci, &key, c, &on, params)?,
                    },
                },
            };
            let Some((mut made, marked)) = made else {
                return Err(self.wrong(&key, c, &on));
            };
            debug_assert!(!made.is_empty());
            eqs.append(&mut made);
            marks.push((marked, mark_label(&c.kind, &c.value)));
        }
        let nc = self.raw.constraints.len();
        for (i, a) in self.raw.arcs.iter().enumerate() {
            let cp = self.point_index[&a.centre];
            for p in [&a.start, &a.end] {
                eqs.push(Equation {
                    owner: nc + i,
                    vars: [
                        v.xs(self.point_index[p]).as_slice(),
                        &v.xs(cp),
                        &[v.arc_r(i)],
                    ]
                    .concat(),
                    residual: Residual::OnCircle,
                });
            }
        }
        Ok((eqs, marks))
    }

    /// The refusal of a constraint on entities its kind does not take.
    fn wrong(&self, key: &str, c: &ConstraintFile, on: &[Entity]) -> SketchError {
        let allowed = super::KINDS
            .iter()
            .find(|(k, _)| *k == c.kind)
            .map_or("", |k| k.1);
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
    }

    /// A dimension's value: a number, or an expression of the parameters.
    fn value(
        &self,
        key: &str,
        c: &ConstraintFile,
        params: &BTreeMap<String, f64>,
    ) -> Result<f64, SketchError> {
        match &c.value {
            Some(Value::Number(v)) if v.is_finite() => Ok(*v),
            Some(Value::Number(v)) => Err(self.bad(&format!("{key}.value"), v, "a finite number")),
            Some(Value::Expr(e)) => {
                eval(e, params).map_err(|m| self.bad(&format!("{key}.value"), format!("{e:?}"), &m))
            }
            None => Err(self.bad(
                &format!("{key}.value"),
                "missing",
                &format!("{} needs a value", c.kind),
            )),
        }
    }

    /// Equations that put points on points, lines and circles: coincident, point_on_line, point_on_circle, collinear, concentric, midpoint, symmetric, fix.
    fn placing(
        &self,
        v: &Vars,
        ci: usize,
        key: &str,
        c: &ConstraintFile,
        on: &[Entity],
    ) -> Result<Made, SketchError> {
        let mut eqs = Vec::new();
        let marked = match (c.kind.as_str(), on) {
            ("coincident", [Entity::Point(p), Entity::Point(q)]) => {
                eqs.push(lin(ci, &[(v.xs(*p)[0], 1.0), (v.xs(*q)[0], -1.0)], 0.0));
                eqs.push(lin(ci, &[(v.xs(*p)[1], 1.0), (v.xs(*q)[1], -1.0)], 0.0));
                vec![*p]
            }
            ("point_on_line", [Entity::Point(p), Entity::Line(l)]) => {
                let (a, b) = v.line_pts(*l);
                eqs.push(Equation {
                    owner: ci,
                    vars: [v.xs(*p), v.xs(a), v.xs(b)].concat(),
                    residual: Residual::FromLine { side: 1.0, d: 0.0 },
                });
                vec![*p]
            }
            ("point_on_circle", [Entity::Point(p), e @ (Entity::Arc(_) | Entity::Circle(_))]) => {
                let Some((cp, r, _)) = v.curve(*e) else {
                    return Ok(None);
                };
                eqs.push(Equation {
                    owner: ci,
                    vars: [v.xs(*p).as_slice(), &v.xs(cp), &[r]].concat(),
                    residual: Residual::OnCircle,
                });
                vec![*p]
            }
            ("collinear", [Entity::Line(l1), Entity::Line(l2)]) => {
                let (a, b) = v.line_pts(*l1);
                let (c2, d2) = v.line_pts(*l2);
                for p in [c2, d2] {
                    eqs.push(Equation {
                        owner: ci,
                        vars: [v.xs(p), v.xs(a), v.xs(b)].concat(),
                        residual: Residual::FromLine { side: 1.0, d: 0.0 },
                    });
                }
                vec![a, b, c2, d2]
            }
            (
                "concentric",
                [e1 @ (Entity::Arc(_) | Entity::Circle(_)), e2 @ (Entity::Arc(_) | Entity::Circle(_))],
            ) => {
                let (Some((p, _, _)), Some((q, _, _))) = (v.curve(*e1), v.curve(*e2)) else {
                    return Ok(None);
                };
                eqs.push(lin(ci, &[(v.xs(p)[0], 1.0), (v.xs(q)[0], -1.0)], 0.0));
                eqs.push(lin(ci, &[(v.xs(p)[1], 1.0), (v.xs(q)[1], -1.0)], 0.0));
                vec![p]
            }
            ("midpoint", [Entity::Point(p), Entity::Line(l)]) => {
                let (a, b) = v.line_pts(*l);
                for k in 0..2 {
                    eqs.push(lin(
                        ci,
                        &[(v.xs(*p)[k], 1.0), (v.xs(a)[k], -0.5), (v.xs(b)[k], -0.5)],
                        0.0,
                    ));
                }
                vec![*p]
            }
            ("symmetric", [Entity::Point(p), Entity::Point(q), Entity::Line(l)]) => {
                let (a, b) = v.line_pts(*l);
                eqs.push(Equation {
                    owner: ci,
                    vars: [v.xs(*p), v.xs(*q), v.xs(a), v.xs(b)].concat(),
                    residual: Residual::MidOnLine,
                });
                eqs.push(Equation {
                    owner: ci,
                    vars: [v.xs(*p), v.xs(*q), v.xs(a), v.xs(b)].concat(),
                    residual: Residual::Angle { cos: 0.0, sin: 1.0 },
                });
                vec![*p, *q]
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
                    None => v.pt(*p),
                };
                eqs.push(lin(ci, &[(v.xs(*p)[0], 1.0)], -at.x));
                eqs.push(lin(ci, &[(v.xs(*p)[1], 1.0)], -at.y));
                vec![*p]
            }
            _ => return Ok(None),
        };
        Ok(Some((eqs, marked)))
    }

    /// Equations between two entities' directions or sizes: equal_length, equal_radius,
    /// horizontal, vertical, parallel, perpendicular.
    fn relating(
        &self,
        v: &Vars,
        ci: usize,
        c: &ConstraintFile,
        on: &[Entity],
    ) -> Result<Made, SketchError> {
        let mut eqs = Vec::new();
        let marked = match (c.kind.as_str(), on) {
            ("equal_length", [Entity::Line(l1), Entity::Line(l2)]) => {
                let (a, b) = v.line_pts(*l1);
                let (c2, d2) = v.line_pts(*l2);
                eqs.push(Equation {
                    owner: ci,
                    vars: [v.xs(a), v.xs(b), v.xs(c2), v.xs(d2)].concat(),
                    residual: Residual::EqualLength,
                });
                vec![a, b, c2, d2]
            }
            (
                "equal_radius",
                [e1 @ (Entity::Arc(_) | Entity::Circle(_)), e2 @ (Entity::Arc(_) | Entity::Circle(_))],
            ) => {
                let (Some((p, r1, _)), Some((q, r2, _))) = (v.curve(*e1), v.curve(*e2)) else {
                    return Ok(None);
                };
                eqs.push(lin(ci, &[(r1, 1.0), (r2, -1.0)], 0.0));
                vec![p, q]
            }
            (
                "horizontal" | "vertical",
                [Entity::Line(_)] | [Entity::Point(_), Entity::Point(_)],
            ) => {
                let (a, b) = match on {
                    [Entity::Line(l)] => v.line_pts(*l),
                    [Entity::Point(p), Entity::Point(q)] => (*p, *q),
                    _ => return Ok(None),
                };
                let k = usize::from(c.kind == "horizontal");
                eqs.push(lin(ci, &[(v.xs(a)[k], 1.0), (v.xs(b)[k], -1.0)], 0.0));
                vec![a, b]
            }
            ("parallel" | "perpendicular", [Entity::Line(l1), Entity::Line(l2)]) => {
                let (a, b) = v.line_pts(*l1);
                let (c2, d2) = v.line_pts(*l2);
                let (cos, sin) = if c.kind == "parallel" {
                    (1.0, 0.0)
                } else {
                    (0.0, 1.0)
                };
                eqs.push(Equation {
                    owner: ci,
                    vars: [v.xs(a), v.xs(b), v.xs(c2), v.xs(d2)].concat(),
                    residual: Residual::Angle { cos, sin },
                });
                vec![a, b, c2, d2]
            }
            _ => return Ok(None),
        };
        Ok(Some((eqs, marked)))
    }

    /// A tangency: a line and an arc or circle, or two arcs or circles; at a shared end
    /// (the radius square to the line, or both centres on one line through it), or
    /// anywhere (the centre a radius from the line, or the centres the radii's sum or
    /// difference apart, as drawn).
    fn tangent(
        &self,
        v: &Vars,
        ci: usize,
        c: &ConstraintFile,
        on: &[Entity],
    ) -> Result<Made, SketchError> {
        let mut eqs = Vec::new();
        let marked = match (c.kind.as_str(), on) {
            ("tangent", [Entity::Line(l), e @ (Entity::Arc(_) | Entity::Circle(_))])
            | ("tangent", [e @ (Entity::Arc(_) | Entity::Circle(_)), Entity::Line(l)]) => {
                let (a, b) = v.line_pts(*l);
                let Some((cp, r, ends)) = v.curve(*e) else {
                    return Ok(None);
                };
                let shared = [a, b]
                    .into_iter()
                    .find(|p| ends.iter().any(|q| v.class[*q] == v.class[*p]));
                match shared {
                    Some(p) => {
                        // The radius to the shared end is perpendicular to the line.
                        eqs.push(Equation {
                            owner: ci,
                            vars: [v.xs(cp), v.xs(p), v.xs(a), v.xs(b)].concat(),
                            residual: Residual::Angle { cos: 0.0, sin: 1.0 },
                        });
                        vec![p]
                    }
                    None => {
                        let side = signed(v.pt(cp), v.pt(a), v.pt(b)).signum();
                        let side = if side == 0.0 { 1.0 } else { side };
                        eqs.push(Equation {
                            owner: ci,
                            vars: [v.xs(cp).as_slice(), &v.xs(a), &v.xs(b), &[r]].concat(),
                            residual: Residual::LineTangent { side },
                        });
                        vec![a, b]
                    }
                }
            }
            (
                "tangent",
                [e1 @ (Entity::Arc(_) | Entity::Circle(_)), e2 @ (Entity::Arc(_) | Entity::Circle(_))],
            ) => {
                let (Some((c1, r1, ends1)), Some((c2, r2, ends2))) = (v.curve(*e1), v.curve(*e2))
                else {
                    return Ok(None);
                };
                let shared = ends1
                    .iter()
                    .copied()
                    .find(|p| ends2.iter().any(|q| v.class[*q] == v.class[*p]));
                match shared {
                    Some(p) => {
                        // Both centres on one line through the shared end.
                        eqs.push(Equation {
                            owner: ci,
                            vars: [v.xs(c1), v.xs(p), v.xs(c2), v.xs(p)].concat(),
                            residual: Residual::Angle { cos: 1.0, sin: 0.0 },
                        });
                        vec![p]
                    }
                    None => {
                        let d = v.pt(c1).distance(v.pt(c2));
                        let (ra, rb) = (v.x[r1], v.x[r2]);
                        let external = (d - (ra + rb)).abs() <= (d - (ra - rb).abs()).abs();
                        let order = if ra >= rb { 1.0 } else { -1.0 };
                        eqs.push(Equation {
                            owner: ci,
                            vars: [v.xs(c1).as_slice(), &v.xs(c2), &[r1, r2]].concat(),
                            residual: Residual::CentreDistance {
                                s: if external { 1.0 } else { -1.0 },
                                order,
                            },
                        });
                        vec![c1, c2]
                    }
                }
            }
            _ => return Ok(None),
        };
        Ok(Some((eqs, marked)))
    }

    /// Equations of a dimension: distance, length, radius, diameter, angle.
    fn measuring(
        &self,
        v: &Vars,
        ci: usize,
        key: &str,
        c: &ConstraintFile,
        on: &[Entity],
        params: &BTreeMap<String, f64>,
    ) -> Result<Made, SketchError> {
        let mut eqs = Vec::new();
        let marked = match (c.kind.as_str(), on) {
            ("distance", [Entity::Point(p), Entity::Point(q)]) => {
                let d = self.value(key, c, params)?;
                eqs.push(Equation {
                    owner: ci,
                    vars: [v.xs(*p), v.xs(*q)].concat(),
                    residual: Residual::Distance { d },
                });
                vec![*p, *q]
            }
            ("distance", [Entity::Point(p), Entity::Line(l)])
            | ("distance", [Entity::Line(l), Entity::Point(p)]) => {
                let d = self.value(key, c, params)?;
                let (a, b) = v.line_pts(*l);
                let side = signed(v.pt(*p), v.pt(a), v.pt(b)).signum();
                let side = if side == 0.0 { 1.0 } else { side };
                eqs.push(Equation {
                    owner: ci,
                    vars: [v.xs(*p), v.xs(a), v.xs(b)].concat(),
                    residual: Residual::FromLine { side, d },
                });
                vec![*p]
            }
            ("length", [Entity::Line(l)]) => {
                let d = self.value(key, c, params)?;
                let (a, b) = v.line_pts(*l);
                eqs.push(Equation {
                    owner: ci,
                    vars: [v.xs(a), v.xs(b)].concat(),
                    residual: Residual::Distance { d },
                });
                vec![a, b]
            }
            ("radius" | "diameter", [e @ (Entity::Arc(_) | Entity::Circle(_))]) => {
                let value = self.value(key, c, params)?;
                let radius = if c.kind == "diameter" {
                    value / 2.0
                } else {
                    value
                };
                let Some((cp, r, _)) = v.curve(*e) else {
                    return Ok(None);
                };
                eqs.push(lin(ci, &[(r, 1.0)], -radius));
                vec![cp]
            }
            ("angle", [Entity::Line(l1), Entity::Line(l2)]) => {
                let t = self.value(key, c, params)?.to_radians();
                let (a, b) = v.line_pts(*l1);
                let (c2, d2) = v.line_pts(*l2);
                eqs.push(Equation {
                    owner: ci,
                    vars: [v.xs(a), v.xs(b), v.xs(c2), v.xs(d2)].concat(),
                    residual: Residual::Angle {
                        cos: t.cos(),
                        sin: t.sin(),
                    },
                });
                vec![a, b, c2, d2]
            }
            _ => return Ok(None),
        };
        Ok(Some((eqs, marked)))
    }
}
