//! Command-line parsing (clap) and the subcommands that drive the library.

/// `println!` to standard output that returns a write error (a full disk,
/// a closed terminal) to the caller instead of panicking.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let text = format!($($arg)*);
        writeln!(std::io::stdout(), "{}", $crate::cli::printable(&text, true))
            .map_err($crate::cli::stdout_error)?;
    }};
}

/// `print!` to standard output, as [`outln!`].
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let text = format!($($arg)*);
        write!(std::io::stdout(), "{}", $crate::cli::printable(&text, true))
            .map_err($crate::cli::stdout_error)?;
    }};
}

/// `eprintln!` of one note line, with any control character from a file
/// or an argument shown escaped.
macro_rules! noteln {
    ($($arg:tt)*) => {{
        let text = format!($($arg)*);
        eprintln!("{}", $crate::cli::printable(&text, false));
    }};
}

/// A failed write to standard output, as the one-line error `main` prints.
pub(crate) fn stdout_error(error: std::io::Error) -> anyhow::Error {
    anyhow::anyhow!("cannot write to standard output: {error}")
}

mod arguments;
mod compare_command;
mod log_commands;
mod merge_command;
mod printable;
mod reproduce_command;
mod run_command;
mod sweep_command;
mod trial_options;

pub(crate) use printable::printable;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use corral::WorldSpec;
use corral::logging::{ArenaExtent, foxglove_layout};
use corral::world::plan_spawn;

use compare_command::{CompareArgs, compare};
use log_commands::{contacts, diff_logs, inspect, verify_log};
use merge_command::merge;
use reproduce_command::{ReproduceArgs, reproduce};
use run_command::{RunArgs, run_world};
use sweep_command::{SweepArgs, sweep};

/// corral: physics-based multi-robot encirclement simulator.
#[derive(Debug, Parser)]
#[command(name = "corral", version = env!("CORRAL_VERSION_TEXT"), about, long_about = None)]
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
    /// Every contact a log holds, one CSV row each (time, pair, point,
    /// normal, impact speed, peak force, impulse, duration).
    Contacts {
        /// The MCAP log.
        log: PathBuf,
        /// Write the table here instead of standard output.
        #[arg(long)]
        csv: Option<PathBuf>,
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
        /// Write the layout to this file (whole or not at all) instead of
        /// standard output.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Rewrite what an interrupted or full-disk run wrote (a `.partial-*`
    /// file, or a log cut short) as a finished, indexed log that inspect,
    /// diff and Foxglove read.
    Recover {
        /// The unfinished log.
        partial: PathBuf,
        /// Where to write the finished log.
        #[arg(long)]
        out: PathBuf,
    },
    /// Run a world at its physics step and at successive halvings of it and
    /// report how far each summary quantity moves (exit 0 when the world's
    /// step is converged, 1 when it is not).
    Converge {
        /// The world file (TOML).
        world: PathBuf,
        /// The seed (default: the world's).
        #[arg(long)]
        seed: Option<u64>,
        /// The hunters' algorithm (default: the world's).
        #[arg(long)]
        algorithm: Option<String>,
        /// How many steps to try: dt, dt/2, ... dt/2^(levels-1).
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(2..=6))]
        levels: u32,
    },
    /// Run algorithms on the same seeds in parallel and compare them (the paper's Figs. 9 and 10).
    Compare(CompareArgs),
    /// Sweep world parameters (`--set key=v1,v2`), one CSV row per run.
    Sweep(SweepArgs),
    /// Judge the paper's claims (faster, steadier, cheaper, no blind angle)
    /// under each condition they depend on; write runs/reproduce/report.md.
    Reproduce(ReproduceArgs),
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
        /// Give each figure a title (as the shards' `compare --figure-titles`).
        #[arg(long)]
        figure_titles: bool,
    },
}

/// Parse arguments and run. Errors are bad input; `main` maps them to exit code 2.
pub fn run() -> anyhow::Result<ExitCode> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) if !error.use_stderr() => {
            // --help and --version: clap's own text, exit 0.
            let _ = error.print();
            return Ok(ExitCode::SUCCESS);
        }
        Err(error)
            if error.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand =>
        {
            // `corral` alone: the help screen, as an error.
            let _ = error.print();
            return Ok(ExitCode::from(2));
        }
        Err(error) => anyhow::bail!("{}", one_line_usage_error(&error.render().to_string())),
    };
    let code = run_command(cli.command)?;
    // What print! left in the buffer must reach its reader too.
    std::io::Write::flush(&mut std::io::stdout()).map_err(stdout_error)?;
    Ok(code)
}

