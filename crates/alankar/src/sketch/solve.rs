//! The numerical core: equations over a vector of unknowns, a damped Gauss–Newton
//! (Levenberg–Marquardt) solve with minimum-norm steps — so an under-constrained sketch
//! moves as little as it can from where it was drawn — and the rank analysis behind the
//! diagnostics (degrees of freedom, what can move, which equations depend on which).

use super::dual::{Dual, N};

/// One scalar equation `residual(x[vars]) = 0`.
#[derive(Clone, Debug)]
pub(super) struct Equation {
    /// The constraint it comes from (index into the sketch's constraints; built-in
    /// equations of entities are numbered after them).
    pub owner: usize,
    /// The unknowns it reads, in the order [`Residual::eval`] expects.
    pub vars: Vec<usize>,
    /// Its form.
    pub residual: Residual,
}

/// The forms of equation, each over its local variables (listed per variant).
#[derive(Clone, Debug)]
pub(super) enum Residual {
    /// Σ cᵢ·vᵢ + k.
    Linear {
        /// One coefficient per variable.
        coeffs: Vec<f64>,
        /// The constant.
        k: f64,
    },
    /// (px, py, qx, qy): |p − q| − d.
    Distance {
        /// The distance.
        d: f64,
    },
    /// (px, py, cx, cy, r): |p − c| − r.
    OnCircle,
    /// (px, py, ax, ay, bx, by): s·(signed distance of p from line ab) − d.
    FromLine {
        /// Which side (±1).
        side: f64,
        /// The distance.
        d: f64,
    },
    /// (px, py, qx, qy, ax, ay, bx, by): the midpoint of pq lies on line ab.
    MidOnLine,
    /// (cx, cy, ax, ay, bx, by, r): s·(signed distance of c from line ab) − r.
    LineTangent {
        /// Which side (±1).
        side: f64,
    },
    /// (a1, b1, a2, b2): |b1 − a1| − |b2 − a2|.
    EqualLength,
    /// (a1, b1, a2, b2): (cross(d1, d2)·cos θ − dot(d1, d2)·sin θ)/(|d1||d2|), the sine of
    /// (angle from d1 to d2) − θ; θ = 0 is parallel, π/2 perpendicular.
    Angle {
        /// cos θ.
        cos: f64,
        /// sin θ.
        sin: f64,
    },
    /// (c1x, c1y, c2x, c2y, r1, r2): |c1 − c2| − (r1 + s·r2).
    CentreDistance {
        /// +1 externally tangent, −1 internally.
        s: f64,
        /// For internal tangency, the sign of r1 − r2.
        order: f64,
    },
}

type P = (Dual, Dual);

fn sub(a: P, b: P) -> P {
    (a.0 - b.0, a.1 - b.1)
}

fn len(a: P) -> Dual {
    (a.0 * a.0 + a.1 * a.1).sqrt()
}

fn cross(a: P, b: P) -> Dual {
    a.0 * b.1 - a.1 * b.0
}

fn dot(a: P, b: P) -> Dual {
    a.0 * b.0 + a.1 * b.1
}

impl Residual {
    /// The residual at local values `v`.
    pub(super) fn eval(&self, v: &[Dual]) -> Dual {
        let p = |i: usize| (v[i], v[i + 1]);
        match self {
            Residual::Linear { coeffs, k } => coeffs
                .iter()
                .zip(v)
                .fold(Dual::constant(*k), |acc, (c, x)| acc + *x * *c),
            Residual::Distance { d } => len(sub(p(0), p(2))) - *d,
            Residual::OnCircle => len(sub(p(0), p(2))) - v[4],
            Residual::FromLine { side, d } => {
                let ab = sub(p(4), p(2));
                cross(ab, sub(p(0), p(2))) / len(ab) * *side - *d
            }
            Residual::MidOnLine => {
                let ab = sub(p(6), p(4));
                let m = ((v[0] + v[2]) * 0.5, (v[1] + v[3]) * 0.5);
                cross(ab, sub(m, p(4))) / len(ab)
            }
            Residual::LineTangent { side } => {
                let ab = sub(p(4), p(2));
                cross(ab, sub(p(0), p(2))) / len(ab) * *side - v[6]
            }
            Residual::EqualLength => len(sub(p(2), p(0))) - len(sub(p(6), p(4))),
            Residual::Angle { cos, sin } => {
                let (d1, d2) = (sub(p(2), p(0)), sub(p(6), p(4)));
                (cross(d1, d2) * *cos - dot(d1, d2) * *sin) / (len(d1) * len(d2))
            }
            Residual::CentreDistance { s, order } => {
                let d = len(sub(p(0), p(2)));
                if *s > 0.0 {
                    d - v[4] - v[5]
                } else {
                    d - (v[4] - v[5]) * *order
                }
            }
        }
    }
}

/// The residuals and (dense) Jacobian at `x`.
fn evaluate(eqs: &[Equation], x: &[f64]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = x.len();
    let mut f = Vec::with_capacity(eqs.len());
    let mut jac = Vec::with_capacity(eqs.len());
    for e in eqs {
        let local: Vec<Dual> = e
            .vars
            .iter()
            .enumerate()
            .map(|(i, &k)| Dual::var(x[k], i.min(N - 1)))
            .collect();
        let r = e.residual.eval(&local);
        let mut row = vec![0.0; n];
        for (i, &k) in e.vars.iter().enumerate() {
            row[k] += r.d[i];
        }
        f.push(r.v);
        jac.push(row);
    }
    (f, jac)
}

