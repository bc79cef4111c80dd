//! The 3D truck linearised about its static equilibrium (the design pose), with every term
//! the simulation has there: the elements' tangents from their laws, and the geometric
//! stiffness of the preloads (which turn with the bodies when `preload_geometry` is on) and
//! of gravity on bodies guided on others. Its state-space form gives modes, frequency
//! responses from any plate to any sensor, and an exact time response.
//!
//! Reduced coordinates respect the guides (an axle heaves and rolls under the chassis, a
//! seat slides in the cabin). Each dynamic body moves by `u` (at its CG) and a small
//! rotation `theta`; a point `P` of it by `u + theta x (P - cg)`. The mass, material
//! stiffness and damping are assembled from the elements' deflections in these
//! coordinates: `K = sum G^T K_t G`, `C = sum G^T C_t G`. The geometric stiffness is the
//! second derivative, at the equilibrium, of the potential of the preloads and of gravity,
//! `V = sum (-P . d_e(q)) + sum m g z_cg(q)`, evaluated on exact poses with the
//! simulation's own kinematics (`kinematics.rs`), by central differences.

mod coordinates;
mod modes;
mod rows;

pub(crate) use coordinates::reduced_basis;
pub use modes::{LinearisedMode, LinearisedModes, ModeBody};
pub(crate) use rows::{OutputRow, element_rows, point_rows, rotation_rows};

use nalgebra::{Complex, DMatrix, DVector, Matrix3, Vector3};

use crate::elements::Motion;
use crate::linear::modal;
use crate::multibody::NonlinearEffects;
use crate::multibody::kinematics::ElementGeometry;
use crate::multibody::parts::{BodyModel, ElementModel};
use coordinates::geometric_potential;
use rows::complex;

type C64 = Complex<f64>;

/// Step of the central differences of the geometric stiffness, m and rad.
const HESSIAN_STEP: f64 = 1e-4;

/// The linearised 3D truck.
#[derive(Debug, Clone)]
pub struct Linearised {
    /// Map from reduced coordinates to body coordinates (`[u, theta]` of each dynamic
    /// body, 6 per body, in model order).
    pub basis: DMatrix<f64>,
    /// Mass matrix in reduced coordinates.
    pub mass: DMatrix<f64>,
    /// Stiffness matrix in reduced coordinates: material plus geometric.
    pub stiffness: DMatrix<f64>,
    /// The elements' tangent stiffness alone.
    pub material_stiffness: DMatrix<f64>,
    /// The geometric stiffness of the preloads and gravity.
    pub geometric_stiffness: DMatrix<f64>,
    /// Damping matrix in reduced coordinates.
    pub damping: DMatrix<f64>,
    /// Generalised force per unit rise of each plate (columns in plate order): `F = P_k u`.
    pub plate_stiffness: DMatrix<f64>,
    /// ... and per unit plate velocity: `F = P_c u'`.
    pub plate_damping: DMatrix<f64>,
    /// Largest |lambda| of the linear system's eigenvalues, 1/s.
    pub fastest_rate_1_s: f64,
    /// The body that moves most in that fastest mode.
    pub fastest_body: String,
    /// The force element that holds most of that mode's elastic and damping energy.
    pub fastest_element: String,
    /// Eigenvalues of the linear system (upper half plane and real), 1/s.
    pub eigenvalues: Vec<Complex<f64>>,
    /// Mass matrix in body coordinates (6 per dynamic body).
    pub(crate) body_mass: DMatrix<f64>,
    pub(crate) dynamic: Vec<usize>,
    /// The pairs of bodies (indices among the dynamic ones) that a frame-torsion element
    /// joins: a mode in which they roll against each other is the frame's torsion.
    pub(crate) torsion_pairs: Vec<(usize, usize)>,
}

