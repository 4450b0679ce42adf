//! `compare`, `sweep` and `merge`: many seeded trials on all cores, their tables, plots and shards.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;

use corral::WorldSpec;
use corral::experiments::{
    COMPARE_OUTPUTS, ContenderOrder, FigureOptions, MANIFEST_FILE, Shard, ShardManifest, SweepAxis,
    TrialResult, combinations, plan_trials, read_trials, run_trials, table, with_setting,
    write_outputs,
};
use corral::provenance::Provenance;
use corral::world::Algorithm;

use super::arguments::{default_output, parse_algorithm, plural, with_faults};

#[derive(Debug, clap::Args)]
pub(super) struct TrialArgs {
    /// Trials (seeds) per algorithm.
    #[arg(long, default_value_t = 40)]
    trials: usize,
    /// First seed; trial k uses seed-base + k.
    #[arg(long, default_value_t = 1)]
    seed_base: u64,
    /// Comma-separated algorithms, all run on the same seeds; tables, rows
    /// and figures keep this order.
    #[arg(long, default_value = "adaptive,rigid")]
    algorithms: String,
    /// The algorithm every other is paired against (default: the first).
    #[arg(long)]
    reference: Option<String>,
    /// Give each figure a title (off by default: a paper's caption says it).
    #[arg(long)]
    figure_titles: bool,
    /// Parallel runs (default: all cores). Each run stays single-threaded.
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only the I-th (0-based) of N disjoint slices of the seeds, e.g. 0/4.
    #[arg(long)]
    shard: Option<String>,
}

#[derive(Debug, clap::Args)]
pub(super) struct CompareArgs {
    /// The world file (TOML).
    world: PathBuf,
    #[command(flatten)]
    trials: TrialArgs,
    /// Output directory (default: runs/compare-<world>, or the next free
    /// runs/compare-<world>-N when that one is the --baseline).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Add a fault, written as the keys of a `[[faults]]` entry, e.g.
    /// --fault 'kind = "stop", robot = "leader", at_s = 10' (repeatable).
    #[arg(long = "fault")]
    faults: Vec<String>,
    /// An earlier compare output: print each algorithm's change against it
    /// (capture rate, median capture time, energy, contacts), with paired
    /// tests on the seeds both share.
    #[arg(long)]
    baseline: Option<PathBuf>,
}

#[derive(Debug, clap::Args)]
pub(super) struct SweepArgs {
    /// The world file (TOML).
    world: PathBuf,
    /// A dotted world-file key and its values, e.g. --set hunters.count=5,8,10 (repeatable).
    #[arg(long = "set", required = true)]
    sets: Vec<String>,
    #[command(flatten)]
    trials: TrialArgs,
    /// Output directory for sweep.csv (default: runs/sweep-<world>).
    #[arg(long)]
    out: Option<PathBuf>,
}

fn parse_algorithms(text: &str) -> anyhow::Result<Vec<Algorithm>> {
    let algorithms = text
        .split(',')
        .map(|name| {
            parse_algorithm(name.trim())
                .map_err(|problem| anyhow::anyhow!("--algorithms: {problem}"))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    if algorithms.is_empty() {
        anyhow::bail!("--algorithms: give at least one algorithm");
    }
    Ok(algorithms)
}

/// Validated trial settings: algorithms, shard, job count.
/// The most trials one compare or sweep runs (each keeps a row in memory).
use corral::experiments::MAX_TRIALS;
/// The most threads `--jobs` starts.
const MAX_JOBS: usize = 1024;
/// The most combinations one sweep runs.
const MAX_SWEEP_POINTS: usize = 10_000;

fn trial_settings(args: &TrialArgs) -> anyhow::Result<(Vec<Algorithm>, Shard, usize)> {
    let algorithms = parse_algorithms(&args.algorithms)?;
    let names: Vec<String> = algorithms.iter().map(|a| a.name().to_owned()).collect();
    ContenderOrder::new(&names, args.reference.as_deref()).map_err(|e| match e {
        corral::CorralError::Argument { what, problem } if what == "contenders" => {
            anyhow::anyhow!("--algorithms: {problem}")
        }
        other => other.into(),
    })?;
    let shard = match &args.shard {
        Some(text) => Shard::parse(text)?,
        None => Shard::WHOLE,
    };
    if args.trials == 0 {
        anyhow::bail!("--trials: must be at least 1");
    }
    if args.trials > MAX_TRIALS {
        anyhow::bail!(
            "--trials: at most {MAX_TRIALS} per run, got {}; shard larger studies with --shard",
            args.trials
        );
    }
    if shard.count > args.trials {
        anyhow::bail!(
            "--shard {}/{}: more shards than the {} trials",
            shard.index,
            shard.count,
            args.trials
        );
    }
    let jobs = match args.jobs {
        Some(0) => anyhow::bail!("--jobs: must be at least 1"),
        Some(jobs) if jobs > MAX_JOBS => {
            anyhow::bail!("--jobs: at most {MAX_JOBS} threads, got {jobs}")
        }
        Some(jobs) => jobs,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    Ok((algorithms, shard, jobs))
}

/// A progress bar on a terminal, nothing otherwise.
fn progress(total: usize) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(total as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}",
            )
            .expect("valid template"),
        );
        bar
    } else {
        indicatif::ProgressBar::hidden()
    }
}

