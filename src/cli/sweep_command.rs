//! `corral sweep`: one compare at every combination of the swept settings.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use corral::WorldSpec;
use corral::experiments::{SweepAxis, combinations, plan_trials, run_trials, with_setting};

use super::arguments::{default_output, plural};

use super::trial_options::*;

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

/// The most combinations one sweep runs.
const MAX_SWEEP_POINTS: usize = 10_000;

/// Run one compare at every combination of the swept settings.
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
    // A finished compare output is not a sweep's to write into: it would
    // replace the compare's summary.json and leave its shard.json, so the
    // directory would still look like the finished compare.
    if out.join(corral::experiments::MANIFEST_FILE).exists() {
        anyhow::bail!(
            "--out {}: holds a finished compare output ({}); a sweep would replace its summary.json; give another --out",
            out.display(),
            corral::experiments::MANIFEST_FILE
        );
    }
    let _lock = prepare_output_directory(&out, "--out")?;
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
