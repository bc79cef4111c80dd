//! The lane kernel: [`super::LANES`] designs' modal steps and outputs, lane-innermost so
//! that each operation is one vector instruction over the designs.

// The lane loops index several arrays by one lane index: the form the compiler vectorises.
#![allow(clippy::needless_range_loop)]

use super::{MAX_ELEMENTS, ModalDesign, NOUT};
use crate::comfort::{WeightingFilter, WeightingLanes};

/// [`LANES`] designs laid out lane-innermost: the oscillating modes' numbers as
/// `[mode][re, im][lane]`, the real (overdamped) modes' as `[mode][lane]` (half the work),
/// for a half truck of `NX` states and `NU` inputs (its sizes fixed at compile time: the
/// loops over them are unrolled and vectorised as they were for the thesis truck's).
#[derive(Clone)]
pub(crate) struct Kernel<const L: usize, const NX: usize, const NU: usize> {
    pub(crate) outputs: usize,
    out_direct: [[[f64; L]; NU]; NOUT],
    modes: usize,
    mu: [[[f64; L]; 2]; NX],
    drive: [[[[f64; L]; 2]; NU]; NX],
    start: [[[[f64; L]; 2]; NU]; NX],
    out_modal: [[[[f64; L]; 2]; NX]; NOUT],
    real_modes: usize,
    real_mu: [[f64; L]; NX],
    real_drive: [[[f64; L]; NU]; NX],
    real_start: [[[f64; L]; NU]; NX],
    real_out: [[[f64; L]; NX]; NOUT],
}

impl<const L: usize, const NX: usize, const NU: usize> Default for Kernel<L, NX, NU> {
    fn default() -> Self {
        Kernel {
            outputs: 0,
            out_direct: [[[0.0; L]; NU]; NOUT],
            modes: 0,
            mu: [[[0.0; L]; 2]; NX],
            drive: [[[[0.0; L]; 2]; NU]; NX],
            start: [[[[0.0; L]; 2]; NU]; NX],
            out_modal: [[[[0.0; L]; 2]; NX]; NOUT],
            real_modes: 0,
            real_mu: [[0.0; L]; NX],
            real_drive: [[[0.0; L]; NU]; NX],
            real_start: [[[0.0; L]; NU]; NX],
            real_out: [[[0.0; L]; NX]; NOUT],
        }
    }
}

impl<const L: usize, const NX: usize, const NU: usize> Kernel<L, NX, NU> {
    pub(crate) fn set_lane(&mut self, l: usize, d: &ModalDesign) {
        let (mut jc, mut jr) = (0, 0);
        for (m, &real) in d.real.iter().enumerate() {
            if real {
                self.real_mu[jr][l] = d.mu[m].re;
                for i in 0..NU {
                    self.real_drive[jr][i][l] = d.drive[m][i].re;
                    self.real_start[jr][i][l] = d.start[m][i].re;
                }
                for (o, row) in d.out_modal.iter().enumerate() {
                    self.real_out[o][jr][l] = row[m].re;
                }
                jr += 1;
                continue;
            }
            self.mu[jc][0][l] = d.mu[m].re;
            self.mu[jc][1][l] = d.mu[m].im;
            for i in 0..NU {
                self.drive[jc][i][0][l] = d.drive[m][i].re;
                self.drive[jc][i][1][l] = d.drive[m][i].im;
                self.start[jc][i][0][l] = d.start[m][i].re;
                self.start[jc][i][1][l] = d.start[m][i].im;
            }
            for (o, row) in d.out_modal.iter().enumerate() {
                self.out_modal[o][jc][0][l] = row[m].re;
                self.out_modal[o][jc][1][l] = row[m].im;
            }
            jc += 1;
        }
        self.modes = self.modes.max(jc);
        self.real_modes = self.real_modes.max(jr);
        for (o, direct) in d.out_direct.iter().enumerate() {
            for i in 0..NU {
                self.out_direct[o][i][l] = direct[i];
            }
        }
    }
}

