//! What a run's summary needs to know of each model beyond its series: the element and
//! tyre groups it reports and their members, the angles it has, what it does not model,
//! what drove it, what the rig did; and the run's summary made from them.

use std::collections::BTreeMap;

use super::RunSummary;
use crate::elements::Motion;
use crate::multibody::{NonlinearEffects, RigRun};
use crate::rig::{LimitExceeded, PlatePeaks, Rig, RigSummary};
use crate::run::output::ModelRun;
use crate::scene::{ModelKind, Scene};
use crate::series::MissingChannel;
use crate::vehicle::{ElementRole, ForceElement, Truck};

/// What the half truck does not represent.
pub const LINEAR_NOT_MODELLED: [&str; 5] = [
    "roll",
    "lateral and longitudinal motion",
    "tyre lift-off (see tyres.NAME.tensile)",
    "bump stops",
    "large rotations",
];

/// What a run was, for its summary.
#[derive(Debug, Clone, Copy)]
pub struct RunContext<'a> {
    /// The scene as run.
    pub scene: &'a Scene,
    /// The truck as built.
    pub truck: &'a Truck,
    /// The rig the 3D truck ran on.
    pub rig: &'a Rig,
    /// The limits the command exceeds (checked before the run).
    pub command_limits: &'a [LimitExceeded],
    /// How the road sources' plate inputs were made.
    pub tyre_envelope: &'a str,
    /// Input that is legal but implausible.
    pub warnings: &'a [String],
}

fn is_tyre_group(truck: &Truck, g: &str) -> bool {
    truck.group(g).all(|e| e.role == ElementRole::Tyre)
}

/// What the half truck reports: its groups, whole.
fn linear_facts(truck: &Truck, input: &'static str) -> ModelFacts {
    ModelFacts {
        model: ModelKind::Linear.as_str().into(),
        angles: vec!["cabin_pitch".to_string(), "chassis_pitch".to_string()],
        elements: truck
            .half_truck_groups()
            .iter()
            .map(|g| (g.to_string(), vec![g.to_string()]))
            .collect(),
        tyres: truck
            .groups()
            .into_iter()
            .filter(|g| is_tyre_group(truck, g))
            .map(|g| (g.to_string(), vec![g.to_string()]))
            .collect(),
        lift_off: None,
        effects: Vec::new(),
        not_modelled: LINEAR_NOT_MODELLED.to_vec(),
        passive_stand_ins: passive_stand_ins(truck),
        input,
        rig: None,
    }
}

/// The elements whose law a linear model takes as its stated passive tangent (a
/// controller's), with the law: `cabin_mount_rear_left (skyhook)`.
fn passive_stand_ins(truck: &Truck) -> Vec<String> {
    truck
        .elements
        .iter()
        .filter(|e| e.law.tangent_is_stand_in())
        .map(|e| format!("{} ({})", e.name, e.law.name()))
        .collect()
}

/// The 3D truck's translational elements by group (a group covers its members, which
/// are reported on their own too), and its tyres the same way.
type Reported = Vec<(String, Vec<String>)>;

fn three_d_groups(truck: &Truck) -> (Reported, Reported) {
    let translational = |e: &&ForceElement| e.law.motion() == Motion::Translation;
    let members = |g: &str| {
        truck
            .group(g)
            .filter(translational)
            .map(|e| e.name.clone())
            .collect::<Vec<_>>()
    };
    let mut elements: Reported = truck
        .groups()
        .iter()
        .map(|g| (g.to_string(), members(g)))
        .filter(|(_, m)| !m.is_empty())
        .collect();
    elements.extend(
        truck
            .elements
            .iter()
            .filter(|e| e.group != e.name && translational(e))
            .map(|e| (e.name.clone(), vec![e.name.clone()])),
    );
    let mut tyres: Reported = truck
        .groups()
        .into_iter()
        .filter(|g| is_tyre_group(truck, g))
        .map(|g| (g.to_string(), members(g)))
        .collect();
    tyres.extend(
        truck
            .elements
            .iter()
            .filter(|e| e.role == ElementRole::Tyre && e.group != e.name)
            .map(|e| (e.name.clone(), vec![e.name.clone()])),
    );
    (elements, tyres)
}

