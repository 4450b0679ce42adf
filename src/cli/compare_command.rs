//! `corral compare`: every contender over the same seeds, its tables, plots and the check against a baseline.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use corral::WorldSpec;
use corral::experiments::{
    COMPARE_OUTPUTS, ContenderOrder, FigureOptions, MANIFEST_FILE, ShardManifest, TrialResult,
    plan_trials, read_trials, run_trials, table, write_outputs,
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
