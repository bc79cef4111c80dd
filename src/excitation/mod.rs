//! Road and rig excitation: four plate channels (front-left, front-right, rear-left,
//! rear-right), each a displacement and a velocity at any time. The excitation is a pure
//! signal source (like a rig driver) and knows nothing of the truck but its wheelbase,
//! which delays a road event from the front plates to the rear ones.

mod envelope;
mod iso8608;
mod replay;
mod road;
mod signal;
mod source;
mod timing;

use std::path::Path;
use std::sync::Arc;

pub use envelope::{DiscContact, EnvelopedTrack, RoadSurface, TyreEnvelope, TyreGeometry};
pub use iso8608::{
    RoadClass, TrackCoherence, gd_n0_m3, generate as generate_random_road, reference_psd_m3,
};
pub use replay::{ChannelRef, Replay};
pub use road::{RandomProfile, RoadProfile};
pub use signal::{SweepLaw, TimeSignal, multisine_components};
pub use source::{
    BuiltSource, BumpSpec, Check, CleatSpec, ExcitationSpec, Iso8608Spec, KINDS, MultisineSpec,
    PlateSelection, PotholeSpec, ReplayFormat, ReplaySpec, RoadSineSpec, SineSpec, SourceSpec,
    SweepSpec,
};

use crate::vehicle::Plate;

/// Conversion from km/h to m/s.
pub const KMH_TO_M_S: f64 = 1.0 / 3.6;

/// The motion of one plate at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlateMotion {
    /// Vertical displacement from the design height, m (up positive).
    pub displacement_m: f64,
    /// Vertical velocity, m/s.
    pub velocity_m_s: f64,
}

impl std::ops::AddAssign for PlateMotion {
    fn add_assign(&mut self, o: Self) {
        self.displacement_m += o.displacement_m;
        self.velocity_m_s += o.velocity_m_s;
    }
}

/// Errors in an excitation: which source, which key, what is allowed.
#[derive(Debug, thiserror::Error)]
pub enum ExcitationError {
    /// A value of a source is out of range.
    #[error("excitation {index} ({kind}): {key}: {problem}")]
    Invalid {
        /// 1-based position of the source in the scene.
        index: usize,
        /// The source's type.
        kind: &'static str,
        /// The key.
        key: &'static str,
        /// What is wrong and what is allowed.
        problem: String,
    },
    /// A replay file is unreadable or malformed.
    #[error(transparent)]
    Replay(#[from] crate::table::TableError),
    /// An RPC III replay file is unreadable or malformed.
    #[error(transparent)]
    Rpc3(#[from] crate::rpc3::Rpc3Error),
    /// An RPC III file's channels do not map onto the plates.
    #[error("{}: {problem}", path.display())]
    Rpc3Mapping {
        /// The file.
        path: std::path::PathBuf,
        /// What is wrong.
        problem: String,
    },
}

/// What one source does.
#[derive(Debug, Clone)]
pub(crate) enum Signal {
    /// A road profile driven over at a speed: the front plates meet distance 0 at
    /// `start_s`, the rear plates one wheelbase later. With a disc envelope, each plate
    /// follows its tyre's enveloped track instead of the road under the contact point.
    Road {
        profile: RoadProfile,
        speed_m_s: f64,
        start_s: f64,
        wheelbase_m: f64,
        envelope: Option<[Option<Arc<EnvelopedTrack>>; 4]>,
    },
    /// A rig signal in time, the same on every selected plate.
    Time(TimeSignal),
    /// Measured or prepared plate motions.
    Replay(Replay),
}

#[derive(Debug, Clone)]
struct Source {
    plates: [bool; 4],
    signal: Signal,
}

/// The excitation of the rig: the sum of its sources on each plate.
#[derive(Debug, Clone, Default)]
pub struct Excitation {
    sources: Vec<Source>,
    shortest_feature_s: Option<(f64, String)>,
    /// Legal but implausible sources (a speed no truck drives, a replay outside the run).
    warnings: Vec<String>,
    /// How each road source's plate input was made.
    envelopes: Vec<TyreEnvelope>,
}

/// Plate motions sampled at a fixed step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlateSamples {
    /// Sample interval, s.
    pub step_s: f64,
    /// Displacement of the four plates per sample, m.
    pub displacement_m: Vec<[f64; 4]>,
    /// Velocity of the four plates per sample, m/s.
    pub velocity_m_s: Vec<[f64; 4]>,
}

/// What building an excitation needs to know of the run.
#[derive(Debug, Clone, Copy)]
pub struct BuildContext<'a> {
    /// Wheelbase of the truck, m.
    pub wheelbase_m: f64,
    /// Duration of the run, s (random roads are generated this long).
    pub duration_s: f64,
    /// Folder that relative file names (replay CSV) are taken from.
    pub base_dir: &'a Path,
    /// The tyre on each plate, in [`Plate::ALL`] order (for a disc envelope).
    pub tyres: [TyreGeometry; 4],
    /// The envelope of road sources that do not name their own.
    pub tyre_envelope: TyreEnvelope,
}