/// What the kernel accumulates per lane.
pub(crate) struct Sums<const L: usize> {
    pub(crate) square: [f64; L],
    pub(crate) weighted_square: [f64; L],
    pub(crate) peak: [[f64; L]; MAX_ELEMENTS],
}

impl<const L: usize> Default for Sums<L> {
    fn default() -> Self {
        Sums {
            square: [0.0; L],
            weighted_square: [0.0; L],
            peak: [[0.0; L]; MAX_ELEMENTS],
        }
    }
}

/// Multiply-add, fused where the CPU has FMA (the AVX2 path), else a product and a sum:
/// the two differ by rounding only.
trait MulAdd {
    fn mul_add(a: f64, b: f64, c: f64) -> f64;
}

struct Separate;
impl MulAdd for Separate {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
}

#[cfg(target_arch = "x86_64")]
struct Fused;
#[cfg(target_arch = "x86_64")]
impl MulAdd for Fused {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
}

pub(crate) fn run_kernel<const L: usize, const NX: usize, const NU: usize>(
    k: &Kernel<L, NX, NU>,
    input: &[[f64; NU]],
    filter: &WeightingFilter,
) -> Sums<L> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU supports AVX2 and FMA, checked just above.
        return unsafe { run_kernel_avx2(k, input, filter) };
    }
    kernel_body::<L, NX, NU, Separate>(k, input, filter)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn run_kernel_avx2<const L: usize, const NX: usize, const NU: usize>(
    k: &Kernel<L, NX, NU>,
    input: &[[f64; NU]],
    filter: &WeightingFilter,
) -> Sums<L> {
    kernel_body::<L, NX, NU, Fused>(k, input, filter)
}

