//! Real roots of polynomials and of functions monotone between known
//! critical points, isolated between the critical points and refined by
//! safeguarded Newton-bisection; the torus's quartic is solved with it.

/// Up to four real roots in ascending order.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Roots {
    values: [f64; 4],
    len: usize,
}

impl Roots {
    /// Appends `x` unless it repeats the last root or the buffer is full (which
    /// rounding can only cause for roots beyond the nearest four).
    pub(crate) fn push(&mut self, x: f64) {
        let repeat = self.len > 0 && self.values[self.len - 1] == x;
        if !repeat && self.len < self.values.len() {
            self.values[self.len] = x;
            self.len += 1;
        }
    }

    pub(crate) fn as_slice(&self) -> &[f64] {
        &self.values[..self.len]
    }
}

/// A function the root finder can bracket.
pub(crate) trait Segmented {
    /// Value at x and a bound on its rounding error.
    fn value(&self, x: f64) -> (f64, f64);
    /// Derivative at x; it only steers Newton steps, so it need not be exact.
    fn slope(&self, x: f64) -> f64;
}

/// A polynomial, coefficients highest power first.
pub(crate) struct Poly<'a>(&'a [f64]);

impl Segmented for Poly<'_> {
    fn value(&self, x: f64) -> (f64, f64) {
        let magnitude = self.0.iter().fold(0.0, |acc, c| acc * x.abs() + c.abs());
        (
            horner(self.0, x),
            4.0 * self.0.len() as f64 * f64::EPSILON * magnitude,
        )
    }

    fn slope(&self, x: f64) -> f64 {
        self.0
            .iter()
            .fold((0.0, 0.0), |(p, dp), &c| (p * x + c, dp * x + p))
            .1
    }
}

/// Polynomial value by Horner's rule, coefficients highest power first.
pub(crate) fn horner(coeffs: &[f64], x: f64) -> f64 {
    coeffs.iter().fold(0.0, |acc, &c| acc * x + c)
}

/// Derivative of a quartic, coefficients highest power first.
pub(crate) fn derivative(c: &[f64; 5]) -> [f64; 4] {
    [4.0 * c[0], 3.0 * c[1], 2.0 * c[2], c[3]]
}

/// Real roots in `[lo, hi]` of a polynomial of degree 1 to 3 (coefficients
/// highest power first, leading one nonzero), found between the roots of its
/// derivative, which are found the same way.
pub(crate) fn poly_roots(coeffs: &[f64], lo: f64, hi: f64) -> Roots {
    let n = coeffs.len().saturating_sub(1);
    if n < 2 {
        return linear_root(coeffs, lo, hi);
    }
    let mut d = [0.0; 3];
    for (i, (di, c)) in d.iter_mut().zip(coeffs).take(n).enumerate() {
        *di = c * (n - i) as f64;
    }
    let crit = poly_roots(&d[..n], lo, hi);
    roots_between(&Poly(coeffs), &crit, lo, hi)
}

/// The root in `[lo, hi]` of `a x + b` (`coeffs = [a, b]`), if any.
pub(crate) fn linear_root(coeffs: &[f64], lo: f64, hi: f64) -> Roots {
    let mut roots = Roots::default();
    if let [a, b] = *coeffs {
        let x = -b / a;
        if x >= lo && x <= hi {
            roots.push(x);
        }
    }
    roots
}

/// Real roots in `[lo, hi]` of a function monotone between its critical
/// points `crit` (ascending, inside `[lo, hi]`), ascending. Each piece with a
/// sign change holds exactly one root. A critical point whose value is
/// within rounding error of zero is itself reported as a (double) root, so
/// rays tangent to a surface hit it.
pub(crate) fn roots_between(f: &impl Segmented, crit: &Roots, lo: f64, hi: f64) -> Roots {
    let mut roots = Roots::default();
    let (mut a, mut fa) = (lo, f.value(lo).0);
    if fa == 0.0 {
        roots.push(a);
    }
    let ends = crit
        .as_slice()
        .iter()
        .map(|&c| (c, true))
        .chain([(hi, false)]);
    for (b, is_crit) in ends {
        let (mut fb, err) = f.value(b);
        if is_crit && fb.abs() <= err {
            fb = 0.0;
        }
        if fa != 0.0 && fb != 0.0 && (fa < 0.0) != (fb < 0.0) {
            roots.push(solve_bracketed(f, a, b, fa));
        }
        if fb == 0.0 {
            roots.push(b);
        }
        (a, fa) = (b, fb);
    }
    roots
}

/// The root of `f` in `(lo, hi)`, where `f(lo) = f_lo` and `f(hi)` differ in
/// sign: Newton steps while they stay in the bracket and at least halve
/// the step before last, bisection otherwise (Numerical Recipes' rtsafe).
pub(crate) fn solve_bracketed(f: &impl Segmented, mut lo: f64, mut hi: f64, f_lo: f64) -> f64 {
    let mut x = 0.5 * (lo + hi);
    let (mut step, mut step_before) = (hi - lo, hi - lo);
    for _ in 0..100 {
        let (fx, _) = f.value(x);
        if fx == 0.0 {
            return x;
        }
        if (fx < 0.0) == (f_lo < 0.0) {
            lo = x
        } else {
            hi = x
        }
        let newton = fx / f.slope(x);
        let use_newton =
            x - newton > lo && x - newton < hi && 2.0 * newton.abs() <= step_before.abs();
        let next = if use_newton {
            x - newton
        } else {
            0.5 * (lo + hi)
        };
        (step_before, step) = (step, next - x);
        // Steps this small only move x by an ulp or so (scaled lengths are O(1)).
        if step.abs() <= 2.0 * f64::EPSILON * x.abs().max(1.0) {
            return next;
        }
        x = next;
    }
    x
}
