//! A small dense complex solver for the 7x7 systems of the frequency response and the
//! mode shapes: Gaussian elimination with partial pivoting on stack arrays (several times
//! faster than a generic LU at this size, which matters at 1000 frequencies).

use nalgebra::Complex;

use super::{DofMatrix, N_DOF};

type C64 = Complex<f64>;

/// The dynamic stiffness `K + s C + s^2 M` at a complex `s`, as an array.
pub(crate) fn pencil(
    mass: &DofMatrix,
    damping: &DofMatrix,
    stiffness: &DofMatrix,
    s: C64,
) -> [[C64; N_DOF]; N_DOF] {
    let s2 = s * s;
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            C64::new(stiffness[(i, j)], 0.0) + s * damping[(i, j)] + s2 * mass[(i, j)]
        })
    })
}

/// Solves `a x = b` in place; `None` when `a` is singular to working precision.
pub(crate) fn solve(mut a: [[C64; N_DOF]; N_DOF], mut b: [C64; N_DOF]) -> Option<[C64; N_DOF]> {
    for col in 0..N_DOF {
        let mut piv = col;
        let mut best = a[col][col].norm_sqr();
        for (r, row) in a.iter().enumerate().skip(col + 1) {
            let v = row[col].norm_sqr();
            if v > best {
                best = v;
                piv = r;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return None;
        }
        if piv != col {
            a.swap(piv, col);
            b.swap(piv, col);
        }
        let inv = a[col][col].inv();
        for r in col + 1..N_DOF {
            let f = a[r][col] * inv;
            if f == C64::new(0.0, 0.0) {
                continue;
            }
            let (top, bottom) = a.split_at_mut(r);
            let pivot_row = &top[col];
            for (x, p) in bottom[0][col + 1..].iter_mut().zip(&pivot_row[col + 1..]) {
                *x -= f * p;
            }
            b[r] -= f * b[col];
        }
    }
    let mut x = [C64::new(0.0, 0.0); N_DOF];
    for r in (0..N_DOF).rev() {
        let mut s = b[r];
        for c in r + 1..N_DOF {
            s -= a[r][c] * x[c];
        }
        x[r] = s / a[r][r];
    }
    x.iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(x)
}
