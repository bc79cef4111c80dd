//! The 3D truck linearised about its design pose: reduced coordinates that respect the
//! guides (an axle heaves and rolls under the chassis, a seat slides in the cabin), the
//! mass, stiffness and damping matrices in them, the static deflection under gravity
//! (which gives every element its preload), and the fastest rate of the linear system
//! (which bounds the stable time step).
//!
//! Each body moves by `u` (at its CG) and a small rotation `theta`; a point `P` of it by
//! `u + theta x (P - cg)`. An element's deflection is the motion of its child point on
//! the child less that of the same point on the parent, in vehicle axes.

use nalgebra::{Complex, DMatrix, DVector, Matrix3, Vector3};

use super::model::{BodyModel, ElementModel, Mount};

/// The linearised 3D truck.
#[derive(Debug, Clone)]
pub struct Linearised {
    /// Map from reduced coordinates to body coordinates (`[u, theta]` of each dynamic
    /// body, 6 per body, in model order).
    pub basis: DMatrix<f64>,
    /// Mass matrix in reduced coordinates.
    pub mass: DMatrix<f64>,
    /// Stiffness matrix in reduced coordinates.
    pub stiffness: DMatrix<f64>,
    /// Damping matrix in reduced coordinates.
    pub damping: DMatrix<f64>,
    /// Body coordinates of the static deflection under gravity, were the elements free at
    /// the design geometry.
    pub static_body_coordinates: DVector<f64>,
    /// Largest |lambda| of the linear system's eigenvalues, 1/s.
    pub fastest_rate_1_s: f64,
    /// The body that moves most in that fastest mode.
    pub fastest_body: String,
    /// The force element that holds most of that mode's elastic and damping energy.
    pub fastest_element: String,
    /// Eigenvalues of the linear system (upper half plane and real), 1/s.
    pub eigenvalues: Vec<Complex<f64>>,
    /// Mass matrix in body coordinates (6 per dynamic body).
    body_mass: DMatrix<f64>,
    /// Generalised force per unit upward displacement of every plate at once, body
    /// coordinates: `F = f_k + j w f_c`.
    plate_stiffness: DVector<f64>,
    plate_damping: DVector<f64>,
}

fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

/// Rows (3 x n) giving the displacement of `point` fixed on body `b`, in body
/// coordinates.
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

fn rotation_rows(dynamic: &[usize], b: usize) -> DMatrix<f64> {
    let n = 6 * dynamic.len();
    let mut g = DMatrix::zeros(3, n);
    if let Some(k) = dynamic.iter().position(|&d| d == b) {
        g.view_mut((0, 6 * k + 3), (3, 3))
            .copy_from(&Matrix3::identity());
    }
    g
}

