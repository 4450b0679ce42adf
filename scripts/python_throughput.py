#!/usr/bin/env python3
"""VectorEnv against `corral run`, like for like, on one core.

Both run the same world on the same seed and algorithm for the same
simulated time with nobody driven from Python (`controlled="none"`), so
both step the identical simulation: `corral run --no-log --duration D`
(the wall time its summary records, the run loop alone) and `corral.VectorEnv` with
one world (the step loop alone, timed in Python). Rounds alternate the two;
the table gives simulated seconds per wall second, the median of rounds,
and the ratio per round. Pin it to one core as the issue measures it:

    taskset -c 0 python3 scripts/python_throughput.py [world] [--rounds 5] [--duration 60]

Needs the package installed (`pip install ./python`) and target/release/corral.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time

import numpy as np

import corral


def corral_run(world, seed, algorithm, duration_s):
    # The summary's wall time, in full: the printed one has 3 decimals, a 3%
    # step on a 0.03 s run.
    with tempfile.TemporaryDirectory() as scratch:
        summary = os.path.join(scratch, "summary.json")
        subprocess.run(
            ["target/release/corral", "run", world, "--no-log", "--seed", str(seed),
             "--algorithm", algorithm, "--duration", str(duration_s), "--summary-json", summary],
            check=True, capture_output=True, text=True,
        )
        with open(summary) as f:
            s = json.load(f)
    return s["sim_time_s"] / s["wall_time_s"]


def vector_env(world, seed, algorithm, duration_s):
    batch = corral.VectorEnv(world=world, num_envs=1, controlled="none", algorithm=algorithm)
    batch.reset(seed=seed)
    period = corral.parallel_env(world=world, controlled="none").control_period_s
    steps = int(round(duration_s / period))
    actions = np.zeros((1, batch.num_agents, 2), dtype=np.float32)
    start = time.perf_counter()
    for _ in range(steps):
        batch.step(actions)
    return steps * period / (time.perf_counter() - start)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("world", nargs="?", default="worlds/paper.toml")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--algorithm", default="patrol")
    args = parser.parse_args()
    cli, python, ratios = [], [], []
    for _ in range(args.rounds):
        c = corral_run(args.world, args.seed, args.algorithm, args.duration)
        p = vector_env(args.world, args.seed, args.algorithm, args.duration)
        cli.append(c)
        python.append(p)
        ratios.append(p / c)
    print(f"{args.world}, {args.algorithm}, seed {args.seed}, {args.duration:g} simulated s, {args.rounds} rounds")
    print("| runner | simulated s per wall s, median | per round |")
    print("| --- | --- | --- |")
    print(f"| corral run --no-log | {statistics.median(cli):.0f} | {', '.join(f'{c:.0f}' for c in cli)} |")
    print(f"| VectorEnv, 1 world | {statistics.median(python):.0f} | {', '.join(f'{p:.0f}' for p in python)} |")
    print(f"| VectorEnv / corral run | {statistics.median(ratios):.2f} | {', '.join(f'{r:.2f}' for r in ratios)} |")


if __name__ == "__main__":
    main()