#[inline(always)]
fn kernel_body<const L: usize, const NX: usize, const NU: usize, M: MulAdd>(
    k: &Kernel<L, NX, NU>,
    input: &[[f64; NU]],
    filter: &WeightingFilter,
) -> Sums<L> {
    let fma = M::mul_add;
    let mut filter = WeightingLanes::<L>::new(filter);
    let mut w = [[[0.0; L]; 2]; NX];
    if let Some(u0) = input.first() {
        for j in 0..k.modes {
            for (i, u) in u0.iter().enumerate() {
                for p in 0..2 {
                    for l in 0..L {
                        w[j][p][l] -= k.start[j][i][p][l] * u;
                    }
                }
            }
        }
    }
    let mut v = [[0.0; L]; NX];
    if let Some(u0) = input.first() {
        for j in 0..k.real_modes {
            for (i, u) in u0.iter().enumerate() {
                for l in 0..L {
                    v[j][l] -= k.real_start[j][i][l] * u;
                }
            }
        }
    }
    let mut sums = Sums::<L>::default();
    let last = input.len().saturating_sub(1);
    for (n, u) in input.iter().enumerate() {
        // Modes outer, outputs inner: each output's sum is a chain of additions, and
        // the outputs' chains interleave.
        let mut y = [[0.0; L]; NOUT];
        for (o, yo) in y.iter_mut().enumerate().take(k.outputs) {
            for (i, ui) in u.iter().enumerate() {
                for l in 0..L {
                    yo[l] = fma(k.out_direct[o][i][l], *ui, yo[l]);
                }
            }
        }
        for (j, wj) in w.iter().enumerate().take(k.modes) {
            for (o, yo) in y.iter_mut().enumerate().take(k.outputs) {
                let c = &k.out_modal[o][j];
                for l in 0..L {
                    yo[l] = fma(c[0][l], wj[0][l], fma(-c[1][l], wj[1][l], yo[l]));
                }
            }
        }
        for (j, vj) in v.iter().enumerate().take(k.real_modes) {
            for (o, yo) in y.iter_mut().enumerate().take(k.outputs) {
                let c = &k.real_out[o][j];
                for l in 0..L {
                    yo[l] = fma(c[l], vj[l], yo[l]);
                }
            }
        }
        let weighted = filter.process(y[0]);
        for l in 0..L {
            sums.square[l] = fma(y[0][l], y[0][l], sums.square[l]);
            sums.weighted_square[l] = fma(weighted[l], weighted[l], sums.weighted_square[l]);
        }
        for o in 1..k.outputs {
            for l in 0..L {
                sums.peak[o - 1][l] = sums.peak[o - 1][l].max(y[o][l].abs());
            }
        }
        if n == last {
            break;
        }
        for (j, wj) in w.iter_mut().enumerate().take(k.modes) {
            let (mu, drive) = (&k.mu[j], &k.drive[j]);
            let mut next = [[0.0; L]; 2];
            for l in 0..L {
                next[0][l] = fma(mu[0][l], wj[0][l], -mu[1][l] * wj[1][l]);
                next[1][l] = fma(mu[0][l], wj[1][l], mu[1][l] * wj[0][l]);
            }
            for (i, ui) in u.iter().enumerate() {
                for p in 0..2 {
                    for l in 0..L {
                        next[p][l] = fma(drive[i][p][l], *ui, next[p][l]);
                    }
                }
            }
            *wj = next;
        }
        for (j, vj) in v.iter_mut().enumerate().take(k.real_modes) {
            let (mu, drive) = (&k.real_mu[j], &k.real_drive[j]);
            let mut next = [0.0; L];
            for l in 0..L {
                next[l] = mu[l] * vj[l];
            }
            for (i, ui) in u.iter().enumerate() {
                for l in 0..L {
                    next[l] = fma(drive[i][l], *ui, next[l]);
                }
            }
            *vj = next;
        }
    }
    sums
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::{HalfTruck, RoadSamples, StudyRoad};

    /// The baseline kernel (a product and a sum) and the one this CPU runs (fused where
    /// it has FMA) give the same sums to rounding.
    #[test]
    fn the_baseline_and_the_vector_kernel_agree() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let d = crate::vehicle::Description::load(&root.join("models/truck.toml")).unwrap();
        let truck = d
            .truck(&crate::vehicle::Variant {
                preset: "table-4.2".into(),
                ..Default::default()
            })
            .unwrap();
        let h = HalfTruck::from_truck(&truck).unwrap();
        let step_s = 0.002;
        let n = 3000;
        let samples = RoadSamples {
            step_s,
            displacement_m: (0..n)
                .map(|i| {
                    let t = i as f64 * step_s;
                    vec![0.02 * (9.0 * t).sin(), 0.02 * (9.0 * t - 1.0).sin()]
                })
                .collect(),
            velocity_m_s: (0..n)
                .map(|i| {
                    let t = i as f64 * step_s;
                    vec![0.18 * (9.0 * t).cos(), 0.18 * (9.0 * t - 1.0).cos()]
                })
                .collect(),
        };
        let road = StudyRoad::new(samples).unwrap();
        let mounts = [h.element_index("cabin_mount_front").unwrap()];
        let modes = h.modes().unwrap();
        let design = ModalDesign::new(&h, &modes, step_s, &mounts).unwrap();
        let mut k = Kernel::<4, 14, 4> {
            outputs: 2,
            ..Default::default()
        };
        for l in 0..4 {
            k.set_lane(l, &design);
        }
        let input = road.input::<4>();
        let baseline = kernel_body::<4, 14, 4, Separate>(&k, input, &road.filter);
        let chosen = run_kernel(&k, input, &road.filter);
        for l in 0..4 {
            let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
            assert!(baseline.weighted_square[l] > 0.0);
            assert!(rel(chosen.weighted_square[l], baseline.weighted_square[l]) < 1e-12);
            assert!(rel(chosen.square[l], baseline.square[l]) < 1e-12);
            assert!(rel(chosen.peak[0][l], baseline.peak[0][l]) < 1e-12);
        }
    }
}
