"""Agent-steps per second of corral's Python environments on one core, and
what Python costs against corral's own binary on the same worlds.

    taskset -c 0 env RAYON_NUM_THREADS=1 python python/bench/bench_env.py

(python/bench/bench_vmas.py measures VMAS the same way.)

An agent-step is one agent through one control period (0.1 s of simulated
time, 6 physics steps). Every figure is the median of 3 repetitions.
"""

import argparse
import statistics
import subprocess
import time
from pathlib import Path

import numpy as np

import corral

ROOT = Path(__file__).resolve().parents[2]
PAPER = str(ROOT / "worlds" / "paper.toml")
CORRAL = str(ROOT / "target" / "release" / "corral")
PERIODS = 300  # 30 s of simulated time
BATCH = 64


def median_rate(run, repeats=3):
    rates = []
    for _ in range(repeats):
        started = time.perf_counter()
        count = run()
        rates.append(count / (time.perf_counter() - started))
    return statistics.median(rates)


def single():
    env = corral.parallel_env(world=PAPER, controlled="hunters")
    rng = np.random.default_rng(0)
    env.reset(seed=1)
    count = 0
    for _ in range(PERIODS):
        actions = {a: rng.uniform(-1, 1, 2).astype(np.float32) for a in env.agents}
        env.step(actions)
        count += len(actions)
    return count


def batched(controlled="hunters", algorithm=None):
    vec = corral.VectorEnv(world=PAPER, num_envs=BATCH, controlled=controlled, algorithm=algorithm)
    vec.reset(seed=1)
    rng = np.random.default_rng(0)
    agents = max(vec.num_agents, 1)
    for _ in range(PERIODS):
        vec.step(rng.uniform(-1, 1, (BATCH, vec.num_agents, 2)).astype(np.float32))
    return BATCH * PERIODS * (agents if controlled != "none" else 10)


def binary(algorithm):
    for seed in range(1, BATCH + 1):
        subprocess.run(
            [CORRAL, "run", PAPER, "--no-log", "--seed", str(seed), "--algorithm", algorithm,
             "--duration", str(PERIODS / 10)],
            check=True, capture_output=True,
        )
    return BATCH * PERIODS * 10


def main():
    argparse.ArgumentParser(description=__doc__).parse_args()
    rows = [
        ("parallel_env, 1 paper world, hunters from Python", median_rate(single)),
        (f"VectorEnv, {BATCH} paper worlds, hunters from Python", median_rate(batched)),
        (f"VectorEnv, {BATCH} paper worlds, built-in patrol (no agents)", median_rate(lambda: batched("none", "patrol"), 3)),
        (f"corral run --no-log, the same {BATCH} worlds, patrol", median_rate(lambda: binary("patrol"), 3)),
    ]
    for name, rate in rows:
        print(f"{name:<70} {rate:>12,.0f} agent-steps/s")


if __name__ == "__main__":
    main()
