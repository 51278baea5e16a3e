#!/usr/bin/python3
"""Writes a task config with its [policy] section replaced by a policy type's (experiments/policies.sh).

    compose_policy_config.py TASK.toml POLICY.toml NAME OUT.toml [TUNED.toml]

The task's head, [run], [env] and [spsa] are kept; run.name becomes NAME. POLICY's [policy] keys
replace the task's ESN keys, except with `keep_task_esn = true`, where they are laid over them.
TUNED (the settings tuned for this task and policy, if any) is laid over the result, key by key.
"""
import sys
import tomllib


def literal(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(literal(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {literal(x)}" for k, x in v.items()) + " }"
    return repr(v)


def main(task_path, policy_path, name, out_path, tuned_path=None):
    with open(task_path, "rb") as f:
        task = tomllib.load(f)
    with open(policy_path, "rb") as f:
        policy = tomllib.load(f).get("policy", {})
    old = task.get("policy", {})
    keep = policy.pop("keep_task_esn", False) or not policy
    new = dict(old) if keep else {"head": old.get("head", "greedy")}
    new.update(policy)
    task["policy"] = new
    task.setdefault("run", {})["name"] = name
    lines = [f"# {name}: {task_path} with the [policy] of {policy_path} (experiments/policies.sh)"]
    if tuned_path:
        with open(tuned_path, "rb") as f:
            for section, table in tomllib.load(f).items():
                task.setdefault(section, {}).update(table)
        lines[0] += f", tuned by {tuned_path}"
    for section, table in task.items():
        lines.append(f"\n[{section}]")
        for k, v in table.items():
            lines.append(f"{k} = {literal(v)}")
    with open(out_path, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    if len(sys.argv) not in (5, 6):
        sys.exit(__doc__)
    main(*sys.argv[1:])