fn norm2(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum()
}

/// Solves A·y = b for symmetric positive definite A (Cholesky); None if it is not.
#[allow(clippy::needless_range_loop)] // the factorisation reads best by index
fn cholesky_solve(mut a: Vec<Vec<f64>>, b: &[f64]) -> Option<Vec<f64>> {
    let m = b.len();
    for j in 0..m {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..m {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
    }
    let mut y = b.to_vec();
    for i in 0..m {
        for k in 0..i {
            y[i] -= a[i][k] * y[k];
        }
        y[i] /= a[i][i];
    }
    for i in (0..m).rev() {
        for k in i + 1..m {
            y[i] -= a[k][i] * y[k];
        }
        y[i] /= a[i][i];
    }
    Some(y)
}

/// How a solve ended.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Outcome {
    /// The unknowns at the end.
    pub x: Vec<f64>,
    /// Largest |residual| at the end.
    pub residual: f64,
    /// Iterations taken.
    pub iterations: usize,
    /// Whether every equation holds within the tolerance.
    pub converged: bool,
}

/// Residual below which an equation holds, in mm (or, for angle equations, their sine).
pub(super) const TOLERANCE: f64 = 1e-10;

/// Solves `eqs` from `x0`, each step the least change that reduces the residuals.
pub(super) fn solve(eqs: &[Equation], x0: &[f64], max_iterations: usize) -> Outcome {
    let mut x = x0.to_vec();
    let (mut f, mut jac) = evaluate(eqs, &x);
    let mut cost = norm2(&f);
    let mut lambda = 1e-9;
    let mut iterations = 0;
    let worst = |f: &[f64]| f.iter().fold(0.0f64, |a, r| a.max(r.abs()));
    while iterations < max_iterations && worst(&f) > TOLERANCE * 0.01 {
        iterations += 1;
        let m = eqs.len();
        // (J Jᵀ + λ I) y = f, step = −Jᵀ y: the minimum-norm damped step.
        let mut a = vec![vec![0.0; m]; m];
        for i in 0..m {
            for j in 0..=i {
                let s: f64 = jac[i].iter().zip(&jac[j]).map(|(p, q)| p * q).sum();
                a[i][j] = s;
                a[j][i] = s;
            }
        }
        let mut improved = false;
        for _ in 0..12 {
            let mut damped = a.clone();
            let scale = (0..m).map(|i| a[i][i]).fold(0.0f64, f64::max).max(1e-30);
            for (i, row) in damped.iter_mut().enumerate() {
                row[i] += lambda * scale + 1e-300;
            }
            let Some(y) = cholesky_solve(damped, &f) else {
                lambda *= 10.0;
                continue;
            };
            let mut trial = x.clone();
            for (i, yi) in y.iter().enumerate() {
                for (k, j) in jac[i].iter().enumerate() {
                    trial[k] -= j * yi;
                }
            }
            let (tf, tj) = evaluate(eqs, &trial);
            let tc = norm2(&tf);
            if tc < cost && tc.is_finite() {
                x = trial;
                f = tf;
                jac = tj;
                cost = tc;
                lambda = (lambda / 10.0).max(1e-15);
                improved = true;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    let residual = worst(&f);
    Outcome {
        x,
        residual,
        iterations,
        converged: residual <= TOLERANCE,
    }
}

/// The rank structure of the Jacobian at `x`.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Analysis {
    /// Rank of the Jacobian.
    pub rank: usize,
    /// For each equation that depends on earlier ones: (it, the equations it depends on).
    pub dependent: Vec<(usize, Vec<usize>)>,
    /// For each unknown, whether some motion that keeps every equation moves it.
    pub free: Vec<bool>,
}

/// Gram–Schmidt over the Jacobian's rows, in equation order, tracking each reduced row
/// as a combination of the original rows.
pub(super) fn analyse(eqs: &[Equation], x: &[f64]) -> Analysis {
    let (_, jac) = evaluate(eqs, x);
    let n = x.len();
    let mut basis: Vec<(Vec<f64>, Vec<f64>)> = Vec::new(); // (unit row, combination)
    let mut dependent = Vec::new();
    for (i, row) in jac.iter().enumerate() {
        let scale = norm2(row).sqrt();
        let mut r = row.clone();
        let mut comb = vec![0.0; eqs.len()];
        comb[i] = 1.0;
        for _pass in 0..2 {
            for (b, bc) in &basis {
                let c: f64 = r.iter().zip(b).map(|(p, q)| p * q).sum();
                if c != 0.0 {
                    for (rk, bk) in r.iter_mut().zip(b) {
                        *rk -= c * bk;
                    }
                    for (ck, bck) in comb.iter_mut().zip(bc) {
                        *ck -= c * bck;
                    }
                }
            }
        }
        let left = norm2(&r).sqrt();
        if scale == 0.0 || left <= 1e-8 * scale {
            let with: Vec<usize> = comb
                .iter()
                .enumerate()
                .filter(|&(k, c)| k != i && c.abs() > 1e-6)
                .map(|(k, _)| k)
                .collect();
            dependent.push((i, with));
        } else {
            for v in &mut r {
                *v /= left;
            }
            for c in &mut comb {
                *c /= left;
            }
            basis.push((r, comb));
        }
    }
    let free = (0..n)
        .map(|j| {
            let fixed: f64 = basis.iter().map(|(b, _)| b[j] * b[j]).sum();
            1.0 - fixed > 1e-8
        })
        .collect();
    Analysis {
        rank: basis.len(),
        dependent,
        free,
    }
}
