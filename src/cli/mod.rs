//! Command-line parsing (clap) and the subcommands that drive the library.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::Context;
use clap::{Parser, Subcommand};

use corral::experiments::{
    MANIFEST_FILE, Shard, ShardManifest, SweepAxis, TrialResult, combinations, plan_trials,
    read_trials, run_trials, table, with_setting, write_outputs,
};
use corral::logging::{ArenaExtent, LogFile, RunRecorder, Verification, foxglove_layout, verify};
use corral::world::{Algorithm, plan_spawn};
use corral::{Simulation, WorldSpec};

/// corral: physics-based multi-robot encirclement simulator.
#[derive(Debug, Parser)]
#[command(name = "corral", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: CommandLine,
}

#[derive(Debug, Subcommand)]
enum CommandLine {
    /// Simulate a world file and print a summary.
    Run(RunArgs),
    /// Validate a world file (parse, check every key, try the spawn) without running it.
    Check {
        /// The world file (TOML).
        world: PathBuf,
    },
    /// Show a log's channels, message counts, duration, metadata and outcome.
    Inspect {
        /// An MCAP file written by `corral run`.
        log: PathBuf,
    },
    /// Re-run a log's world and seed and check every logged pose bit for bit
    /// (exit 1 and name the first diverging time and robot otherwise).
    Verify {
        /// An MCAP file written by `corral run`.
        log: PathBuf,
        /// Replay this world file instead of the one attached to the log.
        #[arg(long)]
        world: Option<PathBuf>,
    },
    /// Compare two logs of one world frame by frame: per robot the largest
    /// position, heading and energy difference and when, the first divergence
    /// beyond --tolerance-cm, and whether the captures agree (exit 0 within
    /// tolerance, 1 beyond it, 2 for bad input).
    Diff {
        /// The reference log.
        a: PathBuf,
        /// The log compared with it.
        b: PathBuf,
        /// Position difference allowed, cm (0: every pose bit for bit).
        #[arg(long, default_value_t = 0.0)]
        tolerance_cm: f64,
        /// Write the deviation over time (one row per frame and robot) here.
        #[arg(long)]
        csv: Option<PathBuf>,
    },
    /// Print a Foxglove layout for corral logs (`corral layout worlds/paper.toml > corral.json`),
    /// its 3D view fitted to the world's arena (the paper's arena without one).
    Layout {
        /// The world whose arena the 3D view shows whole.
        world: Option<PathBuf>,
    },
    /// Run algorithms on the same seeds in parallel and compare them (the paper's Figs. 9 and 10).
    Compare(CompareArgs),
    /// Sweep world parameters (`--set key=v1,v2`), one CSV row per run.
    Sweep(SweepArgs),
    /// Combine shard outputs of `compare --shard` into one trials.csv, summary and plots.
    Merge {
        /// Output directories of the shards.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Where to write the merged outputs.
        #[arg(long)]
        out: PathBuf,
        /// Write what the finished shards hold even if some are missing or
        /// incomplete (the result then has no shard.json).
        #[arg(long)]
        allow_partial: bool,
    },
}