fn world_name(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// The study's record: this build, the world and what changed it, the
/// contenders and the seeds.
fn provenance(
    world: &Path,
    world_text: &str,
    args: &TrialArgs,
    faults: &[String],
    overrides: &[String],
) -> anyhow::Result<Provenance> {
    let algorithms: Vec<String> = parse_algorithms(&args.algorithms)?
        .iter()
        .map(|a| a.name().to_owned())
        .collect();
    let reference = args
        .reference
        .clone()
        .unwrap_or_else(|| algorithms[0].clone());
    Ok(Provenance {
        faults: faults.to_vec(),
        overrides: overrides.to_vec(),
        algorithms,
        reference,
        seed_base: args.seed_base,
        trials: args.trials,
        ..Provenance::of_this_build(&world_name(world), world_text)
    })
}

/// `invocation.json`: how this output was made here (the command line,
/// the world's path, the shard), beside the study's provenance. It is the
/// one output that may differ between a sharded and an unsharded run.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
pub(super) struct Invocation {
    pub command_line: Vec<String>,
    pub working_directory: String,
    pub world_path: Option<String>,
    pub shard: Option<String>,
    /// For a merge: the invocations of the shards it read, where they kept one.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub inputs: Vec<serde_json::Value>,
}

pub(super) const INVOCATION_FILE: &str = "invocation.json";

impl Invocation {
    fn here(world_path: Option<&Path>, shard: Option<Shard>) -> Self {
        Self {
            command_line: std::env::args().collect(),
            working_directory: std::env::current_dir()
                .map(|d| d.display().to_string())
                .unwrap_or_default(),
            world_path: world_path.map(|p| p.display().to_string()),
            shard: shard.map(|s| format!("{}/{}", s.index, s.count)),
            inputs: Vec::new(),
        }
    }

    fn write(&self, dir: &Path) -> anyhow::Result<()> {
        let text = serde_json::to_string_pretty(self).expect("an invocation serialises") + "\n";
        corral::files::write_atomically(&dir.join(INVOCATION_FILE), text.as_bytes())?;
        Ok(())
    }
}

/// The default output of a compare: runs/compare-<stem>, or when that is
/// the baseline being read, the first runs/compare-<stem>-N that does not exist.
fn default_compare_output(world: &Path, baseline: Option<&Path>) -> PathBuf {
    let plain = default_output(world, "compare");
    let Some(baseline) = baseline else {
        return plain;
    };
    if !same_directory(&plain, baseline) {
        return plain;
    }
    (2..)
        .map(|n| {
            let mut name = plain.file_name().unwrap_or_default().to_os_string();
            name.push(format!("-{n}"));
            plain.with_file_name(name)
        })
        .find(|candidate| std::fs::symlink_metadata(candidate).is_err())
        .expect("a free name")
}

/// Make `out` and check it takes files, before any run.
fn prepare_output_directory(out: &Path, flag: &str) -> anyhow::Result<()> {
    std::fs::create_dir_all(out)
        .with_context(|| format!("{flag} {}: cannot create", out.display()))?;
    corral::files::check_writable(&out.join("trials.csv"), &[], flag)?;
    Ok(())
}

/// Check, before any run, that every file named in `names` can be written
/// in `out` and is none of `inputs` (a world file named `summary.json` in
/// its own output directory is refused, not overwritten).
fn check_outputs<'a>(
    out: &Path,
    names: impl IntoIterator<Item = &'a str>,
    inputs: &[&Path],
    flag: &str,
) -> anyhow::Result<()> {
    for name in names {
        corral::files::check_writable(&out.join(name), inputs, flag)?;
    }
    Ok(())
}

