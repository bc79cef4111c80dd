//! `truckride slurm sweep ARGS... --shards N --out DIR`: a Slurm job array that runs one
//! shard of the study per task, a merge job that runs once every shard succeeded
//! (`--dependency=afterok`), and the script that submits both; for a cluster where the
//! binary, the models and the scenes are on a shared file system.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Args, Parser};
use truckride::output::OutputSet;
use truckride::study::design;

use super::sweep::SweepArgs;

#[derive(Debug, Args)]
#[command(trailing_var_arg = true)]
pub struct SlurmArgs {
    /// The study to shard: `sweep` (a study over --param).
    study: String,
    /// The study's arguments, and: --shards N (array tasks), --out DIR (scripts, parts,
    /// logs, result), optionally --partition NAME, --time LIMIT (Slurm's format),
    /// --cpus-per-task C (default 1), --binary PATH (truckride on the cluster, default
    /// this one).
    #[arg(allow_hyphen_values = true, num_args = 0..)]
    args: Vec<String>,
}

#[derive(Debug, Parser)]
#[command(name = "truckride sweep")]
struct Sweep {
    #[command(flatten)]
    sweep: SweepArgs,
}

/// The options of `slurm` itself, taken out of the study's arguments.
#[derive(Debug, Default)]
struct Cluster {
    shards: Option<usize>,
    out: Option<PathBuf>,
    partition: Option<String>,
    time: Option<String>,
    cpus_per_task: Option<usize>,
    binary: Option<PathBuf>,
    json: bool,
    /// The study's --csv and --plot: the merge job's outputs (the array tasks write parts).
    csv: Option<PathBuf>,
    plot: Option<PathBuf>,
}

fn split(args: &[String]) -> Result<(Cluster, Vec<String>)> {
    let mut c = Cluster::default();
    let mut rest = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let (key, inline) = match a.split_once('=') {
            Some((k, v)) if k.starts_with("--") => (k, Some(v.to_string())),
            _ => (a.as_str(), None),
        };
        let mut value = |name: &str| -> Result<String> {
            match &inline {
                Some(v) => Ok(v.clone()),
                None => it
                    .next()
                    .cloned()
                    .with_context(|| format!("{name} needs a value")),
            }
        };
        match key {
            "--shards" => {
                let v = value("--shards")?;
                let n: usize = v.parse().ok().filter(|n| *n >= 1).with_context(|| {
                    format!("--shards '{v}': a whole number of array tasks, at least 1")
                })?;
                design::Shard::check_count(n)
                    .map_err(|why| anyhow::anyhow!("--shards {v}: {why}"))?;
                c.shards = Some(n);
            }
            "--csv" => c.csv = Some(PathBuf::from(value("--csv")?)),
            "--plot" => c.plot = Some(PathBuf::from(value("--plot")?)),
            "--out" => c.out = Some(PathBuf::from(value("--out")?)),
            "--partition" => c.partition = Some(partition(&value("--partition")?)?),
            "--time" => c.time = Some(time_limit(&value("--time")?)?),
            "--cpus-per-task" => {
                let v = value("--cpus-per-task")?;
                c.cpus_per_task = Some(v.parse().ok().filter(|n| *n >= 1).with_context(|| {
                    format!("--cpus-per-task '{v}': a whole number, at least 1")
                })?);
            }
            "--binary" => c.binary = Some(PathBuf::from(value("--binary")?)),
            "--json" => c.json = true,
            "--shard" | "--part-out" => {
                anyhow::bail!("{key}: slurm gives each array task its shard and part file itself")
            }
            _ => rest.push(a.clone()),
        }
    }
    Ok((c, rest))
}

/// A word for a POSIX shell, single-quoted.
fn quote(word: &str) -> String {
    format!("'{}'", word.replace('\'', r"'\''"))
}

/// Refuses a value with a control character (a newline would end its script line and
/// start a command of its own).
fn no_control(what: &str, value: &str) -> Result<()> {
    if let Some(c) = value.chars().find(|c| c.is_control()) {
        anyhow::bail!(
            "{what} {value:?}: holds the control character {c:?}; a value written into a script may not"
        );
    }
    Ok(())
}

