//! `corral reproduce`: the paper's claims under each condition, one compare per condition and one report (Markdown with the figures, and summary.json).

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use serde::Serialize;

use corral::WorldSpec;
use corral::experiments::{
    CONDITIONS, Condition, ConditionResult, ContenderCounts, ContenderOrder, FigureOptions,
    PrecisionOn, PrecisionRule, claims_table, judge, run_to_precision, with_setting, write_outputs,
};
use corral::files::write_atomically;
use corral::provenance::Provenance;
use corral::world::Algorithm;

use super::trial_options::{job_count, prepare_output_directory, progress, world_name};

#[derive(Debug, clap::Args)]
pub(super) struct ReproduceArgs {
    /// Where the conditions' world files are (paper.toml, border.toml, corner.toml).
    #[arg(long, default_value = "worlds")]
    worlds: PathBuf,
    /// The report's directory: report.md, summary.json and one compare
    /// output per condition.
    #[arg(long, default_value = "runs/reproduce")]
    out: PathBuf,
    /// Each condition runs seeds until the paired restricted-mean
    /// difference's 95% half-width is at most this, s.
    #[arg(long, default_value_t = 2.0)]
    precision_s: f64,
    /// Seeds per batch.
    #[arg(long, default_value_t = 100)]
    batch: usize,
    /// The most seeds a condition runs.
    #[arg(long, default_value_t = 800)]
    max_trials: usize,
    /// Parallel runs (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only this condition (repeatable): paper-mechanical,
    /// paper-electrical, wall-aware, keeps-escaping, border, corner, dt-240.
    #[arg(long = "only")]
    only: Vec<String>,
}

/// `summary.json`: the rule, then each condition's verdicts.
#[derive(Serialize)]
struct ReproduceSummary<'a> {
    corral_version: &'a str,
    git_commit: Option<&'a str>,
    claim_level: f64,
    conditions: &'a [ConditionResult],
}

/// The conditions `--only` names, in the report's order.
fn chosen(only: &[String]) -> anyhow::Result<Vec<Condition>> {
    for name in only {
        if !CONDITIONS.iter().any(|c| c.slug == name) {
            let names: Vec<&str> = CONDITIONS.iter().map(|c| c.slug).collect();
            anyhow::bail!(
                "--only {name}: no such condition; expected one of {}",
                names.join(", ")
            );
        }
    }
    Ok(CONDITIONS
        .into_iter()
        .filter(|c| only.is_empty() || only.iter().any(|o| o == c.slug))
        .collect())
}

/// The condition's world: the file with its keys set.
fn condition_world(worlds: &Path, condition: &Condition) -> anyhow::Result<WorldSpec> {
    let spec = WorldSpec::load(&worlds.join(condition.world))?;
    if condition.settings.is_empty() {
        return Ok(spec);
    }
    let settings: Vec<(String, String)> = condition
        .settings
        .iter()
        .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
        .collect();
    Ok(with_setting(&spec, &settings)?)
}

