//! A solved sketch's geometry: its lines and arcs where they were solved, its outline
//! walked into one loop, centred (on the point a turning shape turns about) and checked
//! (simple, and of the symmetry it claims) into a [`Profile`].

use std::f64::consts::TAU;

use glam::DVec2;

use super::equations::Vars;
use super::{CircleFile, Sketch, SketchError, SolveReport, Solved};
use crate::geom::Tolerance;
use std::collections::BTreeMap;

use crate::units::{Profile, Segment, Symmetry};

impl Sketch {
    /// The solved sketch at `v`, with its `report` and constraint `marks`.
    pub(super) fn solved(
        &self,
        v: &Vars,
        report: SolveReport,
        marks: Vec<(Vec<usize>, String)>,
    ) -> Result<Solved, SketchError> {
        // The solved geometry.
        let lines: Vec<(String, DVec2, DVec2, bool)> = self
            .raw
            .lines
            .iter()
            .map(|l| {
                (
                    l.name.clone(),
                    v.pt(self.point_index[&l.from]),
                    v.pt(self.point_index[&l.to]),
                    l.construction,
                )
            })
            .collect();
        let mut arcs: Vec<(String, DVec2, f64, f64, f64, bool)> = Vec::new();
        for (i, a) in self.raw.arcs.iter().enumerate() {
            let c = v.pt(self.point_index[&a.centre]);
            let (s, e) = (
                v.pt(self.point_index[&a.start]) - c,
                v.pt(self.point_index[&a.end]) - c,
            );
            let start = s.to_angle();
            let mut sweep = (e.to_angle() - start).rem_euclid(TAU);
            if sweep < 1e-12 {
                sweep = TAU;
            }
            arcs.push((
                a.name.clone(),
                c,
                v.x[v.arc_r(i)],
                start,
                sweep,
                a.construction,
            ));
        }
        for (i, c) in self.raw.circles.iter().enumerate() {
            arcs.push((
                c.name.clone(),
                v.pt(self.point_index[&c.centre]),
                v.x[v.circle_r(i)],
                0.0,
                TAU,
                c.construction,
            ));
        }
        let segments = self.outline(v.x, v.class, &report)?;
        let name = self.raw.name.clone().unwrap_or_else(|| "sketch".into());
        let raw_profile = Profile {
            name,
            segments,
            symmetry: Symmetry::Asymmetric,
        };
        let (profile, offset) = self.centred(raw_profile, &report)?;
        let marks = marks
            .into_iter()
            .map(|(ps, label)| {
                let at = ps.iter().map(|&p| v.pt(p)).fold(DVec2::ZERO, |a, b| a + b)
                    / ps.len().max(1) as f64;
                (at, label)
            })
            .collect();
        let points = self
            .raw
            .points
            .keys()
            .enumerate()
            .map(|(i, n)| ((*n).clone(), v.pt(i)))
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

    /// The solved outline centred on its bounds, or, for a shape that turns onto itself,
    /// on the point it turns about (its centroid); counter-clockwise, simple, and of the
    /// symmetry the sketch claims. With the offset that centred it.
    fn centred(
        &self,
        raw_profile: Profile,
        report: &SolveReport,
    ) -> Result<(Profile, DVec2), SketchError> {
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
            profile.segments = profile
                .segments
                .iter()
                .rev()
                .map(Segment::reversed)
                .collect();
        }
        let size = (hi - lo).max_element();
        let tol = Tolerance::new((size * 1e-3).clamp(Tolerance::MIN_MM, Tolerance::MAX_MM))
            .unwrap_or_default();
        if !profile.outline(tol).is_simple() {
            return Err(self.unsolvable("the solved outline crosses itself".into(), report));
        }
        if let Some(claim) = claim {
            profile.symmetry = claim;
            let r = profile.symmetry_residual();
            if r > 1e-6 * size.max(1.0) {
                return Err(self.unsolvable(
                    format!(
                        "the solved outline is not {} (residual {r:.3e} mm)",
                        profile.symmetry
                    ),
                    report,
                ));
            }
        }
        Ok((profile, offset))
    }

    /// The outline: every non-construction line and arc, walked end to end into one loop
    /// (or a single non-construction circle).
    fn outline(
        &self,
        x: &[f64],
        class: &[usize],
        report: &SolveReport,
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
                _ => Err(self.unsolvable("the sketch has no outline: draw lines and arcs (not construction) that close into a loop, or one circle".into(), report)),
            };
        }
        if !circles.is_empty() {
            return Err(self.unsolvable(format!("circle {:?} cannot be part of an outline of lines and arcs; mark it construction = true", circles[0].name), report));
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
                return Err(self.unsolvable(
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
                loop_.push(s.reversed());
                at = *a;
            }
        }
        if used.iter().any(|u| !u) {
            return Err(self.unsolvable(format!("the outline falls into separate loops ({} of {} curves in the first); a profile is one loop", loop_.len(), edges.len()), report));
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
