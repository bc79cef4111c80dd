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

use nalgebra::{Complex, DMatrix, DVector, Matrix3, Vector3};
use rapier3d_f64::prelude::{Rotation, Vector};

use super::NonlinearEffects;
use super::kinematics::{self, BodyNow, Design, ElementGeometry, vec};
use super::parts::{BodyModel, ElementModel, Mount};
use crate::elements::Motion;
use crate::linear::modal::{self, ModalPair, SeatModeFacts};
use crate::vehicle::BodyRole;

type C64 = Complex<f64>;

/// Step of the central differences of the geometric stiffness, m and rad.
const HESSIAN_STEP: f64 = 1e-4;

fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

fn complex(m: &DMatrix<f64>) -> DMatrix<C64> {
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
    let mut plates = DMatrix::zeros(3, 4);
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
    pub u: [f64; 4],
    pub du: [f64; 4],
    /// A constant (a tyre's static load), in the output's unit.
    pub offset: f64,
}

impl OutputRow {
    pub fn zeros(n: usize) -> Self {
        OutputRow {
            q: DVector::zeros(n),
            dq: DVector::zeros(n),
            ddq: DVector::zeros(n),
            u: [0.0; 4],
            du: [0.0; 4],
            offset: 0.0,
        }
    }
}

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

