//! Tyre enveloping: the plate motion that makes a wheel ride as it would over the road.
//!
//! A point follower (the thesis, `point`) puts the plate at the road's height under the
//! wheel centre. A real tyre cannot follow a crest sharper than its radius nor reach the
//! floor of a dip shorter than its contact: it bridges and rounds them (enveloping, a
//! spatial low-pass filter: Beres 1987; Chrono's `ENVELOPE` contact after Sui and
//! Hirshey). `disc` treats the wheel as a rigid cylinder of the tyre's radius and width
//! lowered onto the road surface: its centre rests at
//!
//! ```text
//!     h(s) = max over |x - s| <= R of  z(x) + sqrt(R^2 - (x - s)^2)
//! ```
//!
//! and the plate moves by `h(s) - R`, so that a tyre on the flat plate sits where it would
//! sit on the road. A rigid disc filters only what is sharper than its radius (a crest of
//! curvature above `1 / R`, a dip shorter than its chord): a gentle random road passes
//! almost unchanged. A real tread also gives over its contact patch of length `2a` (the
//! chord of the circle deflected by the static load); `flexible` averages the disc's path
//! over it,
//!
//! ```text
//!     w(s) = 1 / (2a) * integral from s - a to s + a of (h(x) - R) dx,
//! ```
//!
//! a moving average whose transfer `sin(pi n 2a) / (pi n 2a)` removes wavenumbers near
//! `1 / (2a)` and above (Zegelaar's and Schmeitz's effective road inputs do this with
//! tandem cams fitted to a tyre; no truck-tyre cam parameters are published, so the
//! simplest average over the patch stands in).
//!
//! The road is a parry3d [`HeightField`] per track, sampled along the track and spanning
//! the tyre's width (parry's frame: x along the road, y up, z across); the wheel a parry3d
//! [`Cylinder`] with its axis across the road. [`RoadSurface::cast_cylinder`] is parry's
//! downward shape cast of the cylinder onto the height field, the definition.
//! [`RoadSurface::disc`] gives the same height faster: each track is one profile, the same
//! across the tyre's width, so the cylinder first touches in its mid-plane, where it is the
//! disc of its radius against the height field's cells; the cells are searched from the
//! centre outwards with bounds from the cells' highest points (a cell whose highest point
//! cannot lift the disc above the best contact found is skipped), and the contact with a
//! cell is exact (a vertex: `z + sqrt(R^2 - u^2)`; a face of slope m touched inside it:
//! `z(s) + R sqrt(1 + m^2)`). Tests check the two against each other and against geometry.

use std::f64::consts::FRAC_PI_2;

use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::query::{self, ShapeCastOptions};
use parry3d_f64::shape::{Cylinder, HeightField};
use parry3d_f64::utils::Array2;

use super::road::RoadProfile;
pub use crate::vehicle::TyreGeometry;

/// How the plate input is made from a road: `point` (the thesis) or `disc`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TyreEnvelope {
    /// The plate follows the road under the wheel centre (the thesis).
    #[default]
    Point,
    /// The wheel as a rigid cylinder of the tyre's radius rolling over the road.
    Disc,
    /// The rigid disc's path averaged over the tyre's static contact length: a tread that
    /// gives over the patch (see [`EnvelopedTrack::rigid`]).
    Flexible,
}

impl TyreEnvelope {
    /// The name as written in a scene.
    pub fn as_str(self) -> &'static str {
        match self {
            TyreEnvelope::Point => "point",
            TyreEnvelope::Disc => "disc",
            TyreEnvelope::Flexible => "flexible",
        }
    }
}

/// Where a disc rests on the road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscContact {
    /// Height of the wheel centre above the road's datum, m.
    pub centre_height_m: f64,
    /// Its slope along the road, dh/ds.
    pub slope: f64,
    /// Where along the road it touches, m.
    pub contact_m: f64,
}

/// Cells per block of the search's bounds.
const BLOCK: usize = 16;

/// A track of road as a parry3d height field: heights at equally spaced distances, the
/// same across the tyre's width.
#[derive(Debug, Clone)]
pub struct RoadSurface {
    field: HeightField,
    /// Distance of the first column along the road, m.
    start_m: f64,
    /// Column spacing, m.
    spacing_m: f64,
    /// Highest point of each block of [`BLOCK`] cells, m.
    block_max_m: Vec<f64>,
    /// Highest point of the track, m.
    max_m: f64,
}