impl<'a> BuildContext<'a> {
    /// A context with the thesis truck's tyres and point contact.
    pub fn new(wheelbase_m: f64, duration_s: f64, base_dir: &'a Path) -> Self {
        BuildContext {
            wheelbase_m,
            duration_s,
            base_dir,
            tyres: [TyreGeometry::default(); 4],
            tyre_envelope: TyreEnvelope::Point,
        }
    }
}

impl Excitation {
    /// No motion at all.
    pub fn none() -> Self {
        Self::default()
    }

    /// Builds the sources described by `specs`.
    pub fn build(specs: &[ExcitationSpec], ctx: BuildContext<'_>) -> Result<Self, ExcitationError> {
        let mut ex = Excitation::default();
        for (i, s) in specs.iter().enumerate() {
            let BuiltSource {
                plates,
                mut signal,
                shortest_feature: mut feature,
            } = s.build(i + 1, ctx)?;
            ex.warnings
                .extend(timing::check_timing(i + 1, s.kind(), &signal, ctx)?);
            if let Signal::Road {
                profile,
                speed_m_s,
                start_s,
                wheelbase_m,
                envelope,
            } = &mut signal
            {
                let kind = s.tyre_envelope().unwrap_or(ctx.tyre_envelope);
                ex.envelopes.push(kind);
                if kind != TyreEnvelope::Point {
                    *envelope = Some(envelope_plates(
                        i + 1,
                        s.kind(),
                        kind,
                        profile,
                        *speed_m_s,
                        *start_s,
                        *wheelbase_m,
                        plates.mask(),
                        ctx,
                    )?);
                    // The tyre rounds what the road has sharper than itself: the plate
                    // input's shortest feature is the envelope's.
                    let radius = ctx
                        .tyres
                        .iter()
                        .map(|t| t.radius_m)
                        .fold(f64::INFINITY, f64::min);
                    if let (Some(m), Some((t, what))) =
                        (profile.enveloped_feature_m(radius), feature.as_mut())
                        && m / *speed_m_s > *t
                    {
                        *t = m / *speed_m_s;
                        *what = format!("{what} as the tyre envelopes it");
                    }
                }
            }
            ex.push(plates, signal);
            if let Some((t, what)) = feature
                && ex.shortest_feature_s.as_ref().is_none_or(|(t0, _)| t < *t0)
            {
                ex.shortest_feature_s = Some((t, what));
            }
        }
        Ok(ex)
    }

    fn push(&mut self, plates: PlateSelection, signal: Signal) {
        self.sources.push(Source {
            plates: plates.mask(),
            signal,
        });
    }

    /// The thesis bump (Section 4.3.1, Table 5.2; `scenes/bump-10kmh.toml`): a cosine
    /// bump 0.1 m high and 0.5 m long driven over at 10 km/h on all four plates, the front
    /// plates meeting it at 0.5 s.
    pub fn thesis_bump(wheelbase_m: f64) -> Self {
        Excitation::road(
            RoadProfile::Bump {
                height_m: 0.1,
                length_m: 0.5,
            },
            10.0 * KMH_TO_M_S,
            0.5,
            wheelbase_m,
            PlateSelection::all(),
        )
    }

    /// A single road profile driven over at `speed_m_s` on the selected plates.
    pub fn road(
        profile: RoadProfile,
        speed_m_s: f64,
        start_s: f64,
        wheelbase_m: f64,
        plates: PlateSelection,
    ) -> Self {
        let mut ex = Excitation::default();
        ex.push(
            plates,
            Signal::Road {
                profile,
                speed_m_s,
                start_s,
                wheelbase_m,
                envelope: None,
            },
        );
        ex.envelopes.push(TyreEnvelope::Point);
        ex
    }

