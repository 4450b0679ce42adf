use corral::logging::{LogSink, McapSink, MemorySink, RunRecorder, run_info};
use std::path::Path;
use std::time::Instant;
fn main() {
    let spec = corral::WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let mut sim = corral::Simulation::new(&spec, None, None).unwrap();
    let mut recorder = RunRecorder::start(MemorySink::default(), &sim).unwrap();
    while sim.step_with(&mut recorder).unwrap().is_none() {}
    let mem = recorder.finish(&sim, false).unwrap();
    let info = run_info(&sim);
    let round = |d: &[u8], digits: i32| -> Vec<u8> {
        let mut v: serde_json::Value = serde_json::from_slice(d).unwrap();
        for (k, x) in v.as_object_mut().unwrap().iter_mut() {
            if ["x_cm", "y_cm", "heading_rad"].contains(&k.as_str()) {
                continue;
            }
            if let Some(f) = x.as_f64() {
                if x.is_f64() {
                    let r = if digits == 0 {
                        serde_json::json!(f as f32)
                    } else {
                        let m = 10f64.powi(digits);
                        serde_json::json!((f * m).round() / m)
                    };
                    *x = r;
                }
            }
        }
        serde_json::to_vec(&v).unwrap()
    };
    for skip in ["", "ROBOTS_ONLY", "ROBOTS_ONLY_Z", "NO_ROBOTS"] {
        let msgs: Vec<(u16, u64, Vec<u8>)> = mem
            .messages
            .iter()
            .map(|(c, t, d)| {
                let topic = &mem.channels[*c as usize].0;
                if (skip.starts_with("ROBOTS_ONLY") && topic != "/robots")
                    || (skip == "NO_ROBOTS" && topic == "/robots")
                {
                    return (u16::MAX, 0, vec![]);
                }
                if skip == "ROBOTS_ONLY_Z" {
                    let text = String::from_utf8(d.clone()).unwrap();
                    let z = regex_lite_free(&text);
                    return (*c, *t, z.into_bytes());
                }
                let d = if topic.starts_with("/robot/") && skip == "XX" {
                    round(
                        d,
                        match skip {
                            "F32" => 0,
                            "R4" => 4,
                            "R3" => 3,
                            _ => 2,
                        },
                    )
                } else {
                    d.clone()
                };
                (*c, *t, d)
            })
            .collect();
        if skip == "R3" {
            let m = msgs
                .iter()
                .find(|m| mem.channels[m.0 as usize].0 == "/robot/3/state" && m.1 > 3_000_000_000)
                .unwrap();
            println!("{}", String::from_utf8_lossy(&m.2));
        }
        let mut times = Vec::new();
        for _ in 0..21 {
            let t = Instant::now();
            let mut sink = McapSink::create(Path::new("/tmp/sink.mcap"), &info).unwrap();
            let ids: Vec<u16> = mem
                .channels
                .iter()
                .map(|(topic, schema)| sink.add_channel(topic, schema, "{}").unwrap())
                .collect();
            for (c, t, d) in msgs.iter().filter(|m| m.0 != u16::MAX) {
                let topic = &mem.channels[*c as usize].0;
                if skip == "ALL"
                    || (!skip.is_empty()
                        && topic.starts_with(skip)
                        && !(skip == "/robot/" && topic == "/robots"))
                {
                    continue;
                }
                sink.write(ids[*c as usize], *t, if skip == "TINY" { b"{}" } else { d })
                    .unwrap();
            }
            sink.finish(Default::default()).unwrap();
            times.push(t.elapsed().as_secs_f64() * 1e3);
        }
        times.sort_by(f64::total_cmp);
        println!(
            "skip {skip}: sink only: median {:.2} ms for {} messages {} bytes",
            times[10],
            mem.messages.len(),
            mem.messages.iter().map(|m| m.2.len()).sum::<usize>()
        );
    }
}

fn regex_lite_free(text: &str) -> String {
    // Replace every entity timestamp {"sec":S,"nsec":N} with zeros.
    let mut out = String::new();
    let mut rest = text;
    while let Some(i) = rest.find("{\"timestamp\":{\"sec\":") {
        out.push_str(&rest[..i]);
        let after = &rest[i..];
        let end = after.find('}').unwrap();
        out.push_str("{\"timestamp\":{\"sec\":0,\"nsec\":0}");
        rest = &after[end + 1..];
    }
    out.push_str(rest);
    out
}
