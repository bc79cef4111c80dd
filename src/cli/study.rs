//! Studies over any parameters (`sweep --param`), their shards (`--shard`, `--part-out`)
//! and `truckride merge`.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use truckride::output::OutputSet;
use truckride::scene::Scene;
use truckride::study::design::{
    self, Constraint, DEFAULT_OBJECTIVE, Parameter, Part, Sampling, Shard, StudySpec,
};
use truckride::study::sweep::{Road, SweepModel};
use truckride::vehicle::Description;

use super::StudyOutputArgs;

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum DesignArg {
    /// Every combination of the parameters' grid points (FROM:TO:N each).
    Grid,
    /// A Latin hypercube of --samples designs.
    Lhs,
    /// The first --samples points of an Owen-scrambled Sobol sequence.
    Sobol,
}

/// The options of a study over any parameters.
#[derive(Debug, Clone, Args)]
pub struct StudyArgs {
    /// A design parameter: any element, group or link field --set accepts, over a range,
    /// NAME.FIELD=FROM:TO[:N] (repeatable); several fields set alike are joined by
    /// commas: cabin_mount_front.k,cabin_mount_rear.k=20000:200000:10.
    #[arg(long, value_name = "NAME.FIELD=FROM:TO[:N]")]
    pub param: Vec<String>,
    /// How the designs are chosen from the parameters' ranges.
    #[arg(long, value_enum, default_value = "grid")]
    pub design: DesignArg,
    /// Number of designs of a sampled design (--design lhs|sobol).
    #[arg(long, value_name = "N")]
    pub samples: Option<usize>,
    /// Metric to minimise: seat.a_w_m_s2, seat.a_v_m_s2 (3D), seat.vdv_m_s1_75,
    /// seat.mtvv_m_s2, seat.rms_m_s2, seat_damped_hz, GROUP.max_travel_m,
    /// GROUP.load_variation, tyre_load_variation.
    #[arg(long, default_value = DEFAULT_OBJECTIVE)]
    pub objective: String,
    /// A constraint on a metric, METRIC<=LIMIT or METRIC>=LIMIT (repeatable), e.g.
    /// 'cabin_mount_front.max_travel_m<=0.04' or 'seat_damped_hz>=1'.
    #[arg(long, value_name = "METRIC<=LIMIT")]
    pub constraint: Vec<String>,
    /// Run only shard I of N (0 <= I < N) of the study, into --part-out.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Write the designs run as a part file, for `truckride merge` (an existing part of
    /// the same study and shard is kept: the study resumes from the parts it has).
    #[arg(long, value_name = "PATH")]
    pub part_out: Option<PathBuf>,
}

impl StudyArgs {
    fn parameters(&self) -> Result<Vec<Parameter>> {
        self.param
            .iter()
            .map(|p| Parameter::parse(p, "--param").map_err(Into::into))
            .collect()
    }

    fn constraints(&self) -> Result<Vec<Constraint>> {
        self.constraint
            .iter()
            .map(|c| Constraint::parse(c).map_err(Into::into))
            .collect()
    }

    fn sampling(&self, seed: u64) -> Result<Sampling> {
        let samples = || {
            self.samples
                .context("--design lhs|sobol needs --samples N (how many designs)")
        };
        Ok(match self.design {
            DesignArg::Grid => {
                if self.samples.is_some() {
                    anyhow::bail!(
                        "--samples is for --design lhs|sobol; a grid has FROM:TO:N per parameter"
                    );
                }
                Sampling::Grid
            }
            DesignArg::Lhs => Sampling::Lhs {
                samples: samples()?,
                seed,
            },
            DesignArg::Sobol => Sampling::Sobol {
                samples: samples()?,
                seed,
            },
        })
    }

    /// The study these options describe.
    pub fn spec(&self, model: SweepModel, road: Road, seed: u64) -> Result<StudySpec> {
        Ok(StudySpec {
            parameters: self.parameters()?,
            sampling: self.sampling(seed)?,
            model,
            road,
            objective: self.objective.clone(),
            constraints: self.constraints()?,
        })
    }

    /// Whether any option of a study over any parameters was given.
    pub fn any_given(&self) -> bool {
        self.shard.is_some()
            || self.part_out.is_some()
            || self.samples.is_some()
            || !self.constraint.is_empty()
            || self.objective != DEFAULT_OBJECTIVE
            || !matches!(self.design, DesignArg::Grid)
    }
}

