//! The linearised truck's rows: how a point, a rotation or an element's deflection
//! follows the reduced coordinates, and the form of a linear output.

use nalgebra::{Complex, DMatrix, DVector, Matrix3, Vector3};

use crate::elements::Motion;
use crate::multibody::parts::{BodyModel, ElementModel};
use crate::vehicle::{BodyRole, MAX_PLATES, PerPlate};

type C64 = Complex<f64>;

pub(crate) fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

pub(crate) fn complex(m: &DMatrix<f64>) -> DMatrix<C64> {
    m.map(|v| C64::new(v, 0.0))
}

/// Rows (3 x n) giving the displacement of `point` fixed on body `b`, in body
/// coordinates (zero for a body that does not move under forces).
pub(crate) fn point_rows(
    bodies: &[BodyModel],
    dynamic: &[usize],
    b: usize,
    point: &Vector3<f64>,
) -> DMatrix<f64> {
    let n = 6 * dynamic.len();
    let mut g = DMatrix::zeros(3, n);
    if let Some(k) = dynamic.iter().position(|&d| d == b) {
        let r = point - bodies[b].cg;
        g.view_mut((0, 6 * k), (3, 3))
            .copy_from(&Matrix3::identity());
        g.view_mut((0, 6 * k + 3), (3, 3)).copy_from(&(-skew(&r)));
    }
    g
}

/// Rows (3 x n) giving the rotation of body `b`.
pub(crate) fn rotation_rows(dynamic: &[usize], b: usize) -> DMatrix<f64> {
    let n = 6 * dynamic.len();
    let mut g = DMatrix::zeros(3, n);
    if let Some(k) = dynamic.iter().position(|&d| d == b) {
        g.view_mut((0, 6 * k + 3), (3, 3))
            .copy_from(&Matrix3::identity());
    }
    g
}

/// An element's deflection in its parent's axes per body coordinate (3 x 6 n rows), and
/// per unit rise of each plate (3 x 4).
pub(crate) fn element_rows(
    bodies: &[BodyModel],
    dynamic: &[usize],
    e: &ElementModel,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut plates = DMatrix::zeros(3, MAX_PLATES);
    let g = match e.motion {
        Motion::Torsion => {
            let mut g = DMatrix::zeros(3, 6 * dynamic.len());
            let row =
                rotation_rows(dynamic, e.child).row(0) - rotation_rows(dynamic, e.parent).row(0);
            g.row_mut(0).copy_from(&row);
            g
        }
        Motion::Translation => {
            let r0 = bodies[e.parent].rotation.inverse().to_rotation_matrix();
            let world = point_rows(bodies, dynamic, e.child, &e.child_point)
                - point_rows(bodies, dynamic, e.parent, &e.child_point);
            if let BodyRole::Plate(p) = bodies[e.parent].role {
                // The plate's unit rise moves the parent point up.
                let up = r0 * Vector3::z();
                plates.column_mut(p.index()).copy_from(&(-up));
            }
            DMatrix::from_fn(3, world.ncols(), |i, j| {
                (0..3).map(|k| r0[(i, k)] * world[(k, j)]).sum()
            })
        }
    };
    (g, plates)
}

/// A linear output: `y = a . q + b . q' + c . q'' + d . u + e . u'` in reduced coordinates
/// `q` and plate displacements `u` (four, in plate order).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct OutputRow {
    pub q: DVector<f64>,
    pub dq: DVector<f64>,
    pub ddq: DVector<f64>,
    pub u: PerPlate<f64>,
    pub du: PerPlate<f64>,
    /// A constant (a tyre's static load), in the output's unit.
    pub offset: f64,
}

impl OutputRow {
    pub fn zeros(n: usize) -> Self {
        OutputRow {
            q: DVector::zeros(n),
            dq: DVector::zeros(n),
            ddq: DVector::zeros(n),
            u: [0.0; MAX_PLATES],
            du: [0.0; MAX_PLATES],
            offset: 0.0,
        }
    }
}
