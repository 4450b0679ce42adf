//! `corral compare`: every contender over the same seeds, its tables, plots and the check against a baseline.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use corral::WorldSpec;
use corral::experiments::{
    COMPARE_OUTPUTS, ContenderOrder, FigureOptions, MANIFEST_FILE, PrecisionOn, PrecisionRule,
    ShardManifest, TrialResult, plan_trials, read_trials, run_to_precision, run_trials, table,
    write_outputs,
};
use corral::provenance::Provenance;

use super::arguments::{default_output, plural, with_faults};

use super::trial_options::*;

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
    /// Choose the number of trials by precision: run seeds in batches of
    /// --trials until every pair's 95% CI half-width is at most this many
    /// seconds (or --max-trials is reached).
    #[arg(long)]
    precision_s: Option<f64>,
    /// With --precision-s: the most seeds to run.
    #[arg(long, default_value_t = 1000)]
    max_trials: usize,
    /// With --precision-s: the difference whose interval is measured,
    /// restricted-mean (every seed, a miss counting the limit) or
    /// captured-pairs (the seeds both captured).
    #[arg(long, default_value = "restricted-mean", value_parser = PrecisionOn::parse)]
    precision_on: PrecisionOn,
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

/// Run every contender over the same seeds, write the study's outputs and,
/// given `--baseline`, check them against an earlier compare.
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
                noteln!(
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
    let _lock = prepare_output_directory(&out, "--out")?;
    let outputs = COMPARE_OUTPUTS.into_iter().chain([INVOCATION_FILE]);
    check_outputs(&out, outputs, &[&args.world], "--out")?;
    let rule = precision_rule(&args, shard)?;
    let started = Instant::now();
    let (rows, precision) = match rule {
        None => {
            let plan = plan_trials(
                &algorithms,
                args.trials.seed_base,
                args.trials.trials,
                shard,
            );
            let bar = progress(plan.len());
            let rows = run_trials(&spec, &plan, jobs, &|| bar.inc(1))?;
            bar.finish_and_clear();
            (rows, None)
        }
        Some(rule) => {
            let order = ContenderOrder::new(&study.algorithms, Some(&study.reference))?;
            let bar = progress(rule.max_trials * algorithms.len());
            let (rows, reached) = run_to_precision(
                &spec,
                &algorithms,
                &order,
                args.trials.seed_base,
                rule,
                jobs,
                &|| bar.inc(1),
            )?;
            bar.finish_and_clear();
            (rows, Some(reached))
        }
    };
    // A precision-chosen study is the study of the N it reached: its
    // outputs are those of `--trials N`.
    let mut study = study;
    if let Some(reached) = &precision {
        study.trials = reached.trials;
    }
    let wall = started.elapsed().as_secs_f64();
    let figures = FigureOptions {
        titles: args.trials.figure_titles,
    };
    let summary = write_outputs(&out, &rows, &study, &figures)?;
    let mut invocation = Invocation::here(Some(&args.world), Some(shard));
    invocation.precision = precision;
    invocation.write(&out)?;
    // Written last: the mark that this output is finished.
    let study_order = (study.algorithms.clone(), study.reference.clone());
    ShardManifest::new(study, shard, rows.len()).write(&out)?;
    out!("{}", table(&summary));
    if let Some(reached) = &precision {
        outln!("{}", reached.line());
    }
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
        plural(rows.len(), "run"),
        plural(jobs, "thread"),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// The precision rule the flags ask for (`None` without `--precision-s`).
fn precision_rule(
    args: &CompareArgs,
    shard: corral::experiments::Shard,
) -> anyhow::Result<Option<PrecisionRule>> {
    let Some(half_width_s) = args.precision_s else {
        return Ok(None);
    };
    if shard != corral::experiments::Shard::WHOLE {
        anyhow::bail!(
            "--precision-s: the stop is decided from every seed, so it cannot run one shard; run it whole, then shard with --trials set to the N it reached"
        );
    }
    Ok(Some(PrecisionRule::new(
        half_width_s,
        args.precision_on,
        args.trials.trials,
        args.max_trials,
    )?))
}

/// The baseline's summary.json must be the one its compare wrote: whole,
/// with the provenance of its shard.json and the seeds of its rows.
fn check_baseline_summary(
    dir: &Path,
    manifest: &ShardManifest,
    rows: &[TrialResult],
) -> anyhow::Result<()> {
    #[derive(serde::Deserialize)]
    struct BaselineSummary {
        provenance: Provenance,
        #[serde(flatten)]
        summary: corral::experiments::ComparisonSummary,
    }
    let path = dir.join("summary.json");
    let text = corral::files::read_regular_text(&path)?;
    let read: BaselineSummary = serde_json::from_str(&text).map_err(|e| {
        anyhow::anyhow!(
            "--baseline {}: {e} (not the summary.json a compare writes)",
            path.display()
        )
    })?;
    if read.provenance != manifest.provenance {
        let differences = read.provenance.differences(&manifest.provenance);
        anyhow::bail!(
            "--baseline {}: its provenance differs from {} ({}); the directory mixes two studies",
            path.display(),
            MANIFEST_FILE,
            differences.join("; ")
        );
    }
    let mut seeds: Vec<u64> = rows.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    if read.summary.seeds != seeds.len() {
        anyhow::bail!(
            "--baseline {}: says {} seeds, trials.csv holds {}",
            path.display(),
            read.summary.seeds,
            seeds.len()
        );
    }
    Ok(())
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
    check_baseline_summary(dir, &manifest, &rows)?;
    let differences = manifest.provenance.differences(study);
    if differences.is_empty() {
        noteln!(
            "corral: note: --baseline {}: the same study (build, world, faults, seeds)",
            dir.display()
        );
    } else {
        noteln!(
            "corral: note: --baseline {} differs from this run in:",
            dir.display()
        );
        for line in differences {
            noteln!("corral: note:   {line}");
        }
    }
    Ok(rows)
}
