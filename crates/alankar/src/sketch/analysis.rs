//! A solved sketch's analysis for people: what can still move, which constraints are
//! implied by others (redundant) and which cannot hold together (conflicting), and the
//! sketch's status.

use super::dual::Dual;
use super::equations::Vars;
use super::solve::{self, Analysis, Equation, Outcome};
use super::{Sketch, SolveReport};

impl Sketch {
    /// The report of solving `eqs` into `v` (the solver's `out`, the rank analysis at
    /// its solution).
    pub(super) fn report(
        &self,
        v: &Vars,
        eqs: &[Equation],
        out: &Outcome,
        analysis: &Analysis,
    ) -> SolveReport {
        let names: Vec<&String> = self.raw.points.keys().collect();
        let mut movable = Vec::new();
        for (i, n) in names.iter().enumerate() {
            if analysis.free[2 * i] || analysis.free[2 * i + 1] {
                movable.push((*n).clone());
            }
        }
        for (i, a) in self.raw.arcs.iter().enumerate() {
            if analysis.free[v.arc_r(i)] {
                movable.push(format!("{}.radius", a.name));
            }
        }
        for (i, c) in self.raw.circles.iter().enumerate() {
            if analysis.free[v.circle_r(i)] {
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
            let local: Vec<Dual> = eqs[e]
                .vars
                .iter()
                .map(|&k| Dual::constant(v.x[k]))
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
        let dof = v.x.len() - analysis.rank;
        let status = if !out.converged {
            "inconsistent"
        } else if !redundant.is_empty() {
            "over-constrained"
        } else if dof > 0 {
            "under-constrained"
        } else {
            "well-constrained"
        };
        SolveReport {
            status: status.into(),
            unknowns: v.x.len(),
            equations: eqs.len(),
            dof,
            movable,
            redundant,
            conflicting,
            residual: out.residual,
            iterations: out.iterations,
        }
    }
}
