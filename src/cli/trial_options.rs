//! What `compare`, `sweep` and `merge` share: the trial flags, their checks, progress, provenance and the invocation record.

use std::path::Path;

use anyhow::Context;

use corral::experiments::{ContenderOrder, MAX_TRIALS, Shard};
use corral::provenance::Provenance;
use corral::world::Algorithm;

use super::arguments::parse_algorithm;

#[derive(Debug, clap::Args)]
pub(super) struct TrialArgs {
    /// Trials (seeds) per algorithm.
    #[arg(long, default_value_t = 40)]
    pub(super) trials: usize,
    /// First seed; trial k uses seed-base + k.
    #[arg(long, default_value_t = 1)]
    pub(super) seed_base: u64,
    /// Comma-separated algorithms, all run on the same seeds; tables, rows
    /// and figures keep this order.
    #[arg(long, default_value = "adaptive,rigid")]
    algorithms: String,
    /// The algorithm every other is paired against (default: the first).
    #[arg(long)]
    reference: Option<String>,
    /// Give each figure a title (off by default: a paper's caption says it).
    #[arg(long)]
    pub(super) figure_titles: bool,
    /// Parallel runs (default: all cores). Each run stays single-threaded.
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only the I-th (0-based) of N disjoint slices of the seeds, e.g. 0/4.
    #[arg(long)]
    shard: Option<String>,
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

/// The most threads `--jobs` starts.
const MAX_JOBS: usize = 1024;

/// Validated trial settings: algorithms, shard, job count.
pub(super) fn trial_settings(args: &TrialArgs) -> anyhow::Result<(Vec<Algorithm>, Shard, usize)> {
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
    Ok((algorithms, shard, job_count(args.jobs)?))
}

/// The threads `--jobs` asks for, checked (default: all cores).
pub(super) fn job_count(jobs: Option<usize>) -> anyhow::Result<usize> {
    Ok(match jobs {
        Some(0) => anyhow::bail!("--jobs: must be at least 1"),
        Some(jobs) if jobs > MAX_JOBS => {
            anyhow::bail!("--jobs: at most {MAX_JOBS} threads, got {jobs}")
        }
        Some(jobs) => jobs,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    })
}

/// A progress bar on a terminal, nothing otherwise.
pub(super) fn progress(total: usize) -> indicatif::ProgressBar {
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

pub(super) fn world_name(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// The study's record: this build, the world and what changed it, the
/// contenders and the seeds.
pub(super) fn provenance(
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
    /// For a compare with --precision-s: the rule and how N was reached.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub precision: Option<corral::experiments::PrecisionReached>,
}

pub(super) const INVOCATION_FILE: &str = "invocation.json";

impl Invocation {
    pub(super) fn here(world_path: Option<&Path>, shard: Option<Shard>) -> Self {
        Self {
            command_line: std::env::args_os()
                .map(|a| a.to_string_lossy().into_owned())
                .collect(),
            working_directory: std::env::current_dir()
                .map(|d| d.display().to_string())
                .unwrap_or_default(),
            world_path: world_path.map(|p| p.display().to_string()),
            shard: shard.map(|s| format!("{}/{}", s.index, s.count)),
            inputs: Vec::new(),
            precision: None,
        }
    }

    pub(super) fn write(&self, dir: &Path) -> anyhow::Result<()> {
        let text = serde_json::to_string_pretty(self).expect("an invocation serialises") + "\n";
        corral::files::write_atomically(&dir.join(INVOCATION_FILE), text.as_bytes())?;
        Ok(())
    }
}

/// Make `out`, lock it against a second writer, and check it takes files,
/// before any run. The lock is held as long as the guard returned lives.
pub(super) fn prepare_output_directory(
    out: &Path,
    flag: &str,
) -> anyhow::Result<corral::experiments::OutputLock> {
    std::fs::create_dir_all(out)
        .with_context(|| format!("{flag} {}: cannot create", out.display()))?;
    let lock = corral::experiments::OutputLock::acquire(out, flag)?;
    corral::files::check_writable(&out.join("trials.csv"), &[], flag)?;
    Ok(lock)
}

/// Check, before any run, that every file named in `names` can be written
/// in `out` and is none of `inputs` (a world file named `summary.json` in
/// its own output directory is refused, not overwritten).
pub(super) fn check_outputs<'a>(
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

/// Two paths that name the same existing directory.
pub(super) fn same_directory(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}
