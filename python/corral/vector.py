"""Many corral worlds stepped together in Rust, on all cores, as numpy arrays.

``VectorEnv(world, num_envs)`` is a ``gymnasium.vector.VectorEnv`` holding
``num_envs`` environments of one world, each run single-threaded, the batch
spread over Rust threads (rayon): no Python loop per agent or per world.
One environment is the world's whole team, so Gymnasium's wrappers
(``RecordEpisodeStatistics`` and the rest) see one episode per world:

- observations ``(num_envs, num_agents, obs_dim)`` float32
  (``single_observation_space`` is one world's ``(num_agents, obs_dim)``),
  actions ``(num_envs, num_agents, 2)`` in [-1, 1];
- rewards ``(num_envs,)``: the team's reward, the sum over its agents;
  ``infos["agent_rewards"]`` holds each agent's ``(num_envs, num_agents)``;
- terminations and truncations ``(num_envs,)``.

Autoreset is Gymnasium 1.x's same-step mode (``metadata["autoreset_mode"]``
is ``AutoresetMode.SAME_STEP``): an environment whose episode ends is reset
at once with the next unused seed, the returned observation is the new
episode's first, ``infos["final_obs"]`` (an object array, None where
nothing ended) holds the one it ended on, and ``infos["_final_obs"]`` says
where. ``reset(seed=s)`` runs seeds ``s .. s + num_envs - 1``, ``seed=[...]``
one seed per environment, ``seed=None`` the next unused ones;
``options={"reset_mask": mask}`` resets only the masked environments.
Observation, action and reward are those of ``corral.parallel_env`` (see
``corral.env``).
"""

from __future__ import annotations

from typing import Dict, Optional

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from gymnasium.vector import VectorEnv as GymnasiumVectorEnv
from gymnasium.vector.utils import batch_space

from corral import checks
from corral._corral import CoreVectorEnv
from corral.env import _reward_tuple


class VectorEnv(GymnasiumVectorEnv):
    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}
    render_mode = None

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
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._started = False
        self._every_env = np.ones(self.num_envs, dtype=bool)

    def __reduce__(self):
        """Pickled (and copied) as its constructor's arguments: the copy is
        a new batch that has not been reset."""
        return (_rebuild_vector_env, (self._init_kwargs,))

    def reset(self, seed=None, options: Optional[dict] = None):
        """Start episodes: on ``seed .. seed + num_envs - 1`` for an integer
        ``seed``, on one seed each for a list, on the next unused seeds for
        None (0 onwards at first); with ``options={"reset_mask": mask}``
        only where the boolean ``(num_envs,)`` mask is True."""
        self._owner.check("reset")
        mask = None
        if options is not None:
            if not isinstance(options, dict):
                raise TypeError(f"options: {options!r} is not a dict")
            unknown = set(options) - {"reset_mask"}
            if unknown:
                raise ValueError(f"options: unknown keys {sorted(unknown)}; only reset_mask is read")
            if "reset_mask" in options:
                mask = np.asarray(options["reset_mask"])
                if mask.dtype != np.bool_ or mask.shape != (self.num_envs,):
                    raise ValueError(
                        f"options['reset_mask']: a bool array of shape ({self.num_envs},) is needed, "
                        f"got {mask.dtype} {mask.shape}"
                    )
                if not self._started:
                    raise ValueError("options['reset_mask']: the batch has not been reset yet")
        indices = list(range(self.num_envs)) if mask is None else [int(i) for i in np.flatnonzero(mask)]
        if seed is None:
            first = checks.seed(self._core.next_seed(), "seed", count=len(indices))
            seeds = list(range(first, first + len(indices)))
        elif isinstance(seed, (list, tuple, np.ndarray)):
            seeds = [checks.seed(s) for s in seed]
            if len(seeds) != len(indices):
                raise ValueError(f"seed: {len(seeds)} seeds for {len(indices)} environments")
        else:
            first = checks.seed(seed, count=len(indices))
            seeds = list(range(first, first + len(indices)))
        observations = self._core.reset(seeds, None if mask is None else indices)
        self._started = True
        seed_info = np.zeros(self.num_envs, dtype=np.uint64)
        seed_info[indices] = seeds
        present = np.zeros(self.num_envs, dtype=bool)
        present[indices] = True
        return observations, {"seed": seed_info, "_seed": present}

    def step(self, actions):
        self._owner.check("step")
        if not self._started:
            raise RuntimeError("step() before reset(): call reset() first")
        actions = np.ascontiguousarray(actions, dtype=np.float32)
        shape = (self.num_envs, self.num_agents, 2)
        if actions.shape != shape:
            raise ValueError(f"actions: shape {actions.shape}, expected {shape}")
        # The core checks that every entry is finite.
        observations, agent_rewards, rewards, terminated, truncated, final = self._core.step(actions)
        infos = {"agent_rewards": agent_rewards, "_agent_rewards": self._every_env}
        if final is not None:
            ended = terminated | truncated
            final_obs = np.full(self.num_envs, None, dtype=object)
            for k, e in enumerate(np.flatnonzero(ended)):
                final_obs[e] = final[k]
            infos["final_obs"] = final_obs
            infos["_final_obs"] = ended
        return observations, rewards, terminated, truncated, infos

    def close_extras(self, **kwargs):
        pass


def _rebuild_vector_env(kwargs: dict) -> VectorEnv:
    return VectorEnv(**kwargs)
