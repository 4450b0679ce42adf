"""A corral world as a PettingZoo ``ParallelEnv``.

Agents are the controlled robots (``controlled="hunters"`` or
``"targets"``); the others keep their built-in controllers (targets their
escape policy, hunters the world's algorithm or ``algorithm=``). With
``controlled="none"`` nobody is driven from Python and the run is the same
as ``corral run`` with that world and seed, bit for bit.

One ``step`` is one control period of the world (0.1 s in the shipped
worlds, ``timing.control_period_s``). The action of an agent, a ``Box(-1, 1,
(2,))``, is its twist (v, omega) as fractions of the robot's speed and turn
limits; it drives from the physics step after the observation it answers,
through the next control tick. The drive, grip, energy meter and contacts
are exactly those of ``corral run``.

The observation is a ``float32`` vector of ``obs_dim`` slots, built only
from the robot's own sensing and radio at the last control tick
(``slot_names()`` lists them):

- ``self.v_forward_m_s``, ``self.v_left_m_s``: its velocity in its own frame;
  ``self.cos_heading``, ``self.sin_heading``; ``self.x_fraction``,
  ``self.y_fraction``: its position over the arena's width and height;
  ``self.energy_left_fraction`` of its budget.
- ``hunter{k}.*`` for the ``k_hunters`` nearest sensed hunters and
  ``target{k}.*`` for the ``k_targets`` nearest sensed targets: ``present``
  (1, or 0 for an empty entry), ``dx_m``, ``dy_m`` (relative position in its
  own frame, x forward, y left), ``dvx_m_s``, ``dvy_m_s`` (their velocity,
  own frame), and for targets ``declared_captured``.
- ``surface{k}.*`` for the ``k_surfaces`` nearest wall or obstacle points:
  ``present``, ``dx_m``, ``dy_m``, ``is_boundary_wall``.
- ``message{k}.*`` for the ``k_messages`` latest radio messages it heard:
  ``present``, ``kind`` (1 sighting, 2 recruit, 3 join, 4 assign, 5 ack,
  6 claim, 7 dismiss, 8 leave: the sender ran out of energy),
  ``sender_dx_m``, ``sender_dy_m`` (where the sender was, own frame),
  ``age_s``.
- ``proximity{k}.distance_m``, one per infrared sensor of the controlled
  robots' model (a platform preset's ring; none for corral's own robot):
  the distance from the sensor to the nearest wall, obstacle or robot along
  its direction, or its range when nothing is nearer.
- with ``global_state=True`` only: ``global.robot{r}.*`` for every robot
  (x and y fractions, heading cos and sin, kind 1 hunter / -1 target),
  which no robot senses.

The reward (``rewards=`` overrides any of ``DEFAULT_REWARDS``), per step:
``capture`` per newly captured target to every hunter and minus it to the
captured target; ``time`` taken from each hunter and given to each free
target; ``energy`` times the fraction of its budget the agent drew; and
``collision`` times the impact speed (cm/s) of each contact it took part in,
taken. An agent's ``termination`` is set at the step it leaves: a target
at its capture, a hunter when it fails or runs out of energy, and every
agent when every target is captured (or one escapes); it then leaves
``agents`` with that step's reward and info, and its robot stands still.
``truncations`` are set at the world's time limit. ``infos[agent]``
holds ``contacts``, ``max_impact_speed_cm_s``, ``energy_used_fraction``, ``terminated`` and
the step's ``events`` (time, kind, text).

Render modes:

- ``"rgb_array"``: ``render()`` returns the arena now as a ``(height,
  width, 3)`` uint8 image (``render_width_px`` wide, 640 by default): walls,
  obstacles, and every robot in its role's colour with a tick along its
  heading (the colours of the Foxglove layout's legend).
- ``"human"``: each episode is served live to Foxglove over its WebSocket
  protocol on ``127.0.0.1:live_port`` (8765 by default, 0 for any free
  port), as ``corral run --live`` does; the address is printed on stderr
  at each reset, and ``render()`` returns None. Python's own pace sets the
  live view's.
- ``"mcap"``: each episode's log goes to ``<log_stem>-seed<N>.mcap``, which
  ``corral inspect`` and Foxglove open (and ``corral verify`` re-runs, when
  nobody was driven from Python); ``render()`` returns that path.
"""