/// Run every chosen condition, write the report and print its table.
pub(super) fn reproduce(args: ReproduceArgs) -> anyhow::Result<ExitCode> {
    let conditions = chosen(&args.only)?;
    let rule = PrecisionRule::new(
        args.precision_s,
        PrecisionOn::RestrictedMean,
        args.batch,
        args.max_trials,
    )?;
    let jobs = job_count(args.jobs)?;
    // Every world is loaded and checked before the first run.
    let worlds: Vec<WorldSpec> = conditions
        .iter()
        .map(|c| condition_world(&args.worlds, c))
        .collect::<anyhow::Result<_>>()?;
    let _lock = prepare_output_directory(&args.out, "--out")?;
    let algorithms = [Algorithm::Adaptive, Algorithm::Rigid];
    let names: Vec<String> = algorithms.iter().map(|a| a.name().to_owned()).collect();
    let order = ContenderOrder::new(&names, None)?;
    let started = Instant::now();
    let mut results = Vec::new();
    for (condition, spec) in conditions.iter().zip(&worlds) {
        let bar = progress(rule.max_trials * algorithms.len());
        let (rows, reached) =
            run_to_precision(spec, &algorithms, &order, 1, rule, jobs, &|| bar.inc(1))?;
        bar.finish_and_clear();
        let overrides: Vec<String> = condition
            .settings
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        let study = Provenance {
            overrides: overrides.clone(),
            algorithms: names.clone(),
            reference: names[0].clone(),
            seed_base: 1,
            trials: reached.trials,
            ..Provenance::of_this_build(&world_name(Path::new(condition.world)), &spec.source)
        };
        let summary = write_outputs(
            &args.out.join(condition.slug),
            &rows,
            &study,
            &FigureOptions::default(),
        )?;
        results.push(ConditionResult {
            slug: condition.slug.to_owned(),
            name: condition.name.to_owned(),
            note: condition.note.to_owned(),
            world: std::iter::once(condition.world.to_owned())
                .chain(overrides)
                .collect::<Vec<_>>()
                .join(" "),
            precision: reached,
            detectable_effect_s: summary
                .paired
                .first()
                .and_then(|p| p.restricted_mean_s.detectable_effect),
            claims: judge(&summary, condition.at_a_wall),
            contenders: ContenderCounts::of(&summary),
        });
    }
    let table = claims_table(&results);
    write_report(&args, &results, &table)?;
    outln!("{table}");
    outln!(
        "{} conditions in {:.1} s; report in {}",
        results.len(),
        started.elapsed().as_secs_f64(),
        args.out.join("report.md").display()
    );
    Ok(ExitCode::SUCCESS)
}

/// `report.md` and `summary.json` under `--out`.
fn write_report(
    args: &ReproduceArgs,
    results: &[ConditionResult],
    table: &str,
) -> anyhow::Result<()> {
    let build = Provenance::of_this_build("", "");
    let mut report = format!(
        "# The paper's claims, reproduced\n\ncorral {} ({}). Adaptive against rigid on the same seeds 1 .. N per condition; N grows in batches of {} until the paired restricted-mean difference's 95% half-width is at most {} s (at most {} seeds). A claim holds when its test finds the paper's direction at the {} level: faster and no blind angle by the paired restricted mean time to capture over every seed (a miss counts the time limit; Wilcoxon p), steadier by Brown-Forsythe on the captured times (bootstrap interval of the difference in standard deviations), cheaper by the paired energy over the seeds both captured. Effects are adaptive - rigid.\n\n{table}\n",
        build.corral_version,
        build.git_commit.as_deref().map_or_else(
            || "not built from git".to_owned(),
            |c| format!("commit {c}")
        ),
        args.batch,
        args.precision_s,
        args.max_trials,
        corral::experiments::CLAIM_LEVEL,
    );
    for result in results {
        report.push_str(&format!(
            "## {}\n\n{} `{}`, {} seeds: {}. Outputs in `{}/`.\n\n![time]({}/time.svg) ![still free]({}/survival.svg) ![energy]({}/energy.svg)\n\n",
            result.name,
            result.note,
            result.world,
            result.precision.trials,
            result
                .contenders
                .iter()
                .map(ContenderCounts::text)
                .collect::<Vec<_>>()
                .join(", "),
            result.slug,
            result.slug,
            result.slug,
            result.slug
        ));
    }
    write_atomically(&args.out.join("report.md"), report.as_bytes())?;
    let summary = ReproduceSummary {
        corral_version: &build.corral_version,
        git_commit: build.git_commit.as_deref(),
        claim_level: corral::experiments::CLAIM_LEVEL,
        conditions: results,
    };
    let json = serde_json::to_string_pretty(&summary).expect("the summary serialises") + "\n";
    write_atomically(&args.out.join("summary.json"), json.as_bytes())?;
    Ok(())
}
