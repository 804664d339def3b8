"""Stock LeRobot finds the task environments through the plugin: after ``register_third_party_plugins()`` in a
fresh interpreter the five env types exist, ``make_env`` builds them, LeRobot's observation mapping yields
exactly the declared policy features, and LeRobot's own rollout loop reads the expert's success."""

import json
import subprocess
import sys
import textwrap

from lerobot_unitachand.sim.tasks.spec import TASKS

SCRIPT = textwrap.dedent('''
    import json
    import numpy as np, torch
    from lerobot.envs.configs import EnvConfig

    names = json.loads(__import__("sys").argv[1])
    before = [n for n in names if n in EnvConfig.get_known_choices()]
    from lerobot.utils.import_utils import register_third_party_plugins
    register_third_party_plugins()
    from lerobot.envs.factory import make_env, make_env_config
    from lerobot.envs.utils import env_to_policy_features, preprocess_observation
    from lerobot.processor import PolicyProcessorPipeline
    from lerobot.processor.converters import policy_action_to_transition, transition_to_policy_action
    from lerobot.scripts.lerobot_eval import rollout

    out = {"before": before, "after": [n for n in names if n in EnvConfig.get_known_choices()], "envs": {}}
    for name, domain in [(n, "robot") for n in names] + [("unitachand_oneshot", "human")]:
        cfg = make_env_config(name, domain=domain)
        vec = make_env(cfg, n_envs=1)[name][0]
        obs, _ = vec.reset(seed=[0])
        policy_obs, features = preprocess_observation(obs), env_to_policy_features(cfg)
        out["envs"][f"{name}/{domain}"] = {
            "gym_id": cfg.gym_id, "max_steps": vec.call("_max_episode_steps")[0],
            "keys": sorted(policy_obs), "features": sorted(k for k in features if k != "action"),
            "shapes_match": all(tuple(policy_obs[k].shape[1:]) == tuple(features[k].shape) for k in policy_obs),
            "action": list(features["action"].shape), "space": list(vec.single_action_space.shape)}
        vec.close()

    class Expert(torch.nn.Module):
        """The scripted expert behind LeRobot's policy interface."""
        def reset(self):
            pass
        def select_action(self, observation):
            return torch.tensor(np.stack(vec.call("expert_action")))

    cfg = make_env_config("unitachand_compliant", domain="human")
    vec = make_env(cfg, n_envs=2)["unitachand_compliant"][0]
    identity = PolicyProcessorPipeline(steps=[])
    actions = PolicyProcessorPipeline(steps=[], to_transition=policy_action_to_transition,
                                      to_output=transition_to_policy_action)
    env_pre, env_post = cfg.get_env_processors()
    data = rollout(vec, Expert(), env_pre, env_post, identity, actions, seeds=[3, 4])
    out["rollout_success"] = data["success"].any(dim=1).tolist()

    out["errors"] = {}
    for kwargs in ({"domain": "cyborg"}, {"objects": "maybe"}, {"task": "Other-v0"}, {"image_size": 3}):
        try:
            make_env_config("unitachand_softhard", **kwargs)
            out["errors"][next(iter(kwargs))] = None
        except ValueError as e:
            out["errors"][next(iter(kwargs))] = str(e)
    print("RESULT " + json.dumps(out))
''')


def test_lerobot_makes_the_task_envs_after_plugin_discovery():
    proc = subprocess.run([sys.executable, "-c", SCRIPT, json.dumps(list(TASKS))], capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = json.loads(next(line for line in proc.stdout.splitlines() if line.startswith("RESULT "))[7:])
    assert out["before"] == [] and out["after"] == list(TASKS)
    for key, env in out["envs"].items():
        name, domain = key.split("/")
        spec = TASKS[name]
        assert env["gym_id"] == f"lerobot_policy_unitachand/{spec.name}-v0"
        assert env["max_steps"] == spec.episode_steps
        assert env["keys"] == env["features"] and env["shapes_match"], key
        tactile = ("observation.glove.raw", "observation.glove.pose") if domain == "human" else \
            ("observation.inspire.raw", "observation.inspire.joints")
        assert set(tactile) | {"observation.domain", "observation.state"} <= set(env["keys"])
        assert ("observation.images.front" in env["keys"]) == (spec.camera is not None)
        assert env["action"] == env["space"] == [len(spec.action_names)]
    assert out["rollout_success"] == [True, True]
    errors = out["errors"]
    assert "domain" in errors["domain"] and "objects" in errors["objects"]
    assert "task" in errors["task"] and "image_size" in errors["image_size"]
