//! Command-line parsing (clap) and the subcommands that drive the library.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Parser, Subcommand};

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
}

#[derive(Debug, clap::Args)]
struct RunArgs {
    /// The world file (TOML).
    world: PathBuf,
    /// Seed of the run's RNG stream (default: the world file's `seed`).
    #[arg(long)]
    seed: Option<u64>,
    /// Simulated seconds to run at most (default: the world's timing.max_time_s).
    #[arg(long)]
    duration: Option<f64>,
    /// Hunter algorithm (default: the world file's `algorithm`).
    #[arg(long, value_parser = parse_algorithm)]
    algorithm: Option<Algorithm>,
    /// Also write the summary as JSON to this file.
    #[arg(long)]
    summary_json: Option<PathBuf>,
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
    }
}

fn run_world(args: RunArgs) -> anyhow::Result<ExitCode> {
    if let Some(duration) = args.duration {
        if !(duration.is_finite() && duration > 0.0) {
            anyhow::bail!("--duration: must be a positive number of seconds, got {duration}");
        }
    }
    let spec = WorldSpec::load(&args.world)?;
    let mut simulation = Simulation::new(&spec, args.seed, args.algorithm)?;
    let summary = simulation.run_to_end(args.duration);
    print!("{}", summary.to_text());
    if let Some(path) = &args.summary_json {
        let json = serde_json::to_string_pretty(&summary).context("serialising the summary")?;
        std::fs::write(path, json + "\n")
            .with_context(|| format!("{}: cannot write summary", path.display()))?;
    }
    Ok(ExitCode::SUCCESS)
}
