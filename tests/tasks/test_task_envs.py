"""The five task environments in both domains: the expert solves them and chance does not, the observations
are what the spaces and the LeRobot features declare, episodes are functions of their seeds, and bad
settings fail with messages that name them."""

import numpy as np
import pytest
from lerobot.envs.utils import preprocess_observation
from task_helpers import run_episode, success_rate, task_env

from lerobot_unitachand.sim.tasks.demos import make_task_env
from lerobot_unitachand.sim.tasks.spec import TACTILE, policy_features, task_spec

# (expert episodes, random episodes, the most a uniform random policy may reach). Chance levels measured
# over 50 episodes: 0 for the pick-and-place tasks (the reflex grasp alone is rare, the right place rarer);
# ObjectLocating 0.08-0.18 (a random walk ends near the workspace centre, near many grasp poses);
# CompliantControl 0.04-0.22 (0.09 over 300; a 40° cone out of 360° is 0.11); ObjectClassification 0.08
# (one class in ten).
BUDGET = {
    "unitachand_softhard": (6, 4, 0.1),
    "unitachand_locating": (6, 16, 0.35),
    "unitachand_compliant": (6, 16, 0.3),
    "unitachand_classification": (8, 20, 0.3),
    "unitachand_oneshot": (4, 2, 0.1),
}


def test_expert_succeeds_where_random_actions_do_not(case):
    task, domain = case
    env = task_env(task, domain)
    n_expert, n_random, chance = BUDGET[task]
    expert = success_rate(env, range(100, 100 + n_expert), "expert")
    random = success_rate(env, range(500, 500 + n_random), "random")
    assert expert >= 0.9, f"{task}/{domain}: the scripted expert succeeded in {expert:.0%} of episodes"
    assert random <= chance, f"{task}/{domain}: random actions succeeded in {random:.0%} of episodes"


def _entries(obs: dict) -> dict:
    """Observation arrays by LeRobot feature key (``pixels/<camera>`` for images)."""
    flat = {k: v for k, v in obs.items() if k != "pixels"}
    flat.update({f"pixels/{cam}": img for cam, img in obs.get("pixels", {}).items()})
    return flat


def test_observations_match_spaces_and_lerobot_features(case):
    task, domain = case
    env = task_env(task, domain)
    spec = task_spec(task)
    features, mapping = policy_features(spec, domain, env.image_size)
    obs, info = env.reset(seed=3)
    assert info == {"is_success": False}
    for observation in (obs, env.step(env.expert_action())[0]):
        assert env.observation_space.contains(observation)
        entries = _entries(observation)
        assert set(entries) == set(features) - {"action"}
        for key, value in entries.items():
            assert value.shape == features[key].shape, key
            expected = np.uint8 if key.startswith("pixels") else np.int64 if key == "domain" else np.float32
            assert value.dtype == expected, key
        assert int(observation["domain"][0]) == ("human", "robot").index(domain)
        assert set(TACTILE[domain]) <= set(observation)
        batched = {k: (np.stack([v]) if not isinstance(v, dict) else {c: np.stack([i]) for c, i in v.items()})
                   for k, v in observation.items()}
        assert set(preprocess_observation(batched)) == {mapping[k] for k in entries}
    assert features["action"].shape == env.action_space.shape == (len(spec.action_names),)
    frame = env.dataset_frame(obs, env.expert_action())
    assert frame["observation.state"].shape == (len(spec.state_names),)


def _trace(env, seed: int, steps: int = 4) -> tuple[list[dict], dict]:
    obs, _ = env.reset(seed=seed)
    trace = [_entries(obs)]
    for _ in range(steps):
        trace.append(_entries(env.step(env.expert_action())[0]))
    return trace, env.labels()


def test_an_episode_is_a_function_of_its_seed(case):
    env = task_env(*case)
    (a, labels), (b, again), (other, other_labels) = _trace(env, 11), _trace(env, 11), _trace(env, 12)
    assert labels == again
    for x, y in zip(a, b):
        for key in x:
            np.testing.assert_array_equal(x[key], y[key], err_msg=key)
    raw = next(k for k in a[0] if k.endswith(".raw"))
    assert other_labels != labels or any(not np.array_equal(x[raw], y[raw]) for x, y in zip(a, other))


def test_the_episode_ends_by_its_time_limit_at_the_latest(case):
    task, _ = case
    env = task_env(*case)
    success, steps = run_episode(env, 7, "random")
    assert steps <= task_spec(task).episode_steps
    with pytest.raises(RuntimeError, match="reset"):
        env.step(env.action_space.sample())


@pytest.mark.parametrize("kwargs, field", [
    ({"domain": "cyborg"}, "domain"),
    ({"domain": "robot", "objects": "maybe"}, "objects"),
    ({"domain": "robot", "image_size": 8}, "image_size"),
    ({"domain": "robot", "render_mode": "human"}, "render_mode"),
])
def test_bad_settings_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        make_task_env("unitachand_softhard", **kwargs)


def test_bad_actions_are_refused():
    env = task_env("unitachand_softhard", "robot")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action: expected 3 finite values"):
        env.step(np.zeros(2))
    with pytest.raises(ValueError, match="action"):
        env.step(np.array([0.3, np.nan, 0.1]))
    with pytest.raises(ValueError, match="task"):
        make_task_env("unitachand_juggling", "robot")


def _held_reading(env, name: str) -> np.ndarray:
    """The glove reading once the expert holds the bottle ``name`` (the first seed that draws it)."""
    for seed in range(100):
        env.reset(seed=seed)
        if env.obj.name == name:
            break
    while env.hold is None or env.closing < 12:
        obs = env.step(env.expert_action())[0]
    return obs["glove.raw"]


def test_one_shot_bottles_look_alike_and_feel_different():
    """A pair's bottles render identically (the camera tells the type, not the fill); held, the full one
    presses the glove harder (a heavier bottle needs a firmer grip)."""
    env = task_env("unitachand_oneshot", "human")
    env.reset(seed=0)
    twins = {o.name: t for pair in env.pairs for o, t in (pair, pair[::-1])}
    image = env.render()
    env.obj = twins[env.obj.name]
    np.testing.assert_array_equal(env.render(), image)
    for empty, full in env.pairs:
        assert _held_reading(env, full.name).sum() > 1.5 * _held_reading(env, empty.name).sum(), full.name
