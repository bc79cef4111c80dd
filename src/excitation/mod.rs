//! Road and rig excitation: a channel per plate (two per axle: front_left, front_right,
//! rear_left, rear_right for a two-axle truck), each a displacement and a velocity at any
//! time. The excitation is a pure signal source (like a rig driver) and knows nothing of
//! the truck but its plates and its axles' distances behind the front axle, which delay a
//! road event from the front plates to each axle's.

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

use crate::vehicle::{MAX_PLATES, PerPlate, Plate, Plates};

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
    /// `start_s`, each axle's plates their distance behind the front axle later
    /// (`behind_m`, per plate). With a disc envelope, each plate follows its tyre's
    /// enveloped track instead of the road under the contact point.
    Road {
        profile: RoadProfile,
        speed_m_s: f64,
        start_s: f64,
        behind_m: PerPlate<f64>,
        envelope: Option<PerPlate<Option<Arc<EnvelopedTrack>>>>,
    },
    /// A rig signal in time, the same on every selected plate.
    Time(TimeSignal),
    /// Measured or prepared plate motions.
    Replay(Replay),
}

#[derive(Debug, Clone)]
struct Source {
    plates: PerPlate<bool>,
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
    /// The plates (their names, in the rig's order).
    pub plates: Plates,
    /// Sample interval, s.
    pub step_s: f64,
    /// Displacement of each plate per sample, m (the entries past the plates unused).
    pub displacement_m: Vec<PerPlate<f64>>,
    /// Velocity of each plate per sample, m/s.
    pub velocity_m_s: Vec<PerPlate<f64>>,
}

/// What building an excitation needs to know of the run.
#[derive(Debug, Clone, Copy)]
pub struct BuildContext<'a> {
    /// The truck's plates.
    pub plates: &'a Plates,
    /// Each axle's distance behind the front axle, m, front first (`[0, wheelbase]` for
    /// a two-axle truck).
    pub axles_behind_m: &'a [f64],
    /// Duration of the run, s (random roads are generated this long).
    pub duration_s: f64,
    /// Folder that relative file names (replay CSV) are taken from.
    pub base_dir: &'a Path,
    /// The tyre on each plate, in the rig's order (for a disc envelope).
    pub tyres: PerPlate<TyreGeometry>,
    /// The envelope of road sources that do not name their own.
    pub tyre_envelope: TyreEnvelope,
}

impl<'a> BuildContext<'a> {
    /// A context with the thesis truck's tyres and point contact, for a truck of
    /// `plates` whose axles ride `axles_behind_m` behind the front one.
    pub fn new(
        plates: &'a Plates,
        axles_behind_m: &'a [f64],
        duration_s: f64,
        base_dir: &'a Path,
    ) -> Self {
        BuildContext {
            plates,
            axles_behind_m,
            duration_s,
            base_dir,
            tyres: [TyreGeometry::default(); MAX_PLATES],
            tyre_envelope: TyreEnvelope::Point,
        }
    }

    /// The longest distance an axle rides behind the front one, m (the last axle's).
    pub fn longest_behind_m(&self) -> f64 {
        self.axles_behind_m.iter().copied().fold(0.0, f64::max)
    }
}

