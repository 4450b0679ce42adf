//! `corral merge`: shards of one study joined into the output an unsharded run would have written.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use corral::experiments::{
    FigureOptions, MANIFEST_FILE, ShardManifest, TrialResult, read_trials, table, write_outputs,
};

use super::arguments::plural;

use super::trial_options::*;

/// Join the outputs of a study's shards into `out`, checked to be one study.
pub(super) fn merge(
    shards: &[PathBuf],
    out: &Path,
    allow_partial: bool,
    figures: &FigureOptions,
) -> anyhow::Result<ExitCode> {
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
        let differences = first.provenance.differences(&manifest.provenance);
        if !differences.is_empty() || manifest.shard_count != first.shard_count {
            let mut problems = differences;
            if manifest.shard_count != first.shard_count {
                problems.push(format!(
                    "shard count: {} -> {}",
                    first.shard_count, manifest.shard_count
                ));
            }
            anyhow::bail!(
                "merge: {} and {} are shards of different runs ({})",
                first_dir.display(),
                dir.display(),
                problems.join("; ")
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
    if let Some(dir) = shards.iter().find(|dir| same_directory(dir, out)) {
        anyhow::bail!(
            "merge --out {}: is the shard {}; refusing to overwrite an input",
            out.display(),
            dir.display()
        );
    }
    let mut rows: Vec<TrialResult> = Vec::new();
    let mut inputs = Vec::new();
    for (dir, manifest) in &finished {
        if let Ok(text) = corral::files::read_regular_text(&dir.join(INVOCATION_FILE))
            && let Ok(value) = serde_json::from_str::<serde_json::Value>(&text)
        {
            inputs.push(value);
        }
        let path = dir.join("trials.csv");
        let shard_rows = read_trials(&path)?;
        manifest.check_rows(&shard_rows, &path)?;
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
        let which = if missing.len() == 1 {
            format!("shard {list} of {} is", first.shard_count)
        } else {
            format!("shards {list} of {} are", first.shard_count)
        };
        if !allow_partial {
            // The Slurm re-run line only where Slurm runs.
            let rerun = if std::env::var_os("SLURM_JOB_ID").is_some()
                || std::env::var_os("SLURM_ARRAY_JOB_ID").is_some()
            {
                format!("sbatch --array={list} scripts/slurm/compare-array.sbatch")
            } else {
                format!(
                    "compare ... --shard I/{} for each missing I",
                    first.shard_count
                )
            };
            anyhow::bail!(
                "merge: {which} missing or incomplete{unfinished_note}; re-run just those ({rerun}) or pass --allow-partial"
            );
        }
        noteln!("corral: merge: writing a partial result: {which} missing{unfinished_note}");
    }
    // Made only once every row is checked: bad input leaves nothing behind.
    let _lock = prepare_output_directory(out, "merge --out")?;
    let summary = write_outputs(out, &rows, &first.provenance, figures)?;
    let mut invocation = Invocation::here(None, None);
    invocation.inputs = inputs;
    invocation.write(out)?;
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
    out!("{}", table(&summary));
    outln!(
        "merged {} from {} into {}",
        plural(rows.len(), "row"),
        plural(finished.len(), "shard"),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}