impl RoadSurface {
    /// A surface from its heights (m) at `start_m + j * spacing_m`, `width_m` wide.
    pub fn new(start_m: f64, spacing_m: f64, heights_m: &[f64], width_m: f64) -> Self {
        assert!(heights_m.len() >= 2 && spacing_m > 0.0 && width_m > 0.0);
        let n = heights_m.len();
        let mut data = Vec::with_capacity(2 * n);
        for &z in heights_m {
            // Column-major: both rows (across the width) of each column.
            data.push(z);
            data.push(z);
        }
        let field = HeightField::new(
            Array2::new(2, n, data),
            Vector::new(spacing_m * (n - 1) as f64, 1.0, width_m),
        );
        let block_max_m = heights_m
            .chunks(BLOCK)
            .enumerate()
            .map(|(b, _)| {
                // A block's cells end at the first vertex of the next block.
                let end = ((b + 1) * BLOCK + 1).min(n);
                heights_m[b * BLOCK..end]
                    .iter()
                    .fold(f64::NEG_INFINITY, |m, &z| m.max(z))
            })
            .collect();
        let max_m = heights_m.iter().fold(f64::NEG_INFINITY, |m, &z| m.max(z));
        RoadSurface {
            field,
            start_m,
            spacing_m,
            block_max_m,
            max_m,
        }
    }

    /// A track of a road profile sampled every `spacing_m` from `from_m` to (at least)
    /// `to_m`.
    pub fn of_profile(
        profile: &RoadProfile,
        left: bool,
        from_m: f64,
        to_m: f64,
        spacing_m: f64,
        width_m: f64,
    ) -> Self {
        let n = (((to_m - from_m) / spacing_m).ceil() as usize + 1).max(2);
        let heights: Vec<f64> = (0..n)
            .map(|j| profile.height(from_m + j as f64 * spacing_m, left).0)
            .collect();
        Self::new(from_m, spacing_m, &heights, width_m)
    }

    /// Number of columns.
    pub fn columns(&self) -> usize {
        self.field.heights().ncols()
    }

    /// Distance of column `j` along the road, m.
    fn x(&self, j: usize) -> f64 {
        self.start_m + j as f64 * self.spacing_m
    }

    /// Height of column `j`, m.
    fn z(&self, j: usize) -> f64 {
        self.field.heights()[(0, j)]
    }

    /// The disc of radius `radius_m` (m) with its centre above distance `s_m`: where it
    /// rests (see the module documentation). `s_m` must be at least a radius inside the
    /// surface.
    pub fn disc(&self, s_m: f64, radius_m: f64) -> DiscContact {
        let cells = self.columns() - 1;
        let r = radius_m;
        let cell_of = |x: f64| {
            (((x - self.start_m) / self.spacing_m).floor().max(0.0) as usize).min(cells - 1)
        };
        let (lo, hi) = (cell_of(s_m - r), cell_of(s_m + r));
        let centre = cell_of(s_m);
        let mut best = DiscContact {
            centre_height_m: f64::NEG_INFINITY,
            slope: 0.0,
            contact_m: s_m,
        };
        self.touch_cell(centre, s_m, r, &mut best);
        // Blocks outwards from the centre's, each side until no point can lift the disc.
        let block_of = |j: usize| j / BLOCK;
        let (b_lo, b_hi, b_c) = (block_of(lo), block_of(hi), block_of(centre));
        let mut left_open = true;
        let mut right_open = true;
        for offset in 0.. {
            if !left_open && !right_open {
                break;
            }
            for (side, open) in [(-1i64, &mut left_open), (1, &mut right_open)] {
                if !*open || (offset == 0 && side == 1) {
                    continue;
                }
                let b = b_c as i64 + side * offset as i64;
                if b < b_lo as i64 || b > b_hi as i64 {
                    *open = false;
                    continue;
                }
                let b = b as usize;
                let first = (b * BLOCK).max(lo);
                let last = ((b + 1) * BLOCK - 1).min(hi);
                let block_gap = gap(s_m, self.x(first), self.x(last + 1));
                if block_gap >= r {
                    *open = false;
                    continue;
                }
                let reach = (r * r - block_gap * block_gap).sqrt();
                if self.max_m + reach <= best.centre_height_m {
                    // Farther blocks are lower still in what they can reach.
                    *open = false;
                    continue;
                }
                if self.block_max_m[b] + reach <= best.centre_height_m {
                    continue;
                }
                for j in first..=last {
                    let top = self.z(j).max(self.z(j + 1));
                    if j == centre || top + r <= best.centre_height_m {
                        continue;
                    }
                    let g = gap(s_m, self.x(j), self.x(j + 1));
                    if g >= r {
                        continue;
                    }
                    if top + (r * r - g * g).sqrt() > best.centre_height_m {
                        self.touch_cell(j, s_m, r, &mut best);
                    }
                }
            }
        }
        best
    }

