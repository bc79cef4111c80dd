//! The excitation as written in a scene file: a list of `[[excitation]]` sources, each
//! with a `type` and the plates it drives, summed on each plate.

use std::path::PathBuf;
use std::sync::Arc;

use serde::Deserialize;

use super::iso8608::{self, RoadClass, TrackCoherence};
use super::replay::Replay;
use super::road::RoadProfile;
use super::signal::{SweepLaw, TimeSignal};
use super::{BuildContext, ExcitationError, KMH_TO_M_S, Signal};
use crate::vehicle::Plate;

/// The plates a source drives (default: all four).
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(transparent)]
pub struct PlateSelection(pub Vec<Plate>);

impl Default for PlateSelection {
    fn default() -> Self {
        PlateSelection(Plate::ALL.to_vec())
    }
}

impl PlateSelection {
    /// All four plates.
    pub fn all() -> Self {
        Self::default()
    }

    /// A mask in [`Plate::ALL`] order.
    pub fn mask(&self) -> [bool; 4] {
        let mut m = [false; 4];
        for p in &self.0 {
            m[p.index()] = true;
        }
        m
    }
}

fn default_ramp_m() -> f64 {
    0.05
}
fn default_seed() -> u64 {
    1
}
fn default_n_min() -> f64 {
    0.011
}
fn default_n_max() -> f64 {
    2.83
}
fn default_sweep_taper_s() -> f64 {
    0.25
}
fn default_law() -> SweepLaw {
    SweepLaw::Logarithmic
}
fn default_tracks() -> TrackCoherence {
    TrackCoherence::Independent
}

/// Cosine bump (eq. 8) driven over at a speed.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BumpSpec {
    /// Height H, m.
    pub height_m: f64,
    /// Length L, m.
    pub length_m: f64,
    /// Driving speed, km/h.
    pub speed_kmh: f64,
    /// When the front plates meet the bump, s.
    #[serde(default)]
    pub start_s: f64,
    /// How the plate input is made from the road: `point` or `disc` (default: the
    /// scene's `tyre_envelope`).
    #[serde(default)]
    pub tyre_envelope: Option<super::TyreEnvelope>,
    /// Plates that see it (the rear ones a wheelbase later).
    #[serde(default)]
    pub plates: PlateSelection,
}

/// Cosine pothole: a bump of negative height (Section 2.3.1).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PotholeSpec {
    /// Depth, m (positive).
    pub depth_m: f64,
    /// Length L, m.
    pub length_m: f64,
    /// Driving speed, km/h.
    pub speed_kmh: f64,
    /// When the front plates meet it, s.
    #[serde(default)]
    pub start_s: f64,
    /// How the plate input is made from the road: `point` or `disc` (default: the
    /// scene's `tyre_envelope`).
    #[serde(default)]
    pub tyre_envelope: Option<super::TyreEnvelope>,
    /// Plates that see it.
    #[serde(default)]
    pub plates: PlateSelection,
}

/// Rectangular cleat (eq. 7) with half-cosine ramps.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CleatSpec {
    /// Height H, m.
    pub height_m: f64,
    /// Length L, m.
    pub length_m: f64,
    /// Ramp at each edge, m (default 0.05 m, about a tyre's envelope).
    #[serde(default = "default_ramp_m")]
    pub ramp_m: f64,
    /// Driving speed, km/h.
    pub speed_kmh: f64,
    /// When the front plates meet it, s.
    #[serde(default)]
    pub start_s: f64,
    /// How the plate input is made from the road: `point` or `disc` (default: the
    /// scene's `tyre_envelope`).
    #[serde(default)]
    pub tyre_envelope: Option<super::TyreEnvelope>,
    /// Plates that see it.
    #[serde(default)]
    pub plates: PlateSelection,
}

/// Sinusoidal road (eqs. 9-10) driven over at a speed.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadSineSpec {
    /// Amplitude A, m.
    pub amplitude_m: f64,
    /// Wavelength 2 pi / Omega, m.
    pub wavelength_m: f64,
    /// Phase lag Psi, degrees.
    #[serde(default)]
    pub phase_deg: f64,
    /// Driving speed, km/h.
    pub speed_kmh: f64,
    /// When the front plates reach the start of the waves, s.
    #[serde(default)]
    pub start_s: f64,
    /// How the plate input is made from the road: `point` or `disc` (default: the
    /// scene's `tyre_envelope`).
    #[serde(default)]
    pub tyre_envelope: Option<super::TyreEnvelope>,
    /// Plates that see it.
    #[serde(default)]
    pub plates: PlateSelection,
}

