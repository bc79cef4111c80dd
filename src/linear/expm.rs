//! The matrix exponential of the half truck's augmented discretisation matrix, computed
//! by nalgebra on a matrix whose size is fixed at compile time for the sizes the half
//! trucks have (two, three and four axles), else on a dynamic one.
//!
//! Why: nalgebra multiplies dynamic matrices larger than 5 x 5 through a BLAS-like kernel
//! (matrixmultiply), fixed-size ones by its own loops; the two round differently in the
//! last bits. The two-axle truck's time response was computed on fixed sizes since the
//! start, and its runs are compared byte for byte (tests/golden_runs.rs): its exponential
//! stays the fixed-size one, bit for bit, while the model itself takes its size at run
//! time.

use nalgebra::{DMatrix, SMatrix};

/// `e^a` of a square matrix.
pub(crate) fn exp(a: &DMatrix<f64>) -> DMatrix<f64> {
    macro_rules! fixed {
        ($($n:literal),*) => {
            match a.nrows() {
                $($n => {
                    let m = SMatrix::<f64, $n, $n>::from_column_slice(a.as_slice());
                    let e = m.exp();
                    DMatrix::from_column_slice($n, $n, e.as_slice())
                })*
                _ => a.clone().exp(),
            }
        };
    }
    // 2 (5 + N) + 4 N for N = 2, 3, 4 axles.
    fixed!(22, 28, 34)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_exponential_is_one_of_a_rotation_and_the_fixed_and_dynamic_ones_agree() {
        // e^[[0, -w], [w, 0]] t is a rotation by w t.
        let (w, t) = (3.0, 0.25);
        let a = DMatrix::from_row_slice(2, 2, &[0.0, -w * t, w * t, 0.0]);
        let e = exp(&a);
        assert!((e[(0, 0)] - (w * t).cos()).abs() < 1e-14);
        assert!((e[(1, 0)] - (w * t).sin()).abs() < 1e-14);
        // A 22 x 22 matrix: the fixed-size exponential and the dynamic one agree to
        // rounding (they differ in the last bits only).
        let a = DMatrix::from_fn(22, 22, |i, j| ((i * 7 + j * 3) % 11) as f64 * 1e-2 - 0.05);
        let (fixed, dynamic) = (exp(&a), a.clone().exp());
        assert!((&fixed - &dynamic).amax() < 1e-13 * dynamic.amax());
    }
}
