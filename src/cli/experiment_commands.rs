//! `compare`, `sweep` and `merge`: many seeded trials on all cores, their tables, plots and shards.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;

use corral::WorldSpec;
use corral::experiments::{
    MANIFEST_FILE, Shard, ShardManifest, SweepAxis, TrialResult, combinations, plan_trials,
    read_trials, run_trials, table, with_setting, write_outputs,
};
use corral::world::Algorithm;

use super::arguments::{default_output, parse_algorithm, with_faults};

#[derive(Debug, clap::Args)]
pub(super) struct TrialArgs {
    /// Trials (seeds) per algorithm.
    #[arg(long, default_value_t = 40)]
    trials: usize,
    /// First seed; trial k uses seed-base + k.
    #[arg(long, default_value_t = 1)]
    seed_base: u64,
    /// Comma-separated algorithms, all run on the same seeds.
    #[arg(long, default_value = "adaptive,rigid")]
    algorithms: String,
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
    /// Output directory (default: runs/compare-<world>).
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

pub(super) fn compare(args: CompareArgs) -> anyhow::Result<ExitCode> {
    let (algorithms, shard, jobs) = trial_settings(&args.trials)?;
    let spec = with_faults(WorldSpec::load(&args.world)?, &args.faults)?;
    let name = world_name(&args.world);
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| default_output(&args.world, "compare"));
    // Read and check before the run: a missing, broken or foreign baseline
    // is bad input, found at once.
    let baseline = match &args.baseline {
        Some(dir) => Some(read_baseline(dir, &name, &spec.source, &out)?),
        None => None,
    };
    let plan = plan_trials(
        &algorithms,
        args.trials.seed_base,
        args.trials.trials,
        shard,
    );
    let bar = progress(plan.len());
    let started = Instant::now();
    let rows = run_trials(&spec, &name, &plan, jobs, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    let summary = write_outputs(&out, &rows)?;
    // Written last: the mark that this output is finished.
    ShardManifest::new(
        &name,
        &spec.source,
        &algorithms
            .iter()
            .map(|a| a.name().to_owned())
            .collect::<Vec<_>>(),
        args.trials.seed_base,
        args.trials.trials,
        shard,
        rows.len(),
    )
    .write(&out)?;
    out!("{}", table(&summary));
    if let Some(baseline) = &baseline {
        let changes = corral::experiments::compare_to_baseline(baseline, &rows);
        if changes.is_empty() {
            anyhow::bail!(
                "--baseline {}: shares no algorithm with this run",
                args.baseline.as_ref().expect("given").display()
            );
        }
        out!("{}", corral::experiments::baseline_table(&changes));
    }
    outln!(
        "{} runs on {jobs} threads in {wall:.2} s; outputs in {}",
        plan.len(),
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
/// manifest and against this run (world `name`, world text `source`,
/// output directory `out`).
fn read_baseline(
    dir: &Path,
    name: &str,
    source: &str,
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
    if manifest.world != name {
        anyhow::bail!(
            "--baseline {}: is a run of {}, not of {name}",
            dir.display(),
            manifest.world
        );
    }
    let path = dir.join("trials.csv");
    let rows = read_trials(&path)?;
    manifest.check_rows(&rows, &path)?;
    if manifest.world_hash != corral::experiments::world_hash(source) {
        eprintln!(
            "corral: note: --baseline {}: the world file differs from the one the baseline ran (hash {} against {})",
            dir.display(),
            manifest.world_hash,
            corral::experiments::world_hash(source)
        );
    }
    Ok(rows)
}

pub(super) fn merge(
    shards: &[PathBuf],
    out: &Path,
    allow_partial: bool,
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
        if manifest.run_key() != first.run_key() {
            anyhow::bail!(
                "merge: {} and {} are shards of different runs ({} {} seeds from {} of {}, {} shards; against {} {} seeds from {} of {}, {} shards)",
                first_dir.display(),
                dir.display(),
                first.world,
                first.trials,
                first.seed_base,
                first.algorithms.join("+"),
                first.shard_count,
                manifest.world,
                manifest.trials,
                manifest.seed_base,
                manifest.algorithms.join("+"),
                manifest.shard_count,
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
    for (dir, manifest) in &finished {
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
        if !allow_partial {
            anyhow::bail!(
                "merge: shards {list} of {} are missing or incomplete{unfinished_note}; re-run just those (sbatch --array={list} scripts/slurm/compare-array.sbatch) or pass --allow-partial",
                first.shard_count
            );
        }
        eprintln!(
            "corral: merge: writing a partial result without shards {list} of {}{unfinished_note}",
            first.shard_count
        );
    }
    let summary = write_outputs(out, &rows)?;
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
        "merged {} rows from {} shards into {}",
        rows.len(),
        finished.len(),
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
    let name = world_name(&args.world);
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
    for (settings, variant) in points.iter().zip(&variants) {
        let rows = run_trials(variant, &name, &plan, jobs, &|| bar.inc(1))?;
        for row in rows {
            let values: Vec<&str> = settings.iter().map(|(_, v)| v.as_str()).collect();
            csv.push_str(&format!("{},{}\n", values.join(","), row.to_csv()));
            runs += 1;
        }
    }
    bar.finish_and_clear();
    let out = args
        .out
        .unwrap_or_else(|| default_output(&args.world, "sweep"));
    std::fs::create_dir_all(&out).with_context(|| format!("{}: cannot create", out.display()))?;
    let path = out.join("sweep.csv");
    corral::files::write_atomically(&path, csv.as_bytes())?;
    outln!(
        "{runs} runs ({} settings x {} trials) on {jobs} threads in {:.2} s: {}",
        points.len(),
        plan.len(),
        started.elapsed().as_secs_f64(),
        path.display()
    );
    Ok(ExitCode::SUCCESS)
}
