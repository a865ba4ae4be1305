//! Forward-mode automatic differentiation: a value with its partial derivatives in up to
//! [`N`] local variables, so each constraint's residual is written once and its Jacobian
//! row is exact (not a finite difference).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Most variables one equation may touch.
pub(super) const N: usize = 10;

/// A number with its gradient in the equation's local variables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Dual {
    /// The value.
    pub v: f64,
    /// ∂/∂ each local variable.
    pub d: [f64; N],
}

impl Dual {
    /// A constant.
    pub(super) fn constant(v: f64) -> Self {
        Self { v, d: [0.0; N] }
    }

    /// Local variable `i` at value `v`.
    pub(super) fn var(v: f64, i: usize) -> Self {
        let mut d = [0.0; N];
        d[i] = 1.0;
        Self { v, d }
    }

    fn map(self, v: f64, k: f64) -> Self {
        let mut d = self.d;
        for x in &mut d {
            *x *= k;
        }
        Self { v, d }
    }

    /// √x (its derivative is taken as 0 at 0).
    pub(super) fn sqrt(self) -> Self {
        let s = self.v.max(0.0).sqrt();
        self.map(s, if s > 0.0 { 0.5 / s } else { 0.0 })
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        let mut d = self.d;
        for (x, y) in d.iter_mut().zip(o.d) {
            *x += y;
        }
        Dual { v: self.v + o.v, d }
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        self + (-o)
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        self.map(-self.v, -1.0)
    }
}

impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        let mut d = [0.0; N];
        for (i, x) in d.iter_mut().enumerate() {
            *x = self.d[i] * o.v + self.v * o.d[i];
        }
        Dual { v: self.v * o.v, d }
    }
}

impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        let mut d = [0.0; N];
        let q = self.v / o.v;
        for (i, x) in d.iter_mut().enumerate() {
            *x = (self.d[i] - q * o.d[i]) / o.v;
        }
        Dual { v: q, d }
    }
}

impl Mul<f64> for Dual {
    type Output = Dual;
    fn mul(self, k: f64) -> Dual {
        self.map(self.v * k, k)
    }
}

impl Add<f64> for Dual {
    type Output = Dual;
    fn add(self, k: f64) -> Dual {
        Dual {
            v: self.v + k,
            d: self.d,
        }
    }
}

impl Sub<f64> for Dual {
    type Output = Dual;
    fn sub(self, k: f64) -> Dual {
        self + (-k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_a_distance_match_the_closed_form() {
        let (x, y) = (Dual::var(3.0, 0), Dual::var(4.0, 1));
        let r = (x * x + y * y).sqrt();
        assert_eq!(r.v, 5.0);
        assert!((r.d[0] - 0.6).abs() < 1e-15 && (r.d[1] - 0.8).abs() < 1e-15);
        let q = x / y - 1.0;
        assert!((q.d[0] - 0.25).abs() < 1e-15 && (q.d[1] + 3.0 / 16.0).abs() < 1e-15);
    }
}
