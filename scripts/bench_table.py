#!/usr/bin/env python3
"""The README's scale table from `cargo bench --bench step`'s results.

Reads every target/criterion/**/new/{benchmark,estimates}.json of the
`step/<world>/<hunters>` groups and prints a markdown table: median ms per
step of the hunt and of a patrol of the same robots, each against a bare
rapier step of the same bodies and velocities, robot-steps per second and
the real-time factor. Usage: python3 scripts/bench_table.py [target/criterion]
"""
import json
import sys
from pathlib import Path

STEPS_PER_ITERATION = 30  # benches/step.rs MEASURED_STEPS
DT_S = 1.0 / 60.0  # the worlds' physics step

root = Path(sys.argv[1] if len(sys.argv) > 1 else "target/criterion")
results = {}
for bench in root.glob("**/new/benchmark.json"):
    meta = json.loads(bench.read_text())
    group = meta["group_id"]
    if not group.startswith("step/"):
        continue
    estimates = json.loads((bench.parent / "estimates.json").read_text())
    ms_per_step = estimates["median"]["point_estimate"] / 1e6 / STEPS_PER_ITERATION
    _, world, hunters = group.split("/")
    results.setdefault((int(hunters), world), {})[meta["function_id"]] = ms_per_step

print("| hunters (targets) | world | patrol, ms/step | hunt, ms/step | hunt / patrol | hunt robot-steps/s | hunt real-time factor | bare rapier, ms/step (hunt's velocities) | hunt / bare rapier | patrol / bare rapier |")
print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
for (hunters, world), r in sorted(results.items()):
    robots = hunters + hunters // 10
    hunt, patrol = r.get("hunt"), r.get("patrol")
    bare_hunt, bare_patrol = r.get("bare_rapier_hunt"), r.get("bare_rapier_patrol")
    if None in (hunt, patrol, bare_hunt, bare_patrol):
        continue
    print(
        f"| {hunters:,} ({hunters // 10:,}) | {world} | {patrol:.3f} | {hunt:.3f} | {hunt / patrol:.2f}x "
        f"| {robots / (hunt / 1e3):,.0f} | {DT_S / (hunt / 1e3):.1f}x | {bare_hunt:.3f} "
        f"| {hunt / bare_hunt:.2f}x | {patrol / bare_patrol:.2f}x |"
    )