/// A Slurm partition (or a comma-separated list of them), as Slurm names them.
fn partition(value: &str) -> Result<String> {
    no_control("--partition", value)?;
    let ok = !value.is_empty()
        && value.split(',').all(|p| {
            !p.is_empty()
                && p.chars()
                    .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
        });
    if !ok {
        anyhow::bail!(
            "--partition {value:?}: a partition name (letters, digits, '_', '-', '.'), or several separated by commas"
        );
    }
    Ok(value.to_string())
}

/// A Slurm time limit in one of the forms `sbatch --time` accepts: `M`, `M:S`, `H:M:S`,
/// `D-H`, `D-H:M`, `D-H:M:S`, or `UNLIMITED` / `INFINITE`.
fn time_limit(value: &str) -> Result<String> {
    no_control("--time", value)?;
    let digits = |s: &str| !s.is_empty() && s.len() <= 9 && s.chars().all(|c| c.is_ascii_digit());
    let clock = |s: &str, max: usize| {
        let parts: Vec<&str> = s.split(':').collect();
        parts.len() <= max && parts.iter().all(|p| digits(p))
    };
    let ok = matches!(
        value.to_ascii_uppercase().as_str(),
        "UNLIMITED" | "INFINITE"
    ) || match value.split_once('-') {
        Some((days, rest)) => digits(days) && clock(rest, 3),
        None => clock(value, 3),
    };
    if !ok {
        anyhow::bail!(
            "--time {value:?}: Slurm's time limit, one of M, M:S, H:M:S, D-H, D-H:M, D-H:M:S, UNLIMITED"
        );
    }
    Ok(value.to_string())
}

/// A path for an `#SBATCH` line, which sbatch reads without a shell: no whitespace,
/// quotes or control characters.
fn sbatch_path(what: &str, p: &Path) -> Result<String> {
    let text = p.display().to_string();
    if let Some(c) = text
        .chars()
        .find(|c| c.is_whitespace() || c.is_control() || matches!(c, '"' | '\'' | '\\'))
    {
        anyhow::bail!(
            "{what} {text:?}: holds {c:?}, which an #SBATCH line cannot carry; choose a folder without whitespace or quotes"
        );
    }
    Ok(text)
}

fn absolute(p: &Path) -> Result<PathBuf> {
    Ok(if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir()?.join(p)
    })
}