impl Linearised {
    /// Linearises a model; `None` when the stiffness in reduced coordinates is singular.
    pub(crate) fn new(
        bodies: &[BodyModel],
        dynamic: &[usize],
        elements: &[ElementModel],
        gravity_m_s2: f64,
    ) -> Option<Self> {
        let nd = dynamic.len();
        let nfull = 6 * nd;
        // Reduced coordinates, body by body in model order (parents come first).
        let mut columns: Vec<DVector<f64>> = Vec::new();
        let column = |k: usize, local: [f64; 6]| {
            let mut c = DVector::zeros(nfull);
            c.rows_mut(6 * k, 6).copy_from_slice(&local);
            c
        };
        for (k, &b) in dynamic.iter().enumerate() {
            let body = &bodies[b];
            match &body.mount {
                Mount::Free { locked_roll } => {
                    for i in 0..6 {
                        if *locked_roll && i == 3 {
                            continue;
                        }
                        let mut l = [0.0; 6];
                        l[i] = 1.0;
                        columns.push(column(k, l));
                    }
                }
                Mount::Guided {
                    parent,
                    free_translations,
                    free_rotations,
                    joint_point,
                } => {
                    let pk = dynamic
                        .iter()
                        .position(|d| d == parent)
                        .expect("a guide's parent is dynamic and comes first");
                    // The body follows its parent's rigid motion...
                    let r = body.cg - bodies[*parent].cg;
                    let mut follow = DMatrix::<f64>::zeros(6, 6);
                    follow
                        .view_mut((0, 0), (3, 3))
                        .copy_from(&Matrix3::identity());
                    follow.view_mut((0, 3), (3, 3)).copy_from(&(-skew(&r)));
                    follow
                        .view_mut((3, 3), (3, 3))
                        .copy_from(&Matrix3::identity());
                    for c in columns.iter_mut() {
                        let parent_part = c.rows(6 * pk, 6).clone_owned();
                        let add = &follow * parent_part;
                        let mut mine = c.rows_mut(6 * k, 6);
                        mine += add;
                    }
                    // ...plus its free motions about the joint point.
                    for axis in free_translations {
                        let mut l = [0.0; 6];
                        l[..3].copy_from_slice(axis.as_slice());
                        columns.push(column(k, l));
                    }
                    for axis in free_rotations {
                        let lin = axis.cross(&(body.cg - joint_point));
                        let mut l = [0.0; 6];
                        l[..3].copy_from_slice(lin.as_slice());
                        l[3..].copy_from_slice(axis.as_slice());
                        columns.push(column(k, l));
                    }
                }
            }
        }
        let nr = columns.len();
        let basis = DMatrix::from_columns(&columns);

        let mut mfull = DMatrix::<f64>::zeros(nfull, nfull);
        let mut fgrav = DVector::<f64>::zeros(nfull);
        for (k, &b) in dynamic.iter().enumerate() {
            let body = &bodies[b];
            for i in 0..3 {
                mfull[(6 * k + i, 6 * k + i)] = body.mass_kg;
            }
            mfull
                .view_mut((6 * k + 3, 6 * k + 3), (3, 3))
                .copy_from(&body.inertia_world);
            fgrav[6 * k + 2] = -body.mass_kg * gravity_m_s2;
        }
        let mut kfull = DMatrix::<f64>::zeros(nfull, nfull);
        let mut cfull = DMatrix::<f64>::zeros(nfull, nfull);
        let mut plate_stiffness = DVector::<f64>::zeros(nfull);
        let mut plate_damping = DVector::<f64>::zeros(nfull);
        for e in elements {
            if let Some(t) = &e.torsion {
                let g = rotation_rows(dynamic, e.child).row(0)
                    - rotation_rows(dynamic, e.parent).row(0);
                kfull += g.transpose() * &g * t.stiffness_n_m_rad;
                cfull += g.transpose() * &g * t.damping_n_m_s_rad;
                continue;
            }
            let g = point_rows(bodies, dynamic, e.child, &e.child_point)
                - point_rows(bodies, dynamic, e.parent, &e.child_point);
            let kd = DMatrix::from_diagonal(&DVector::from_row_slice(&e.stiffness));
            let cd = DMatrix::from_diagonal(&DVector::from_row_slice(&e.damping));
            kfull += g.transpose() * &kd * &g;
            cfull += g.transpose() * &cd * &g;
            if matches!(bodies[e.parent].role, crate::vehicle::BodyRole::Plate(_)) {
                // The parent is a plate: its unit rise shortens the element by e_z.
                let ez = DVector::from_row_slice(&[0.0, 0.0, 1.0]);
                plate_stiffness += g.transpose() * &kd * &ez;
                plate_damping += g.transpose() * &cd * &ez;
            }
        }
        let bt = basis.transpose();
        let mass = &bt * &mfull * &basis;
        let stiffness = &bt * &kfull * &basis;
        let damping = &bt * &cfull * &basis;
        let q = stiffness.clone().lu().solve(&(&bt * &fgrav))?;
        if !q.iter().all(|v| v.is_finite()) {
            return None;
        }
        let static_body_coordinates = &basis * q;

        // Fastest rate: eigenvalues of [[0, I], [-M^-1 K, -M^-1 C]].
        let minv = mass.clone().try_inverse()?;
        let mut a = DMatrix::<f64>::zeros(2 * nr, 2 * nr);
        a.view_mut((0, nr), (nr, nr))
            .copy_from(&DMatrix::identity(nr, nr));
        a.view_mut((nr, 0), (nr, nr))
            .copy_from(&(-&minv * &stiffness));
        a.view_mut((nr, nr), (nr, nr))
            .copy_from(&(-&minv * &damping));
        let eig = a.complex_eigenvalues();
        let eigenvalues: Vec<Complex<f64>> = eig.iter().copied().filter(|l| l.im >= 0.0).collect();
        let lam = eig
            .iter()
            .copied()
            .max_by(|x, y| x.norm().total_cmp(&y.norm()))
            .unwrap_or(Complex::new(0.0, 0.0));
        // The body that holds most of that mode's kinetic energy: its shape is the null
        // vector of lambda^2 M + lambda C + K.
        let c = |m: &DMatrix<f64>| m.map(|v| Complex::new(v, 0.0));
        let body_shape = c(&basis) * pencil_null_vector(&mass, &damping, &stiffness, lam);
        let energy = |k: usize| {
            let part = body_shape.rows(6 * k, 6).clone_owned();
            let mb = c(&mfull.view((6 * k, 6 * k), (6, 6)).clone_owned());
            (part.adjoint() * mb * part)[(0, 0)].re
        };
        let body_k = (0..nd)
            .max_by(|x, y| energy(*x).total_cmp(&energy(*y)))
            .unwrap_or(0);
        // The element that holds most of the fastest mode's elastic and damping energy
        // (k |d|^2 + |lambda| c |d|^2 over its deflection d in the mode).
        let element_energy = |e: &ElementModel| -> f64 {
            if let Some(t) = &e.torsion {
                let g = c(&(rotation_rows(dynamic, e.child) - rotation_rows(dynamic, e.parent)));
                let d = (g * &body_shape)[0].norm_sqr();
                return (t.stiffness_n_m_rad + lam.norm() * t.damping_n_m_s_rad) * d;
            }
            let g = c(&(point_rows(bodies, dynamic, e.child, &e.child_point)
                - point_rows(bodies, dynamic, e.parent, &e.child_point)));
            let d = g * &body_shape;
            (0..3)
                .map(|i| (e.stiffness[i] + lam.norm() * e.damping[i]) * d[i].norm_sqr())
                .sum()
        };
        let fastest_element = elements
            .iter()
            .max_by(|a, b| element_energy(a).total_cmp(&element_energy(b)))
            .map(|e| e.name.clone())
            .unwrap_or_default();
        Some(Linearised {
            basis,
            mass,
            stiffness,
            damping,
            static_body_coordinates,
            fastest_rate_1_s: lam.norm(),
            fastest_body: bodies[dynamic[body_k]].name.clone(),
            fastest_element,
            eigenvalues,
            body_mass: mfull,
            plate_stiffness,
            plate_damping,
        })
    }