/// `sweep --param ...`: a study over any parameters, whole or as one shard.
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    a: &StudyArgs,
    out: &StudyOutputArgs,
    scene: Scene,
    description: Description,
    model: SweepModel,
    road: Road,
    seed: u64,
) -> Result<()> {
    let spec = a.spec(model, road, seed)?;
    let shard = a.shard.as_deref().map(Shard::parse).transpose()?;
    if shard.is_some() && a.part_out.is_none() {
        anyhow::bail!(
            "--shard needs --part-out PATH: a shard's designs go to a part file for `truckride merge`"
        );
    }
    let mut set = OutputSet::new();
    super::register_inputs(&mut set, &description, Some(&scene));
    out.declare(&mut set)?;
    if let Some(p) = &a.part_out {
        // A part is read back to resume: it must be a file, not a stream.
        if let Ok(meta) = std::fs::metadata(p)
            && let Some(kind) = truckride::source::special_kind(meta.file_type())
        {
            anyhow::bail!(
                "--part-out {}: it is {kind}; a part must be a regular file (it is read back to resume the shard)",
                p.display()
            );
        }
        set.declare(p, "--part-out")?;
    }
    let prepared = design::prepare(&scene, &description, &spec)?;
    super::warn(&prepared.header.warnings);
    let shard = shard.unwrap_or(Shard::WHOLE);
    if let Some(path) = &a.part_out {
        let hash = prepared.hash();
        // Only a regular file that is there is read for a resume (the output check has
        // refused anything else).
        if let Ok(text) =
            truckride::source::read_text_up_to(path, truckride::study::design::MAX_PART_BYTES)
        {
            match Part::parse(&text, &path.display().to_string()) {
                Ok(p) if p.study_hash == hash && p.shard == shard => {
                    super::note(&format!(
                        "{}: shard {} of this study is already done; kept (delete it to run again)",
                        path.display(),
                        shard.text()
                    ));
                    return part_summary(out, path, &p);
                }
                Ok(p) => super::warn(&[format!(
                    "{}: a part of another study or shard ({} of {}) is replaced",
                    path.display(),
                    p.shard.text(),
                    p.study_hash
                )]),
                Err(_) => {}
            }
        }
        let designs = prepared.run(shard);
        let part = Part::new(prepared.header.clone(), shard, designs);
        set.stage(path, &part.to_json()?)?;
        return super::commit_with(set, || part_summary(out, path, &part));
    }
    let designs = prepared.run(shard);
    let result = design::assemble(prepared.header, designs)?;
    finish(out, set, &result)
}

fn part_summary(out: &StudyOutputArgs, path: &std::path::Path, p: &Part) -> Result<()> {
    if out.out.json {
        return super::print_json(&serde_json::json!({
            "part": path,
            "study_hash": p.study_hash,
            "shard": p.shard.text(),
            "designs": p.designs.len(),
            "designs_total": p.header.designs_total,
        }));
    }
    outln!(
        "shard {} of study {}: {} of its {} designs in {}",
        p.shard.text(),
        p.study_hash,
        p.designs.len(),
        p.header.designs_total,
        path.display()
    );
    Ok(())
}

fn finish(out: &StudyOutputArgs, set: OutputSet, result: &design::StudyResult) -> Result<()> {
    out.finish(
        set,
        serde_json::to_value(result)?,
        || design::csv(result),
        |d| design::plot(result, d),
        || design::text(result),
    )
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The part files of one study (`sweep --shard I/N --part-out PATH`), every shard once.
    #[arg(required = true, value_name = "PART")]
    parts: Vec<PathBuf>,
    #[command(flatten)]
    out: StudyOutputArgs,
}

/// `truckride merge PART...`: the study's result, exactly as the unsharded run prints it.
pub fn merge(a: MergeArgs) -> Result<()> {
    let mut set = OutputSet::new();
    let mut parts = Vec::new();
    for p in &a.parts {
        set.input(p, "a part file");
        let name = p.display().to_string();
        let text = truckride::source::read_text_up_to(p, truckride::study::design::MAX_PART_BYTES)
            .with_context(|| format!("{name}: cannot read the part"))?;
        parts.push((name.clone(), Part::parse(&text, &name)?));
    }
    a.out.declare(&mut set)?;
    let result = design::merge(parts)?;
    finish(&a.out, set, &result)
}
