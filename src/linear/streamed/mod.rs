//! Time responses of many designs of one half truck, for the studies: each design in its
//! modal coordinates (the eigenvectors of its state matrix), [`LANES`] designs stepped
//! together so that the compiler vectorises across designs, and only what a study keeps
//! accumulated (the seat's Wk-weighted and unweighted r.m.s., the largest deflection of
//! chosen elements); nothing is stored per sample.
//!
//! The discretisation is [`HalfTruck::simulate`]'s, exact for a road input linear between
//! samples (first-order hold), taken mode by mode: for `z' = lambda z + beta u`,
//! `z[n+1] = mu z[n] + beta ((g_a - g_b / h) u[n] + g_b / h u[n+1])`, `mu = e^(lambda h)`,
//! `g_a = (mu - 1) / lambda`, `g_b = (mu - 1 - lambda h) / lambda^2`. In the shifted
//! coordinate `w[n] = z[n] - beta g_b / h u[n]` a step needs one input sample,
//! `w[n+1] = mu w[n] + beta (mu g_b / h + g_a - g_b / h) u[n]`: about 14 operations per
//! mode and step where the dense step takes 250 for the whole state.
//!
//! A design whose modes do not reconstruct its state space to [`MODAL_TOLERANCE`] (a
//! double eigenvalue at critical damping) takes the dense step of
//! [`HalfTruck::simulate`] instead.

use nalgebra::{Complex, SMatrix, SVector};

mod kernel;

use super::{HalfTruck, HalfTruckDof, LinearError, Modes, N_DOF, RoadSamples};
use crate::comfort::{Weighting, WeightingFilter};
use kernel::{Kernel, Sums, run_kernel};

type C64 = Complex<f64>;
pub(crate) const NX: usize = 2 * N_DOF;
pub(crate) const NU: usize = 4;
/// Designs stepped together.
pub const LANES: usize = 8;
/// Most elements whose deflection a study follows.
pub const MAX_ELEMENTS: usize = 4;
pub(crate) const NOUT: usize = 1 + MAX_ELEMENTS;
/// Largest deviation from the identity of `sum_j v_j r_j` (right eigenvectors times
/// their dual rows) for which a design is stepped in modal coordinates. The thesis'
/// designs reconstruct it to 2e-11 to 5e-10 (positions and velocities mixed in one
/// matrix), and their outputs then agree with the dense step to about 1e-11.
pub const MODAL_TOLERANCE: f64 = 1e-8;

/// What a study keeps of one design's time response.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyResponse {
    /// The seat's Wk-weighted vertical acceleration r.m.s. over the record, m/s^2.
    pub seat_a_w_m_s2: f64,
    /// The seat's unweighted vertical acceleration r.m.s., m/s^2.
    pub seat_rms_m_s2: f64,
    /// The largest absolute deflection of each requested element, m.
    pub peak_deflection_m: Vec<f64>,
    /// The design's modes (its seat damped frequency is a study's constraint).
    pub modes: Result<Modes, String>,
    /// Whether the design was stepped in modal coordinates (else densely).
    pub modal: bool,
}

/// The road of a study, sampled once for all its designs, and the Wk filter designed
/// once at its rate.
#[derive(Debug, Clone)]
pub struct StudyRoad {
    samples: RoadSamples,
    input: Vec<[f64; NU]>,
    filter: WeightingFilter,
}

impl StudyRoad {
    /// Prepares `samples` (the axle inputs at a fixed step).
    pub fn new(samples: RoadSamples) -> Result<Self, LinearError> {
        if samples.velocity_m_s.len() != samples.displacement_m.len() {
            return Err(LinearError::BadArgument(
                "road displacement and velocity have different lengths".into(),
            ));
        }
        let filter = WeightingFilter::new(Weighting::Wk, 1.0 / samples.step_s)
            .map_err(|e| LinearError::BadArgument(e.to_string()))?;
        let input = samples
            .displacement_m
            .iter()
            .zip(&samples.velocity_m_s)
            .map(|(y, v)| [y[0], y[1], v[0], v[1]])
            .collect();
        Ok(StudyRoad {
            samples,
            input,
            filter,
        })
    }