/// ISO 8608 random road of a class, driven over at a speed.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Iso8608Spec {
    /// Road class, `A`..`H`.
    pub class: String,
    /// Driving speed, km/h.
    pub speed_kmh: f64,
    /// Random seed (same seed, same road).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// `identical` or `independent` left and right tracks (default independent).
    #[serde(default = "default_tracks")]
    pub tracks: TrackCoherence,
    /// Lowest spatial frequency, cycle/m (default 0.011).
    #[serde(default = "default_n_min")]
    pub n_min_cycles_per_m: f64,
    /// Highest spatial frequency, cycle/m (default 2.83).
    #[serde(default = "default_n_max")]
    pub n_max_cycles_per_m: f64,
    /// When the front plates reach the start of the road, s.
    #[serde(default)]
    pub start_s: f64,
    /// How the plate input is made from the road: `point` or `disc` (default: the
    /// scene's `tyre_envelope`).
    #[serde(default)]
    pub tyre_envelope: Option<super::TyreEnvelope>,
    /// Plates that see it.
    #[serde(default)]
    pub plates: PlateSelection,
}

/// Sine on the plates.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineSpec {
    /// Amplitude, m.
    pub amplitude_m: f64,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Phase lag, degrees (180 for the other diagonal of a twist).
    #[serde(default)]
    pub phase_deg: f64,
    /// Start, s.
    #[serde(default)]
    pub start_s: f64,
    /// Amplitude taper at the start, s.
    #[serde(default)]
    pub taper_s: f64,
    /// Plates driven.
    #[serde(default)]
    pub plates: PlateSelection,
}

/// Swept sine on the plates.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Amplitude, m.
    pub amplitude_m: f64,
    /// Start frequency, Hz.
    pub start_hz: f64,
    /// End frequency, Hz.
    pub end_hz: f64,
    /// `linear` or `logarithmic` (default).
    #[serde(default = "default_law")]
    pub law: SweepLaw,
    /// Start, s.
    #[serde(default)]
    pub start_s: f64,
    /// Duration of the sweep, s (default: to the end of the run).
    pub sweep_s: Option<f64>,
    /// Amplitude taper at both ends, s (default 0.25).
    #[serde(default = "default_sweep_taper_s")]
    pub taper_s: f64,
    /// Plates driven.
    #[serde(default)]
    pub plates: PlateSelection,
}

/// A periodic multisine on the plates (periodic random): equal amplitudes on every
/// `1 / period_s` from `start_hz` to `end_hz`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MultisineSpec {
    /// R.m.s. of the sum, m.
    pub amplitude_m: f64,
    /// Lowest line, Hz.
    pub start_hz: f64,
    /// Highest line, Hz.
    pub end_hz: f64,
    /// Period, s: the lines' spacing is its inverse.
    pub period_s: f64,
    /// Random phases from this seed (default: Schroeder's phases).
    pub seed: Option<u64>,
    /// Start, s.
    #[serde(default)]
    pub start_s: f64,
    /// Amplitude taper at the start, s (default: one period).
    pub taper_s: Option<f64>,
    /// Plates driven.
    #[serde(default)]
    pub plates: PlateSelection,
}

/// Replay of plate motions from a CSV or an RPC III file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplaySpec {
    /// The file, relative to the scene file.
    pub file: PathBuf,
    /// `csv` or `rpc3` (default: by the extension, `.rsp`, `.drv`, `.tim`, `.rpc` for RPC
    /// III, else CSV).
    pub format: Option<ReplayFormat>,
    /// RPC III: which channel drives which plate, by description or number from 1
    /// (default: the channels whose descriptions are the plates' names).
    #[serde(default)]
    pub channels: std::collections::BTreeMap<Plate, ChannelRef>,
}

/// A replay file's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReplayFormat {
    /// A CSV table (`t`, `front_left`, ...).
    Csv,
    /// An MTS RPC III time history.
    Rpc3,
}

