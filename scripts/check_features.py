#!/usr/bin/env python3
"""Check that maturin's build of wsm-py reuses what `cargo test --workspace` compiled.

`cargo test --workspace --release` resolves every dependency with the union of the
features the workspace's members, their tests and benches enable; maturin (`pip install
.`) builds wsm-py alone, and cargo resolves its graph on its own. Any shared dependency
whose feature set differs is compiled twice, with everything that depends on it (serde
drags nalgebra, parry and rapier along: minutes of CPU). crates/wsm-py/Cargo.toml lists
the features that make the two resolutions identical; this script says which line to add
there when a change to the workspace makes them drift apart.

    python3 scripts/check_features.py      exit 0: identical; 1: differences, listed
"""

import re
import subprocess
import sys
from collections import defaultdict

LINE = re.compile(r"^(\S+) v(\S+)(?: \([^)]*\))?(?: \(\*\))? \[([^\]]*)\]")


def features(args):
    """{(crate, version): set of features} of `cargo tree ARGS`."""
    out = subprocess.run(
        ["cargo", "tree", "--locked", "--prefix", "none", "-f", "{p} [{f}]", *args],
        check=True, capture_output=True, text=True,
    ).stdout
    found = defaultdict(set)
    for line in out.splitlines():
        m = LINE.match(line)
        if m:
            found[(m.group(1), m.group(2))].update(f for f in m.group(3).split(",") if f)
    return found


def main():
    workspace = features(["--workspace", "-e", "normal,build,dev"])
    wheel = features(["-p", "wsm-py", "-e", "normal,build"])
    missing = []
    for (name, version), feats in sorted(wheel.items()):
        extra = workspace.get((name, version), feats) - feats
        if extra:
            missing.append((name, version, sorted(extra)))
    if not missing:
        print(f"check_features: the wheel's {len(wheel)} crates have the workspace's features")
        return 0
    print("check_features: maturin would compile these crates again with other features;")
    print("add to crates/wsm-py/Cargo.toml (section 'Feature unification'):")
    for name, version, extra in missing:
        major = version.split(".")[0] if not version.startswith("0.") else ".".join(version.split(".")[:2])
        quoted = ", ".join(f'"{f}"' for f in extra)
        print(f'  [dependencies.{name}]  version = "{major}"  features = [{quoted}]')
    return 1


if __name__ == "__main__":
    sys.exit(main())