    /// The samples.
    pub fn samples(&self) -> &RoadSamples {
        &self.samples
    }
}

/// The responses of `designs` (at most [`LANES`] give one vector step) on `road`, with
/// the peak deflection of the elements at `elements` (indices into each design's
/// elements, at most [`MAX_ELEMENTS`]).
pub fn study_responses(
    designs: &[&HalfTruck],
    road: &StudyRoad,
    elements: &[usize],
) -> Vec<Result<StudyResponse, LinearError>> {
    if elements.len() > MAX_ELEMENTS {
        let e = format!(
            "a study follows at most {MAX_ELEMENTS} elements, not {}",
            elements.len()
        );
        return designs
            .iter()
            .map(|_| Err(LinearError::BadArgument(e.clone())))
            .collect();
    }
    if let Some((h, i)) = designs.iter().find_map(|h| {
        elements
            .iter()
            .find(|&&i| i >= h.elements.len())
            .map(|i| (h, i))
    }) {
        let e = format!(
            "element {i} requested: the half truck has {} elements",
            h.elements.len()
        );
        return designs
            .iter()
            .map(|_| Err(LinearError::BadArgument(e.clone())))
            .collect();
    }
    let mut out = Vec::with_capacity(designs.len());
    for chunk in designs.chunks(LANES) {
        out.extend(chunk_responses(chunk, road, elements));
    }
    out
}

fn chunk_responses(
    chunk: &[&HalfTruck],
    road: &StudyRoad,
    elements: &[usize],
) -> Vec<Result<StudyResponse, LinearError>> {
    let modes: Vec<Result<Modes, String>> = chunk
        .iter()
        .map(|h| h.modes().map_err(|e| e.to_string()))
        .collect();
    let mut kernel = Box::new(Kernel::<LANES>::default());
    kernel.outputs = 1 + elements.len();
    let mut modal = [false; LANES];
    for (l, (h, m)) in chunk.iter().zip(&modes).enumerate() {
        if let Some(d) = m
            .as_ref()
            .ok()
            .and_then(|m| ModalDesign::new(h, m, road.samples.step_s, elements))
        {
            kernel.set_lane(l, &d);
            modal[l] = true;
        }
    }
    let sums = if modal.iter().any(|m| *m) {
        run_kernel(&kernel, &road.input, &road.filter)
    } else {
        Sums::default()
    };
    let n = road.input.len().max(1) as f64;
    chunk
        .iter()
        .zip(modes)
        .enumerate()
        .map(|(l, (h, modes))| {
            if !modal[l] {
                return dense_response(h, road, elements, modes);
            }
            Ok(StudyResponse {
                seat_a_w_m_s2: (sums.weighted_square[l] / n).sqrt(),
                seat_rms_m_s2: (sums.square[l] / n).sqrt(),
                peak_deflection_m: (0..elements.len()).map(|e| sums.peak[e][l]).collect(),
                modes,
                modal: true,
            })
        })
        .collect()
}

/// One design by the dense step (what [`HalfTruck::simulate`] gives, stored and read).
fn dense_response(
    h: &HalfTruck,
    road: &StudyRoad,
    elements: &[usize],
    modes: Result<Modes, String>,
) -> Result<StudyResponse, LinearError> {
    let r = h.simulate(&road.samples)?;
    let seat = r.acceleration(HalfTruckDof::Seat);
    let mut filter = road.filter.clone();
    filter.reset();
    let weighted: Vec<f64> = seat.iter().map(|&a| filter.process(a)).collect();
    Ok(StudyResponse {
        seat_a_w_m_s2: crate::dsp::rms(&weighted),
        seat_rms_m_s2: crate::dsp::rms(&seat),
        peak_deflection_m: elements
            .iter()
            .map(|&i| crate::dsp::peak_abs(&r.deflection(i)))
            .collect(),
        modes,
        modal: false,
    })
}

