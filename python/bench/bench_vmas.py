"""VMAS on CPU beside python/bench/bench_env.py: its simple_tag scenario with
10 adversaries (the paper's 10 hunters) and 1 good agent, 300 steps, in one
world and in 64 batched, one thread. VMAS integrates point masses with
penalty-force contacts in torch; corral runs rapier's rigid-body solver (6
physics steps per 0.1 s control period), tyre grip and parry sensing.
Needs vmas and torch, which CI does not install:

    python3 -m venv vmas-venv && vmas-venv/bin/pip install vmas
    taskset -c 0 vmas-venv/bin/python python/bench/bench_vmas.py
"""

import statistics
import time

import torch
import vmas

torch.set_num_threads(1)
BATCH, PERIODS, ADVERSARIES = 64, 300, 10


def rate(num_envs):
    env = vmas.make_env(scenario="simple_tag", num_envs=num_envs, device="cpu", continuous_actions=True,
                        num_good_agents=1, num_adversaries=ADVERSARIES, num_landmarks=0, seed=0)
    env.reset()
    started = time.perf_counter()
    for _ in range(PERIODS):
        env.step([torch.rand(num_envs, 2) * 2 - 1 for _ in env.agents])
    return num_envs * PERIODS * ADVERSARIES / (time.perf_counter() - started)


for n in (1, BATCH):
    print(f"VMAS simple_tag, {n} world(s), {ADVERSARIES} adversaries: "
          f"{statistics.median(rate(n) for _ in range(3)):,.0f} adversary-steps/s")
