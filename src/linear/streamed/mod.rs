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

use nalgebra::{Complex, DMatrix, DVector};

mod kernel;

use super::{HalfTruck, HalfTruckDof, LinearError, Modes, RoadSamples};
use crate::comfort::{Weighting, WeightingFilter};
use kernel::{Kernel, Sums, run_kernel};

type C64 = Complex<f64>;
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
    /// `u = [y1 .. yN, y1' .. yN']` per sample, one after the other.
    input: Vec<f64>,
    /// Inputs per sample (`2 N`).
    nu: usize,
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
        let nu = 2 * samples.displacement_m.first().map_or(0, Vec::len);
        let mut input = Vec::with_capacity(nu * samples.displacement_m.len());
        for (y, v) in samples.displacement_m.iter().zip(&samples.velocity_m_s) {
            if 2 * y.len() != nu || v.len() != y.len() {
                return Err(LinearError::BadArgument(
                    "the road's samples do not all have one input per axle".into(),
                ));
            }
            input.extend(y.iter().chain(v));
        }
        Ok(StudyRoad {
            samples,
            input,
            nu,
            filter,
        })
    }

    /// The samples.
    pub fn samples(&self) -> &RoadSamples {
        &self.samples
    }

    /// The inputs per sample, as the kernel of `NU` inputs reads them.
    pub(crate) fn input<const NU: usize>(&self) -> &[[f64; NU]] {
        self.input.as_chunks::<NU>().0
    }

    /// Samples.
    fn len(&self) -> usize {
        self.input.len() / self.nu.max(1)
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

/// The lanes' sums of `designs` (each its modal design, or none for the dense step) on the
/// kernel of a half truck of `NX` states and `NU` inputs.
fn modal_sums<const NX: usize, const NU: usize>(
    designs: &[Option<ModalDesign>],
    road: &StudyRoad,
    outputs: usize,
) -> Sums<LANES> {
    let mut kernel = Box::new(Kernel::<LANES, NX, NU>::default());
    kernel.outputs = outputs;
    for (l, d) in designs.iter().enumerate() {
        if let Some(d) = d {
            kernel.set_lane(l, d);
        }
    }
    run_kernel(&kernel, road.input::<NU>(), &road.filter)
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
    // The kernel's sizes are fixed at compile time: a truck of two, three or four axles
    // (and its road) is stepped in modal coordinates, another densely.
    let sizes = chunk.first().map(|h| (2 * h.n_dof(), 2 * h.n_axles()));
    let kernel_fits = matches!(sizes, Some((14, 4) | (16, 6) | (18, 8)))
        && sizes.is_some_and(|(_, nu)| nu == road.nu)
        && chunk
            .iter()
            .all(|h| Some((2 * h.n_dof(), 2 * h.n_axles())) == sizes);
    let designs: Vec<Option<ModalDesign>> = chunk
        .iter()
        .zip(&modes)
        .map(|(h, m)| {
            m.as_ref()
                .ok()
                .filter(|_| kernel_fits)
                .and_then(|m| ModalDesign::new(h, m, road.samples.step_s, elements))
        })
        .collect();
    let modal: Vec<bool> = designs.iter().map(Option::is_some).collect();
    let outputs = 1 + elements.len();
    let sums = if !modal.iter().any(|m| *m) {
        Sums::default()
    } else {
        match sizes {
            Some((14, 4)) => modal_sums::<14, 4>(&designs, road, outputs),
            Some((16, 6)) => modal_sums::<16, 6>(&designs, road, outputs),
            _ => modal_sums::<18, 8>(&designs, road, outputs),
        }
    };
    let n = road.len().max(1) as f64;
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
    pub(crate) drive: Vec<Vec<C64>>,
    pub(crate) start: Vec<Vec<C64>>,
    pub(crate) out_modal: Vec<Vec<C64>>,
    pub(crate) out_direct: Vec<Vec<f64>>,
}

impl ModalDesign {
    fn new(h: &HalfTruck, modes: &Modes, step_s: f64, elements: &[usize]) -> Option<Self> {
        let kept: usize = modes
            .modes
            .iter()
            .map(|m| if m.overdamped { 1 } else { 2 })
            .sum();
        let (nd, nx, nu) = (h.n_dof(), 2 * h.n_dof(), 2 * h.n_axles());
        if kept != nx || modes.modes.iter().any(|m| m.eigenvalue.norm() == 0.0) {
            return None;
        }
        let a = h.state_matrix();
        let b = h.input_matrix();
        let mut rows: Vec<(DMatrix<f64>, Vec<f64>)> = Vec::with_capacity(NOUT);
        let seat = nd + h.index(HalfTruckDof::Seat);
        rows.push((
            a.view((seat, 0), (1, nx)).into_owned(),
            (0..nu).map(|i| b[(seat, i)]).collect(),
        ));
        for &i in elements {
            let e = h.elements.get(i)?;
            let mut c = DMatrix::<f64>::zeros(1, nx);
            c.view_mut((0, 0), (1, nd)).copy_from(&e.b.transpose());
            let mut d = vec![0.0; nu];
            if let Some(axle) = e.road {
                d[axle] = -1.0;
            }
            rows.push((c, d));
        }
        let mut identity = DMatrix::<f64>::zeros(nx, nx);
        let mut design = ModalDesign {
            real: Vec::with_capacity(nx),
            mu: Vec::with_capacity(nx),
            drive: Vec::with_capacity(nx),
            start: Vec::with_capacity(nx),
            out_modal: vec![Vec::with_capacity(nx); rows.len()],
            out_direct: rows.iter().map(|r| r.1.clone()).collect(),
        };
        for m in &modes.modes {
            let weight = if m.overdamped { 1.0 } else { 2.0 };
            let lam = m.eigenvalue;
            let (v, r) = eigenvector_pair(h, lam, &m.shape)?;
            let vr = &v * &r;
            identity += vr.map(|z| z.re * weight);
            let beta: Vec<C64> = (0..nu)
                .map(|i| (0..nx).map(|k| r[k] * b[(k, i)]).sum::<C64>())
                .collect();
            let (mu, g_a, g_b) = hold_gains(lam, step_s);
            for (o, (c, _)) in rows.iter().enumerate() {
                let cv: C64 = (0..nx).map(|k| v[k] * c[k]).sum::<C64>() * weight;
                design.out_modal[o].push(cv);
                for (i, bi) in beta.iter().enumerate() {
                    design.out_direct[o][i] += (cv * bi * g_b / step_s).re;
                }
            }
            design.real.push(m.overdamped);
            design.mu.push(mu);
            design
                .start
                .push(beta.iter().map(|bi| bi * g_b / step_s).collect());
            design.drive.push(
                beta.iter()
                    .map(|bi| bi * (mu * g_b / step_s + g_a - g_b / step_s))
                    .collect(),
            );
        }
        let error = (identity - DMatrix::<f64>::identity(nx, nx)).abs().max();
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
    shape: &DVector<C64>,
) -> Option<(DVector<C64>, DMatrix<C64>)> {
    let n = h.n_dof();
    let c = |m: &DMatrix<f64>| m.map(|v| C64::new(v, 0.0));
    let (m, cd, k) = (c(&h.mass), c(&h.damping), c(&h.stiffness));
    let shift = lam * (1.0 + 1e-13);
    let p = &m * (shift * shift) + &cd * shift + &k;
    let phi = null_vector(p.clone(), shape.clone())?;
    let psi = null_vector(p.transpose(), DVector::from_element(n, C64::new(1.0, 0.0)))?;
    let mut v = DVector::<C64>::zeros(2 * n);
    v.rows_mut(0, n).copy_from(&phi);
    v.rows_mut(n, n).copy_from(&(&phi * lam));
    let mut y = DMatrix::<C64>::zeros(1, 2 * n);
    y.columns_mut(0, n)
        .copy_from(&(-(k.transpose() * &psi) / lam).transpose());
    y.columns_mut(n, n)
        .copy_from(&(m.transpose() * &psi).transpose());
    let norm = (&y * &v)[(0, 0)];
    (norm.norm() > 0.0).then(|| (v, y / norm))
}

/// Two steps of inverse iteration on the nearly singular `p` from `start`.
fn null_vector(p: DMatrix<C64>, start: DVector<C64>) -> Option<DVector<C64>> {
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