/// One design in modal coordinates: per kept mode (one of each conjugate pair, counted
/// twice), its step `mu`, the drive of `w` by `u[n]`, the start `w[0] = -start u[0]`, and
/// each output's modal row (the weight folded in) and direct row.
pub(crate) struct ModalDesign {
    /// Whether each mode is real (its numbers then have no imaginary part).
    pub(crate) real: Vec<bool>,
    pub(crate) mu: Vec<C64>,
    pub(crate) drive: Vec<[C64; NU]>,
    pub(crate) start: Vec<[C64; NU]>,
    pub(crate) out_modal: Vec<Vec<C64>>,
    pub(crate) out_direct: Vec<[f64; NU]>,
}

impl ModalDesign {
    fn new(h: &HalfTruck, modes: &Modes, step_s: f64, elements: &[usize]) -> Option<Self> {
        let kept: usize = modes
            .modes
            .iter()
            .map(|m| if m.overdamped { 1 } else { 2 })
            .sum();
        if kept != NX || modes.modes.iter().any(|m| m.eigenvalue.norm() == 0.0) {
            return None;
        }
        let a = h.state_matrix();
        let b = h.input_matrix();
        let mut rows: Vec<(SMatrix<f64, 1, NX>, [f64; NU])> = Vec::with_capacity(NOUT);
        let seat = N_DOF + HalfTruckDof::Seat.index();
        rows.push((
            a.fixed_view::<1, NX>(seat, 0).into_owned(),
            std::array::from_fn(|i| b[(seat, i)]),
        ));
        for &i in elements {
            let e = h.elements.get(i)?;
            let mut c = SMatrix::<f64, 1, NX>::zeros();
            c.fixed_view_mut::<1, N_DOF>(0, 0)
                .copy_from(&e.b.transpose());
            let mut d = [0.0; NU];
            if let Some(axle) = e.road {
                d[axle as usize] = -1.0;
            }
            rows.push((c, d));
        }
        let mut identity = SMatrix::<f64, NX, NX>::zeros();
        let mut design = ModalDesign {
            real: Vec::with_capacity(NX),
            mu: Vec::with_capacity(NX),
            drive: Vec::with_capacity(NX),
            start: Vec::with_capacity(NX),
            out_modal: vec![Vec::with_capacity(NX); rows.len()],
            out_direct: rows.iter().map(|r| r.1).collect(),
        };
        for m in &modes.modes {
            let weight = if m.overdamped { 1.0 } else { 2.0 };
            let lam = m.eigenvalue;
            let (v, r) = eigenvector_pair(h, lam, &m.shape)?;
            let vr = v * r;
            identity += vr.map(|z| z.re * weight);
            let beta: [C64; NU] =
                std::array::from_fn(|i| (0..NX).map(|k| r[k] * b[(k, i)]).sum::<C64>());
            let (mu, g_a, g_b) = hold_gains(lam, step_s);
            for (o, (c, _)) in rows.iter().enumerate() {
                let cv: C64 = (0..NX).map(|k| v[k] * c[k]).sum::<C64>() * weight;
                design.out_modal[o].push(cv);
                for (i, bi) in beta.iter().enumerate() {
                    design.out_direct[o][i] += (cv * bi * g_b / step_s).re;
                }
            }
            design.real.push(m.overdamped);
            design.mu.push(mu);
            design.start.push(beta.map(|bi| bi * g_b / step_s));
            design
                .drive
                .push(beta.map(|bi| bi * (mu * g_b / step_s + g_a - g_b / step_s)));
        }
        let error = (identity - SMatrix::<f64, NX, NX>::identity()).abs().max();
        let finite = design.drive.iter().flatten().all(|z| z.is_finite());
        (error <= MODAL_TOLERANCE && finite).then_some(design)
    }
}

