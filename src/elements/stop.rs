//! A progressive bump stop: past its travel, a rubber stop whose rate grows with its
//! compression.
//!
//! With `e = |d| - travel` the compression of the stop (zero inside the travel):
//!
//! ```text
//!     F = k e (1 + e / progression)        (pushing back towards the design position)
//!     K = dF/de = k (1 + 2 e / progression)
//!     V = k (e^2 / 2 + e^3 / (3 progression))
//! ```

use super::step_mean::mean_over_step;

/// A progressive bump stop, both ways along an element's extension.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProgressiveStop {
    /// Travel from the design position to the stop, each way, m (the rattle space).
    pub travel_m: f64,
    /// Initial rate, N/m.
    pub stiffness_n_m: f64,
    /// Compression over which the rate grows by its initial value, m.
    pub progression_m: f64,
}

impl ProgressiveStop {
    /// Compression of the stop at extension `d`, m (zero inside the travel).
    fn compression(&self, d: f64) -> f64 {
        (d.abs() - self.travel_m).max(0.0)
    }

    /// Force of the stop along the extension at extension `d` (negative when extended past
    /// the travel: it pulls back), N.
    pub fn force_n(&self, d: f64) -> f64 {
        let e = self.compression(d);
        -d.signum() * self.stiffness_n_m * e * (1.0 + e / self.progression_m)
    }

    /// The mean force over a physics step of `step_s` centred on deflection `d`, the
    /// attachment moving at `rate_m_s` ([`mean_over_step`] with the stop's two edges).
    pub fn force_over_step_n(&self, d: f64, rate_m_s: f64, step_s: f64) -> f64 {
        mean_over_step(
            d,
            rate_m_s * step_s,
            &[-self.travel_m, self.travel_m],
            |d| self.force_n(d),
            |d| self.energy_j(d),
        )
    }

    /// Tangent rate at extension `d`, N/m (zero inside the travel).
    pub fn rate_n_m(&self, d: f64) -> f64 {
        let e = self.compression(d);
        if e > 0.0 {
            self.stiffness_n_m * (1.0 + 2.0 * e / self.progression_m)
        } else {
            0.0
        }
    }

    /// Stored energy at extension `d`, J.
    pub fn energy_j(&self, d: f64) -> f64 {
        let e = self.compression(d);
        self.stiffness_n_m * (0.5 * e * e + e * e * e / (3.0 * self.progression_m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_rate_and_energy_agree() {
        let s = ProgressiveStop {
            travel_m: 0.04,
            stiffness_n_m: 4e5,
            progression_m: 0.01,
        };
        assert_eq!(s.force_n(0.039), 0.0);
        // 10 mm into the stop: F = k e (1 + 1) = 8000 N, pulling back.
        assert!((s.force_n(0.05) + 8000.0).abs() < 1e-9);
        assert!((s.force_n(-0.05) - 8000.0).abs() < 1e-9);
        for d in [0.045, 0.06, -0.07] {
            let h = 1e-7;
            let rate = -(s.force_n(d + h) - s.force_n(d - h)) / (2.0 * h);
            assert!((rate / s.rate_n_m(d) - 1.0).abs() < 1e-6, "{d}");
            let de = (s.energy_j(d + h) - s.energy_j(d - h)) / (2.0 * h);
            assert!((de + s.force_n(d)).abs() < 1e-4 * s.force_n(d).abs(), "{d}");
        }
    }

    /// The mean of the force along the step's straight path, by a fine midpoint rule.
    fn mean_along(s: &ProgressiveStop, d: f64, swept: f64) -> f64 {
        let n = 200_000;
        (0..n)
            .map(|i| s.force_n(d - 0.5 * swept + swept * (i as f64 + 0.5) / n as f64))
            .sum::<f64>()
            / n as f64
    }

    #[test]
    fn a_stop_met_within_a_step_acts_for_the_part_of_the_step_it_is_met_in() {
        let s = ProgressiveStop {
            travel_m: 0.04,
            stiffness_n_m: 4e5,
            progression_m: 0.01,
        };
        let (rate, step) = (0.5, 0.002);
        // Crossing the travel either way: the exact mean along the path (1 mm swept).
        for d in [0.0398, 0.0404, -0.0401, -0.0396] {
            let mean = s.force_over_step_n(d, rate, step);
            let by_quadrature = mean_along(&s, d, rate * step);
            assert!(
                (mean - by_quadrature).abs() < 1e-6 * by_quadrature.abs().max(1.0),
                "{d}: {mean} against {by_quadrature}"
            );
            // Where the middle is still clear, the force there is none, the step's mean not.
            if d.abs() < 0.04 {
                assert!(s.force_n(d) == 0.0 && mean.abs() > 1.0, "{d}: {mean}");
            }
        }
        // Clear of the edges, and with no step: the force at the middle, to the bit.
        for d in [0.0, 0.039, 0.05, -0.06] {
            assert_eq!(s.force_over_step_n(d, rate, step), s.force_n(d));
            assert_eq!(
                s.force_over_step_n(d + 4e-4, rate, 0.0),
                s.force_n(d + 4e-4)
            );
        }
    }
}
