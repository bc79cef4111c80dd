//! Road profiles as functions of the distance travelled: the thesis' cosine bump and
//! pothole (eq. 8), the cleat (eq. 7), the sine (eqs. 9-10) and ISO 8608 random tracks.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

/// A road profile: height and slope at a distance along the track.
#[derive(Debug, Clone, PartialEq)]
pub enum RoadProfile {
    /// Eq. 8: `z = H/2 (1 - cos(2 pi s / L))` for `0 < s < L`, else 0. A pothole is a
    /// bump of negative height.
    Bump {
        /// Height H, m (negative for a pothole).
        height_m: f64,
        /// Length L, m.
        length_m: f64,
    },
    /// Eq. 7, a rectangular cleat of height H over `0 < s < L`, with a half-cosine ramp
    /// of length `ramp_m` inside each edge so that the plate velocity stays finite (it
    /// stands for the tyre's envelope, which rounds a real cleat's edges).
    Cleat {
        /// Height H, m.
        height_m: f64,
        /// Length L, m.
        length_m: f64,
        /// Ramp length at each edge, m.
        ramp_m: f64,
    },
    /// Eq. 10: `z = A sin(Omega s - Psi)` for `s >= 0`, `Omega = 2 pi / wavelength`.
    Sine {
        /// Amplitude A, m.
        amplitude_m: f64,
        /// Wavelength, m.
        wavelength_m: f64,
        /// Phase lag Psi, rad.
        phase_rad: f64,
    },
    /// An ISO 8608 random road (see [`RandomProfile`]).
    Random(Arc<RandomProfile>),
}

impl RoadProfile {
    /// Where along the road the profile is not flat, m: `Some((from, to))` for an event
    /// (a bump, a pothole, a cleat), `None` for a road that goes on (a sine, a random
    /// road).
    pub fn support_m(&self) -> Option<(f64, f64)> {
        match *self {
            RoadProfile::Bump { length_m, .. } | RoadProfile::Cleat { length_m, .. } => {
                Some((0.0, length_m))
            }
            RoadProfile::Sine { .. } | RoadProfile::Random(_) => None,
        }
    }

    /// The length of road over which a wheel of radius `radius_m` rides onto the
    /// profile's sharpest feature, m: a bump's or cleat's chord at its height,
    /// `sqrt(2 R H - H^2)`, or its own length if longer; `None` for roads that go on.
    pub fn enveloped_feature_m(&self, radius_m: f64) -> Option<f64> {
        let chord = |h: f64| {
            let h = h.abs().min(radius_m);
            (2.0 * radius_m * h - h * h).sqrt()
        };
        match *self {
            RoadProfile::Bump { height_m, length_m } => Some(length_m.max(chord(height_m))),
            RoadProfile::Cleat {
                height_m, ramp_m, ..
            } => Some(ramp_m.max(chord(height_m))),
            RoadProfile::Sine { .. } | RoadProfile::Random(_) => None,
        }
    }

    /// Whether the left and right tracks are the same road.
    pub fn tracks_identical(&self) -> bool {
        match self {
            RoadProfile::Random(r) => r.right.is_none(),
            _ => true,
        }
    }

    /// The spacing at which a road surface represents the profile for a tyre envelope,
    /// m: a fine fraction of its shortest feature (a polyline through samples `h` apart
    /// lies within `kappa h^2 / 8` of a curve of curvature `kappa`).
    pub fn surface_spacing_m(&self) -> f64 {
        match self {
            RoadProfile::Bump { length_m, .. } => length_m / 400.0,
            RoadProfile::Cleat { ramp_m, .. } => ramp_m / 100.0,
            RoadProfile::Sine { wavelength_m, .. } => wavelength_m / 200.0,
            RoadProfile::Random(r) => 0.5 * r.spacing_m,
        }
    }