pub fn run(a: SlurmArgs) -> Result<()> {
    if a.study != "sweep" {
        anyhow::bail!(
            "slurm {}: only `sweep` studies are sharded (a study over --param)",
            a.study
        );
    }
    let (cluster, args) = split(&a.args)?;
    for a in &args {
        no_control("the study's argument", a)?;
    }
    let shards = cluster
        .shards
        .context("--shards N: how many array tasks (shards) the study is cut into")?;
    let out = absolute(
        &cluster
            .out
            .context("--out DIR: where the scripts, parts, logs and result go")?,
    )?;
    let (scene, description, spec) = checked_study(&args)?;
    let prepared = design::prepare(&scene, &description, &spec)?;
    super::warn(&prepared.header.warnings);
    if shards > prepared.header.designs_total {
        super::warn(&[format!(
            "--shards {shards}: more tasks than the study's {} designs; some shards are empty",
            prepared.header.designs_total
        )]);
    }
    let binary = match &cluster.binary {
        Some(b) => absolute(b)?,
        None => std::env::current_exe().context("the path of this truckride")?,
    };
    no_control("--binary", &binary.display().to_string())?;
    let cwd = std::env::current_dir()?;
    sbatch_path("--out", &out)?;
    // The merge job's outputs, checked now against every input and each other: an output
    // that is an input would fail the merge after every array task has run.
    let merge_csv = cluster
        .csv
        .clone()
        .unwrap_or_else(|| out.join("result.csv"));
    {
        let mut check = OutputSet::new();
        super::register_inputs(&mut check, &description, Some(&scene));
        check.declare(&merge_csv, "--csv (the merge's CSV)")?;
        check.declare(&out.join("result.json"), "the merged result")?;
        if let Some(d) = &cluster.plot {
            check.declare_folder(d, "--plot (the merge's charts)")?;
        }
    }
    let job = Job {
        shards,
        cpus: cluster.cpus_per_task.unwrap_or(1),
        cwd_line: sbatch_path("the current folder", &cwd)?,
        head: directives(cluster.partition.as_deref(), cluster.time.as_deref()),
        binary: quote(&binary.display().to_string()),
        logs: out.join("logs"),
        result: out.join("result.json"),
        out: out.clone(),
    };
    let files = [
        (out.join("array.sbatch"), job.array_script(&args, &prepared)),
        (
            out.join("merge.sbatch"),
            job.merge_script(&merge_csv, cluster.plot.as_deref())?,
        ),
        (out.join("submit.sh"), job.submit_script()),
    ];
    let mut set = OutputSet::new();
    super::register_inputs(&mut set, &description, Some(&scene));
    for (p, _) in &files {
        set.declare(p, "a Slurm script")?;
    }
    for (p, text) in &files {
        set.stage(p, text.as_bytes())?;
    }
    set.commit()?;
    std::fs::create_dir_all(&job.logs)
        .with_context(|| format!("{}: cannot create", job.logs.display()))?;
    {
        use std::os::unix::fs::PermissionsExt;
        let submit = out.join("submit.sh");
        let mut perm = std::fs::metadata(&submit)?.permissions();
        perm.set_mode(0o755);
        std::fs::set_permissions(&submit, perm)?;
    }
    if cluster.json {
        return super::print_json(&serde_json::json!({
            "array": out.join("array.sbatch"),
            "merge": out.join("merge.sbatch"),
            "submit": out.join("submit.sh"),
            "shards": shards,
            "designs_total": prepared.header.designs_total,
            "study_hash": prepared.hash(),
            "result": job.result,
        }));
    }
    outln!(
        "wrote {}, {} and {} for {} designs in {shards} shards (study {})",
        out.join("array.sbatch").display(),
        out.join("merge.sbatch").display(),
        out.join("submit.sh").display(),
        prepared.header.designs_total,
        prepared.hash()
    );
    outln!("submit with: {}", out.join("submit.sh").display());
    Ok(())
}

/// The study checked here, before anything is submitted: its arguments, then (in
/// `design::prepare`) its parameters on the truck, its objective and constraints.
fn checked_study(
    args: &[String],
) -> Result<(
    truckride::scene::Scene,
    truckride::vehicle::Description,
    truckride::study::design::StudySpec,
)> {
    let parsed = Sweep::try_parse_from(
        std::iter::once("truckride sweep".to_string()).chain(args.iter().cloned()),
    )
    .map_err(|e| anyhow::anyhow!("the study's arguments: {e}"))?
    .sweep;
    if parsed.k.is_some() {
        anyhow::bail!(
            "slurm shards studies over --param; the cab-mount grid is --param cabin_mount_front.k,cabin_mount_rear.k=FROM:TO:N --param cabin_mount_front.c,cabin_mount_rear.c=FROM:TO:N"
        );
    }
    let (scene, description) = parsed.truck.scene(parsed.scene.as_ref())?;
    let model = parsed.model_road.model();
    let road = super::sweep::road(&parsed.model_road)?;
    let spec = parsed.study.spec(model, road, parsed.model_road.seed)?;
    Ok((scene, description, spec))
}

/// The cluster's own `#SBATCH` lines (partition, time limit).
fn directives(partition: Option<&str>, time: Option<&str>) -> String {
    let mut head = String::new();
    if let Some(p) = partition {
        head += &format!("#SBATCH --partition={p}\n");
    }
    if let Some(t) = time {
        head += &format!("#SBATCH --time={t}\n");
    }
    head
}

