//! The Kubernetes Indexed Job in `scripts/kubernetes/compare-job.yaml`
//! cannot run here (no cluster), so it is checked as far as it can be: it
//! is valid YAML, its completions are its shard count, its pods share a
//! ReadWriteMany claim mounted where they write, and its command, with the
//! Job's environment, is one corral runs.

use std::process::Command;

use yaml_rust2::{Yaml, YamlLoader};

use crate::common;

fn manifest() -> Vec<Yaml> {
    let text = std::fs::read_to_string("scripts/kubernetes/compare-job.yaml").unwrap();
    YamlLoader::load_from_str(&text).expect("the manifest is valid YAML")
}

fn of_kind<'a>(docs: &'a [Yaml], kind: &str) -> &'a Yaml {
    docs.iter()
        .find(|d| d["kind"].as_str() == Some(kind))
        .unwrap_or_else(|| panic!("no {kind} in the manifest"))
}

#[test]
fn the_job_runs_one_shard_per_index_into_a_volume_every_pod_can_write() {
    let docs = manifest();
    let job = of_kind(&docs, "Job");
    let spec = &job["spec"];
    assert_eq!(spec["completionMode"].as_str(), Some("Indexed"));
    let completions = spec["completions"].as_i64().unwrap();
    let parallelism = spec["parallelism"].as_i64().unwrap();
    assert!(parallelism >= 1 && parallelism <= completions);
    let pod = &spec["template"]["spec"];
    assert_eq!(pod["restartPolicy"].as_str(), Some("Never"));
    let container = &pod["containers"][0];
    let env: Vec<(String, String)> = container["env"]
        .as_vec()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e["name"].as_str().unwrap().to_owned(),
                e["value"].as_str().unwrap().to_owned(),
            )
        })
        .collect();
    let var = |name: &str| {
        env.iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.clone())
            .unwrap_or_else(|| panic!("the Job sets no {name}"))
    };
    let shards: i64 = var("SHARDS").parse().unwrap();
    assert_eq!(shards, completions, "one completion per shard");
    let trials: i64 = var("TRIALS").parse().unwrap();
    assert!(trials >= shards, "every shard has a seed");
    let script = container["args"][0].as_str().unwrap();
    assert!(
        script.contains("--shard \"${JOB_COMPLETION_INDEX}/${SHARDS}\""),
        "{script}"
    );
    assert!(
        script.contains("--out \"/results/${JOB_COMPLETION_INDEX}\""),
        "{script}"
    );
    let mount = &container["volumeMounts"][0];
    assert_eq!(mount["mountPath"].as_str(), Some("/results"));
    let volume = pod["volumes"]
        .as_vec()
        .unwrap()
        .iter()
        .find(|v| v["name"] == mount["name"])
        .expect("the mounted volume is declared");
    let claim = volume["persistentVolumeClaim"]["claimName"]
        .as_str()
        .unwrap();
    let pvc = of_kind(&docs, "PersistentVolumeClaim");
    assert_eq!(pvc["metadata"]["name"].as_str(), Some(claim));
    let modes: Vec<&str> = pvc["spec"]["accessModes"]
        .as_vec()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap())
        .collect();
    assert_eq!(
        modes,
        ["ReadWriteMany"],
        "every pod writes the one claim at once"
    );

    // The pod's command, as the image's shell runs it, with index 0 of a
    // small study (the Job's own would take hours), writing where the pod would.
    let results = common::fresh_dir("k8s");
    let local = script
        .replace("/results", &results.display().to_string())
        .replacen("corral ", &format!("{} ", env!("CARGO_BIN_EXE_corral")), 1);
    common::run_ok(
        Command::new("sh")
            .args(["-c", &local])
            .env("JOB_COMPLETION_INDEX", "0")
            .env("WORLD", var("WORLD"))
            .env("TRIALS", "4")
            .env("SHARDS", "2")
            .env("JOBS", "1"),
    );
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(results.join("0/shard.json")).unwrap())
            .unwrap();
    assert_eq!(
        (
            manifest["shard_index"].as_i64(),
            manifest["shard_count"].as_i64()
        ),
        (Some(0), Some(2))
    );
}