/// What the rig did in a 3D run: each plate's peaks, every limit exceeded (the
/// command's, checked before the run, and the run's).
fn rig_summary(rig: &Rig, command_limits: &[LimitExceeded], r: &RigRun) -> RigSummary {
    RigSummary {
        mode: rig.mode,
        plates: (rig.plates.iter().zip(&r.peaks))
            .map(|(p, &[d, v, a, f])| {
                (
                    rig.plates.name(p),
                    PlatePeaks {
                        max_displacement_m: d,
                        max_velocity_m_s: v,
                        max_acceleration_m_s2: a,
                        max_force_n: f,
                    },
                )
            })
            .collect(),
        limits_exceeded: command_limits
            .iter()
            .chain(&r.limits_exceeded)
            .cloned()
            .collect(),
    }
}

/// What the summary needs to know of a model besides its series.
pub fn model_facts(run: &RunContext<'_>, m: &ModelRun) -> ModelFacts {
    let input = if m.driven_by_achieved {
        "achieved"
    } else {
        "command"
    };
    if m.kind == ModelKind::Linear {
        return linear_facts(run.truck, input);
    }
    let (elements, tyres) = three_d_groups(run.truck);
    let effects = if m.kind == ModelKind::Linearised {
        run.scene.effects.linear_part()
    } else {
        run.scene.effects
    };
    let not_modelled = NonlinearEffects::default()
        .active()
        .into_iter()
        .filter(|e| !effects.active().contains(e))
        .collect();
    let angles = ["cabin_pitch", "chassis_pitch", "cabin_roll", "chassis_roll"]
        .map(String::from)
        .to_vec();
    ModelFacts {
        model: m.kind.as_str().into(),
        angles,
        elements,
        tyres,
        lift_off: m.lift_off.clone(),
        effects: effects.active(),
        not_modelled,
        // The 3D truck runs the controllers; the linearised one takes their stand-ins.
        passive_stand_ins: if m.kind == ModelKind::Linearised {
            passive_stand_ins(run.truck)
        } else {
            Vec::new()
        },
        input,
        rig: m
            .rig
            .as_ref()
            .map(|r| rig_summary(run.rig, run.command_limits, r)),
    }
}

/// The summary of a run's models, with the models side by side.
pub fn summarise(run: &RunContext<'_>, models: &[ModelRun]) -> Result<RunSummary, MissingChannel> {
    let mut summaries = BTreeMap::new();
    for m in models {
        summaries.insert(
            m.kind.as_str().to_string(),
            super::summarise(&m.series, model_facts(run, m))?,
        );
    }
    // The cab's rattle space: the travel of the cabin mounts' groups.
    let truck = run.truck;
    let cab_mounts: Vec<String> = truck
        .groups()
        .into_iter()
        .filter(|g| truck.group(g).all(|e| e.role == ElementRole::CabinMount))
        .map(String::from)
        .collect();
    let comparison = super::comparison::compare(&summaries, &cab_mounts);
    let scene = run.scene;
    Ok(RunSummary {
        scene: scene.path.display().to_string(),
        description: scene.description.clone(),
        preset: scene.variant.preset.clone(),
        scenario: scene.variant.scenario,
        overrides: scene.variant.overrides.iter().map(|o| o.text()).collect(),
        duration_s: scene.duration_s,
        output_rate_hz: scene.output_rate_hz,
        tyre_envelope: run.tyre_envelope.to_string(),
        rig_mode: run.rig.mode.as_str().to_string(),
        models: summaries,
        comparison,
        warnings: run.warnings.to_vec(),
    })
}

/// What a summary needs to know of the model besides its series.
#[derive(Debug, Clone, Default)]
pub struct ModelFacts {
    /// The model's name (for messages).
    pub model: String,
    /// The angles it has (`cabin_pitch`, `cabin_roll`, ...): their channels must be in
    /// its series; the others are reported as not modelled (null).
    pub angles: Vec<String>,
    /// Element summaries to make: a name and the element channels it covers (a group
    /// covers its instances; the summary is the worst of them).
    pub elements: Vec<(String, Vec<String>)>,
    /// Tyre summaries to make, the same way.
    pub tyres: Vec<(String, Vec<String>)>,
    /// Lift-off per tyre, if the model can lift one.
    pub lift_off: Option<BTreeMap<String, crate::multibody::LiftOff>>,
    /// Nonlinear effects on.
    pub effects: Vec<&'static str>,
    /// What the model lacks.
    pub not_modelled: Vec<&'static str>,
    /// The controlled elements it takes as their passive stand-ins.
    pub passive_stand_ins: Vec<String>,
    /// The plate motion that drove it (`command` or `achieved`).
    pub input: &'static str,
    /// What the rig did (multibody only).
    pub rig: Option<crate::rig::RigSummary>,
}