    /// The exact contact of the disc with cell `j` (its two vertices and its face), kept
    /// in `best` when it lifts the disc higher.
    fn touch_cell(&self, j: usize, s: f64, r: f64, best: &mut DiscContact) {
        let (xa, za, xb, zb) = (self.x(j), self.z(j), self.x(j + 1), self.z(j + 1));
        let mut keep = |h: f64, slope: f64, at: f64| {
            if h > best.centre_height_m {
                *best = DiscContact {
                    centre_height_m: h,
                    slope,
                    contact_m: at,
                };
            }
        };
        for (x, z) in [(xa, za), (xb, zb)] {
            let u = x - s;
            if u.abs() < r {
                let w = (r * r - u * u).sqrt();
                keep(z + w, u / w, x);
            }
        }
        let m = (zb - za) / (xb - xa);
        let q = (1.0 + m * m).sqrt();
        // The tangent point on the face's line, below the centre and towards the rise.
        let xt = s + r * m / q;
        if (xa..=xb).contains(&xt) {
            keep(za + m * (s - xa) + r * q, m, xt);
        }
    }

    /// Parry's downward shape cast of a cylinder (the tyre, axis across the road) centred
    /// above `s_m`: the height of its centre where it first touches the surface, m. The
    /// definition that [`RoadSurface::disc`] computes faster; `None` past the surface.
    pub fn cast_cylinder(&self, s_m: f64, tyre: TyreGeometry) -> Option<f64> {
        let wheel = Cylinder::new(0.5 * tyre.width_m, tyre.radius_m);
        let length = self.spacing_m * (self.columns() - 1) as f64;
        let local_x = s_m - (self.start_m + 0.5 * length);
        let top = self.max_m + tyre.radius_m + 1.0;
        // Parry's cylinder stands along y; turned about x its axis lies across the road.
        let pose = Pose::from_parts(
            Vector::new(local_x, top, 0.0),
            Rotation::from_rotation_x(FRAC_PI_2),
        );
        let hit = query::cast_shapes(
            &Pose::IDENTITY,
            Vector::ZERO,
            &self.field,
            &pose,
            Vector::new(0.0, -1.0, 0.0),
            &wheel,
            ShapeCastOptions::with_max_time_of_impact(top - self.lowest() + tyre.radius_m),
        )
        .ok()??;
        Some(top - hit.time_of_impact)
    }

    fn lowest(&self) -> f64 {
        self.field
            .heights()
            .data()
            .iter()
            .fold(f64::INFINITY, |m, &z| m.min(z))
    }
}

/// Horizontal distance from `s` to the interval `[a, b]`, m (0 inside).
fn gap(s: f64, a: f64, b: f64) -> f64 {
    if s < a {
        a - s
    } else if s > b {
        s - b
    } else {
        0.0
    }
}

/// A plate input made by a disc from a road track: the plate's displacement and its slope
/// at equally spaced distances, interpolated by cubic Hermite splines in between (straight
/// across a kink of the path); the road's own (flat) height outside.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopedTrack {
    /// Distance of the first sample, m.
    pub start_m: f64,
    /// Sample spacing, m.
    pub spacing_m: f64,
    /// Plate displacement (m) and slope dz/ds per sample.
    pub samples: Vec<(f64, f64)>,
}

impl EnvelopedTrack {
    /// The flexible tread's plate input: the rigid disc's averaged over the static
    /// contact length (see the module documentation); the rigid disc's when the length is
    /// not known.
    pub fn flexible(
        profile: &RoadProfile,
        left: bool,
        tyre: TyreGeometry,
        from_m: f64,
        to_m: f64,
        spacing_m: f64,
    ) -> Self {
        let a = 0.5 * tyre.contact_length_m;
        Self::rigid(profile, left, tyre, from_m - a, to_m + a, spacing_m)
            .averaged(tyre.contact_length_m)
    }

