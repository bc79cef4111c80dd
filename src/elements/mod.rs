//! Force laws: one file per law, each stating its equation, and for a state (deflection
//! and rate in the element's axes, with the element's static preload) its force, its
//! stored energy, and its tangent stiffness and damping at the design geometry (what the
//! 7-DOF derivation and the 3D linearisation use, so that both are linearisations of the
//! simulated truck).
//!
//! An element's axes are its parent's at the attachment, with z along the element's
//! extension (positive when the attachment points part): `x` fore-aft, `y` lateral, `z`
//! extension, m. Forces act on the child along these axes (`z` positive pushes the points
//! apart), N. A torsion law acts about `x` (twist, rad; torque, N m).
//!
//! A truck file names each element's `law` and gives its parameters beside it. Each law
//! declares itself once (`declare.rs`: its parameters, with meaning, unit, default and
//! place, and the roles it may take); a new law is one file here and one line in
//! [`LAWS`].

mod declare;
mod preload;
pub mod semi_active;
mod step_mean;
mod stop;

use std::fmt;

use nalgebra::{Matrix3, Vector3};

pub use air_spring::ATMOSPHERE_PA;
pub use declare::{
    Declared, LawEntry, LawError, Parameter, ParameterInfo, Parametrised, RoleUse, describe, entry,
    markdown_table,
};
pub use fmu::{Controller, ControllerInput, FORCE_OUTPUT, FmuBinding};
pub use friction::friction_after;
pub use preload::{PreloadGeometry, preload_geometric_forces};
pub use stop::ProgressiveStop;

use crate::kinds::ElementRole;

/// The list of laws: each `module::Law` is a law of its own file, declared there
/// ([`Declared`]); makes the module, its public law and [`LAWS`].
macro_rules! laws {
    ($($module:ident::$law:ident,)*) => {
        $(mod $module;)*
        $(pub use $module::$law;)*

        /// Every law, in the order a truck file's messages list them.
        pub const LAWS: &[LawEntry] = &[$(entry::<$law>(),)*];
    };
}

laws! {
    spring_damper::SpringDamper,
    tyre::Tyre,
    torsion_bar::TorsionBar,
    damper::Damper,
    air_spring::AirSpring,
    leaf_spring::LeafSpring,
    friction::Friction,
    end_stop::EndStop,
    bump_rubber::BumpRubber,
    skyhook::Skyhook,
    groundhook::Groundhook,
    fmu::FmuLaw,
}

/// The laws an element of `role` may have, by name.
pub fn laws_for(role: ElementRole) -> Vec<&'static str> {
    LAWS.iter()
        .filter(|l| l.roles.iter().any(|r| r.role == role))
        .map(|l| l.name)
        .collect()
}

/// Every key law `law` takes (its numbers and its other parameters).
pub fn parameter_names(law: &str) -> Vec<&'static str> {
    LAWS.iter()
        .find(|l| l.name == law)
        .map(|l| {
            (l.parameters)()
                .iter()
                .map(|p| p.name)
                .chain(l.other.iter().map(|o| o.0))
                .collect()
        })
        .unwrap_or_default()
}

/// The parameters of law `law` that name a file (given relative to the truck file).
pub fn file_parameters(law: &str) -> &'static [&'static str] {
    LAWS.iter().find(|l| l.name == law).map_or(&[], |l| l.files)
}

/// The parameters an element of `role` with law `law` must give (it carries its load
/// through them: a missing one is an error, not a default).
pub fn required_for(law: &str, role: ElementRole) -> &'static [&'static str] {
    LAWS.iter()
        .find(|l| l.name == law)
        .and_then(|l| l.roles.iter().find(|r| r.role == role))
        .map_or(&[], |r| r.requires)
}

/// What a law acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// Translation of the child's attachment point relative to the parent (3 axes).
    Translation,
    /// Rotation of the child relative to the parent about the parent's x axis.
    Torsion,
}