/// Each plate's distance behind the front axle (its axle's), m.
pub fn behind_per_plate(axles_behind_m: &[f64]) -> PerPlate<f64> {
    let mut out = [0.0; MAX_PLATES];
    for (k, b) in out.iter_mut().enumerate() {
        *b = axles_behind_m
            .get(Plate::at(k).axle())
            .copied()
            .unwrap_or(0.0);
    }
    out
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
            let mask = Check {
                index: i + 1,
                kind: s.kind(),
            }
            .mask(&plates, ctx.plates)?;
            if let Signal::Road {
                profile,
                speed_m_s,
                start_s,
                behind_m,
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
                        behind_m,
                        mask,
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
            ex.sources.push(Source {
                plates: mask,
                signal,
            });
            if let Some((t, what)) = feature
                && ex.shortest_feature_s.as_ref().is_none_or(|(t0, _)| t < *t0)
            {
                ex.shortest_feature_s = Some((t, what));
            }
        }
        Ok(ex)
    }

    fn push(&mut self, plates: &[Plate], signal: Signal) {
        let mut mask = [false; MAX_PLATES];
        for p in plates {
            mask[p.index()] = true;
        }
        self.sources.push(Source {
            plates: mask,
            signal,
        });
    }

    /// The thesis bump (Section 4.3.1, Table 5.2; `scenes/bump-10kmh.toml`): a cosine
    /// bump 0.1 m high and 0.5 m long driven over at 10 km/h on a two-axle truck's four
    /// plates, the front plates meeting it at 0.5 s, the rear ones a wheelbase later.
    pub fn thesis_bump(wheelbase_m: f64) -> Self {
        Excitation::road(
            RoadProfile::Bump {
                height_m: 0.1,
                length_m: 0.5,
            },
            10.0 * KMH_TO_M_S,
            0.5,
            &[0.0, wheelbase_m],
            &Plates::default().iter().collect::<Vec<_>>(),
        )
    }

    /// A single road profile driven over at `speed_m_s` on `plates`, each axle's plates
    /// `axles_behind_m` behind the front ones.
    pub fn road(
        profile: RoadProfile,
        speed_m_s: f64,
        start_s: f64,
        axles_behind_m: &[f64],
        plates: &[Plate],
    ) -> Self {
        let mut ex = Excitation::default();
        ex.push(
            plates,
            Signal::Road {
                profile,
                speed_m_s,
                start_s,
                behind_m: behind_per_plate(axles_behind_m),
                envelope: None,
            },
        );
        ex.envelopes.push(TyreEnvelope::Point);
        ex
    }

    /// Plate displacements of `plates` sampled every `step_s` (a drive), replayed by
    /// linear interpolation; `name` says where they come from in messages.
    pub fn from_samples(
        plates: &Plates,
        step_s: f64,
        displacement_m: Vec<PerPlate<f64>>,
        name: &str,
    ) -> Self {
        let mut ex = Excitation::default();
        let time_s = (0..displacement_m.len())
            .map(|i| i as f64 * step_s)
            .collect();
        ex.push(
            &plates.iter().collect::<Vec<_>>(),
            Signal::Replay(Replay {
                path: std::path::PathBuf::from(name),
                time_s,
                displacement_m,
            }),
        );
        ex
    }

    /// A single time signal on `plates`.
    pub fn signal(signal: TimeSignal, plates: &[Plate]) -> Self {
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

    /// The motion of each plate at `t_s`, in the rig's order (the entries past the
    /// truck's plates still).
    pub fn plates_at(&self, t_s: f64) -> PerPlate<PlateMotion> {
        let mut out = [PlateMotion::default(); MAX_PLATES];
        for src in &self.sources {
            match &src.signal {
                Signal::Road {
                    profile,
                    speed_m_s,
                    start_s,
                    behind_m,
                    envelope,
                } => {
                    for p in (0..MAX_PLATES).map(Plate::at) {
                        if !src.plates[p.index()] {
                            continue;
                        }
                        let behind = behind_m[p.index()];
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
                    for (o, on) in out.iter_mut().zip(&src.plates) {
                        if *on {
                            *o += m;
                        }
                    }
                }
                Signal::Replay(r) => {
                    let m = r.at(t_s);
                    for ((o, on), mk) in out.iter_mut().zip(&src.plates).zip(m) {
                        if *on {
                            *o += mk;
                        }
                    }
                }
            }
        }
        out
    }

    /// Samples the plates at `t = i * step_s`, `i = 0..n`.
    pub fn sample(&self, plates: &Plates, step_s: f64, n: usize) -> PlateSamples {
        let mut d = Vec::with_capacity(n);
        let mut v = Vec::with_capacity(n);
        for i in 0..n {
            let m = self.plates_at(i as f64 * step_s);
            d.push(m.map(|p| p.displacement_m));
            v.push(m.map(|p| p.velocity_m_s));
        }
        PlateSamples {
            plates: plates.clone(),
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
    behind_m: &PerPlate<f64>,
    plates: PerPlate<bool>,
    ctx: BuildContext<'_>,
) -> Result<PerPlate<Option<Arc<EnvelopedTrack>>>, ExcitationError> {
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
    for p in ctx.plates.iter() {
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
                    ctx.plates.name(p),
                    tyre.radius_m,
                    tyre.width_m
                ),
            });
        }
        let contact = if flexible { tyre.contact_length_m } else { 0.0 };
        let behind = behind_m[p.index()];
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
    let mut out: PerPlate<Option<Arc<EnvelopedTrack>>> = Default::default();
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
