"""Many corral worlds stepped together in Rust, on all cores, as numpy arrays.

``VectorEnv(world, num_envs)`` holds ``num_envs`` environments of one
world, each run single-threaded, the batch spread over Rust threads
(rayon): no Python loop per agent or per world. Observations are
``(num_envs, num_agents, obs_dim)`` float32, actions ``(num_envs,
num_agents, 2)``, rewards ``(num_envs, num_agents)``, terminations and
truncations ``(num_envs,)``. An environment whose episode ends is reset at
once with the next unused seed (Gymnasium's same-step autoreset): the
returned observation is the new episode's first, and
``infos["final_observation"]`` holds the one it ended on, where
``infos["_final_observation"]`` is True. Observation, action and reward are
those of ``corral.parallel_env`` (see ``corral.env``).
"""

from __future__ import annotations

from typing import Dict, Optional

import numpy as np
from gymnasium import spaces

from corral import checks
from corral._corral import CoreVectorEnv
from corral.env import _reward_tuple


class VectorEnv:
    def __init__(
        self,
        world: str = "worlds/paper.toml",
        num_envs: int = 8,
        controlled: str = "hunters",
        algorithm: Optional[str] = None,
        k_hunters: int = 4,
        k_targets: int = 2,
        k_surfaces: int = 2,
        k_messages: int = 4,
        global_state: bool = False,
        rewards: Optional[Dict[str, float]] = None,
    ):
        self._init_kwargs = dict(
            world=world, num_envs=num_envs, controlled=controlled, algorithm=algorithm,
            k_hunters=k_hunters, k_targets=k_targets, k_surfaces=k_surfaces,
            k_messages=k_messages, global_state=global_state,
            rewards=None if rewards is None else dict(rewards),
        )
        world = checks.path(world, "world")
        self.num_envs = checks.integer(num_envs, "num_envs", 1, 10**7)
        checks.observation_sizes(
            k_hunters=k_hunters, k_targets=k_targets, k_surfaces=k_surfaces, k_messages=k_messages
        )
        self._owner = checks.OwnerThread()
        self._core = CoreVectorEnv(
            world, self.num_envs, controlled, algorithm, k_hunters, k_targets, k_surfaces,
            k_messages, global_state, _reward_tuple(rewards),
        )
        self.num_agents, self.obs_dim = self._core.shape()
        # A world takes 60-120 KiB with the paper's 11 robots; twice that,
        # growing with the agents, is the estimate a batch must fit in half
        # of the memory free now (10**6 paper worlds aborted the interpreter).
        per_world = 128 * 1024 + 16 * 1024 * (self.num_agents + 1)
        available = checks.available_memory_bytes()
        if available and self.num_envs * per_world > available // 2:
            raise ValueError(
                f"num_envs: {self.num_envs} worlds need about {self.num_envs * per_world / 2**30:.1f} GiB "
                f"({per_world // 1024} KiB each), more than half of the {available / 2**30:.1f} GiB free"
            )
        self.single_observation_space = spaces.Box(
            -np.inf, np.inf, shape=(self.num_agents, self.obs_dim), dtype=np.float32
        )
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(self.num_agents, 2), dtype=np.float32)

    def __reduce__(self):
        """Pickled (and copied) as its constructor's arguments: the copy is
        a new batch that has not been reset."""
        return (_rebuild_vector_env, (self._init_kwargs,))

    def reset(self, seed: int = 0):
        """Episodes on seeds ``seed .. seed + num_envs - 1``."""
        self._owner.check("reset")
        seed = checks.seed(seed, count=self.num_envs)
        observations = self._core.reset(seed, self.num_envs)
        return observations, {"seed": np.arange(seed, seed + self.num_envs)}

    def step(self, actions):
        self._owner.check("step")
        actions = checks.actions_array(actions, "actions", (self.num_envs, self.num_agents, 2))
        observations, rewards, terminated, truncated, final = self._core.step(actions)
        ended = terminated | truncated
        return observations, rewards, terminated, truncated, {
            "final_observation": final,
            "_final_observation": ended,
        }

    def close(self):
        pass


def _rebuild_vector_env(kwargs: dict) -> VectorEnv:
    return VectorEnv(**kwargs)