/// The state of an element at one instant, in its own axes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LawInput {
    /// Deflection from the design geometry: `x`, `y`, extension (m); twist in `x` (rad).
    pub deflection: Vector3<f64>,
    /// Its rate, m/s (rad/s): the child's attachment's velocity less the parent's.
    pub rate: Vector3<f64>,
    /// The absolute velocity of the child's attachment point (the sprung side: the cab
    /// over the chassis, the seat over the cab), in the element's axes, m/s: what a
    /// skyhook reads (a translational element's; zero for a torsion law).
    pub child_velocity: Vector3<f64>,
    /// The absolute velocity of the parent's attachment point, element axes, m/s: what a
    /// groundhook reads.
    pub parent_velocity: Vector3<f64>,
    /// The physics step this force is applied over, s: symplectic Euler's velocity update
    /// at this instant stands for the impulse over the step centred on it. A law whose
    /// force has a kink or a jump (a stop met, a tyre landing) gives the mean over that
    /// step where it crosses one (`ProgressiveStop::force_over_step_n`,
    /// `Tyre`'s contact). Zero: the force at this instant (statics, linearisation).
    pub step_s: f64,
}

/// What a law gives for a state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LawOutput {
    /// Force on the child in the element's axes, preload included, N (torque, N m).
    pub force: Vector3<f64>,
    /// Stored (elastic) energy relative to the design geometry, the preload's part
    /// included (`-P . d + ...`), J. Its negative gradient is the conservative part of the
    /// force; the rest is dissipated.
    pub stored_energy_j: f64,
    /// Whether the element carries load: false for a tyre off its plate.
    pub engaged: bool,
}

/// Tangent stiffness and damping at the design geometry, at rest, in the element's axes:
/// `dF = -K dd - C dv`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangent {
    /// N/m (N m/rad).
    pub stiffness: Matrix3<f64>,
    /// N s/m (N m s/rad).
    pub damping: Matrix3<f64>,
}

/// Which of a law's nonlinearities the model keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LawOptions {
    /// A tyre pushes but cannot pull (off: a bilateral spring).
    pub one_sided: bool,
    /// Bump stops act beyond their travel (off: none).
    pub stops: bool,
}

impl Default for LawOptions {
    fn default() -> Self {
        LawOptions {
            one_sided: true,
            stops: true,
        }
    }
}

/// One parameter of a law: its name in the truck file, its value, what it is, its unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    /// Name (`k`, `c_lateral`, ...).
    pub name: &'static str,
    /// Value in its unit.
    pub value: f64,
    /// What it is.
    pub meaning: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// A note on its value.
    pub note: &'static str,
}

impl Field {
    /// What it is with its unit and note: `vertical rate, N/m`.
    pub fn described(&self) -> String {
        ParameterInfo {
            name: self.name,
            meaning: self.meaning,
            unit: self.unit,
            note: self.note,
            default: None,
        }
        .described()
    }
}