    /// The mode shape (body coordinates) of an eigenvalue: the null vector of
    /// `lambda^2 M + lambda C + K` in reduced coordinates, mapped to the bodies.
    pub fn mode_shape(&self, lambda: Complex<f64>) -> nalgebra::DVector<Complex<f64>> {
        let c = |m: &DMatrix<f64>| m.map(|v| Complex::new(v, 0.0));
        c(&self.basis) * pencil_null_vector(&self.mass, &self.damping, &self.stiffness, lambda)
    }

    /// The seat mode of the 3D truck, defined as for the half truck: among the lightly
    /// damped modes (zeta below [`crate::linear::SEAT_MODE_MAX_DAMPING_RATIO`]) in which
    /// the two seats bounce in phase (the symmetric motions the half truck has), the one
    /// in which the driver's seat holds the largest share of the kinetic energy; its
    /// damped natural frequency, Hz.
    pub fn seat_mode_damped_hz(&self, model: &super::MultibodyModel) -> Option<f64> {
        let find = |role| {
            model
                .dynamic
                .iter()
                .position(|&b| model.bodies[b].role == role)
        };
        let seat = find(crate::vehicle::BodyRole::DriverSeat)?;
        let other = find(crate::vehicle::BodyRole::CodriverSeat)?;
        let c = |m: &DMatrix<f64>| m.map(|v| Complex::new(v, 0.0));
        let mass = c(&self.body_mass);
        self.eigenvalues
            .iter()
            .filter(|l| {
                l.im > 1e-9 * l.norm()
                    && -l.re / l.norm() < crate::linear::SEAT_MODE_MAX_DAMPING_RATIO
            })
            .filter_map(|l| {
                let phi = self.mode_shape(*l);
                let (zd, zc) = (phi[6 * seat + 2], phi[6 * other + 2]);
                if (zd + zc).norm() < (zd - zc).norm() {
                    return None;
                }
                let total = (phi.adjoint() * &mass * &phi)[(0, 0)].re;
                let part = phi.rows(6 * seat, 6).clone_owned();
                let m_seat = mass.view((6 * seat, 6 * seat), (6, 6)).clone_owned();
                let own = (part.adjoint() * m_seat * part)[(0, 0)].re;
                Some((l.im / std::f64::consts::TAU, own / total))
            })
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(hz, _)| hz)
    }

    /// Complex response of every body coordinate to a unit harmonic rise of all four
    /// plates at once (in phase) at `frequency_hz`.
    pub fn response_to_plates(&self, frequency_hz: f64) -> nalgebra::DVector<Complex<f64>> {
        let w = std::f64::consts::TAU * frequency_hz;
        let c = |m: &DMatrix<f64>| m.map(|v| Complex::new(v, 0.0));
        let dynamic = c(&self.stiffness) - c(&self.mass) * Complex::new(w * w, 0.0)
            + c(&self.damping) * Complex::new(0.0, w);
        let bt = self.basis.transpose();
        let cv = |v: &DVector<f64>| v.map(|x| Complex::new(x, 0.0));
        let f = cv(&(&bt * &self.plate_stiffness))
            + cv(&(&bt * &self.plate_damping)) * Complex::new(0.0, w);
        let q = dynamic
            .lu()
            .solve(&f)
            .unwrap_or_else(|| f.map(|_| Complex::new(f64::NAN, 0.0)));
        c(&self.basis) * q
    }

    /// Displacement of a point fixed on body `b` in the static deflection, m.
    pub(crate) fn static_point(
        &self,
        bodies: &[BodyModel],
        dynamic: &[usize],
        b: usize,
        point: &Vector3<f64>,
    ) -> Vector3<f64> {
        let v = point_rows(bodies, dynamic, b, point) * &self.static_body_coordinates;
        Vector3::new(v[0], v[1], v[2])
    }

    /// Rotation of body `b` in the static deflection, rad.
    pub(crate) fn static_rotation(&self, dynamic: &[usize], b: usize) -> Vector3<f64> {
        let v = rotation_rows(dynamic, b) * &self.static_body_coordinates;
        Vector3::new(v[0], v[1], v[2])
    }
}

/// The null vector of `lambda^2 M + lambda C + K` (reduced coordinates): the right
/// singular vector of its smallest singular value.
fn pencil_null_vector(
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    lambda: Complex<f64>,
) -> nalgebra::DVector<Complex<f64>> {
    let c = |m: &DMatrix<f64>| m.map(|v| Complex::new(v, 0.0));
    let pencil = c(mass) * (lambda * lambda) + c(damping) * lambda + c(stiffness);
    let svd = pencil.svd(false, true);
    let smallest = svd.singular_values.imin();
    svd.v_t
        .as_ref()
        .map(|vt| vt.row(smallest).adjoint())
        .unwrap_or_else(|| nalgebra::DVector::from_element(mass.nrows(), Complex::new(1.0, 0.0)))
}