/// clap's multi-line error as one line: its first line, with the usage it
/// names, if any.
fn one_line_usage_error(rendered: &str) -> String {
    let mut lines = rendered.lines().map(str::trim).filter(|l| !l.is_empty());
    let mut first = lines
        .next()
        .unwrap_or("bad arguments")
        .trim_start_matches("error: ")
        .to_owned();
    // "the following required arguments were not provided:" names them
    // on the lines after it, up to the usage.
    if first.ends_with(':') {
        let named: Vec<&str> = lines
            .by_ref()
            .take_while(|l| !l.starts_with("Usage: "))
            .collect();
        if !named.is_empty() {
            first = format!("{} {}", first, named.join(", "));
        }
    }
    let usage = rendered
        .lines()
        .map(str::trim)
        .find_map(|l| l.strip_prefix("Usage: "));
    match usage {
        Some(usage) => format!("{first} (usage: {usage}; see --help)"),
        None => first,
    }
}

fn run_command(command: CommandLine) -> anyhow::Result<ExitCode> {
    match command {
        CommandLine::Check { world } => {
            let spec = WorldSpec::load(&world)?;
            let mut rng =
                <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(spec.file.seed);
            let spawn = plan_spawn(&spec, &mut rng)?;
            outln!(
                "{}: ok ({}, {}, {}, algorithm {})",
                world.display(),
                arguments::plural(spawn.hunters.len(), "hunter"),
                arguments::plural(spawn.targets.len(), "target"),
                arguments::plural(spec.file.obstacles.len(), "obstacle"),
                spec.file.algorithm.name()
            );
            Ok(ExitCode::SUCCESS)
        }
        CommandLine::Run(args) => run_world(args),
        CommandLine::Contacts { log, csv } => contacts(&log, csv.as_deref()),
        CommandLine::Inspect { log } => inspect(&log),
        CommandLine::Verify { log, world } => verify_log(&log, world.as_deref()),
        CommandLine::Diff {
            a,
            b,
            tolerance_cm,
            csv,
        } => diff_logs(&a, &b, tolerance_cm, csv.as_deref()),
        CommandLine::Converge {
            world,
            seed,
            algorithm,
            levels,
        } => {
            let algorithm = algorithm
                .map(|name| arguments::parse_algorithm(&name))
                .transpose()
                .map_err(|problem| anyhow::anyhow!("--algorithm: {problem}"))?;
            let report =
                corral::experiments::step_convergence_of(&world, seed, algorithm, levels as usize)?;
            out!("{}", report.to_text());
            Ok(if report.converged() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
        CommandLine::Recover { partial, out } => {
            let recovery = corral::logging::recover(&partial, &out)?;
            outln!(
                "{}: {} messages on {} channels up to {:.3} s, {} metadata records, {} attachments; {}",
                out.display(),
                recovery.messages,
                recovery.channels,
                recovery.last_log_time_ns.map_or(0.0, |t| t as f64 * 1e-9),
                recovery.metadata,
                recovery.attachments,
                match &recovery.stopped {
                    Some(why) => format!("the file ends inside its last record ({why})"),
                    None => "read to the end of its data".to_owned(),
                }
            );
            for skip in &recovery.skipped {
                eprintln!("corral: recover skipped {}", skip.text());
            }
            // Exit 1: a finished log was written, but damaged data was
            // left out of it.
            Ok(if recovery.dropped_data() {
                ExitCode::from(1)
            } else {
                ExitCode::SUCCESS
            })
        }
        CommandLine::Compare(args) => compare(args),
        CommandLine::Sweep(args) => sweep(args),
        CommandLine::Reproduce(args) => reproduce(args),
        CommandLine::Merge {
            shards,
            out,
            allow_partial,
            figure_titles,
        } => merge(
            &shards,
            &out,
            allow_partial,
            &corral::experiments::FigureOptions {
                titles: figure_titles,
            },
        ),
        CommandLine::Layout { world, out } => {
            if let Some(path) = &out {
                let inputs: Vec<&std::path::Path> = world.iter().map(PathBuf::as_path).collect();
                corral::files::check_output(path, &inputs, "--out")?;
            }
            let arena = match world {
                Some(world) => {
                    let spec = WorldSpec::load(&world)?;
                    ArenaExtent {
                        width_cm: spec.file.arena.width_cm,
                        height_cm: spec.file.arena.height_cm,
                        wall_thickness_cm: spec.file.arena.wall_thickness_cm,
                        robot_count: spec.file.hunters.count + spec.file.targets.count,
                    }
                }
                None => ArenaExtent::default(),
            };
            let json =
                serde_json::to_string_pretty(&foxglove_layout(arena)).expect("layout serialises");
            match &out {
                Some(path) => corral::files::write_atomically(path, (json + "\n").as_bytes())?,
                None => outln!("{json}"),
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}