/// What the scripts of one sharded study share (paths absolute; `binary` quoted for the
/// shell).
struct Job {
    shards: usize,
    cpus: usize,
    cwd_line: String,
    head: String,
    binary: String,
    logs: PathBuf,
    result: PathBuf,
    out: PathBuf,
}

fn disp(p: &Path) -> String {
    quote(&p.display().to_string())
}

impl Job {
    /// The array job: each task runs its shard of the study into its part file.
    fn array_script(&self, args: &[String], prepared: &design::Prepared) -> String {
        let study_args: Vec<String> = args.iter().map(|s| quote(s)).collect();
        format!(
            "#!/bin/bash\n\
             # Shard ${{SLURM_ARRAY_TASK_ID}} of {shards} of a truckride study ({total} designs, study {hash}).\n\
             # Written by `truckride slurm sweep`; submit with submit.sh. A shard whose part is\n\
             # already there is kept, so resubmitting runs only the missing ones.\n\
             #SBATCH --job-name=truckride-sweep\n\
             #SBATCH --array=0-{last}\n\
             #SBATCH --cpus-per-task={cpus}\n\
             #SBATCH --chdir={cwd}\n\
             #SBATCH --output={log}\n\
             {head}\
             set -euo pipefail\n\
             export RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-{cpus}}}\"\n\
             exec {bin} sweep {args} --shard \"${{SLURM_ARRAY_TASK_ID}}/{shards}\" --part-out {dir}/\"part-${{SLURM_ARRAY_TASK_ID}}-of-{shards}.json\"\n",
            shards = self.shards,
            total = prepared.header.designs_total,
            hash = prepared.hash(),
            last = self.shards - 1,
            cpus = self.cpus,
            cwd = self.cwd_line,
            log = self.logs.join("shard-%a.out").display(),
            head = self.head,
            bin = self.binary,
            args = study_args.join(" "),
            dir = disp(&self.out),
        )
    }

    /// The merge job: the parts into the study's result, once every task succeeded.
    fn merge_script(&self, merge_csv: &Path, plot: Option<&Path>) -> Result<String> {
        let parts: Vec<String> = (0..self.shards)
            .map(|i| disp(&self.out.join(format!("part-{i}-of-{}.json", self.shards))))
            .collect();
        Ok(format!(
            "#!/bin/bash\n\
             # Merges the {shards} parts of the study into its result (exactly the unsharded\n\
             # study's --json), once every array task succeeded.\n\
             #SBATCH --job-name=truckride-merge\n\
             #SBATCH --chdir={cwd}\n\
             #SBATCH --output={log}\n\
             {head}\
             set -euo pipefail\n\
             {bin} merge {parts} --json --csv {csv}{plot} > {tmp}\n\
             mv {tmp} {result}\n",
            shards = self.shards,
            cwd = self.cwd_line,
            log = self.logs.join("merge.out").display(),
            head = self.head,
            bin = self.binary,
            parts = parts.join(" "),
            csv = disp(&absolute(merge_csv)?),
            plot = match plot {
                Some(d) => format!(" --plot {}", disp(&absolute(d)?)),
                None => String::new(),
            },
            tmp = disp(&self.out.join(".result.json.partial")),
            result = disp(&self.result),
        ))
    }

    /// The submitter: the array, then the merge after every task succeeded.
    fn submit_script(&self) -> String {
        format!(
            "#!/bin/sh\n\
             # Submits the study's job array and, after every task succeeded, its merge.\n\
             set -eu\n\
             cd \"$(dirname \"$0\")\"\n\
             array=$(sbatch --parsable array.sbatch)\n\
             array=${{array%%;*}}\n\
             merge=$(sbatch --parsable --dependency=afterok:\"$array\" merge.sbatch)\n\
             merge=${{merge%%;*}}\n\
             echo \"array job $array ({shards} shards), merge job $merge: the result will be \"{result}\n",
            shards = self.shards,
            result = disp(&self.result),
        )
    }
}