/// Reduced coordinates of the bodies: the basis from reduced to body coordinates.
pub(crate) fn reduced_basis(bodies: &[BodyModel], dynamic: &[usize]) -> DMatrix<f64> {
    let nfull = 6 * dynamic.len();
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
                // The body follows its parent's rigid motion (none for the ground)...
                if let Some(pk) = dynamic.iter().position(|d| d == parent) {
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
    DMatrix::from_columns(&columns)
}

/// The bodies' states at reduced coordinates `q` (exact poses, at rest): a free body moves
/// its CG by `u` and turns by the rotation vector `theta`; a guided body moves with its
/// parent's exact pose, then along its parent's (rotated) free axes and about them through
/// its joint point, as rapier's joints hold it.
pub(crate) fn states_at(bodies: &[BodyModel], dynamic: &[usize], q: &DVector<f64>) -> Vec<BodyNow> {
    let designs: Vec<Design> = bodies.iter().map(Design::of).collect();
    let mut states: Vec<BodyNow> = designs.iter().map(BodyNow::at_design).collect();
    let mut at = 0;
    for &b in dynamic {
        let body = &bodies[b];
        let d = designs[b];
        let com_local = d.rotation.inverse() * (d.com - d.origin);
        match &body.mount {
            Mount::Free { locked_roll } => {
                let mut c = [0.0; 6];
                for (i, ci) in c.iter_mut().enumerate() {
                    if *locked_roll && i == 3 {
                        continue;
                    }
                    *ci = q[at];
                    at += 1;
                }
                let rotation =
                    Rotation::from_scaled_axis(Vector::new(c[3], c[4], c[5])) * d.rotation;
                let com = d.com + Vector::new(c[0], c[1], c[2]);
                let origin = com - rotation * com_local;
                states[b] = BodyNow::at_pose(origin, rotation, com_local);
            }
            Mount::Guided {
                parent,
                free_translations,
                free_rotations,
                joint_point,
            } => {
                let p = states[*parent];
                let pd = designs[*parent];
                let to_local = |v: &Vector3<f64>| pd.rotation.inverse() * vec(v);
                let mut slide = Vector::ZERO;
                for a in free_translations {
                    slide += q[at] * to_local(a);
                    at += 1;
                }
                let mut turn = Vector::ZERO;
                for a in free_rotations {
                    turn += q[at] * to_local(a);
                    at += 1;
                }
                let joint_local = pd.rotation.inverse() * (vec(joint_point) - pd.origin);
                let joint = p.origin + p.matrix * (joint_local + slide);
                let relative0 = pd.rotation.inverse() * d.rotation;
                let rotation = p.rotation * Rotation::from_scaled_axis(turn) * relative0;
                // The joint point is the link origin at design.
                states[b] = BodyNow::at_pose(joint, rotation, com_local);
            }
        }
    }
    states
}

/// The potential of the preloads and of gravity at reduced coordinates `q`, J: what the
/// geometric stiffness is the second derivative of.
fn geometric_potential(
    bodies: &[BodyModel],
    dynamic: &[usize],
    elements: &[ElementModel],
    geometry: &[ElementGeometry],
    gravity_m_s2: f64,
    effects: &NonlinearEffects,
    q: &DVector<f64>,
) -> f64 {
    let states = states_at(bodies, dynamic, q);
    let designs: Vec<Design> = bodies.iter().map(Design::of).collect();
    let mut v = 0.0;
    for (e, g) in elements.iter().zip(geometry) {
        let (p, c) = (&states[e.parent], &states[e.child]);
        let (pd, cd) = (&designs[e.parent], &designs[e.child]);
        match e.motion {
            Motion::Translation => {
                // The deflection the preload works through: exact in the parent's rotated
                // axes when it follows the geometry, else the design points' small-angle
                // motion in the design axes (as the simulation applies it).
                let d = if effects.preload_geometry {
                    kinematics::translation(g, p, c, pd, cd, true).delta
                } else {
                    g.parent_rotation0.inverse() * kinematics::small_angle_relative(g, p, c, pd, cd)
                };
                v -= vec(&e.preload_parent_axes()).dot(d);
            }
            Motion::Torsion => {
                let (phi, _, _) = kinematics::torsion(g, p, c, pd, cd, effects.preload_geometry);
                v -= e.preload.x * phi;
            }
        }
    }
    for &b in dynamic {
        v += bodies[b].mass_kg * gravity_m_s2 * (states[b].com.z - designs[b].com.z);
    }
    v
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
        let mut pk = DMatrix::<f64>::zeros(nfull, 4);
        let mut pc = DMatrix::<f64>::zeros(nfull, 4);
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
            kfull += g.transpose() * &kd * &g;
            cfull += g.transpose() * &cd * &g;
            // d = G q + S u: the element force -(K d + C d') gives -G^T K S u.
            pk -= g.transpose() * &kd * &plates;
            pc -= g.transpose() * &cd * &plates;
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
    ) -> Option<Self> {
        let basis = reduced_basis(bodies, dynamic);
        let nr = basis.ncols();
        let (mass, material_stiffness, damping, plate_stiffness, plate_damping, body_mass) =
            Self::material(bodies, dynamic, elements, &basis);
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
        let body_shape = complex(&lin.basis) * shape;
        let energy = |k: usize| {
            let part = body_shape.rows(6 * k, 6).clone_owned();
            let mb = complex(&lin.body_mass.view((6 * k, 6 * k), (6, 6)).clone_owned());
            (part.adjoint() * mb * part)[(0, 0)].re
        };
        let body_k = (0..dynamic.len())
            .max_by(|x, y| energy(*x).total_cmp(&energy(*y)))
            .unwrap_or(0);
        lin.fastest_body = bodies[dynamic[body_k]].name.clone();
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
        let mut b = DMatrix::<f64>::zeros(2 * n, 8);
        b.view_mut((n, 0), (n, 4))
            .copy_from(&(&minv * &self.plate_stiffness));
        b.view_mut((n, 4), (n, 4))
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
    pub fn harmonic_response(&self, frequency_hz: f64, u: &[C64; 4]) -> Option<DVector<C64>> {
        let w = std::f64::consts::TAU * frequency_hz;
        let dynamic = modal::pencil(&self.mass, &self.damping, &self.stiffness, C64::new(0.0, w));
        let uv = DVector::from_column_slice(u);
        let f = complex(&self.plate_stiffness) * &uv
            + complex(&self.plate_damping) * &uv * C64::new(0.0, w);
        dynamic.lu().solve(&f)
    }

    /// An output's complex amplitude for reduced amplitudes `q` and plate amplitudes `u`
    /// at angular frequency `w`.
    pub(crate) fn output(row: &OutputRow, q: &DVector<C64>, u: &[C64; 4], w: f64) -> C64 {
        let jw = C64::new(0.0, w);
        let c = |v: &DVector<f64>| -> C64 { v.iter().zip(q.iter()).map(|(a, b)| b * *a).sum() };
        c(&row.q)
            + c(&row.dq) * jw
            + c(&row.ddq) * (jw * jw)
            + (0..4)
                .map(|i| u[i] * (row.u[i] + jw * row.du[i]))
                .sum::<C64>()
    }

    /// Modes of the linearised truck with their names and the seat mode.
    pub(crate) fn modes(&self, bodies: &[BodyModel]) -> Option<LinearisedModes> {
        let pairs = modal::modes(&self.mass, &self.damping, &self.stiffness)?;
        let seats: Vec<usize> = self
            .dynamic
            .iter()
            .enumerate()
            .filter(|(_, b)| {
                matches!(
                    bodies[**b].role,
                    BodyRole::DriverSeat | BodyRole::CodriverSeat
                )
            })
            .map(|(k, _)| k)
            .collect();
        let modes: Vec<LinearisedMode> = pairs
            .into_iter()
            .map(|p| {
                let body = complex(&self.basis) * &p.shape;
                self.describe(p, body, &seats)
            })
            .collect();
        let seat = modal::seat_mode(modes.iter().map(|m| m.seat_facts));
        Some(LinearisedModes {
            modes,
            seat,
            bodies: self
                .dynamic
                .iter()
                .map(|&b| ModeBody {
                    name: bodies[b].name.clone(),
                    role: bodies[b].role,
                    mass_kg: bodies[b].mass_kg,
                    cg_m: [bodies[b].cg.x, bodies[b].cg.y, bodies[b].cg.z],
                })
                .collect(),
            torsion_pairs: self.torsion_pairs.clone(),
        })
    }

    fn describe(
        &self,
        pair: ModalPair,
        body_shape: DVector<C64>,
        seats: &[usize],
    ) -> LinearisedMode {
        // Kinetic energy per body and motion (x, y, z, roll, pitch, yaw), vehicle axes.
        let energy_j: Vec<[f64; 6]> = (0..self.dynamic.len())
            .map(|k| {
                std::array::from_fn(|i| {
                    self.body_mass[(6 * k + i, 6 * k + i)] * body_shape[6 * k + i].norm_sqr()
                })
            })
            .collect();
        let total: f64 = energy_j.iter().flatten().sum();
        let seat_energy: f64 = seats.iter().map(|&k| energy_j[k].iter().sum::<f64>()).sum();
        let seats_in_phase = match seats {
            [a, b, ..] => {
                let (za, zb) = (body_shape[6 * a + 2], body_shape[6 * b + 2]);
                (za + zb).norm() >= (za - zb).norm()
            }
            _ => true,
        };
        LinearisedMode {
            damped_hz: pair.damped_hz(),
            undamped_hz: pair.undamped_hz(),
            damping_ratio: pair.damping_ratio(),
            overdamped: pair.overdamped,
            time_constant_s: pair.time_constant_s(),
            seat_facts: SeatModeFacts {
                damping_ratio: pair.damping_ratio(),
                overdamped: pair.overdamped,
                seat_energy_fraction: if total > 0.0 {
                    seat_energy / total
                } else {
                    0.0
                },
                seats_in_phase,
            },
            eigenvalue: pair.eigenvalue,
            body_shape,
            energy_j,
        }
    }
}

/// A moving body of the linearised truck, as its modes' shapes list them.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeBody {
    /// The link's name.
    pub name: String,
    /// Its role.
    pub role: BodyRole,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of gravity at the design pose, vehicle frame, m.
    pub cg_m: [f64; 3],
}

