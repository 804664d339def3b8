"""Helpers of the task-environment tests: one environment per (task, domain), built once per session, and
episode runners."""

import numpy as np

from lerobot_unitachand.sim.tasks.demos import make_task_env
from lerobot_unitachand.sim.tasks.spec import DOMAINS, TASKS

CASES = [(task, domain) for task in TASKS for domain in DOMAINS]
_ENVS: dict = {}


def task_env(task: str, domain: str):
    """A shared environment (tests reset it with their own seeds before use)."""
    if (task, domain) not in _ENVS:
        _ENVS[task, domain] = make_task_env(task, domain)
    return _ENVS[task, domain]


def run_episode(env, seed: int, policy: str) -> tuple[bool, int]:
    """(success, steps) of one episode under the scripted expert or a uniform random policy."""
    env.reset(seed=seed)
    env.action_space.seed(seed)
    steps = 0
    while True:
        action = env.expert_action() if policy == "expert" else env.action_space.sample()
        _, _, terminated, truncated, info = env.step(action)
        steps += 1
        if terminated or truncated:
            return bool(info["is_success"]), steps


def success_rate(env, seeds, policy: str) -> float:
    return float(np.mean([run_episode(env, s, policy)[0] for s in seeds]))