/// The right eigenvector `v = [phi; lambda phi]` of the state matrix at `lambda` and its
/// dual row `r = y^T / (y^T v)`, with `y = [-K^T psi / lambda; M^T psi]`: `phi` and `psi`
/// are the right and left null vectors of `P = lambda^2 M + lambda C + K`, by inverse
/// iteration from the mode's shape with a shift of 1e-13 |lambda| (the residual of inverse
/// iteration is about its shift: the modes' shapes, shifted by 1e-10 for their report,
/// reconstruct the state space to only 1e-8).
fn eigenvector_pair(
    h: &HalfTruck,
    lam: C64,
    shape: &SVector<C64, N_DOF>,
) -> Option<(SVector<C64, NX>, SMatrix<C64, 1, NX>)> {
    let c = |m: &SMatrix<f64, N_DOF, N_DOF>| m.map(|v| C64::new(v, 0.0));
    let (m, cd, k) = (c(&h.mass), c(&h.damping), c(&h.stiffness));
    let shift = lam * (1.0 + 1e-13);
    let p = m * (shift * shift) + cd * shift + k;
    let phi = null_vector(p, *shape)?;
    let psi = null_vector(p.transpose(), SVector::from_element(C64::new(1.0, 0.0)))?;
    let mut v = SVector::<C64, NX>::zeros();
    v.fixed_rows_mut::<N_DOF>(0).copy_from(&phi);
    v.fixed_rows_mut::<N_DOF>(N_DOF).copy_from(&(phi * lam));
    let mut y = SMatrix::<C64, 1, NX>::zeros();
    y.fixed_columns_mut::<N_DOF>(0)
        .copy_from(&(-(k.transpose() * psi) / lam).transpose());
    y.fixed_columns_mut::<N_DOF>(N_DOF)
        .copy_from(&(m.transpose() * psi).transpose());
    let norm = (y * v)[(0, 0)];
    (norm.norm() > 0.0).then(|| (v, y / norm))
}

/// Two steps of inverse iteration on the nearly singular `p` from `start`.
fn null_vector(
    p: SMatrix<C64, N_DOF, N_DOF>,
    start: SVector<C64, N_DOF>,
) -> Option<SVector<C64, N_DOF>> {
    let lu = p.lu();
    let mut x = start;
    for _ in 0..2 {
        let next = lu.solve(&x)?;
        let norm = next.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        x = next / C64::new(norm, 0.0);
    }
    Some(x)
}

/// `mu = e^(lambda h)` and the first-order-hold integrals `g_a = int_0^h e^(lambda s) ds`,
/// `g_b = int_0^h e^(lambda (h - s)) s ds` (by their series where `|lambda h|` is small, to
/// keep the cancellation out).
pub fn hold_gains(lam: C64, h: f64) -> (C64, C64, C64) {
    let x = lam * h;
    let mu = x.exp();
    if x.norm() < 0.1 {
        // g_a = h sum x^k / (k+1)!, g_b = h^2 sum x^k / (k+2)!
        let (mut ga, mut gb) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
        let mut term = C64::new(1.0, 0.0); // x^k / k!
        for k in 0..16 {
            ga += term / (k as f64 + 1.0);
            gb += term / ((k as f64 + 1.0) * (k as f64 + 2.0));
            term = term * x / (k as f64 + 1.0);
        }
        return (mu, ga * h, gb * h * h);
    }
    (mu, (mu - 1.0) / lam, (mu - 1.0 - x) / (lam * lam))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hold integrals against their closed forms and a fine quadrature.
    #[test]
    fn hold_gains_are_the_integrals() {
        for lam in [
            C64::new(-3.0, 40.0),
            C64::new(-0.01, 0.2),
            C64::new(-400.0, 0.0),
        ] {
            let h = 0.002;
            let (mu, ga, gb) = hold_gains(lam, h);
            let n = 20000;
            let ds = h / n as f64;
            let (mut qa, mut qb) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
            for i in 0..n {
                let s = (i as f64 + 0.5) * ds;
                qa += (lam * s).exp() * ds;
                qb += (lam * (h - s)).exp() * s * ds;
            }
            assert!((mu - (lam * h).exp()).norm() < 1e-15);
            assert!((ga - qa).norm() < 1e-9 * qa.norm(), "{lam}: {ga} {qa}");
            assert!((gb - qb).norm() < 1e-8 * qb.norm(), "{lam}: {gb} {qb}");
        }
    }
}
