//! `inspect`, `diff` and `verify`: reading logs back.

use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;

use corral::logging::{LogFile, Verification, verify};

/// `corral contacts LOG [--csv FILE]`: one row per contact, as CSV on
/// standard output or into FILE (then a count by kind is printed).
pub(super) fn contacts(path: &Path, csv: Option<&Path>) -> anyhow::Result<ExitCode> {
    if let Some(out) = csv {
        corral::files::check_writable(out, &[path], "--csv")?;
    }
    let log = LogFile::open(path)?;
    let rows = corral::logging::contact_rows(&log)?;
    let text = corral::logging::contact_csv(&rows);
    match csv {
        None => out!("{text}"),
        Some(out) => {
            corral::files::write_atomically(out, text.as_bytes())?;
            let count = |kind: &str| rows.iter().filter(|r| r.other == kind).count();
            outln!(
                "{}: {} contacts ({} robot-robot, {} robot-wall, {} robot-obstacle) in {}",
                path.display(),
                rows.len(),
                count("robot"),
                count("wall"),
                count("obstacle"),
                out.display()
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

pub(super) fn inspect(path: &Path) -> anyhow::Result<ExitCode> {
    let log = LogFile::open(path)?;
    let overview = log.overview()?;
    outln!("{}: written by {}", path.display(), overview.library);
    let seconds = |ns: u64| ns as f64 * 1e-9;
    outln!(
        "{} messages from {:.3} s to {:.3} s (duration {:.3} s of simulated time)",
        overview.message_count,
        seconds(overview.start_ns),
        seconds(overview.end_ns),
        seconds(overview.end_ns.saturating_sub(overview.start_ns))
    );
    outln!("channels:");
    for (topic, schema, count) in &overview.channels {
        outln!("  {topic:<24} {schema:<24} {count:>8}");
    }
    for (name, entries) in &overview.metadata {
        outln!("metadata {name}:");
        for (key, value) in entries {
            outln!("  {key} = {value}");
        }
    }
    for (name, media_type, size) in &overview.attachments {
        outln!("attachment {name} ({media_type}, {size} bytes)");
    }
    match overview
        .metadata
        .get("corral.outcome")
        .and_then(|m| m.get("outcome"))
    {
        Some(outcome) => outln!("outcome: {outcome}"),
        None => outln!("outcome: not recorded"),
    }
    Ok(ExitCode::SUCCESS)
}

pub(super) fn diff_logs(
    a: &Path,
    b: &Path,
    tolerance_cm: f64,
    csv: Option<&Path>,
) -> anyhow::Result<ExitCode> {
    if !(tolerance_cm.is_finite() && tolerance_cm >= 0.0) {
        anyhow::bail!(
            "--tolerance-cm: must be a distance of 0 cm or more, got {}",
            corral::math::short_number(tolerance_cm)
        );
    }
    if let Some(out) = csv {
        corral::files::check_output(out, &[a, b], "--csv")?;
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
    outln!(
        "{} against {}: {} common frames, {} robots",
        b.display(),
        a.display(),
        found.frames,
        found.robots.len()
    );
    outln!(
        "robot  largest position difference   largest heading difference   largest energy difference"
    );
    for robot in &found.robots {
        outln!(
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
        Some((time_s, robot, cm)) => {
            outln!("first divergence ({what}): t = {time_s:.6} s, robot {robot}, {cm:.6} cm apart")
        }
        None => outln!("no divergence ({what})"),
    }
    for (log, (count, first)) in [(a, found.only_in_a), (b, found.only_in_b)] {
        if let Some(first) = first {
            outln!(
                "{count} frames only in {} (the first at {first:.3} s): the logs differ in length or rate",
                log.display()
            );
        }
    }
    let (a_end, b_end) = (&found.endings.a, &found.endings.b);
    let capture = |time: &str| match time {
        "null" => "no capture".to_owned(),
        "not recorded" => "capture not recorded".to_owned(),
        t => format!("capture {t} s"),
    };
    outln!(
        "endings: {} ({}) and {} ({}): {}",
        a_end.0,
        capture(&a_end.1),
        b_end.0,
        capture(&b_end.1),
        if found.endings.agree() {
            "agree"
        } else {
            "differ"
        }
    );
    let within = found.within_tolerance();
    outln!(
        "{}",
        if within {
            "within tolerance"
        } else {
            "beyond tolerance"
        }
    );
    Ok(ExitCode::from(if within { 0 } else { 1 }))
}

pub(super) fn verify_log(path: &Path, world: Option<&Path>) -> anyhow::Result<ExitCode> {
    let log = LogFile::open(path)?;
    match verify(&log, world)? {
        Verification::Identical { frames, poses } => {
            outln!(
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
            outln!(
                "{}: diverged at t = {time_s:.6} s, robot {robot}: {detail}{note}",
                path.display()
            );
            Ok(ExitCode::from(1))
        }
        Verification::Incomplete { detail } => {
            outln!("{}: cannot be verified: {detail}", path.display());
            Ok(ExitCode::from(1))
        }
    }
}