/// One mode of the linearised 3D truck.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearisedMode {
    /// Damped natural frequency, Hz.
    pub damped_hz: f64,
    /// Undamped natural frequency, Hz.
    pub undamped_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// Whether the eigenvalue is real.
    pub overdamped: bool,
    /// An overdamped mode's time constant `-1 / lambda`, s (`None` when it oscillates).
    pub time_constant_s: Option<f64>,
    /// What the seat-mode rule reads.
    pub seat_facts: SeatModeFacts,
    /// Eigenvalue, 1/s.
    pub eigenvalue: C64,
    /// Shape in body coordinates (6 per dynamic body: x, y, z, roll, pitch, yaw).
    pub body_shape: DVector<C64>,
    /// Kinetic energy of each moving body per motion (x, y, z, roll, pitch, yaw) in the
    /// shape as scaled, J: what the mode's name and the seat's share are read from.
    pub energy_j: Vec<[f64; 6]>,
}

/// The modes of the linearised 3D truck.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearisedModes {
    /// Lowest undamped frequency first.
    pub modes: Vec<LinearisedMode>,
    /// The seat mode.
    pub seat: Option<usize>,
    /// The moving bodies, in the order of the shapes' coordinates.
    pub bodies: Vec<ModeBody>,
    /// The pairs of moving bodies (indices into `bodies`) that a frame-torsion element
    /// joins.
    pub torsion_pairs: Vec<(usize, usize)>,
}

impl LinearisedModes {
    /// The seat damped natural frequency, Hz.
    pub fn seat_damped_hz(&self) -> Option<f64> {
        self.seat.map(|i| self.modes[i].damped_hz)
    }
}
