//! Where logging time goes (development aid): `cargo run --release --example log_cost`.
//! Times the paper world's run alone, with frames captured and dropped, with
//! JSON encoding into a sink that discards it, and with encoding plus zstd
//! MCAP writing, all on one thread; medians of 15 runs of each.
use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use corral::logging::{Frame, LogSink, McapSink, RunRecorder, run_info};
use corral::simulation::RunLog;

/// Counts bytes and drops them.
struct NullSink(usize, Vec<u8>);

impl LogSink for NullSink {
    fn add_channel(&mut self, _: &str, _: &str, _: &str) -> corral::Result<u16> {
        Ok(0)
    }
    fn write(&mut self, _: u16, _: u64, data: &[u8]) -> corral::Result<()> {
        self.0 += data.len();
        Ok(())
    }
    fn write_encoded(
        &mut self,
        _: u16,
        _: u64,
        encode: &mut dyn FnMut(&mut Vec<u8>),
    ) -> corral::Result<()> {
        self.1.clear();
        encode(&mut self.1);
        self.0 += self.1.len();
        Ok(())
    }
    fn finish(&mut self, _: BTreeMap<String, String>) -> corral::Result<()> {
        Ok(())
    }
}

/// Takes a snapshot at the log rate and drops it.
struct CaptureOnly(u64);

impl RunLog for CaptureOnly {
    fn record(&mut self, sim: &corral::Simulation) -> corral::Result<()> {
        if sim.steps().is_multiple_of(self.0) {
            std::hint::black_box(Frame::capture(sim));
        }
        Ok(())
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let spec = corral::WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let steps_per_frame = (1.0 / (spec.file.logging.rate_hz * spec.dt_s())).round() as u64;
    let mut times: [Vec<f64>; 4] = Default::default();
    let mut bytes = 0;
    for _ in 0..15 {
        let t = Instant::now();
        let mut sim = corral::Simulation::new(&spec, None, None).unwrap();
        while sim.step().is_none() {}
        times[0].push(t.elapsed().as_secs_f64() * 1e3);

        let t = Instant::now();
        let mut sim = corral::Simulation::new(&spec, None, None).unwrap();
        let mut capture = CaptureOnly(steps_per_frame);
        while sim.step_with(&mut capture).unwrap().is_none() {}
        times[1].push(t.elapsed().as_secs_f64() * 1e3);

        let t = Instant::now();
        let mut sim = corral::Simulation::new(&spec, None, None).unwrap();
        let mut recorder = RunRecorder::start(NullSink(0, Vec::new()), &sim).unwrap();
        while sim.step_with(&mut recorder).unwrap().is_none() {}
        bytes = recorder.finish(&sim, false).unwrap().0;
        times[2].push(t.elapsed().as_secs_f64() * 1e3);

        let t = Instant::now();
        let mut sim = corral::Simulation::new(&spec, None, None).unwrap();
        let path = std::env::temp_dir().join("corral-log-cost.mcap");
        let sink = McapSink::create(&path, &run_info(&sim)).unwrap();
        let mut recorder = RunRecorder::start(sink, &sim).unwrap();
        while sim.step_with(&mut recorder).unwrap().is_none() {}
        recorder.finish(&sim, false).unwrap();
        times[3].push(t.elapsed().as_secs_f64() * 1e3);
    }
    let [sim, capture, json, mcap] = times.map(median);
    println!(
        "medians of 15, one thread: simulation {sim:.2} ms; + frame capture {:.2} ms; + JSON encoding {:.2} ms ({bytes} bytes); + MCAP zstd writing {:.2} ms",
        capture - sim,
        json - capture,
        mcap - json
    );
}
