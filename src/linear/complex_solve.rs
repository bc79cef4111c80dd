//! A small dense complex solver for the systems of the frequency response and the mode
//! shapes: Gaussian elimination with partial pivoting on flat row-major storage (several
//! times faster than a generic LU at this size, which matters at 1000 frequencies).

use nalgebra::Complex;

use super::DofMatrix;

type C64 = Complex<f64>;

/// A square complex matrix, row by row.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Square {
    n: usize,
    a: Vec<C64>,
}

impl Square {
    fn at(&self, r: usize, c: usize) -> C64 {
        self.a[r * self.n + c]
    }
}

/// The dynamic stiffness `K + s C + s^2 M` at a complex `s`.
pub(crate) fn pencil(
    mass: &DofMatrix,
    damping: &DofMatrix,
    stiffness: &DofMatrix,
    s: C64,
) -> Square {
    let n = mass.nrows();
    let s2 = s * s;
    let mut a = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            a.push(C64::new(stiffness[(i, j)], 0.0) + s * damping[(i, j)] + s2 * mass[(i, j)]);
        }
    }
    Square { n, a }
}

/// Solves `a x = b`; `None` when `a` is singular to working precision.
pub(crate) fn solve(mut a: Square, mut b: Vec<C64>) -> Option<Vec<C64>> {
    let n = a.n;
    for col in 0..n {
        let mut piv = col;
        let mut best = a.at(col, col).norm_sqr();
        for r in col + 1..n {
            let v = a.at(r, col).norm_sqr();
            if v > best {
                best = v;
                piv = r;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return None;
        }
        if piv != col {
            for c in 0..n {
                a.a.swap(piv * n + c, col * n + c);
            }
            b.swap(piv, col);
        }
        let inv = a.at(col, col).inv();
        for r in col + 1..n {
            let f = a.at(r, col) * inv;
            if f == C64::new(0.0, 0.0) {
                continue;
            }
            for c in col + 1..n {
                let p = a.a[col * n + c];
                a.a[r * n + c] -= f * p;
            }
            let bc = b[col];
            b[r] -= f * bc;
        }
    }
    let mut x = vec![C64::new(0.0, 0.0); n];
    for r in (0..n).rev() {
        let mut s = b[r];
        for (c, xc) in x.iter().enumerate().skip(r + 1) {
            s -= a.at(r, c) * xc;
        }
        x[r] = s / a.at(r, r);
    }
    x.iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(x)
}
