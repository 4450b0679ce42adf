//! Command-line parsing (clap) and the subcommands that drive the library.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::Context;
use clap::{Parser, Subcommand};

use corral::logging::{
    LogFile, McapSink, RunRecorder, Verification, foxglove_layout, run_info, verify,
};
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
    /// Print a Foxglove layout for corral logs (`corral layout > corral.json`).
    Layout,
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
        CommandLine::Layout => {
            println!(
                "{}",
                serde_json::to_string_pretty(&foxglove_layout()).expect("layout serialises")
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
        } => {
            println!(
                "{}: diverged at t = {time_s:.6} s, robot {robot}: {detail}",
                path.display()
            );
            Ok(ExitCode::from(1))
        }
    }
}

/// Default log path: runs/<world stem>-<algorithm>-seed<N>.mcap.
fn default_log_path(world: &Path, algorithm: Algorithm, seed: u64) -> PathBuf {
    let stem = world
        .file_stem()
        .map_or_else(|| "world".into(), |s| s.to_string_lossy().into_owned());
    PathBuf::from("runs").join(format!("{stem}-{}-seed{seed}.mcap", algorithm.name()))
}

fn run_world(args: RunArgs) -> anyhow::Result<ExitCode> {
    if let Some(duration) = args.duration {
        if !(duration.is_finite() && duration > 0.0) {
            anyhow::bail!("--duration: must be a positive number of seconds, got {duration}");
        }
    }
    let mut spec = WorldSpec::load(&args.world)?;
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
    // Ctrl-C stops the run between steps so the log is finished, not cut.
    let interrupted = Arc::new(AtomicBool::new(false));
    {
        let flag = Arc::clone(&interrupted);
        let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    }
    let duration = args.duration.unwrap_or(spec.file.timing.max_time_s);
    let end_step = (duration / spec.dt_s()).round() as u64;
    let started = Instant::now();
    let mut recorder = match &log_path {
        Some(path) => Some(RunRecorder::start_threaded(
            McapSink::create(path, &run_info(&simulation))?,
            &simulation,
        )?),
        None => None,
    };
    let mut failure = None;
    while simulation.steps() < end_step && !interrupted.load(Ordering::SeqCst) {
        let step = match recorder.as_mut() {
            Some(recorder) => simulation.step_with(recorder),
            None => Ok(simulation.step()),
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
    if let Some(recorder) = recorder {
        recorder.finish(&simulation, was_interrupted)?;
    }
    if let Some(error) = failure {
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
    Ok(if was_interrupted {
        ExitCode::from(130)
    } else {
        ExitCode::SUCCESS
    })
}
