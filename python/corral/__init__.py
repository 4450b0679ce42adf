"""corral from Python: the multi-robot encirclement simulator as a PettingZoo
environment on real rigid-body contact physics, many worlds batched in Rust,
and corral's MCAP logs as arrays.

    import corral
    env = corral.parallel_env(world="worlds/paper.toml", controlled="hunters", seed=1)
    observations, infos = env.reset(seed=1)

See ``corral.env`` for the observation's slots, the action and the reward.
"""

from corral._corral import __version__
from corral.env import DEFAULT_REWARDS, CorralParallelEnv, parallel_env
from corral.logs import read_log
from corral.vector import VectorEnv

__all__ = [
    "DEFAULT_REWARDS",
    "CorralParallelEnv",
    "VectorEnv",
    "__version__",
    "parallel_env",
    "read_log",
]