#[derive(Debug, clap::Args)]
struct TrialArgs {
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
struct CompareArgs {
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
struct SweepArgs {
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
const MAX_TRIALS: usize = 1_000_000;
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

fn compare(args: CompareArgs) -> anyhow::Result<ExitCode> {
    let (algorithms, shard, jobs) = trial_settings(&args.trials)?;
    let spec = with_faults(WorldSpec::load(&args.world)?, &args.faults)?;
    // Read before the run: a missing or broken baseline is bad input, found at once.
    let baseline = match &args.baseline {
        Some(dir) => Some(read_trials(&dir.join("trials.csv"))?),
        None => None,
    };
    let name = world_name(&args.world);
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
    let out = args
        .out
        .unwrap_or_else(|| default_output(&args.world, "compare"));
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
    print!("{}", table(&summary));
    if let Some(baseline) = &baseline {
        let changes = corral::experiments::compare_to_baseline(baseline, &rows);
        if changes.is_empty() {
            anyhow::bail!(
                "--baseline {}: shares no algorithm with this run",
                args.baseline.as_ref().expect("given").display()
            );
        }
        print!("{}", corral::experiments::baseline_table(&changes));
    }
    println!(
        "{} runs on {jobs} threads in {wall:.2} s; outputs in {}",
        plan.len(),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn merge(shards: &[PathBuf], out: &Path, allow_partial: bool) -> anyhow::Result<ExitCode> {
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
    let mut rows: Vec<TrialResult> = Vec::new();
    for (dir, manifest) in &finished {
        let shard_rows = read_trials(&dir.join("trials.csv"))?;
        if shard_rows.len() != manifest.rows {
            anyhow::bail!(
                "merge: {}: trials.csv has {} rows, its {MANIFEST_FILE} says {}",
                dir.display(),
                shard_rows.len(),
                manifest.rows
            );
        }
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
    print!("{}", table(&summary));
    println!(
        "merged {} rows from {} shards into {}",
        rows.len(),
        finished.len(),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn sweep(args: SweepArgs) -> anyhow::Result<ExitCode> {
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
    std::fs::write(&path, csv).with_context(|| format!("{}: cannot write", path.display()))?;
    println!(
        "{runs} runs ({} settings x {} trials) on {jobs} threads in {:.2} s: {}",
        points.len(),
        plan.len(),
        started.elapsed().as_secs_f64(),
        path.display()
    );
    Ok(ExitCode::SUCCESS)
}

#[derive(Debug, clap::Args)]
struct RunArgs {
    /// The world file (TOML).
    world: PathBuf,
    /// Seed of the run's RNG stream (default: the world file's `seed`).
    #[arg(long)]
    seed: Option<u64>,
    /// Time limit in simulated seconds (replaces the world's timing.max_time_s).
    #[arg(long)]
    duration: Option<f64>,
    /// Hunter algorithm (default: the world file's `algorithm`).
    #[arg(long, value_parser = parse_algorithm)]
    algorithm: Option<Algorithm>,
    /// Also write the summary as JSON to this file.
    #[arg(long)]
    summary_json: Option<PathBuf>,
    /// Write the MCAP log here (default: runs/<world>-<algorithm>-seed<N>.mcap).
    #[arg(long, conflicts_with = "no_log")]
    out: Option<PathBuf>,
    /// Write no log.
    #[arg(long)]
    no_log: bool,
    /// Add a fault, written as the keys of a `[[faults]]` entry, e.g.
    /// --fault 'kind = "stop", robot = "leader", at_s = 10' (repeatable).
    #[arg(long = "fault")]
    faults: Vec<String>,
    /// Serve the run live over the Foxglove WebSocket protocol, paced at
    /// real time x --speed (the log file is still written unless --no-log).
    #[arg(long)]
    live: bool,
    /// Check invariants after every step (robots inside the arena, overlaps,
    /// wheel speeds, energy, finite state); stop at the first violation, report it, exit 1.
    #[arg(long)]
    check_invariants: bool,
    /// Port of the live server (with --live; 0 picks a free one).
    #[arg(long, default_value_t = 8765, requires = "live")]
    port: u16,
    /// Live pace: simulated seconds per wall-clock second (with --live).
    #[arg(long, default_value_t = 1.0, requires = "live")]
    speed: f64,
}

/// `spec` with the `--fault` entries added (validated like the world's own).
fn with_faults(spec: WorldSpec, faults: &[String]) -> anyhow::Result<WorldSpec> {
    if faults.is_empty() {
        return Ok(spec);
    }
    #[derive(serde::Deserialize)]
    struct One {
        fault: corral::world::FaultFile,
    }
    let mut file = spec.file;
    for text in faults {
        let one: One = toml::from_str(&format!("fault = {{ {text} }}")).map_err(|e| {
            anyhow::anyhow!(
                "--fault `{}`: {}",
                text.replace('\n', " "),
                e.message().replace('\n', " ")
            )
        })?;
        file.faults.push(one.fault);
    }
    Ok(WorldSpec::from_file(&spec.path, file)?)
}

fn parse_algorithm(text: &str) -> Result<Algorithm, String> {
    match text {
        "adaptive" => Ok(Algorithm::Adaptive),
        "rigid" => Ok(Algorithm::Rigid),
        "patrol" => Ok(Algorithm::Patrol),
        "scripted" => Ok(Algorithm::Scripted),
        other => Err(format!(
            "unknown algorithm `{other}` (adaptive, rigid, patrol, scripted)"
        )),
    }
}

/// Parse arguments and run. Errors are bad input; `main` maps them to exit code 2.
pub fn run() -> anyhow::Result<ExitCode> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) => {
            let code = if error.use_stderr() { 2 } else { 0 };
            let _ = error.print();
            return Ok(ExitCode::from(code));
        }
    };
    match cli.command {
        CommandLine::Check { world } => {
            let spec = WorldSpec::load(&world)?;
            let mut rng =
                <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(spec.file.seed);
            let spawn = plan_spawn(&spec, &mut rng)?;
            println!(
                "{}: ok ({} hunters, {} targets, {} obstacles, algorithm {})",
                world.display(),
                spawn.hunters.len(),
                spawn.targets.len(),
                spec.file.obstacles.len(),
                spec.file.algorithm.name()
            );
            Ok(ExitCode::SUCCESS)
        }
        CommandLine::Run(args) => run_world(args),
        CommandLine::Inspect { log } => inspect(&log),
        CommandLine::Verify { log, world } => verify_log(&log, world.as_deref()),
        CommandLine::Diff {
            a,
            b,
            tolerance_cm,
            csv,
        } => diff_logs(&a, &b, tolerance_cm, csv.as_deref()),
        CommandLine::Compare(args) => compare(args),
        CommandLine::Sweep(args) => sweep(args),
        CommandLine::Merge {
            shards,
            out,
            allow_partial,
        } => merge(&shards, &out, allow_partial),
        CommandLine::Layout { world } => {
            let arena = match world {
                Some(world) => {
                    let spec = WorldSpec::load(&world)?;
                    ArenaExtent {
                        width_cm: spec.file.arena.width_cm,
                        height_cm: spec.file.arena.height_cm,
                    }
                }
                None => ArenaExtent::default(),
            };
            println!(
                "{}",
                serde_json::to_string_pretty(&foxglove_layout(arena)).expect("layout serialises")
            );
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn inspect(path: &Path) -> anyhow::Result<ExitCode> {
    let log = LogFile::open(path)?;
    let overview = log.overview()?;
    println!("{}: written by {}", path.display(), overview.library);
    let seconds = |ns: u64| ns as f64 * 1e-9;
    println!(
        "{} messages from {:.3} s to {:.3} s (duration {:.3} s of simulated time)",
        overview.message_count,
        seconds(overview.start_ns),
        seconds(overview.end_ns),
        seconds(overview.end_ns.saturating_sub(overview.start_ns))
    );
    println!("channels:");
    for (topic, schema, count) in &overview.channels {
        println!("  {topic:<24} {schema:<24} {count:>8}");
    }
    for (name, entries) in &overview.metadata {
        println!("metadata {name}:");
        for (key, value) in entries {
            println!("  {key} = {value}");
        }
    }
    for (name, media_type, size) in &overview.attachments {
        println!("attachment {name} ({media_type}, {size} bytes)");
    }
    match overview
        .metadata
        .get("corral.outcome")
        .and_then(|m| m.get("outcome"))
    {
        Some(outcome) => println!("outcome: {outcome}"),
        None => println!("outcome: not recorded"),
    }
    Ok(ExitCode::SUCCESS)
}

fn diff_logs(
    a: &Path,
    b: &Path,
    tolerance_cm: f64,
    csv: Option<&Path>,
) -> anyhow::Result<ExitCode> {
    if !(tolerance_cm.is_finite() && tolerance_cm >= 0.0) {
        anyhow::bail!("--tolerance-cm: must be a distance of 0 cm or more, got {tolerance_cm}");
    }
    if let Some(out) = csv {
        for input in [a, b] {
            refuse_output_over_input(out, input, "--csv")?;
        }
    }
    let (log_a, log_b) = (LogFile::open(a)?, LogFile::open(b)?);
    let found = corral::logging::diff(&log_a, &log_b, tolerance_cm)?;
    if let Some(path) = csv {
        let mut text =
            String::from("time_s,robot,position_diff_cm,heading_diff_rad,energy_used_diff\n");
        for d in &found.deviations {
            text.push_str(&format!(
                "{},{},{},{},{}\n",
                d.time_s, d.robot, d.position_cm, d.heading_rad, d.energy_used
            ));
        }
        corral::files::write_atomically(path, text.as_bytes())
            .with_context(|| format!("{}: cannot write the deviation CSV", path.display()))?;
    }
    println!(
        "{} against {}: {} common frames, {} robots",
        b.display(),
        a.display(),
        found.frames,
        found.robots.len()
    );
    println!(
        "robot  largest position difference   largest heading difference   largest energy difference"
    );
    for robot in &found.robots {
        println!(
            "{:>5}  {:>12.6} cm at {:>9.3} s   {:>10.6} rad at {:>9.3} s   {:>10.3e} at {:>9.3} s",
            robot.robot,
            robot.position_cm.value,
            robot.position_cm.time_s,
            robot.heading_rad.value,
            robot.heading_rad.time_s,
            robot.energy_used.value,
            robot.energy_used.time_s
        );
    }
    let what = if tolerance_cm > 0.0 {
        format!("beyond {tolerance_cm} cm")
    } else {
        "bit for bit".to_owned()
    };
    match found.first_divergence {
        Some((time_s, robot, cm)) => println!(
            "first divergence ({what}): t = {time_s:.6} s, robot {robot}, {cm:.6} cm apart"
        ),
        None => println!("no divergence ({what})"),
    }
    let (a_end, b_end) = (&found.endings.a, &found.endings.b);
    println!(
        "endings: {} (capture {} s) and {} (capture {} s): {}",
        a_end.0,
        a_end.1,
        b_end.0,
        b_end.1,
        if found.endings.agree() {
            "agree"
        } else {
            "differ"
        }
    );
    let within = found.within_tolerance();
    println!(
        "{}",
        if within {
            "within tolerance"
        } else {
            "beyond tolerance"
        }
    );
    Ok(ExitCode::from(if within { 0 } else { 1 }))
}

fn verify_log(path: &Path, world: Option<&Path>) -> anyhow::Result<ExitCode> {
    let log = LogFile::open(path)?;
    match verify(&log, world)? {
        Verification::Identical { frames, poses } => {
            println!(
                "{}: identical: {poses} poses in {frames} frames reproduced bit for bit",
                path.display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Verification::Diverged {
            time_s,
            robot,
            detail,
            build_note,
        } => {
            let note = build_note.map_or_else(String::new, |n| format!(" ({n})"));
            println!(
                "{}: diverged at t = {time_s:.6} s, robot {robot}: {detail}{note}",
                path.display()
            );
            Ok(ExitCode::from(1))
        }
        Verification::Incomplete { detail } => {
            println!("{}: cannot be verified: {detail}", path.display());
            Ok(ExitCode::from(1))
        }
    }
}

fn world_stem(world: &Path) -> String {
    world
        .file_stem()
        .map_or_else(|| "world".into(), |s| s.to_string_lossy().into_owned())
}

/// Default output directory of `compare` and `sweep`: runs/<kind>-<world stem>.
fn default_output(world: &Path, kind: &str) -> PathBuf {
    PathBuf::from("runs").join(format!("{kind}-{}", world_stem(world)))
}

/// Refuse to write `output` where `input` is (the log would replace the world file).
fn refuse_output_over_input(output: &Path, input: &Path, what: &str) -> anyhow::Result<()> {
    if let (Ok(out), Ok(input)) = (output.canonicalize(), input.canonicalize())
        && out == input
    {
        anyhow::bail!(
            "{what} {}: is the input {}; refusing to overwrite it",
            output.display(),
            input.display()
        );
    }
    Ok(())
}

/// Default log path: runs/<world stem>-<algorithm>-seed<N>.mcap.
fn default_log_path(world: &Path, algorithm: Algorithm, seed: u64) -> PathBuf {
    PathBuf::from("runs").join(format!(
        "{}-{}-seed{seed}.mcap",
        world_stem(world),
        algorithm.name()
    ))
}

fn run_world(args: RunArgs) -> anyhow::Result<ExitCode> {
    if let Some(duration) = args.duration
        && !(duration.is_finite() && duration > 0.0)
    {
        anyhow::bail!("--duration: must be a positive number of seconds, got {duration}");
    }
    if !(args.speed.is_finite() && args.speed > 0.0 && args.speed <= 1e6) {
        anyhow::bail!(
            "--speed: must be a positive factor of real time up to 1e6, got {}",
            args.speed
        );
    }
    let mut spec = with_faults(WorldSpec::load(&args.world)?, &args.faults)?;
    if let Some(duration) = args.duration {
        // --duration is this run's time limit, replacing timing.max_time_s.
        spec.file.timing.max_time_s = duration;
    }
    let mut simulation = Simulation::new(&spec, args.seed, args.algorithm)?;
    let log_path = (!args.no_log).then(|| {
        args.out
            .clone()
            .unwrap_or_else(|| default_log_path(&args.world, simulation.algorithm, simulation.seed))
    });
    if let Some(out) = &log_path {
        refuse_output_over_input(out, &args.world, "--out")?;
    }
    // Ctrl-C stops the run between steps so the log is finished, not cut.
    let interrupted = Arc::new(AtomicBool::new(false));
    {
        let flag = Arc::clone(&interrupted);
        let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    }
    let duration = args.duration.unwrap_or(spec.file.timing.max_time_s);
    let end_step = (duration / spec.dt_s()).round() as u64;
    let started = Instant::now();
    let mut recorder = match (&log_path, args.live) {
        (Some(path), _) => Some(RunRecorder::to_file(path, &simulation)?),
        (None, true) => Some(RunRecorder::without_file(&simulation)?),
        (None, false) => None,
    };
    if let Some(recorder) = recorder.as_mut().filter(|_| args.live) {
        let port = recorder.serve("127.0.0.1", args.port)?;
        println!(
            "live: in Foxglove, Open connection → Foxglove WebSocket → ws://127.0.0.1:{port} \
             (layout: corral layout {}); Ctrl-C ends the run",
            args.world.display()
        );
        use std::io::Write;
        let _ = std::io::stdout().flush();
    }
    let pace = args.live.then(|| (Instant::now(), args.speed));
    let mut invariants = args
        .check_invariants
        .then(corral::metrics::InvariantCheck::new);
    let mut failure = None;
    while simulation.steps() < end_step && !interrupted.load(Ordering::SeqCst) {
        if invariants.as_ref().is_some_and(|c| c.violation().is_some()) {
            break;
        }
        if let Some((start, speed)) = pace {
            // Live: no faster than real time x --speed.
            let due = std::time::Duration::from_secs_f64(simulation.time_s() / speed);
            if let Some(wait) = due.checked_sub(start.elapsed()) {
                std::thread::sleep(wait);
            }
        }
        let step = match (recorder.as_mut(), invariants.as_mut()) {
            (Some(recorder), Some(check)) => {
                simulation.step_with(&mut corral::metrics::BothLogs(check, recorder))
            }
            (Some(recorder), None) => simulation.step_with(recorder),
            (None, Some(check)) => simulation.step_with(check),
            (None, None) => Ok(simulation.step()),
        };
        match step {
            Ok(Some(_)) => break,
            Ok(None) => {}
            Err(error) => {
                failure = Some(error);
                break;
            }
        }
    }
    let was_interrupted = interrupted.load(Ordering::SeqCst);
    let finished = recorder.map(|recorder| recorder.finish(&simulation, was_interrupted));
    if let Some(error) = failure {
        // The first error is the one to report; say where the log went.
        let note = match (&finished, &log_path) {
            (Some(Ok(_)), Some(path)) => format!(
                "; the run stopped at {:.2} s and its log up to then is finished in {}",
                simulation.time_s(),
                path.display()
            ),
            (Some(Err(_)), Some(path)) => format!(
                "; the run stopped at {:.2} s; what was written is in {} (not finished)",
                simulation.time_s(),
                corral::files::partial_path(path).display()
            ),
            _ => String::new(),
        };
        anyhow::bail!("{error}{note}");
    }
    if let Some(Err(error)) = finished {
        return Err(error.into());
    }
    let summary = simulation.summary(started.elapsed().as_secs_f64());
    print!("{}", summary.to_text());
    if was_interrupted {
        println!(
            "interrupted at {:.2} s of simulated time",
            simulation.time_s()
        );
    }
    if let Some(path) = &log_path {
        println!("log: {}", path.display());
    }
    if let Some(path) = &args.summary_json {
        let json = serde_json::to_string_pretty(&summary).context("serialising the summary")?;
        std::fs::write(path, json + "\n")
            .with_context(|| format!("{}: cannot write summary", path.display()))?;
    }
    if let Some(check) = &invariants {
        match check.violation() {
            Some(violation) => {
                println!("invariant violated: {violation}");
                return Ok(ExitCode::from(1));
            }
            None => println!("invariants held over {} steps", check.steps_checked()),
        }
    }
    Ok(if was_interrupted {
        ExitCode::from(130)
    } else {
        ExitCode::SUCCESS
    })
}