/// A channel of an RPC III file, by description or by number (from 1).
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(untagged)]
pub enum ChannelRef {
    /// The channel's description (`DESC.CHAN_n`).
    Name(String),
    /// Its number, from 1.
    Number(usize),
}

/// One source of a scene's excitation.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ExcitationSpec {
    /// Cosine bump (eq. 8).
    Bump(BumpSpec),
    /// Cosine pothole.
    Pothole(PotholeSpec),
    /// Cleat (eq. 7).
    Cleat(CleatSpec),
    /// Sinusoidal road (eqs. 9-10).
    RoadSine(RoadSineSpec),
    /// ISO 8608 random road.
    Iso8608(Iso8608Spec),
    /// Sine on the plates.
    Sine(SineSpec),
    /// Swept sine on the plates.
    Sweep(SweepSpec),
    /// Periodic multisine on the plates.
    Multisine(MultisineSpec),
    /// Replay from CSV.
    Replay(ReplaySpec),
}

type Built = (PlateSelection, Signal, Option<(f64, String)>);

/// Refuses a source that starts only after the run has ended, and warns of one that is
/// implausible: a speed no truck drives, a replay whose times reach well past the run (in
/// ms?), or whose plates start away from their design height.
pub(super) fn check_timing(
    index: usize,
    spec: &ExcitationSpec,
    signal: &Signal,
    ctx: BuildContext<'_>,
) -> Result<Vec<String>, ExcitationError> {
    let kind = spec.kind();
    let mut warnings = Vec::new();
    let start_s = match signal {
        Signal::Road {
            start_s, speed_m_s, ..
        } => {
            let kmh = speed_m_s / KMH_TO_M_S;
            if kmh > crate::limits::PLAUSIBLE_SPEED_KMH {
                warnings.push(format!(
                    "excitation {index} ({kind}): speed_kmh = {kmh} is faster than a heavy truck drives (over {} km/h)",
                    crate::limits::PLAUSIBLE_SPEED_KMH
                ));
            }
            *start_s
        }
        Signal::Time(t) => t.start_s(),
        Signal::Replay(r) => {
            let (first, last) = (r.time_s[0], r.time_s[r.time_s.len() - 1]);
            if last > 1.5 * ctx.duration_s && last > ctx.duration_s + 1.0 {
                warnings.push(format!(
                    "excitation {index} (replay) {}: its times reach {last} s, but the run ends at {} s: only {:.1} % of it is used (are the times in ms?)",
                    r.path.display(),
                    ctx.duration_s,
                    100.0 * ((ctx.duration_s - first) / (last - first)).clamp(0.0, 1.0)
                ));
            }
            // A replay that ends early leaves the plates where its last row put them.
            let tolerance = 1e-9 * ctx.duration_s.abs().max(1.0);
            if last + tolerance < ctx.duration_s {
                let held = r.displacement_m[r.displacement_m.len() - 1];
                warnings.push(format!(
                    "excitation {index} (replay) {}: it ends at {last} s, before the run does at {} s: the plates hold its last row ({} m) for the last {:.3} s",
                    r.path.display(),
                    ctx.duration_s,
                    held.map(|z| format!("{z:.4}")).join(", "),
                    ctx.duration_s - last
                ));
            }
            if let Some((k, z)) = r.displacement_m[0]
                .iter()
                .enumerate()
                .find(|(_, z)| z.abs() > 1e-3)
            {
                warnings.push(format!(
                    "excitation {index} (replay) {}: plate {} starts at {z} m, not at its design height: the plates jump there at t = 0",
                    r.path.display(),
                    crate::vehicle::Plate::ALL[k].as_str()
                ));
            }
            first
        }
    };
    if start_s >= ctx.duration_s {
        return Err(ExcitationError::Invalid {
            index,
            kind,
            key: "start_s",
            problem: format!(
                "it starts at {start_s} s, when the run of {} s has ended: it would never move the plates",
                ctx.duration_s
            ),
        });
    }
    Ok(warnings)
}