    /// Plate displacements sampled every `step_s` (a drive), replayed by linear
    /// interpolation; `name` says where they come from in messages.
    pub fn from_samples(step_s: f64, displacement_m: Vec<[f64; 4]>, name: &str) -> Self {
        let mut ex = Excitation::default();
        let time_s = (0..displacement_m.len())
            .map(|i| i as f64 * step_s)
            .collect();
        ex.push(
            PlateSelection::all(),
            Signal::Replay(Replay {
                path: std::path::PathBuf::from(name),
                time_s,
                displacement_m,
            }),
        );
        ex
    }

    /// A single time signal on the selected plates.
    pub fn signal(signal: TimeSignal, plates: PlateSelection) -> Self {
        let mut ex = Excitation::default();
        ex.push(plates, Signal::Time(signal));
        ex
    }

    /// Adds the sources of another excitation.
    pub fn plus(mut self, other: Excitation) -> Self {
        self.sources.extend(other.sources);
        self.envelopes.extend(other.envelopes);
        self
    }

    /// How the road sources' plate inputs are made: `point` or `disc` when all agree
    /// (`point` without a road source), `mixed` otherwise.
    pub fn tyre_envelope(&self) -> &'static str {
        match self.envelopes.first() {
            None => TyreEnvelope::Point.as_str(),
            Some(first) if self.envelopes.iter().all(|e| e == first) => first.as_str(),
            Some(_) => "mixed",
        }
    }

    /// Legal but implausible sources.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The shortest feature of the excitation in time (a bump's duration, a sine's
    /// period, a cleat ramp), s, with what it is: a time step must resolve it.
    pub fn shortest_feature_s(&self) -> Option<(f64, &str)> {
        self.shortest_feature_s
            .as_ref()
            .map(|(t, w)| (*t, w.as_str()))
    }

    /// The motion of each plate at `t_s`, in [`Plate::ALL`] order.
    pub fn plates_at(&self, t_s: f64) -> [PlateMotion; 4] {
        let mut out = [PlateMotion::default(); 4];
        for src in &self.sources {
            match &src.signal {
                Signal::Road {
                    profile,
                    speed_m_s,
                    start_s,
                    wheelbase_m,
                    envelope,
                } => {
                    for p in Plate::ALL {
                        if !src.plates[p.index()] {
                            continue;
                        }
                        let behind = if p.is_front() { 0.0 } else { *wheelbase_m };
                        let s = speed_m_s * (t_s - start_s) - behind;
                        let (z, slope) = match envelope {
                            Some(tracks) => tracks[p.index()]
                                .as_ref()
                                .map_or((0.0, 0.0), |t| t.height(s)),
                            None => profile.height(s, p.is_left()),
                        };
                        out[p.index()] += PlateMotion {
                            displacement_m: z,
                            velocity_m_s: slope * speed_m_s,
                        };
                    }
                }
                Signal::Time(sig) => {
                    let m = sig.at(t_s);
                    for p in Plate::ALL {
                        if src.plates[p.index()] {
                            out[p.index()] += m;
                        }
                    }
                }
                Signal::Replay(r) => {
                    let m = r.at(t_s);
                    for p in Plate::ALL {
                        if src.plates[p.index()] {
                            out[p.index()] += m[p.index()];
                        }
                    }
                }
            }
        }
        out
    }

    /// Samples the four plates at `t = i * step_s`, `i = 0..n`.
    pub fn sample(&self, step_s: f64, n: usize) -> PlateSamples {
        let mut d = Vec::with_capacity(n);
        let mut v = Vec::with_capacity(n);
        for i in 0..n {
            let m = self.plates_at(i as f64 * step_s);
            d.push(m.map(|p| p.displacement_m));
            v.push(m.map(|p| p.velocity_m_s));
        }
        PlateSamples {
            step_s,
            displacement_m: d,
            velocity_m_s: v,
        }
    }
}