    /// Height (m) and slope dz/ds at distance `s_m` (m) on the left or right track.
    pub fn height(&self, s_m: f64, left: bool) -> (f64, f64) {
        match *self {
            RoadProfile::Bump { height_m, length_m } => {
                if s_m <= 0.0 || s_m >= length_m {
                    (0.0, 0.0)
                } else {
                    let k = TAU / length_m;
                    (
                        0.5 * height_m * (1.0 - (k * s_m).cos()),
                        0.5 * height_m * k * (k * s_m).sin(),
                    )
                }
            }
            RoadProfile::Cleat {
                height_m,
                length_m,
                ramp_m,
            } => {
                if s_m <= 0.0 || s_m >= length_m {
                    (0.0, 0.0)
                } else if s_m < ramp_m {
                    half_cosine_ramp(s_m / ramp_m, height_m, ramp_m)
                } else if s_m > length_m - ramp_m {
                    let (z, dz) = half_cosine_ramp((length_m - s_m) / ramp_m, height_m, ramp_m);
                    (z, -dz)
                } else {
                    (height_m, 0.0)
                }
            }
            RoadProfile::Sine {
                amplitude_m,
                wavelength_m,
                phase_rad,
            } => {
                if s_m < 0.0 {
                    (0.0, 0.0)
                } else {
                    let k = TAU / wavelength_m;
                    let arg = k * s_m - phase_rad;
                    (amplitude_m * arg.sin(), amplitude_m * k * arg.cos())
                }
            }
            RoadProfile::Random(ref r) => r.height(s_m, left),
        }
    }
}

/// `H (1 - cos(pi u)) / 2` for `u` in 0..1 along a ramp of length `ramp_m`, with slope.
fn half_cosine_ramp(u: f64, height_m: f64, ramp_m: f64) -> (f64, f64) {
    (
        0.5 * height_m * (1.0 - (PI * u).cos()),
        0.5 * height_m * PI / ramp_m * (PI * u).sin(),
    )
}

/// A sampled random road, one or two tracks, interpolated by cubic Hermite splines on
/// the sampled heights and slopes (so height and slope are continuous). Zero before
/// `s = 0`; a half-cosine fade over the first `fade_in_m` lets the truck roll onto it
/// from rest; periodic beyond its length (it is generated by an inverse FFT).
#[derive(Debug, Clone, PartialEq)]
pub struct RandomProfile {
    /// Sample spacing, m.
    pub spacing_m: f64,
    /// Left track: height (m) and slope per sample.
    pub left: Vec<(f64, f64)>,
    /// Right track; `None` when it is the left one (identical tracks).
    pub right: Option<Vec<(f64, f64)>>,
    /// Fade-in length, m.
    pub fade_in_m: f64,
}

impl RandomProfile {
    /// Height (m) and slope at `s_m`.
    pub fn height(&self, s_m: f64, left: bool) -> (f64, f64) {
        if s_m <= 0.0 {
            return (0.0, 0.0);
        }
        let track = if left {
            &self.left
        } else {
            self.right.as_ref().unwrap_or(&self.left)
        };
        let (z, dz) = hermite(track, self.spacing_m, s_m);
        if s_m >= self.fade_in_m {
            return (z, dz);
        }
        let u = s_m / self.fade_in_m;
        let w = 0.5 * (1.0 - (PI * u).cos());
        let dw = 0.5 * PI / self.fade_in_m * (PI * u).sin();
        (w * z, w * dz + dw * z)
    }

    /// Heights of a track at its samples (for checking its spectrum).
    pub fn heights(&self, left: bool) -> Vec<f64> {
        let track = if left {
            &self.left
        } else {
            self.right.as_ref().unwrap_or(&self.left)
        };
        track.iter().map(|p| p.0).collect()
    }
}

/// Cubic Hermite interpolation of periodic samples `(z, dz/ds)` at spacing `h`.
fn hermite(track: &[(f64, f64)], h: f64, s: f64) -> (f64, f64) {
    let n = track.len();
    let x = s / h;
    let i0 = x.floor();
    let i = (i0 as usize) % n;
    hermite_segment(track[i], track[(i + 1) % n], h, x - i0)
}

/// Cubic Hermite interpolation between two samples `(z, dz/ds)` a distance `h` apart, at
/// the fraction `t` of the way: height and slope.
pub(super) fn hermite_segment(a: (f64, f64), b: (f64, f64), h: f64, t: f64) -> (f64, f64) {
    let (p0, m0) = (a.0, a.1 * h);
    let (p1, m1) = (b.0, b.1 * h);
    let t2 = t * t;
    let t3 = t2 * t;
    let z = (2.0 * t3 - 3.0 * t2 + 1.0) * p0
        + (t3 - 2.0 * t2 + t) * m0
        + (-2.0 * t3 + 3.0 * t2) * p1
        + (t3 - t2) * m1;
    let dz = ((6.0 * t2 - 6.0 * t) * p0
        + (3.0 * t2 - 4.0 * t + 1.0) * m0
        + (-6.0 * t2 + 6.0 * t) * p1
        + (3.0 * t2 - 2.0 * t) * m1)
        / h;
    (z, dz)
}
