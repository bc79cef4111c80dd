//! The sources of a scene's excitation, as written: one file per source, each a spec
//! that checks its values and builds what drives the plates ([`SourceSpec`]). A new
//! source is its file and one line in the list of [`sources!`]; a scene names it by its
//! `type`.

use super::envelope::TyreEnvelope;
use super::road::RoadProfile;
use super::{BuildContext, ExcitationError, KMH_TO_M_S, Signal};
use crate::vehicle::{MAX_PLATES, PerPlate, Plates};

/// The plates a source drives, by name (default: every plate of the truck).
#[derive(Debug, Clone, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(transparent)]
pub struct PlateSelection(pub Option<Vec<String>>);

impl PlateSelection {
    /// Every plate.
    pub fn all() -> Self {
        Self::default()
    }

    /// These plates, by name.
    pub fn of(names: &[&str]) -> Self {
        PlateSelection(Some(names.iter().map(|n| n.to_string()).collect()))
    }
}

/// A source built: the plates it drives, what it does, and its shortest feature in time
/// (a bump's duration, a sine's period, s, with what it is), which a step must resolve.
#[derive(Debug, Clone)]
pub struct BuiltSource {
    /// The plates it drives.
    pub plates: PlateSelection,
    /// What it does.
    pub(crate) signal: Signal,
    /// Its shortest feature, s, and what it is.
    pub shortest_feature: Option<(f64, String)>,
}

/// A source as written in a scene.
pub trait SourceSpec {
    /// Its `type` as written.
    fn kind(&self) -> &'static str;
    /// Whether it is a road driven over (not a rig signal or a replay).
    fn is_road(&self) -> bool {
        false
    }
    /// The envelope a road source asks for itself.
    fn tyre_envelope(&self) -> Option<TyreEnvelope> {
        None
    }
    /// Sets the envelope a road source asks for (no effect on other sources).
    fn set_tyre_envelope(&mut self, _envelope: Option<TyreEnvelope>) {}
    /// The file it reads, relative to the scene (a replay's).
    fn file(&self) -> Option<&std::path::Path> {
        None
    }
    /// Checks its values and builds it (`check` names the source in messages).
    fn build(&self, check: &Check, ctx: BuildContext<'_>) -> Result<BuiltSource, ExcitationError>;
}

/// The checks of a source's values, naming the source (its place in the scene and its
/// type) and the key in messages.
#[derive(Debug, Clone, Copy)]
pub struct Check {
    /// 1-based place of the source in the scene.
    pub index: usize,
    /// Its type.
    pub kind: &'static str,
}

impl Check {
    /// A refusal of `key`.
    pub fn bad(&self, key: &'static str, problem: String) -> ExcitationError {
        ExcitationError::Invalid {
            index: self.index,
            kind: self.kind,
            key,
            problem,
        }
    }

    /// A finite number.
    pub fn finite(&self, key: &'static str, v: f64) -> Result<f64, ExcitationError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.bad(key, format!("{v} is not a finite number")))
        }
    }

    /// A positive, finite number.
    pub fn positive(&self, key: &'static str, v: f64) -> Result<f64, ExcitationError> {
        self.finite(key, v)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.bad(key, format!("{v} must be positive")))
        }
    }

    /// A finite number, zero or more.
    pub fn non_negative(&self, key: &'static str, v: f64) -> Result<f64, ExcitationError> {
        self.finite(key, v)?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(self.bad(key, format!("{v} must not be negative")))
        }
    }

    /// At least one plate, each once.
    pub fn plates(&self, p: &PlateSelection) -> Result<PlateSelection, ExcitationError> {
        let Some(names) = &p.0 else {
            return Ok(p.clone());
        };
        if names.is_empty() {
            return Err(self.bad("plates", "select at least one plate".into()));
        }
        if let Some((i, twice)) = names
            .iter()
            .enumerate()
            .find(|(i, q)| names[..*i].contains(q))
        {
            return Err(self.bad(
                "plates",
                format!(
                    "'{twice}' is listed twice (at {} and {}): a source drives each plate once",
                    names.iter().position(|q| q == twice).unwrap_or(0) + 1,
                    i + 1
                ),
            ));
        }
        Ok(p.clone())
    }

    /// The selection as a mask over the truck's plates; a name that is not one of its
    /// plates is refused, naming those it has.
    pub fn mask(
        &self,
        p: &PlateSelection,
        plates: &Plates,
    ) -> Result<PerPlate<bool>, ExcitationError> {
        let mut mask = [false; MAX_PLATES];
        match &p.0 {
            None => plates.iter().for_each(|q| mask[q.index()] = true),
            Some(names) => {
                for q in plates.parse(names).map_err(|e| self.bad("plates", e))? {
                    mask[q.index()] = true;
                }
            }
        }
        Ok(mask)
    }

    /// An amplitude taper that ends within the run: one that ends after it (from
    /// `start_s`, over `taper_s`) would leave the signal short of its amplitude for the
    /// whole run (`what` says where the taper's length comes from).
    pub fn taper_within_run(
        &self,
        start_s: f64,
        taper_s: f64,
        what: &str,
        ctx: &BuildContext<'_>,
    ) -> Result<(), ExcitationError> {
        // A source that starts after the run has its own warning.
        if start_s < ctx.duration_s && start_s + taper_s > ctx.duration_s {
            return Err(self.bad(
                "taper_s",
                format!(
                    "{what} {taper_s} s from start_s = {start_s} s ends after the run's {} s: the signal would never reach its amplitude",
                    ctx.duration_s
                ),
            ));
        }
        Ok(())
    }

    /// A road profile driven over at `speed_kmh`, the front plates meeting it at
    /// `start_s`, the rear ones a wheelbase later.
    pub(crate) fn road(
        &self,
        profile: RoadProfile,
        speed_kmh: f64,
        start_s: f64,
        ctx: &BuildContext<'_>,
    ) -> Result<Signal, ExcitationError> {
        Ok(Signal::Road {
            profile,
            speed_m_s: self.positive("speed_kmh", speed_kmh)? * KMH_TO_M_S,
            start_s: self.non_negative("start_s", start_s)?,
            behind_m: super::behind_per_plate(ctx.axles_behind_m),
            envelope: None,
        })
    }
}

