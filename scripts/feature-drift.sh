#!/usr/bin/env bash
# Lists the crates whose enabled features differ between `cargo test --workspace` (every
# member with its dev-dependencies) and a build of crates/wsm-py alone (what maturin does
# for `pip install .`). Each difference makes the wheel build recompile that crate and
# everything depending on it; crates/wsm-py/Cargo.toml enables the missing features to
# avoid it. Prints nothing and exits 0 when the two builds share every dependency; exits 1
# and prints the differences otherwise.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
all=$(mktemp) py=$(mktemp)
trap 'rm -f "$all" "$py"' EXIT
cargo tree --workspace -e normal,build,dev --prefix none -f '{p}|{f}' 2>/dev/null | sort -u >"$all"
cargo tree -p wsm-py -e normal,build --prefix none -f '{p}|{f}' 2>/dev/null | sort -u >"$py"
# Keep "name version|features", drop "(path)" and "(*)" decorations.
norm() { sed -E 's/ \([^)]*\)//g; s/ \(\*\)//g' "$1" | grep '|' | sort -u; }
# A crate can appear several times (host and target builds); a wheel line drifts when the
# test build has the crate but not with exactly these features.
awk -F'|' '
    NR == FNR { seen[$0] = 1; name[$1] = name[$1] " [" $2 "]"; next }
    ($1 in name) && !($0 in seen) {
        printf "%s\n  cargo test:%s\n  wheel:      [%s]\n", $1, name[$1], $2; bad = 1
    }
    END { exit bad }
' <(norm "$all") <(norm "$py")