impl Linearised {
    /// The material part: mass, tangent stiffness and damping of the elements (with their
    /// preloads), the plate inputs, in reduced coordinates.
    #[allow(clippy::type_complexity)]
    pub(crate) fn material(
        bodies: &[BodyModel],
        dynamic: &[usize],
        elements: &[ElementModel],
        basis: &DMatrix<f64>,
        n_plates: usize,
    ) -> (
        DMatrix<f64>,
        DMatrix<f64>,
        DMatrix<f64>,
        DMatrix<f64>,
        DMatrix<f64>,
        DMatrix<f64>,
    ) {
        let nfull = 6 * dynamic.len();
        let mut mfull = DMatrix::<f64>::zeros(nfull, nfull);
        for (k, &b) in dynamic.iter().enumerate() {
            let body = &bodies[b];
            for i in 0..3 {
                mfull[(6 * k + i, 6 * k + i)] = body.mass_kg;
            }
            mfull
                .view_mut((6 * k + 3, 6 * k + 3), (3, 3))
                .copy_from(&body.inertia_world);
        }
        let mut kfull = DMatrix::<f64>::zeros(nfull, nfull);
        let mut cfull = DMatrix::<f64>::zeros(nfull, nfull);
        let mut pk = DMatrix::<f64>::zeros(nfull, n_plates);
        let mut pc = DMatrix::<f64>::zeros(nfull, n_plates);
        for e in elements {
            let t = e.law.tangent(&e.preload);
            // Element axes to the parent's: z flipped when the child is below.
            let s = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, e.extension_sign));
            let (kt, ct) = match e.motion {
                Motion::Translation => (s * t.stiffness * s, s * t.damping * s),
                Motion::Torsion => (t.stiffness, t.damping),
            };
            let kd = DMatrix::from_fn(3, 3, |i, j| kt[(i, j)]);
            let cd = DMatrix::from_fn(3, 3, |i, j| ct[(i, j)]);
            let (g, plates) = element_rows(bodies, dynamic, e);
            let plates = plates.columns(0, n_plates);
            kfull += g.transpose() * &kd * &g;
            cfull += g.transpose() * &cd * &g;
            // d = G q + S u: the element force -(K d + C d') gives -G^T K S u.
            pk -= g.transpose() * &kd * plates;
            pc -= g.transpose() * &cd * plates;
        }
        let bt = basis.transpose();
        (
            &bt * &mfull * basis,
            &bt * &kfull * basis,
            &bt * &cfull * basis,
            &bt * &pk,
            &bt * &pc,
            mfull,
        )
    }

    /// Linearises a model whose elements carry their preloads. `None` when the mass
    /// matrix is singular.
    pub(crate) fn new(
        bodies: &[BodyModel],
        dynamic: &[usize],
        elements: &[ElementModel],
        gravity_m_s2: f64,
        effects: &NonlinearEffects,
        n_plates: usize,
    ) -> Option<Self> {
        let basis = reduced_basis(bodies, dynamic);
        let nr = basis.ncols();
        let (mass, material_stiffness, damping, plate_stiffness, plate_damping, body_mass) =
            Self::material(bodies, dynamic, elements, &basis, n_plates);
        let geometry: Vec<ElementGeometry> = elements
            .iter()
            .map(|e| ElementGeometry::of(e, bodies))
            .collect();
        let potential = |q: &DVector<f64>| {
            geometric_potential(
                bodies,
                dynamic,
                elements,
                &geometry,
                gravity_m_s2,
                effects,
                q,
            )
        };
        let h = HESSIAN_STEP;
        let mut geometric_stiffness = DMatrix::<f64>::zeros(nr, nr);
        let unit = |i: usize, s: f64| {
            let mut v = DVector::zeros(nr);
            v[i] = s;
            v
        };
        let v0 = potential(&DVector::zeros(nr));
        for i in 0..nr {
            let (p, m) = (potential(&unit(i, h)), potential(&unit(i, -h)));
            geometric_stiffness[(i, i)] = (p - 2.0 * v0 + m) / (h * h);
            for j in 0..i {
                let e = |si: f64, sj: f64| {
                    let mut v = unit(i, si);
                    v[j] = sj;
                    potential(&v)
                };
                let hij = (e(h, h) - e(h, -h) - e(-h, h) + e(-h, -h)) / (4.0 * h * h);
                geometric_stiffness[(i, j)] = hij;
                geometric_stiffness[(j, i)] = hij;
            }
        }
        let stiffness = &material_stiffness + &geometric_stiffness;
        let a = modal::state_matrix(&mass, &damping, &stiffness)?;
        let eig = a.complex_eigenvalues();
        let eigenvalues: Vec<Complex<f64>> = eig.iter().copied().filter(|l| l.im >= 0.0).collect();
        let lam = eig
            .iter()
            .copied()
            .max_by(|x, y| x.norm().total_cmp(&y.norm()))
            .unwrap_or(C64::new(0.0, 0.0));
        let mut lin = Linearised {
            basis,
            mass,
            stiffness,
            material_stiffness,
            geometric_stiffness,
            damping,
            plate_stiffness,
            plate_damping,
            fastest_rate_1_s: lam.norm(),
            fastest_body: String::new(),
            fastest_element: String::new(),
            eigenvalues,
            body_mass,
            dynamic: dynamic.to_vec(),
            torsion_pairs: elements
                .iter()
                .filter(|e| e.role == crate::vehicle::ElementRole::FrameTorsion)
                .filter_map(|e| {
                    let at = |b: usize| dynamic.iter().position(|d| *d == b);
                    Some((at(e.parent)?, at(e.child)?))
                })
                .collect(),
        };
        // The body and the element that hold most of the fastest mode's energy.
        let (_, shape) = modal::refine(&lin.mass, &lin.damping, &lin.stiffness, lam, lam.im == 0.0);
        lin.fastest_body = lin.body_moving_most(&shape, bodies);
        let body_shape = complex(&lin.basis) * shape;
        let element_energy = |e: &ElementModel| -> f64 {
            let t = e.law.tangent(&e.preload);
            let (g, _) = element_rows(bodies, dynamic, e);
            let d = complex(&g) * &body_shape;
            (0..3)
                .map(|i| (t.stiffness[(i, i)] + lam.norm() * t.damping[(i, i)]) * d[i].norm_sqr())
                .sum()
        };
        lin.fastest_element = elements
            .iter()
            .max_by(|a, b| element_energy(a).total_cmp(&element_energy(b)))
            .map(|e| e.name.clone())
            .unwrap_or_default();
        Some(lin)
    }

    /// The body with the most kinetic energy in a shape over the reduced coordinates.
    pub(crate) fn body_moving_most(&self, shape: &DVector<C64>, bodies: &[BodyModel]) -> String {
        let body_shape = complex(&self.basis) * shape;
        let energy = |k: usize| {
            let part = body_shape.rows(6 * k, 6).clone_owned();
            let mb = complex(&self.body_mass.view((6 * k, 6 * k), (6, 6)).clone_owned());
            (part.adjoint() * mb * part)[(0, 0)].re
        };
        (0..self.dynamic.len())
            .max_by(|x, y| energy(*x).total_cmp(&energy(*y)))
            .map(|k| bodies[self.dynamic[k]].name.clone())
            .unwrap_or_default()
    }

    /// Number of reduced coordinates.
    pub fn coordinates(&self) -> usize {
        self.basis.ncols()
    }

    /// The state matrix `A` of `x = [q, q']` and input matrix `B` of `w = [u, u']`
    /// (plate displacements and velocities): `x' = A x + B w`.
    pub fn state_space(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.coordinates();
        let a = modal::state_matrix(&self.mass, &self.damping, &self.stiffness)
            .expect("a linearised model has an invertible mass matrix");
        let minv = self.mass.clone().try_inverse().expect("invertible");
        let np = self.plate_stiffness.ncols();
        let mut b = DMatrix::<f64>::zeros(2 * n, 2 * np);
        b.view_mut((n, 0), (n, np))
            .copy_from(&(&minv * &self.plate_stiffness));
        b.view_mut((n, np), (n, np))
            .copy_from(&(&minv * &self.plate_damping));
        (a, b)
    }

    /// The mode shape (body coordinates) of an eigenvalue.
    pub fn mode_shape(&self, lambda: C64) -> DVector<C64> {
        let (_, shape) = modal::refine(
            &self.mass,
            &self.damping,
            &self.stiffness,
            lambda,
            lambda.im == 0.0,
        );
        complex(&self.basis) * shape
    }

    /// Complex reduced coordinates for harmonic plate amplitudes `u` at `frequency_hz`:
    /// `(K - w^2 M + j w C) Q = (P_k + j w P_c) U`.
    pub fn harmonic_response(&self, frequency_hz: f64, u: &[C64]) -> Option<DVector<C64>> {
        let w = std::f64::consts::TAU * frequency_hz;
        let dynamic = modal::pencil(&self.mass, &self.damping, &self.stiffness, C64::new(0.0, w));
        let uv = DVector::from_column_slice(u);
        let f = complex(&self.plate_stiffness) * &uv
            + complex(&self.plate_damping) * &uv * C64::new(0.0, w);
        dynamic.lu().solve(&f)
    }

    /// An output's complex amplitude for reduced amplitudes `q` and plate amplitudes `u`
    /// at angular frequency `w`.
    pub(crate) fn output(row: &OutputRow, q: &DVector<C64>, u: &[C64], w: f64) -> C64 {
        let jw = C64::new(0.0, w);
        let c = |v: &DVector<f64>| -> C64 { v.iter().zip(q.iter()).map(|(a, b)| b * *a).sum() };
        c(&row.q)
            + c(&row.dq) * jw
            + c(&row.ddq) * (jw * jw)
            + (0..u.len())
                .map(|i| u[i] * (row.u[i] + jw * row.du[i]))
                .sum::<C64>()
    }
}
