//! `truckride sweep`: a grid over the cabin-mount rate and damping, with constraints and
//! the optimum under them (`--k`, `--c`); or a study over any parameters (`--param`),
//! by grid or sampled design, with any objective and constraints, whole or as a shard.

use std::path::PathBuf;

use anyhow::Result;
use clap::{Args, ValueEnum};
use truckride::excitation::TrackCoherence;
use truckride::study::GridAxis;
use truckride::study::sweep::{
    self, Constraints, IsoRoad, Mounts, Road, SweepModel, SweepResult, SweepSpec,
};

use super::{StudyOutputArgs, TruckArgs};

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ModelArg {
    Linear,
    Multibody,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum MountsArg {
    Both,
    Front,
    Rear,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum RoadArg {
    /// The scene's own excitation (default scene: the thesis bump).
    Scene,
    /// An ISO 8608 road (--class, --speed-kmh).
    Iso8608,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum TracksArg {
    Independent,
    Identical,
}

/// The model that evaluates a study's designs and the road it runs on.
#[derive(Debug, Clone, Args)]
pub struct ModelRoadArgs {
    /// Model that evaluates each design.
    #[arg(long, value_enum, default_value = "linear")]
    pub model: ModelArg,
    /// Road: the scene's excitation, or an ISO 8608 class at a speed (the linear model
    /// then works exactly in the frequency domain).
    #[arg(long, value_enum, default_value = "scene")]
    pub road: RoadArg,
    /// ISO 8608 class, A to H.
    #[arg(long, default_value = "C")]
    pub class: String,
    /// ISO 8608 road: driving speed, km/h.
    #[arg(long, default_value_t = 60.0)]
    pub speed_kmh: f64,
    /// ISO 8608 road: left and right tracks.
    #[arg(long, value_enum, default_value = "independent")]
    pub tracks: TracksArg,
    /// Seed of the ISO 8608 road's realisation run in time, and of a sampled design
    /// (--design lhs|sobol).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// ISO 8608 road: length of a run in time, s [default: 600 for the linear
    /// cross-check, 60 for multibody designs].
    #[arg(long, value_name = "S")]
    pub duration_s: Option<f64>,
}

impl ModelRoadArgs {
    /// The model.
    pub fn model(&self) -> SweepModel {
        match self.model {
            ModelArg::Linear => SweepModel::Linear,
            ModelArg::Multibody => SweepModel::Multibody,
        }
    }
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Scene file: truck, step, rate, and the road for --road scene [default: the thesis
    /// bump, scenes/bump-10kmh.toml].
    pub(super) scene: Option<PathBuf>,
    /// Cabin-mount rate per mount, N/m: FROM:TO:N (the cab-mount shorthand; with --c).
    #[arg(
        long,
        value_name = "FROM:TO:N",
        required_unless_present = "param",
        requires = "c",
        conflicts_with = "param"
    )]
    pub(super) k: Option<String>,
    /// Cabin-mount damping per mount, N s/m: FROM:TO:N.
    #[arg(
        long,
        value_name = "FROM:TO:N",
        requires = "k",
        conflicts_with = "param"
    )]
    pub(super) c: Option<String>,
    #[command(flatten)]
    pub(super) study: super::study::StudyArgs,
    /// Which mounts the grid sets: both alike, or the front or rear ones on their own.
    #[arg(long, value_enum, default_value = "both")]
    pub(super) mounts: MountsArg,
    #[command(flatten)]
    pub(super) model_road: ModelRoadArgs,
    /// Largest cabin-mount travel allowed, m [default: the mounts' travel to their bump
    /// stops].
    #[arg(long, value_name = "M")]
    pub(super) max_travel_m: Option<f64>,
    /// Lowest seat damped natural frequency allowed, Hz (Section 4.2: about 1 Hz
    /// against motion sickness).
    #[arg(long, default_value_t = 1.0, value_name = "HZ")]
    pub(super) min_seat_hz: f64,
    /// ISO 8608 road, linear model: skip the run in time that cross-checks the
    /// frequency-domain optimum.
    #[arg(long)]
    pub(super) no_cross_check: bool,
    #[command(flatten)]
    pub(super) truck: TruckArgs,
    #[command(flatten)]
    pub(super) out: StudyOutputArgs,
}

