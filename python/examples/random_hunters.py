"""Ten hunters driven by random twists in the paper's arena, logged for Foxglove."""
import numpy as np
import corral

env = corral.parallel_env(world="worlds/paper.toml", controlled="hunters", render_mode="mcap", log_stem="runs/random")
observations, infos = env.reset(seed=1)
rng = np.random.default_rng(0)
while env.agents:
    actions = {agent: rng.uniform(-1, 1, 2) for agent in env.agents}
    observations, rewards, terminations, truncations, infos = env.step(actions)
env.close()
print("log:", env.render())  # open it in Foxglove with the layout from `corral layout worlds/paper.toml`