/// A force law. Immutable: a law with an internal state (friction) keeps it in the slice
/// the simulation owns for it (`state_len` values). Its name and parameters come from its
/// declaration ([`Declared`]); this trait is its physics.
pub trait ForceLaw: fmt::Debug + Send + Sync + CloneLaw + Parametrised {
    /// What it acts on (a translation, unless it is a torsion law).
    fn motion(&self) -> Motion {
        Motion::Translation
    }
    /// Force, stored energy and engagement at a state, with the element's static preload
    /// (force on the child at the design geometry, element axes).
    fn evaluate(
        &self,
        x: &LawInput,
        preload: &Vector3<f64>,
        options: &LawOptions,
        state: &mut [f64],
    ) -> LawOutput;
    /// Tangent stiffness and damping at the design geometry, at rest (where the truck is
    /// in static equilibrium), carrying `preload`.
    fn tangent(&self, preload: &Vector3<f64>) -> Tangent;
    /// Travel from the design position to a bump stop along the extension, each way, m.
    fn travel_m(&self) -> Option<f64> {
        None
    }
    /// The bump stop along the extension, if the law has one that acts (its travel, its
    /// initial rate and progression): what the step's stability is judged by.
    fn stop(&self) -> Option<ProgressiveStop> {
        None
    }
    /// Whether it can carry a static load (a spring can; a damper cannot, so a group of
    /// dampers alone is no load path).
    fn carries_load(&self) -> bool {
        true
    }
    /// Whether the law is linear apart from its stops and a tyre's lift-off (which are
    /// effects of their own): its force is then exactly its tangent's. A law with
    /// friction, a gas law or a damper's asymmetric or digressive curve is not; with the
    /// 3D truck's `nonlinear_laws` off it acts as its tangent.
    fn is_linear(&self) -> bool {
        true
    }
    /// Values of internal state the law needs per element.
    fn state_len(&self) -> usize {
        0
    }
    /// Whether its tangent is a passive stand-in the law states (`tangent_c` of a
    /// controlled damper) rather than its linearisation: the linear models are then a
    /// passive reference, and say so.
    fn tangent_is_stand_in(&self) -> bool {
        false
    }
    /// The files it reads (an FMU), for the list of a description's files.
    fn files(&self) -> Vec<std::path::PathBuf> {
        Vec::new()
    }
    /// The co-simulation slave whose output is part of its force (an `fmu` element): the
    /// simulation instantiates it and steps it each communication step, holding its force
    /// in the law's state.
    fn controller(&self) -> Option<fmu::Controller<'_>> {
        None
    }
}

/// A boxed copy of a law (every law that is `Clone` has it).
pub trait CloneLaw {
    /// A copy.
    fn clone_box(&self) -> Box<dyn ForceLaw>;
}

impl<T: ForceLaw + Clone + 'static> CloneLaw for T {
    fn clone_box(&self) -> Box<dyn ForceLaw> {
        Box::new(self.clone())
    }
}

/// A force law of an element (a boxed [`ForceLaw`] that can be cloned and compared).
#[derive(Debug)]
pub struct Law(Box<dyn ForceLaw>);

impl Clone for Law {
    fn clone(&self) -> Self {
        Law(self.0.clone_box())
    }
}

impl PartialEq for Law {
    fn eq(&self, other: &Self) -> bool {
        self.0.name() == other.0.name() && self.0.fields() == other.0.fields()
    }
}

impl std::ops::Deref for Law {
    type Target = dyn ForceLaw;
    fn deref(&self) -> &Self::Target {
        &*self.0
    }
}

impl std::ops::DerefMut for Law {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut *self.0
    }
}

impl Law {
    /// Wraps a law.
    pub fn new(law: impl ForceLaw + 'static) -> Self {
        Law(Box::new(law))
    }

    /// The law of a name with its parameters from a truck file's element; an unknown law,
    /// an unknown, missing or bad parameter is refused with what is allowed.
    pub fn parse(name: &str, table: &toml::Table) -> Result<Self, LawError> {
        let Some(entry) = LAWS.iter().find(|l| l.name == name) else {
            return Err(LawError::UnknownLaw {
                name: name.to_string(),
                known: LAWS.iter().map(|l| l.name).collect::<Vec<_>>().join(", "),
            });
        };
        (entry.parse)(table)
    }

    /// The value of a parameter.
    pub fn get(&self, field: &str) -> Option<f64> {
        self.fields()
            .into_iter()
            .find(|f| f.name == field)
            .map(|f| f.value)
    }

    /// The vertical (extension) tangent rate and damping at the design geometry with
    /// preload `p` along the extension: what the half truck's k and c are, N/m and N s/m.
    pub fn vertical_tangent(&self, p: f64) -> (f64, f64) {
        let t = self.tangent(&Vector3::new(0.0, 0.0, p));
        (t.stiffness[(2, 2)], t.damping[(2, 2)])
    }
}

/// A diagonal matrix of three values.
pub(crate) fn diagonal(v: [f64; 3]) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::from(v))
}