impl ExcitationSpec {
    /// The envelope a road source asks for itself.
    pub fn tyre_envelope(&self) -> Option<super::TyreEnvelope> {
        match self {
            ExcitationSpec::Bump(s) => s.tyre_envelope,
            ExcitationSpec::Pothole(s) => s.tyre_envelope,
            ExcitationSpec::Cleat(s) => s.tyre_envelope,
            ExcitationSpec::RoadSine(s) => s.tyre_envelope,
            ExcitationSpec::Iso8608(s) => s.tyre_envelope,
            _ => None,
        }
    }

    /// Sets the envelope a road source asks for (no effect on other sources).
    pub fn set_tyre_envelope(&mut self, envelope: Option<super::TyreEnvelope>) {
        match self {
            ExcitationSpec::Bump(s) => s.tyre_envelope = envelope,
            ExcitationSpec::Pothole(s) => s.tyre_envelope = envelope,
            ExcitationSpec::Cleat(s) => s.tyre_envelope = envelope,
            ExcitationSpec::RoadSine(s) => s.tyre_envelope = envelope,
            ExcitationSpec::Iso8608(s) => s.tyre_envelope = envelope,
            _ => {}
        }
    }

    /// Whether the source is a road driven over (not a rig signal or a replay).
    pub fn is_road(&self) -> bool {
        matches!(
            self,
            ExcitationSpec::Bump(_)
                | ExcitationSpec::Pothole(_)
                | ExcitationSpec::Cleat(_)
                | ExcitationSpec::RoadSine(_)
                | ExcitationSpec::Iso8608(_)
        )
    }

