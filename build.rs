//! Records the git commit corral is built from (CORRAL_GIT_COMMIT), for the provenance of every output.

use std::path::Path;
use std::process::Command;

#[path = "src/commit_stamp.rs"]
mod commit_stamp;

fn git(args: &[&str]) -> Option<String> {
    let output = Command::new("git").args(args).output().ok()?;
    output
        .status
        .success()
        .then(|| String::from_utf8_lossy(&output.stdout).trim().to_owned())
}

fn main() {
    // Run again when the checkout moves or the sources change (which
    // rebuilds the crate anyway), so the commit and its dirty mark stay true.
    for path in [
        ".git/HEAD",
        ".git/index",
        ".git/packed-refs",
        "src",
        "Cargo.toml",
        "build.rs",
    ] {
        if Path::new(path).exists() {
            println!("cargo:rerun-if-changed={path}");
        }
    }
    if let Some(reference) = std::fs::read_to_string(".git/HEAD")
        .ok()
        .and_then(|head| head.strip_prefix("ref: ").map(|r| r.trim().to_owned()))
    {
        let path = format!(".git/{reference}");
        if Path::new(&path).exists() {
            println!("cargo:rerun-if-changed={path}");
        }
    }
    let checkout_present = Path::new(".git").exists();
    // --no-optional-locks: a plain `git status` in a fresh clone rewrites
    // .git/index (it refreshes the stat data checkout left), which this
    // script watches: the next cargo command would then rebuild the whole
    // crate for nothing.
    let answers = commit_stamp::GitAnswers {
        checkout_present,
        head: checkout_present
            .then(|| git(&["rev-parse", "--short=12", "HEAD"]))
            .flatten(),
        status: checkout_present
            .then(|| {
                git(&[
                    "--no-optional-locks",
                    "status",
                    "--porcelain",
                    "--untracked-files=no",
                ])
            })
            .flatten(),
    };
    let commit = commit_stamp::commit_stamp(&answers);
    let features: Vec<&str> = [
        ("CARGO_FEATURE_ENHANCED_DETERMINISM", "enhanced-determinism"),
        ("CARGO_FEATURE_PARALLEL", "parallel"),
    ]
    .into_iter()
    .filter(|(variable, _)| std::env::var_os(variable).is_some())
    .map(|(_, name)| name)
    .collect();
    // What `corral --version` prints: a container's binary and the host's
    // can be told apart by it.
    println!(
        "cargo:rustc-env=CORRAL_VERSION_TEXT={} ({}, features: {})",
        std::env::var("CARGO_PKG_VERSION").unwrap_or_default(),
        commit.as_deref().map_or_else(
            || "not built from git".to_owned(),
            |c| format!("commit {c}")
        ),
        if features.is_empty() {
            "default".to_owned()
        } else {
            features.join("+")
        }
    );
    println!(
        "cargo:rustc-env=CORRAL_GIT_COMMIT={}",
        commit.unwrap_or_default()
    );
}
