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
}
