//! `run`: one world to its end, logged to MCAP or served live to Foxglove.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::Context;

use corral::logging::RunRecorder;
use corral::world::Algorithm;
use corral::{Simulation, WorldSpec};

use super::arguments::{default_log_path, parse_algorithm, with_faults};

#[derive(Debug, clap::Args)]
pub(super) struct RunArgs {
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
    /// With --live: end as the run ends, instead of keeping the connection
    /// open until Ctrl-C (for scripts).
    #[arg(long, requires = "live")]
    exit_at_end: bool,
    /// Live pace: simulated seconds per wall-clock second (with --live).
    #[arg(long, default_value_t = 1.0, requires = "live")]
    speed: f64,
}

pub(super) fn run_world(args: RunArgs) -> anyhow::Result<ExitCode> {
    if let Some(duration) = args.duration
        && !(duration.is_finite() && duration > 0.0)
    {
        anyhow::bail!(
            "--duration: must be a positive number of seconds, got {}",
            corral::math::short_number(duration)
        );
    }
    if !(args.speed.is_finite() && (1e-6..=1e6).contains(&args.speed)) {
        anyhow::bail!(
            "--speed: must be a factor of real time from 1e-6 to 1e6, got {}",
            corral::math::short_number(args.speed)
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
        corral::files::check_output(out, &[&args.world], "--out")?;
    }
    if let Some(path) = &args.summary_json {
        // Checked before the run: the summary replaces neither the world
        // nor the log, nor anything but a regular file.
        let mut inputs: Vec<&std::path::Path> = vec![&args.world];
        inputs.extend(log_path.as_deref());
        corral::files::check_writable(path, &inputs, "--summary-json")?;
        if log_path.as_deref() == Some(path.as_path()) {
            anyhow::bail!(
                "--summary-json {}: is the log's --out; give the summary its own path",
                path.display()
            );
        }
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
    if let Some(recorder_ref) = recorder.as_mut().filter(|_| args.live) {
        let port = match recorder_ref.serve("127.0.0.1", args.port) {
            Ok(port) => port,
            Err(error) => {
                // Nothing was run: leave whatever is at --out as it was.
                if let Some(recorder) = recorder.take() {
                    recorder.discard();
                }
                return Err(error.into());
            }
        };
        outln!(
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
            // In short naps, so Ctrl-C or SIGTERM ends the run within one
            // at any --speed.
            let due = std::time::Duration::try_from_secs_f64(simulation.time_s() / speed)
                .unwrap_or(std::time::Duration::MAX);
            while let Some(wait) = due.checked_sub(start.elapsed()) {
                if interrupted.load(Ordering::SeqCst) {
                    break;
                }
                std::thread::sleep(wait.min(std::time::Duration::from_millis(50)));
            }
            if interrupted.load(Ordering::SeqCst) {
                break;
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
    if was_interrupted {
        simulation.interrupt();
    }
    if args.live && !was_interrupted && failure.is_none() && !args.exit_at_end {
        if let Some(recorder) = recorder.as_mut() {
            recorder.linger_after_the_end(Arc::clone(&interrupted));
        }
        outln!(
            "live: the run is over at {:.2} s; the connection stays open, with its final state in the viewers connected now, until Ctrl-C",
            simulation.time_s()
        );
        use std::io::Write;
        let _ = std::io::stdout().flush();
    }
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
    out!("{}", summary.to_text());
    if was_interrupted {
        outln!(
            "interrupted at {:.2} s of simulated time",
            simulation.time_s()
        );
    }
    if let Some(path) = &log_path {
        outln!("log: {}", path.display());
    }
    if let Some(path) = &args.summary_json {
        #[derive(serde::Serialize)]
        struct SummaryFile<'a> {
            provenance: corral::provenance::RunProvenance,
            #[serde(flatten)]
            summary: &'a corral::metrics::RunSummary,
        }
        let file = SummaryFile {
            provenance: corral::provenance::RunProvenance::of(&simulation),
            summary: &summary,
        };
        let json = serde_json::to_string_pretty(&file).context("serialising the summary")?;
        corral::files::write_atomically(path, (json + "\n").as_bytes())?;
    }
    if let Some(check) = &invariants {
        match check.violation() {
            Some(violation) => {
                outln!("invariant violated: {violation}");
                return Ok(ExitCode::from(1));
            }
            None => outln!("invariants held over {} steps", check.steps_checked()),
        }
    }
    Ok(if was_interrupted {
        ExitCode::from(130)
    } else {
        ExitCode::SUCCESS
    })
}