/// The enveloped tracks of a road source for the plates it drives: each plate's distances
/// over the run, only where the road is not flat (within reach of an event). The rigid
/// disc's path is made once per track and radius and shared by the plates that run on it
/// (the road is the same across a tyre's width, so the width does not change it); a
/// flexible tread's is that path averaged over each tyre's contact length.
#[allow(clippy::too_many_arguments)]
fn envelope_plates(
    index: usize,
    kind: &'static str,
    envelope: TyreEnvelope,
    profile: &RoadProfile,
    speed_m_s: f64,
    start_s: f64,
    wheelbase_m: f64,
    plates: [bool; 4],
    ctx: BuildContext<'_>,
) -> Result<[Option<Arc<EnvelopedTrack>>; 4], ExcitationError> {
    let spacing = profile.surface_spacing_m();
    let flexible = envelope == TyreEnvelope::Flexible;
    // The plates that run on one track with one radius, and the distances they cover.
    struct Group {
        left: bool,
        radius_m: f64,
        width_m: f64,
        from: f64,
        to: f64,
        plates: Vec<(usize, f64)>,
    }
    let mut groups: Vec<Group> = Vec::new();
    for p in Plate::ALL {
        if !plates[p.index()] {
            continue;
        }
        let tyre = ctx.tyres[p.index()];
        if !(tyre.radius_m.is_finite() && tyre.radius_m > 0.0 && tyre.width_m > 0.0) {
            return Err(ExcitationError::Invalid {
                index,
                kind,
                key: "tyre_envelope",
                problem: format!(
                    "the tyre on plate {} has no radius and width for a disc (radius {} m, width {} m)",
                    p.as_str(),
                    tyre.radius_m,
                    tyre.width_m
                ),
            });
        }
        let contact = if flexible { tyre.contact_length_m } else { 0.0 };
        let behind = if p.is_front() { 0.0 } else { wheelbase_m };
        // One step of margin each side for the plates read half a step ahead, and half
        // the contact for the tread's average.
        let margin = spacing + 0.5 * contact;
        let mut from = -speed_m_s * start_s - behind - margin;
        let mut to = speed_m_s * (ctx.duration_s - start_s) - behind + margin + speed_m_s;
        if let Some((a, b)) = profile.support_m() {
            let reach = tyre.radius_m + contact;
            from = from.max(a - reach);
            to = to.min(b + reach);
        }
        if from >= to {
            continue;
        }
        let left = profile.tracks_identical() || p.is_left();
        match groups
            .iter_mut()
            .find(|g| g.left == left && g.radius_m == tyre.radius_m)
        {
            Some(g) => {
                g.from = g.from.min(from);
                g.to = g.to.max(to);
                g.width_m = g.width_m.max(tyre.width_m);
                g.plates.push((p.index(), contact));
            }
            None => groups.push(Group {
                left,
                radius_m: tyre.radius_m,
                width_m: tyre.width_m,
                from,
                to,
                plates: vec![(p.index(), contact)],
            }),
        }
    }
    let mut out: [Option<Arc<EnvelopedTrack>>; 4] = Default::default();
    for g in groups {
        let samples = (g.to - g.from) / spacing;
        if samples > crate::limits::MAX_ENVELOPE_SAMPLES {
            return Err(ExcitationError::Invalid {
                index,
                kind,
                key: "tyre_envelope",
                problem: format!(
                    "enveloping {:.0} m of road every {spacing:.4} m is {samples:.2e} samples, more than a run may keep ({:.0e}); shorten the run or use tyre_envelope = \"point\"",
                    g.to - g.from,
                    crate::limits::MAX_ENVELOPE_SAMPLES
                ),
            });
        }
        let tyre = TyreGeometry {
            radius_m: g.radius_m,
            width_m: g.width_m,
            contact_length_m: 0.0,
        };
        let rigid = Arc::new(EnvelopedTrack::rigid(
            profile, g.left, tyre, g.from, g.to, spacing,
        ));
        let mut averaged: Vec<(f64, Arc<EnvelopedTrack>)> = Vec::new();
        for (k, contact) in g.plates {
            out[k] = Some(if contact > 0.0 {
                match averaged.iter().find(|(c, _)| *c == contact) {
                    Some((_, t)) => t.clone(),
                    None => {
                        let t = Arc::new(rigid.averaged(contact));
                        averaged.push((contact, t.clone()));
                        t
                    }
                }
            } else {
                rigid.clone()
            });
        }
    }
    Ok(out)
}
