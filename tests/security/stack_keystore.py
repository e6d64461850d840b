"""The stack's DDS-Security keystore for tests that run the shipped secured launch files or
compose profiles (tests/e2e/e2e_hil.py, tests/docker/compose_test.py): `uuv_keys init` +
`uuv_keys add --all` from configs/security/policy.yaml.

The depth sensor with --backend serial predicts with the applied force
(services/depth_sensor/force_input.hpp), so it subscribes SENSOR_INPUTS; a secured sensor
cannot create those readers unless the policy grants them. When configs/security/policy.yaml
does not, the keystore is made from a copy that adds exactly that grant, and make() says so.
"""
import os
import subprocess

SENSOR_INPUTS = ["uuv/thrust_command", "uuv/thruster_status"]


class KeystoreError(Exception):
    pass


def policy_with_sensor_inputs(repo, work):
    """The policy file to use: the repository's, or a copy in `work` with the grant added."""
    import yaml
    policy = os.path.join(repo, "configs", "security", "policy.yaml")
    with open(policy) as f:
        pol = yaml.safe_load(f)
    sub = list(pol["services"]["depth_sensor"].get("subscribe") or [])
    missing = [t for t in SENSOR_INPUTS if t not in sub]
    if not missing:
        return policy
    print(f"  NOTE: {policy} does not grant depth_sensor subscribe {missing} (its serial backend's force "
          f"input): this test's keystore adds them", flush=True)
    pol["services"]["depth_sensor"]["subscribe"] = sub + missing
    os.makedirs(work, exist_ok=True)
    copy = os.path.join(work, "policy.yaml")
    with open(copy, "w") as f:
        yaml.safe_dump(pol, f, sort_keys=False)
    return copy


def make(keys_cmd, repo, keystore, work):
    """Makes `keystore` with `keys_cmd` (e.g. [BIN/uuv_keys]) for every service of the policy."""
    policy = policy_with_sensor_inputs(repo, work)
    for args in (["init", keystore, "--policy", policy], ["add", keystore, "--all"]):
        r = subprocess.run(list(keys_cmd) + args, capture_output=True, text=True, timeout=300)
        if r.returncode != 0:
            raise KeystoreError(f"uuv_keys {' '.join(args)}: exit {r.returncode}: {r.stdout}{r.stderr}")
    return keystore