/// The road sources' common keys: a driving speed, a start, an envelope, the plates.
macro_rules! road_source {
    ($spec:ident, $kind:literal) => {
        impl super::SourceSpec for $spec {
            fn kind(&self) -> &'static str {
                $kind
            }
            fn is_road(&self) -> bool {
                true
            }
            fn tyre_envelope(&self) -> Option<super::TyreEnvelope> {
                self.tyre_envelope
            }
            fn set_tyre_envelope(&mut self, envelope: Option<super::TyreEnvelope>) {
                self.tyre_envelope = envelope;
            }
            fn build(
                &self,
                check: &super::Check,
                ctx: super::BuildContext<'_>,
            ) -> Result<super::BuiltSource, super::ExcitationError> {
                self.build_road(check, &ctx)
            }
        }
    };
}

/// The list of sources: each `Variant(module::Spec) = "type"` is a source of its own file,
/// and the scene's `type = "..."` names it. Makes [`ExcitationSpec`] (the scene's source,
/// read by its `type`) and its [`SourceSpec`].
macro_rules! sources {
    ($($(#[$doc:meta])* $variant:ident($module:ident::$spec:ident) = $kind:literal,)*) => {
        $(mod $module;)*
        $(pub use $module::$spec;)*

        /// One source of a scene's excitation, by its `type`.
        #[derive(Debug, Clone, PartialEq, serde::Deserialize)]
        #[serde(tag = "type")]
        pub enum ExcitationSpec {
            $($(#[$doc])* #[serde(rename = $kind)] $variant($spec),)*
        }

        impl ExcitationSpec {
            /// The source.
            pub fn source(&self) -> &dyn SourceSpec {
                match self {
                    $(ExcitationSpec::$variant(s) => s,)*
                }
            }

            /// The source, to change.
            pub fn source_mut(&mut self) -> &mut dyn SourceSpec {
                match self {
                    $(ExcitationSpec::$variant(s) => s,)*
                }
            }
        }

        /// Every source's `type`, as a scene writes it.
        pub const KINDS: &[&str] = &[$($kind),*];
    };
}

pub use replay_file::ReplayFormat;

sources! {
    /// Cosine bump (eq. 8).
    Bump(bump::BumpSpec) = "bump",
    /// Cosine pothole.
    Pothole(pothole::PotholeSpec) = "pothole",
    /// Cleat (eq. 7).
    Cleat(cleat::CleatSpec) = "cleat",
    /// Sinusoidal road (eqs. 9-10).
    RoadSine(road_sine::RoadSineSpec) = "road_sine",
    /// ISO 8608 random road.
    Iso8608(iso8608_road::Iso8608Spec) = "iso8608",
    /// Sine on the plates.
    Sine(sine::SineSpec) = "sine",
    /// Swept sine on the plates.
    Sweep(sweep::SweepSpec) = "sweep",
    /// Periodic multisine on the plates.
    Multisine(multisine::MultisineSpec) = "multisine",
    /// Replay of plate motions from a CSV or an RPC III file.
    Replay(replay_file::ReplaySpec) = "replay",
}

impl ExcitationSpec {
    /// The source's type as written.
    pub fn kind(&self) -> &'static str {
        self.source().kind()
    }

    /// Whether the source is a road driven over.
    pub fn is_road(&self) -> bool {
        self.source().is_road()
    }

    /// The envelope a road source asks for itself.
    pub fn tyre_envelope(&self) -> Option<TyreEnvelope> {
        self.source().tyre_envelope()
    }

    /// Sets the envelope a road source asks for (no effect on other sources).
    pub fn set_tyre_envelope(&mut self, envelope: Option<TyreEnvelope>) {
        self.source_mut().set_tyre_envelope(envelope);
    }

    /// Builds the source, the `index`-th of its scene (from 1).
    pub fn build(
        &self,
        index: usize,
        ctx: BuildContext<'_>,
    ) -> Result<BuiltSource, ExcitationError> {
        let check = Check {
            index,
            kind: self.kind(),
        };
        self.source().build(&check, ctx)
    }
}