pub(super) fn compare(args: CompareArgs) -> anyhow::Result<ExitCode> {
    let (algorithms, shard, jobs) = trial_settings(&args.trials)?;
    let spec = with_faults(WorldSpec::load(&args.world)?, &args.faults)?;
    let name = world_name(&args.world);
    let study = provenance(&args.world, &spec.source, &args.trials, &args.faults, &[])?;
    let out = match &args.out {
        Some(out) => out.clone(),
        None => {
            let out = default_compare_output(&args.world, args.baseline.as_deref());
            if args.baseline.is_some() && out != default_output(&args.world, "compare") {
                eprintln!(
                    "corral: note: writing to {} ({} is the baseline)",
                    out.display(),
                    default_output(&args.world, "compare").display()
                );
            }
            out
        }
    };
    // Read and check before the run: a missing, broken or foreign baseline
    // is bad input, found at once.
    let baseline = match &args.baseline {
        Some(dir) => Some(read_baseline(dir, &name, &study, &out)?),
        None => None,
    };
    prepare_output_directory(&out, "--out")?;
    let outputs = COMPARE_OUTPUTS.into_iter().chain([INVOCATION_FILE]);
    check_outputs(&out, outputs, &[&args.world], "--out")?;
    let plan = plan_trials(
        &algorithms,
        args.trials.seed_base,
        args.trials.trials,
        shard,
    );
    let bar = progress(plan.len());
    let started = Instant::now();
    let rows = run_trials(&spec, &plan, jobs, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    let figures = FigureOptions {
        titles: args.trials.figure_titles,
    };
    let summary = write_outputs(&out, &rows, &study, &figures)?;
    Invocation::here(Some(&args.world), Some(shard)).write(&out)?;
    // Written last: the mark that this output is finished.
    let study_order = (study.algorithms.clone(), study.reference.clone());
    ShardManifest::new(study, shard, rows.len()).write(&out)?;
    out!("{}", table(&summary));
    if let Some(baseline) = &baseline {
        let order = ContenderOrder::new(&study_order.0, Some(&study_order.1))?;
        let changes = corral::experiments::compare_to_baseline(baseline, &rows, &order);
        if changes.is_empty() {
            anyhow::bail!(
                "--baseline {}: shares no algorithm with this run",
                args.baseline.as_ref().expect("given").display()
            );
        }
        out!("{}", corral::experiments::baseline_table(&changes));
    }
    outln!(
        "{} on {} in {wall:.2} s; outputs in {}",
        plural(plan.len(), "run"),
        plural(jobs, "thread"),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Two paths that name the same existing directory.
fn same_directory(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

/// The rows of a finished compare output `dir`, checked against its own
/// manifest and against this run (world `name`, this study's record,
/// output directory `out`). How the baseline was made differently is
/// printed before anything is compared.
fn read_baseline(
    dir: &Path,
    name: &str,
    study: &Provenance,
    out: &Path,
) -> anyhow::Result<Vec<TrialResult>> {
    if !dir.is_dir() {
        anyhow::bail!(
            "--baseline {}: not a directory (give the --out of an earlier compare)",
            dir.display()
        );
    }
    if same_directory(dir, out) {
        anyhow::bail!(
            "--baseline {}: is this run's --out; refusing to overwrite the baseline it compares against (give another --out)",
            dir.display()
        );
    }
    let Some(manifest) = ShardManifest::read(dir)? else {
        anyhow::bail!(
            "--baseline {}: has no {MANIFEST_FILE}, so it is not a finished compare output",
            dir.display()
        );
    };
    if manifest.provenance.world != name {
        anyhow::bail!(
            "--baseline {}: is a run of {}, not of {name}",
            dir.display(),
            manifest.provenance.world
        );
    }
    let path = dir.join("trials.csv");
    let rows = read_trials(&path)?;
    manifest.check_rows(&rows, &path)?;
    let differences = manifest.provenance.differences(study);
    if differences.is_empty() {
        eprintln!(
            "corral: note: --baseline {}: the same study (build, world, faults, seeds)",
            dir.display()
        );
    } else {
        eprintln!(
            "corral: note: --baseline {} differs from this run in:",
            dir.display()
        );
        for line in differences {
            eprintln!("corral: note:   {line}");
        }
    }
    Ok(rows)
}

pub(super) fn merge(
    shards: &[PathBuf],
    out: &Path,
    allow_partial: bool,
    figures: &FigureOptions,
) -> anyhow::Result<ExitCode> {
    // Every finished shard has a manifest; a directory without one is a
    // task that did not finish.
    let mut finished: Vec<(PathBuf, ShardManifest)> = Vec::new();
    let mut unfinished: Vec<PathBuf> = Vec::new();
    for dir in shards {
        match ShardManifest::read(dir)? {
            Some(manifest) => finished.push((dir.clone(), manifest)),
            None => unfinished.push(dir.clone()),
        }
    }
    let Some((first_dir, first)) = finished.first().cloned() else {
        anyhow::bail!(
            "merge: none of the {} directories holds a finished shard ({MANIFEST_FILE})",
            shards.len()
        );
    };
    for (dir, manifest) in &finished[1..] {
        let differences = first.provenance.differences(&manifest.provenance);
        if !differences.is_empty() || manifest.shard_count != first.shard_count {
            let mut problems = differences;
            if manifest.shard_count != first.shard_count {
                problems.push(format!(
                    "shard count: {} -> {}",
                    first.shard_count, manifest.shard_count
                ));
            }
            anyhow::bail!(
                "merge: {} and {} are shards of different runs ({})",
                first_dir.display(),
                dir.display(),
                problems.join("; ")
            );
        }
    }
    let mut indexes: Vec<usize> = finished.iter().map(|(_, m)| m.shard_index).collect();
    indexes.sort_unstable();
    if let Some(pair) = indexes.windows(2).find(|w| w[0] == w[1]) {
        anyhow::bail!("merge: shard {} is given more than once", pair[0]);
    }
    let missing: Vec<usize> = (0..first.shard_count)
        .filter(|i| indexes.binary_search(i).is_err())
        .collect();
    if let Some(dir) = shards.iter().find(|dir| same_directory(dir, out)) {
        anyhow::bail!(
            "merge --out {}: is the shard {}; refusing to overwrite an input",
            out.display(),
            dir.display()
        );
    }
    let mut rows: Vec<TrialResult> = Vec::new();
    let mut inputs = Vec::new();
    for (dir, manifest) in &finished {
        if let Ok(text) = corral::files::read_regular_text(&dir.join(INVOCATION_FILE))
            && let Ok(value) = serde_json::from_str::<serde_json::Value>(&text)
        {
            inputs.push(value);
        }
        let path = dir.join("trials.csv");
        let shard_rows = read_trials(&path)?;
        manifest.check_rows(&shard_rows, &path)?;
        rows.extend(shard_rows);
    }
    if !missing.is_empty() {
        let list = missing
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(",");
        let unfinished_note = if unfinished.is_empty() {
            String::new()
        } else {
            format!(
                " ({} without {MANIFEST_FILE}: {})",
                unfinished.len(),
                unfinished
                    .iter()
                    .map(|d| d.display().to_string())
                    .collect::<Vec<_>>()
                    .join(" ")
            )
        };
        let which = if missing.len() == 1 {
            format!("shard {list} of {} is", first.shard_count)
        } else {
            format!("shards {list} of {} are", first.shard_count)
        };
        if !allow_partial {
            // The Slurm re-run line only where Slurm runs.
            let rerun = if std::env::var_os("SLURM_JOB_ID").is_some()
                || std::env::var_os("SLURM_ARRAY_JOB_ID").is_some()
            {
                format!("sbatch --array={list} scripts/slurm/compare-array.sbatch")
            } else {
                format!(
                    "compare ... --shard I/{} for each missing I",
                    first.shard_count
                )
            };
            anyhow::bail!(
                "merge: {which} missing or incomplete{unfinished_note}; re-run just those ({rerun}) or pass --allow-partial"
            );
        }
        eprintln!("corral: merge: writing a partial result: {which} missing{unfinished_note}");
    }
    // Made only once every row is checked: bad input leaves nothing behind.
    prepare_output_directory(out, "merge --out")?;
    let summary = write_outputs(out, &rows, &first.provenance, figures)?;
    let mut invocation = Invocation::here(None, None);
    invocation.inputs = inputs;
    invocation.write(out)?;
    if missing.is_empty() {
        ShardManifest {
            shard_index: 0,
            shard_count: 1,
            rows: rows.len(),
            ..first
        }
        .write(out)?;
    } else if let Err(error) = std::fs::remove_file(out.join(MANIFEST_FILE))
        && error.kind() != std::io::ErrorKind::NotFound
    {
        return Err(error.into());
    }
    out!("{}", table(&summary));
    outln!(
        "merged {} from {} into {}",
        plural(rows.len(), "row"),
        plural(finished.len(), "shard"),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

pub(super) fn sweep(args: SweepArgs) -> anyhow::Result<ExitCode> {
    let (algorithms, shard, jobs) = trial_settings(&args.trials)?;
    let axes = args
        .sets
        .iter()
        .map(|s| SweepAxis::parse(s))
        .collect::<corral::Result<Vec<_>>>()?;
    let spec = WorldSpec::load(&args.world)?;
    let point_count = axes
        .iter()
        .try_fold(1_usize, |n, axis| n.checked_mul(axis.values.len()))
        .unwrap_or(usize::MAX);
    if point_count > MAX_SWEEP_POINTS {
        anyhow::bail!(
            "--set: {point_count} combinations, at most {MAX_SWEEP_POINTS}; split the sweep"
        );
    }
    let points = combinations(&axes);
    // Validate every variant before running any.
    let variants = points
        .iter()
        .map(|settings| with_setting(&spec, settings))
        .collect::<corral::Result<Vec<_>>>()?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_output(&args.world, "sweep"));
    prepare_output_directory(&out, "--out")?;
    let figures: Vec<String> = axes
        .iter()
        .flat_map(|axis| {
            let stem = format!("sweep-{}", axis.key.replace(['/', '\\'], "_"));
            ["svg", "png", "pdf"].map(|extension| format!("{stem}.{extension}"))
        })
        .collect();
    let outputs = ["sweep.csv", "summary.txt", "summary.json", INVOCATION_FILE]
        .into_iter()
        .chain(figures.iter().map(String::as_str));
    check_outputs(&out, outputs, &[&args.world], "--out")?;
    let study = provenance(&args.world, &spec.source, &args.trials, &[], &args.sets)?;
    let plan = plan_trials(
        &algorithms,
        args.trials.seed_base,
        args.trials.trials,
        shard,
    );
    let bar = progress(plan.len() * variants.len());
    let started = Instant::now();
    let mut csv = axes
        .iter()
        .map(|a| a.key.clone())
        .collect::<Vec<_>>()
        .join(",");
    csv.push(',');
    csv.push_str(corral::experiments::CSV_HEADER);
    csv.push('\n');
    let mut runs = 0;
    let mut swept = Vec::new();
    for (settings, variant) in points.iter().zip(&variants) {
        let rows = run_trials(variant, &plan, jobs, &|| bar.inc(1))?;
        for row in &rows {
            let values: Vec<&str> = settings.iter().map(|(_, v)| v.as_str()).collect();
            csv.push_str(&format!("{},{}\n", values.join(","), row.to_csv()));
            runs += 1;
        }
        swept.push(corral::experiments::SweepPoint {
            settings: settings.clone(),
            rows,
        });
    }
    bar.finish_and_clear();
    let path = out.join("sweep.csv");
    corral::files::write_atomically(&path, csv.as_bytes())?;
    let table = corral::experiments::write_sweep_outputs(&out, &axes, &swept, &study)?;
    Invocation::here(Some(&args.world), Some(shard)).write(&out)?;
    out!("{table}");
    outln!(
        "{} ({} x {}) on {} in {:.2} s: {}, summary.txt, summary.json and one figure per key in {}",
        plural(runs, "run"),
        plural(points.len(), "setting"),
        plural(plan.len(), "trial"),
        plural(jobs, "thread"),
        started.elapsed().as_secs_f64(),
        path.display(),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}