from __future__ import annotations

import json
from typing import Any, Dict, Optional

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from corral import checks
from corral._corral import CoreEnv

DEFAULT_REWARDS: Dict[str, float] = {
    "capture": 10.0,
    "time": 0.01,
    "energy": 10.0,
    "collision": 0.01,
}


def _reward_tuple(rewards: Optional[Dict[str, float]]):
    merged = dict(DEFAULT_REWARDS)
    for key, value in (rewards or {}).items():
        if key not in DEFAULT_REWARDS:
            raise ValueError(f"rewards: unknown term {key!r} (capture, time, energy, collision)")
        merged[key] = checks.finite_number(value, f"rewards[{key!r}]")
    return (merged["capture"], merged["time"], merged["energy"], merged["collision"])


class CorralParallelEnv(ParallelEnv):
    """See the module's documentation."""

    metadata = {
        "render_modes": ["rgb_array", "human", "mcap"],
        "name": "corral_v0",
        "is_parallelizable": True,
    }

    def __init__(
        self,
        world: str = "worlds/paper.toml",
        controlled: str = "hunters",
        seed: Optional[int] = None,
        algorithm: Optional[str] = None,
        k_hunters: int = 4,
        k_targets: int = 2,
        k_surfaces: int = 2,
        k_messages: int = 4,
        global_state: bool = False,
        rewards: Optional[Dict[str, float]] = None,
        render_mode: Optional[str] = None,
        log_stem: str = "runs/python",
        live_port: int = 8765,
        render_width_px: int = 640,
    ):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode: {render_mode!r} is not None, 'rgb_array', 'human' or 'mcap'"
            )
        live_port = checks.integer(live_port, "live_port", 0, 65535)
        self._render_width_px = checks.integer(render_width_px, "render_width_px", 16, 4096)
        # What the env is rebuilt from when it is pickled or copied.
        self._init_kwargs = dict(
            world=world, controlled=controlled, seed=seed, algorithm=algorithm,
            k_hunters=k_hunters, k_targets=k_targets, k_surfaces=k_surfaces,
            k_messages=k_messages, global_state=global_state,
            rewards=None if rewards is None else dict(rewards),
            render_mode=render_mode, log_stem=log_stem, live_port=live_port,
            render_width_px=render_width_px,
        )
        world = checks.path(world, "world")
        log_stem = checks.path(log_stem, "log_stem")
        checks.observation_sizes(
            k_hunters=k_hunters, k_targets=k_targets, k_surfaces=k_surfaces, k_messages=k_messages
        )
        if seed is not None:
            seed = checks.seed(seed)
        self._owner = checks.OwnerThread()
        self.render_mode = render_mode
        self._log_stem = log_stem if render_mode == "mcap" else None
        self._core = CoreEnv(
            world, controlled, algorithm, k_hunters, k_targets, k_surfaces, k_messages,
            global_state, _reward_tuple(rewards), self._log_stem,
            live_port if render_mode == "human" else None,
        )
        self._next_seed = 0 if seed is None else int(seed)
        self._seed = self._next_seed
        # The agents are the robots Python drives, as a built world has them.
        indices, self._obs_dim = self._core.probe()
        self._kind = {"hunters": "hunter", "targets": "target", "none": "robot"}[controlled]
        self.possible_agents = [f"{self._kind}_{i}" for i in indices]
        self._index = {a: k for k, a in enumerate(self.possible_agents)}
        self._was_reset = False
        self._observation_space = spaces.Box(-np.inf, np.inf, shape=(self._obs_dim,), dtype=np.float32)
        self._action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.agents = []

    def __reduce__(self):
        """Pickled (and copied) as its constructor's arguments, as other
        Rust-backed environments are: the copy is a new env that has not
        been reset, so SuperSuit's ``concat_vec_envs_v1(num_cpus=2)``,
        ``multiprocessing`` and ``copy.deepcopy`` can each build their own."""
        return (_rebuild_parallel_env, (self._init_kwargs,))

    def observation_space(self, agent):
        # Built once per env and held by it (an lru_cache on the method held
        # every env that ever asked, forever: 1,000 envs leaked 73 MiB).
        return self._observation_space

    def action_space(self, agent):
        return self._action_space

    def slot_names(self):
        """The observation vector's slot names, in order."""
        return self._core.slot_names()

    def reset(self, seed: Optional[int] = None, options: Optional[dict] = None):
        self._owner.check("reset")
        if seed is not None:
            self._next_seed = checks.seed(seed)
        elif self._next_seed > checks.MAX_SEED:
            raise ValueError(f"seed: the next one, {self._next_seed}, is past {checks.MAX_SEED}")
        self._seed = self._next_seed
        self._next_seed += 1
        _, observations = self._core.reset(self._seed)
        self._was_reset = True
        self.agents = list(self.possible_agents)
        obs = {a: observations[k] for k, a in enumerate(self.agents)}
        infos = {a: {"seed": self._seed} for a in self.agents}
        return obs, infos

    def step(self, actions: Dict[str, Any]):
        self._owner.check("step")
        if not self._was_reset:
            raise RuntimeError("step: call reset() first")
        if not self.agents:
            return {}, {}, {}, {}, {}
        if not isinstance(actions, dict):
            raise TypeError(f"actions: {type(actions).__name__}, expected a dict of agent to action")
        batch = np.zeros((len(self.possible_agents), 2), dtype=np.float32)
        for agent, value in actions.items():
            if agent not in self._index:
                raise ValueError(
                    f"actions: no agent {agent!r} (the agents are {', '.join(self.possible_agents)})"
                )
            # An agent that has left may still be given one (SuperSuit's
            # black_death does): it is ignored, as the robot stands still.
            if value is not None and agent in self.agents:
                batch[self._index[agent]] = checks.action(value, f"actions[{agent!r}]")
        observations, rewards, terminated, truncated, info = self._core.step(batch)
        # Each agent still in the episode, by its index among the possible ones.
        live = [(self._index[a], a) for a in self.agents]
        obs = {a: observations[k] for k, a in live}
        rew = {a: float(rewards[k]) for k, a in live}
        terms = {a: bool(terminated) or bool(info["agents"][k]["terminated"]) for k, a in live}
        truncs = {a: bool(truncated) and not terms[a] for k, a in live}
        infos = {a: dict(info["agents"][k], events=info["events"]) for k, a in live}
        # A captured target, a failed or an exhausted hunter leaves at once,
        # with its last reward and info; the rest leave when the episode ends.
        self.agents = [a for _, a in live if not (terms[a] or truncs[a])]
        return obs, rew, terms, truncs, infos

    def step_without_agents(self):
        """One control period when nobody is driven (``controlled="none"``):
        (terminated, truncated, events)."""
        _, _, terminated, truncated, info = self._core.step(np.zeros((0, 2), dtype=np.float32))
        return bool(terminated), bool(truncated), info["events"]

    def summary(self) -> dict:
        """The episode's summary, as ``corral run --summary-json`` writes it."""
        return json.loads(self._core.summary_json())

    @property
    def time_s(self) -> float:
        return self._core.time_s()

    @property
    def control_period_s(self) -> float:
        return self._core.control_period_s()

    @property
    def live_address(self) -> Optional[str]:
        """With ``render_mode="human"``, after ``reset()``: the WebSocket
        address this episode is served on (Foxglove: Open connection →
        Foxglove WebSocket); else None."""
        port = self._core.live_port()
        return None if port is None else f"ws://127.0.0.1:{port}"

    def render(self):
        """What ``render_mode`` asks for (see the module's docstring): an RGB
        image, None (``"human"``: the live view is served), or the path of
        this episode's log. Before ``reset()`` there is no episode to render."""
        if self.render_mode is None:
            return None
        if not self._was_reset:
            raise RuntimeError("render: call reset() first; there is no episode to render yet")
        if self.render_mode == "rgb_array":
            return self._core.render_rgb(self._render_width_px)
        if self.render_mode == "mcap":
            return f"{self._log_stem}-seed{self._seed}.mcap"
        return None

    def close(self):
        self._core.close()


def _rebuild_parallel_env(kwargs: dict) -> CorralParallelEnv:
    return CorralParallelEnv(**kwargs)


def parallel_env(**kwargs) -> CorralParallelEnv:
    """``corral.parallel_env(world="worlds/paper.toml", controlled="hunters", seed=1)``."""
    return CorralParallelEnv(**kwargs)