    /// This path averaged over `length_m` (m) centred on each sample: a tread that gives
    /// over its contact patch. It is shorter by the length: half of it at either end.
    pub fn averaged(&self, length_m: f64) -> Self {
        let half = (0.5 * length_m / self.spacing_m).round() as usize;
        if half == 0 || self.samples.len() <= 2 * half + 1 {
            return self.clone();
        }
        let a = half as f64 * self.spacing_m;
        // Running integral of the path (trapezoids), then the mean over 2a.
        let mut integral = Vec::with_capacity(self.samples.len());
        let mut sum = 0.0;
        integral.push(0.0);
        for w in self.samples.windows(2) {
            sum += 0.5 * (w[0].0 + w[1].0) * self.spacing_m;
            integral.push(sum);
        }
        let n = self.samples.len() - 2 * half;
        let samples = (0..n)
            .map(|k| {
                let (lo, hi) = (k, k + 2 * half);
                (
                    (integral[hi] - integral[lo]) / (2.0 * a),
                    (self.samples[hi].0 - self.samples[lo].0) / (2.0 * a),
                )
            })
            .collect();
        EnvelopedTrack {
            start_m: self.start_m + a,
            spacing_m: self.spacing_m,
            samples,
        }
    }

    /// The disc's plate input over `[from_m, to_m]` for a track of `profile`: a surface
    /// sampled every `spacing_m`, a radius beyond either end, and the disc at every column
    /// in between.
    pub fn rigid(
        profile: &RoadProfile,
        left: bool,
        tyre: TyreGeometry,
        from_m: f64,
        to_m: f64,
        spacing_m: f64,
    ) -> Self {
        let r = tyre.radius_m;
        let pad = r + 2.0 * spacing_m;
        let surface = RoadSurface::of_profile(
            profile,
            left,
            from_m - pad,
            to_m + pad,
            spacing_m,
            tyre.width_m,
        );
        let n = (((to_m - from_m) / spacing_m).ceil() as usize + 1).max(2);
        // A long road takes seconds: a run asked to stop meanwhile stops short here (its
        // caller then keeps nothing of the track).
        let samples = (0..n)
            .take_while(|k| *k < 2 || k % 4096 != 0 || !crate::cancel::asked_here())
            .map(|k| {
                let c = surface.disc(from_m + k as f64 * spacing_m, r);
                (c.centre_height_m - r, c.slope)
            })
            .collect();
        EnvelopedTrack {
            start_m: from_m,
            spacing_m,
            samples,
        }
    }

    /// Plate displacement (m) and slope at distance `s_m`.
    pub fn height(&self, s_m: f64) -> (f64, f64) {
        let x = (s_m - self.start_m) / self.spacing_m;
        let last = self.samples.len() - 1;
        if x.is_nan() || x < 0.0 || x > last as f64 {
            return (0.0, 0.0);
        }
        let i = (x.floor() as usize).min(last.saturating_sub(1));
        let t = x - i as f64;
        let (a, b) = (self.samples[i], self.samples[i + 1]);
        // Where the contact jumps (the disc lands on the ground behind a bump, or touches
        // the far side of a dip) the path has a kink inside the interval: the secant is
        // then far from the mean of the end slopes, and a cubic through them would
        // overshoot the slope; there the path is taken straight.
        let secant = (b.0 - a.0) / self.spacing_m;
        if (secant - 0.5 * (a.1 + b.1)).abs() > 0.1 * (b.1 - a.1).abs() + 1e-12 {
            return (a.0 + secant * t * self.spacing_m, secant);
        }
        super::road::hermite_segment(a, b, self.spacing_m, t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disc_on_flat_ground_rests_a_radius_up() {
        let s = RoadSurface::new(-2.0, 0.01, &[0.0; 401], 0.3);
        let c = s.disc(0.123, 0.5);
        assert!((c.centre_height_m - 0.5).abs() < 1e-12);
        assert_eq!(c.slope, 0.0);
        let cast = s.cast_cylinder(0.123, TyreGeometry::default()).unwrap();
        assert!((cast - 0.5).abs() < 1e-6, "{cast}");
    }

    #[test]
    fn on_an_incline_the_disc_rides_r_sqrt_1_plus_m2_above_the_line() {
        let m = 0.2;
        let heights: Vec<f64> = (0..401).map(|j| m * (-2.0 + j as f64 * 0.01)).collect();
        let s = RoadSurface::new(-2.0, 0.01, &heights, 0.3);
        let c = s.disc(0.0, 0.5);
        assert!((c.centre_height_m - 0.5 * (1.0 + m * m).sqrt()).abs() < 1e-12);
        assert!((c.slope - m).abs() < 1e-12);
    }
}