pub fn run(a: SweepArgs) -> Result<()> {
    let (scene, description) = a.truck.scene(a.scene.as_ref())?;
    let model = a.model_road.model();
    let road = road(&a.model_road)?;
    let (Some(k), Some(c)) = (&a.k, &a.c) else {
        return super::study::sweep(
            &a.study,
            &a.out,
            scene,
            description,
            model,
            road,
            a.model_road.seed,
        );
    };
    if a.study.any_given() {
        anyhow::bail!(
            "--shard, --part-out, --design, --samples, --objective and --constraint are for studies over --param; \
             the cab-mount grid is --param cabin_mount_front.k,cabin_mount_rear.k=FROM:TO:N --param cabin_mount_front.c,cabin_mount_rear.c=FROM:TO:N"
        );
    }
    let k = GridAxis::parse(k, "--k")?;
    let c = GridAxis::parse(c, "--c")?;
    let truck = scene.truck(&description)?;
    let mut constraints = Constraints::for_truck(&truck);
    if let Some(t) = a.max_travel_m {
        constraints.max_travel_m = t;
    }
    constraints.min_seat_hz = a.min_seat_hz;
    let spec = SweepSpec {
        k,
        c,
        mounts: match a.mounts {
            MountsArg::Both => Mounts::Both,
            MountsArg::Front => Mounts::Front,
            MountsArg::Rear => Mounts::Rear,
        },
        model,
        road,
        constraints: Some(constraints),
        cross_check: !a.no_cross_check,
    };
    super::warn(description.warnings());
    let mut set = truckride::output::OutputSet::new();
    super::register_inputs(&mut set, &description, Some(&scene));
    a.out.declare(&mut set)?;
    let result = sweep::run(&scene, &description, &spec)?;
    a.out.finish(
        set,
        serde_json::to_value(&result)?,
        || sweep::csv(&result),
        |d| sweep::plot(&result, &scene, &description, d),
        || text(&result),
    )
}

/// The road of `--road`, with the ISO road's options.
pub(super) fn road(a: &ModelRoadArgs) -> Result<Road> {
    let model = a.model();
    Ok(match a.road {
        RoadArg::Scene => Road::Scene,
        RoadArg::Iso8608 => Road::Iso8608(IsoRoad::for_study(
            &a.class,
            a.speed_kmh,
            match a.tracks {
                TracksArg::Independent => TrackCoherence::Independent,
                TracksArg::Identical => TrackCoherence::Identical,
            },
            a.seed,
            a.duration_s,
            model,
            "--duration-s",
        )?),
    })
}

fn text(r: &SweepResult) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let model = match r.model {
        SweepModel::Linear => "linear half truck",
        SweepModel::Multibody => "multibody truck",
    };
    let _ = writeln!(
        s,
        "Sweep of the cabin mounts ({}): {} rates x {} dampings, {model}, {}, {}",
        match r.mounts {
            Mounts::Both => "front and rear alike",
            Mounts::Front => "front only",
            Mounts::Rear => "rear only",
        },
        r.k_values.len(),
        r.c_values.len(),
        r.method.replace('_', " "),
        r.road
    );
    let _ = writeln!(
        s,
        "constraints: cabin-mount travel <= {:.1} mm, seat damped frequency >= {:.2} Hz",
        r.constraints.max_travel_m * 1e3,
        r.constraints.min_seat_hz
    );
    let feasible = r.grid.iter().filter(|p| p.feasible).count();
    let _ = writeln!(s, "feasible designs: {feasible} of {}", r.grid.len());
    let opt = |v: Option<f64>, scale: f64, p: usize| {
        v.map_or("-".to_string(), |v| format!("{:.p$}", v * scale))
    };
    let _ = writeln!(
        s,
        "base design: k5 {:.0} N/m, c5 {:.0} N s/m, k6 {:.0} N/m, c6 {:.0} N s/m: a_w {} m/s^2",
        r.base.k5,
        r.base.c5,
        r.base.k6,
        r.base.c6,
        opt(r.base.a_w_m_s2, 1.0, 4)
    );
    for (name, o) in [
        ("optimum", &r.optimum),
        ("unconstrained optimum", &r.unconstrained_optimum),
    ] {
        if let Some(o) = o {
            let _ = writeln!(
                s,
                "{name}: k {:.0} N/m, c {:.0} N s/m: a_w {:.4} m/s^2 ({}% against the base), travel {} mm, seat damped frequency {}{}",
                o.k,
                o.c,
                o.a_w_m_s2,
                opt(o.a_w_change_percent, 1.0, 1),
                opt(o.max_travel_m, 1e3, 1),
                o.seat_damped_hz.map_or(
                    "none (no lightly damped seat mode)".to_string(),
                    |h| format!("{h:.3} Hz")
                ),
                match (o.feasible, name) {
                    (true, _) => "",
                    (false, "optimum") =>
                        " (violates the constraints: no design of the grid meets them)",
                    (false, _) => " (violates the constraints)",
                }
            );
        }
    }
    if let Some(x) = &r.cross_check {
        let _ = writeln!(
            s,
            "cross-check at the optimum: frequency domain a_w {:.4} m/s^2, run in time ({} s, seed {}) {:.4} m/s^2: {:+.2}%",
            x.frequency_domain_a_w_m_s2,
            x.duration_s,
            x.seed,
            x.time_domain_a_w_m_s2,
            x.difference_percent
        );
    }
    s
}