    /// The source's type as written.
    pub fn kind(&self) -> &'static str {
        match self {
            ExcitationSpec::Bump(_) => "bump",
            ExcitationSpec::Pothole(_) => "pothole",
            ExcitationSpec::Cleat(_) => "cleat",
            ExcitationSpec::RoadSine(_) => "road_sine",
            ExcitationSpec::Iso8608(_) => "iso8608",
            ExcitationSpec::Sine(_) => "sine",
            ExcitationSpec::Sweep(_) => "sweep",
            ExcitationSpec::Multisine(_) => "multisine",
            ExcitationSpec::Replay(_) => "replay",
        }
    }

    pub(super) fn build(
        &self,
        index: usize,
        ctx: BuildContext<'_>,
    ) -> Result<Built, ExcitationError> {
        let kind = self.kind();
        let bad = |key: &'static str, problem: String| ExcitationError::Invalid {
            index,
            kind,
            key,
            problem,
        };
        let finite = |key: &'static str, v: f64| {
            if v.is_finite() {
                Ok(v)
            } else {
                Err(bad(key, format!("{v} is not a finite number")))
            }
        };
        let positive = |key: &'static str, v: f64| {
            finite(key, v)?;
            if v > 0.0 {
                Ok(v)
            } else {
                Err(bad(key, format!("{v} must be positive")))
            }
        };
        let non_negative = |key: &'static str, v: f64| {
            finite(key, v)?;
            if v >= 0.0 {
                Ok(v)
            } else {
                Err(bad(key, format!("{v} must not be negative")))
            }
        };
        let plates_ok = |p: &PlateSelection| {
            if p.0.is_empty() {
                Err(bad("plates", "select at least one plate".into()))
            } else {
                Ok(p.clone())
            }
        };
        let road = |profile: RoadProfile,
                    speed_kmh: f64,
                    start_s: f64|
         -> Result<Signal, ExcitationError> {
            Ok(Signal::Road {
                profile,
                speed_m_s: positive("speed_kmh", speed_kmh)? * KMH_TO_M_S,
                start_s: non_negative("start_s", start_s)?,
                wheelbase_m: ctx.wheelbase_m,
                envelope: None,
            })
        };
        Ok(match self {
            ExcitationSpec::Bump(s) => {
                let profile = RoadProfile::Bump {
                    height_m: finite("height_m", s.height_m)?,
                    length_m: positive("length_m", s.length_m)?,
                };
                let v = s.speed_kmh * KMH_TO_M_S;
                (
                    plates_ok(&s.plates)?,
                    road(profile, s.speed_kmh, s.start_s)?,
                    Some((s.length_m / v, "the bump".into())),
                )
            }
            ExcitationSpec::Pothole(s) => {
                let profile = RoadProfile::Bump {
                    height_m: -non_negative("depth_m", s.depth_m)?,
                    length_m: positive("length_m", s.length_m)?,
                };
                let v = s.speed_kmh * KMH_TO_M_S;
                (
                    plates_ok(&s.plates)?,
                    road(profile, s.speed_kmh, s.start_s)?,
                    Some((s.length_m / v, "the pothole".into())),
                )
            }
            ExcitationSpec::Cleat(s) => {
                let length_m = positive("length_m", s.length_m)?;
                let ramp_m = positive("ramp_m", s.ramp_m)?;
                if ramp_m > 0.5 * length_m {
                    return Err(bad(
                        "ramp_m",
                        format!("{ramp_m} m is more than half the cleat's length {length_m} m"),
                    ));
                }
                let profile = RoadProfile::Cleat {
                    height_m: finite("height_m", s.height_m)?,
                    length_m,
                    ramp_m,
                };
                let v = s.speed_kmh * KMH_TO_M_S;
                (
                    plates_ok(&s.plates)?,
                    road(profile, s.speed_kmh, s.start_s)?,
                    Some((ramp_m / v, "the cleat's ramp".into())),
                )
            }
            ExcitationSpec::RoadSine(s) => {
                let profile = RoadProfile::Sine {
                    amplitude_m: non_negative("amplitude_m", s.amplitude_m)?,
                    wavelength_m: positive("wavelength_m", s.wavelength_m)?,
                    phase_rad: finite("phase_deg", s.phase_deg)?.to_radians(),
                };
                let v = s.speed_kmh * KMH_TO_M_S;
                (
                    plates_ok(&s.plates)?,
                    road(profile, s.speed_kmh, s.start_s)?,
                    Some((s.wavelength_m / v, "the road's period".into())),
                )
            }
            ExcitationSpec::Iso8608(s) => {
                let class = RoadClass::parse(&s.class).ok_or_else(|| {
                    bad(
                        "class",
                        format!("'{}' is not a class; use A, B, C, D, E, F, G or H", s.class),
                    )
                })?;
                let n_min = positive("n_min_cycles_per_m", s.n_min_cycles_per_m)?;
                let n_max = positive("n_max_cycles_per_m", s.n_max_cycles_per_m)?;
                if n_min >= n_max {
                    return Err(bad(
                        "n_max_cycles_per_m",
                        format!("{n_max} must exceed n_min_cycles_per_m = {n_min}"),
                    ));
                }
                let v = positive("speed_kmh", s.speed_kmh)? * KMH_TO_M_S;
                let length = v * ctx.duration_s.max(0.0) + ctx.wheelbase_m + 10.0;
                // Ten samples per shortest wavelength.
                let spacing = 0.1 / n_max;
                let samples = 2.0 * length / spacing;
                if samples > crate::limits::MAX_ROAD_SAMPLES {
                    return Err(bad(
                        "n_max_cycles_per_m",
                        format!(
                            "a road of {length:.0} m sampled for {n_max} cycle/m is {samples:.2e} samples, more than a run may generate ({:.0e}); lower n_max_cycles_per_m, the speed or the duration",
                            crate::limits::MAX_ROAD_SAMPLES
                        ),
                    ));
                }
                let profile =
                    iso8608::generate(class, length, spacing, n_min, n_max, s.tracks, s.seed);
                (
                    plates_ok(&s.plates)?,
                    road(
                        RoadProfile::Random(Arc::new(profile)),
                        s.speed_kmh,
                        s.start_s,
                    )?,
                    Some((1.0 / (n_max * v), "the road's shortest wavelength".into())),
                )
            }
            ExcitationSpec::Sine(s) => {
                let f = positive("frequency_hz", s.frequency_hz)?;
                let sig = TimeSignal::Sine {
                    amplitude_m: non_negative("amplitude_m", s.amplitude_m)?,
                    frequency_hz: f,
                    phase_rad: finite("phase_deg", s.phase_deg)?.to_radians(),
                    start_s: non_negative("start_s", s.start_s)?,
                    taper_s: non_negative("taper_s", s.taper_s)?,
                };
                (
                    plates_ok(&s.plates)?,
                    Signal::Time(sig),
                    Some((1.0 / f, "the sine's period".into())),
                )
            }
            ExcitationSpec::Sweep(s) => {
                let start_s = non_negative("start_s", s.start_s)?;
                let sweep_s = match s.sweep_s {
                    Some(v) => positive("sweep_s", v)?,
                    None => {
                        let rest = ctx.duration_s - start_s;
                        if rest > 0.0 {
                            rest
                        } else {
                            return Err(bad(
                                "sweep_s",
                                "the sweep starts after the run ends".into(),
                            ));
                        }
                    }
                };
                let taper_s = non_negative("taper_s", s.taper_s)?;
                if 2.0 * taper_s > sweep_s {
                    return Err(bad(
                        "taper_s",
                        format!("{taper_s} s is more than half the sweep's {sweep_s} s"),
                    ));
                }
                let sig = TimeSignal::Sweep {
                    amplitude_m: non_negative("amplitude_m", s.amplitude_m)?,
                    start_hz: positive("start_hz", s.start_hz)?,
                    end_hz: positive("end_hz", s.end_hz)?,
                    law: s.law,
                    start_s,
                    sweep_s,
                    taper_s,
                };
                let fmax = sig.max_frequency_hz();
                (
                    plates_ok(&s.plates)?,
                    Signal::Time(sig),
                    Some((1.0 / fmax, "the sweep's shortest period".into())),
                )
            }
            ExcitationSpec::Multisine(s) => {
                let period = positive("period_s", s.period_s)?;
                let start_hz = positive("start_hz", s.start_hz)?;
                let end_hz = positive("end_hz", s.end_hz)?;
                // The lines are counted before they are made: a long period over a wide
                // band is millions of sines at every step.
                let lines = (end_hz * period).floor() - (start_hz * period).ceil().max(1.0) + 1.0;
                if lines > crate::limits::MAX_MULTISINE_LINES {
                    return Err(bad(
                        "period_s",
                        format!(
                            "{period} s over {start_hz}-{end_hz} Hz is {lines:.3e} lines (one every 1 / period_s), more than the {} a multisine may have: shorten the period or narrow the band",
                            crate::limits::MAX_MULTISINE_LINES
                        ),
                    ));
                }
                if end_hz < start_hz || (end_hz * period).floor() < (start_hz * period).ceil() {
                    return Err(bad(
                        "end_hz",
                        format!(
                            "no line k / {period} s between {start_hz} and {end_hz} Hz: widen the band or lengthen the period"
                        ),
                    ));
                }
                let components = super::signal::multisine_components(
                    non_negative("amplitude_m", s.amplitude_m)?,
                    start_hz,
                    end_hz,
                    period,
                    s.seed,
                );
                let sig = TimeSignal::Multisine {
                    components: Arc::new(components),
                    start_s: non_negative("start_s", s.start_s)?,
                    taper_s: non_negative("taper_s", s.taper_s.unwrap_or(period))?,
                };
                let fmax = sig.max_frequency_hz();
                (
                    plates_ok(&s.plates)?,
                    Signal::Time(sig),
                    Some((1.0 / fmax, "the multisine's shortest period".into())),
                )
            }
            ExcitationSpec::Replay(s) => {
                let path = ctx.base_dir.join(&s.file);
                let rpc3 = match s.format {
                    Some(ReplayFormat::Rpc3) => true,
                    Some(ReplayFormat::Csv) => false,
                    None => crate::rpc3::Rpc3::is_rpc3_path(&path),
                };
                if !rpc3 && !s.channels.is_empty() {
                    return Err(bad(
                        "channels",
                        "a channel map applies to an RPC III file (format = \"rpc3\")".into(),
                    ));
                }
                let r = if rpc3 {
                    Replay::read_rpc3(&path, &s.channels)?
                } else {
                    Replay::read(&path)?
                };
                let dt = r.min_interval_s();
                let what = format!(
                    "the rows of the replay file {} (every {dt:.4e} s{})",
                    path.display(),
                    if rpc3 {
                        ", its DELTA_T"
                    } else {
                        " at the closest"
                    }
                );
                (
                    PlateSelection::all(),
                    Signal::Replay(r),
                    Some((dt * 10.0, what)),
                )
            }
        })
    }
}
