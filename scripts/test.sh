#!/usr/bin/env bash
# The test command of wsm (README, CI): formatting and lints (cargo fmt --check, clippy -D
# warnings), every Rust test of the workspace, then the Python
# package built as an abi3 wheel exactly as a user installs it (`pip install .`), then the
# Python tests (API, argument checking, dynamics cross-checked against Pinocchio).
#
#   bash scripts/test.sh          the default tier (what CI runs, .ci/run)
#   bash scripts/test.sh --full   also the long replays and studies: the Rust tests marked
#                                 #[ignore = "full tier: ..."] (cargo test -- --include-ignored)
#                                 and the Python tests marked @pytest.mark.full (pytest --full)
#
# Needs: a Rust toolchain, python3 (>= 3.9) with venv + pip, network access to crates.io
# and PyPI, and chromium (installed from Debian's packages when missing, as root).
# Creates (or reuses) the virtual environment .venv at the repository root and builds into
# cargo's default target directory (target/, or $CARGO_TARGET_DIR if set).
#
# Environment: PYTHON (interpreter for the venv, default python3), WSM_VENV (default .venv).
# Exits non-zero if any step fails; both test suites run even if the first one fails. The
# summary at the end gives the time of each step and of each Rust test binary.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT=$PWD
PYTHON=${PYTHON:-python3}
VENV=${WSM_VENV:-$ROOT/.venv}
T0=$(date +%s)

die() { printf 'scripts/test.sh: %s\n' "$*" >&2; exit 2; }

FULL=0
for arg in "$@"; do
    case $arg in
        --full) FULL=1 ;;
        -h | --help) sed -n '2,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) die "unknown argument '$arg' (bash scripts/test.sh [--full])" ;;
    esac
done
TIER=$([ "$FULL" = 1 ] && echo full || echo default)

# Each step's name, wall time and CPU time (user + system of the processes it waited for,
# from the `times` builtin: the figure that holds on a shared machine), for the summary.
STEP_NAMES=()
STEP_SECONDS=()
STEP_CPU=()
STEP_T0=
STEP_CPU0=0
CPU_NOW=0
read_cpu() { # CPU_NOW: user + system seconds of the children waited for so far
    times >"$TIMES_FILE" # (in this shell: in a $(...) subshell the count starts at zero)
    CPU_NOW=$(awk 'NR == 2 { n = 0; for (i = 1; i <= 2; i++) { split($i, p, /[ms]/)
                                 n += 60 * p[1] + p[2] }; printf "%d", n }' "$TIMES_FILE")
}
end_step() {
    if [ -n "$STEP_T0" ]; then
        read_cpu
        STEP_SECONDS+=("$(($(date +%s) - STEP_T0))")
        STEP_CPU+=("$((CPU_NOW - STEP_CPU0))")
        printf -- '--- [%4ds] %d s, %d s CPU: %s\n' "$(($(date +%s) - T0))" \
            "${STEP_SECONDS[-1]}" "${STEP_CPU[-1]}" "${STEP_NAMES[-1]}"
        STEP_T0=
    fi
}
step() {
    end_step
    STEP_NAMES+=("$*")
    STEP_T0=$(date +%s)
    read_cpu
    STEP_CPU0=$CPU_NOW
    printf '\n==> [%4ds] %s\n' "$(($(date +%s) - T0))" "$*"
}

command -v cargo >/dev/null || die "cargo not found (install a Rust toolchain)"
command -v "$PYTHON" >/dev/null || die "$PYTHON not found (set PYTHON=...)"
"$PYTHON" -c 'import sys; sys.exit(sys.version_info < (3, 9))' ||
    die "$PYTHON is older than Python 3.9"

LOG_DIR=$(mktemp -d "${TMPDIR:-/tmp}/wsm-test.XXXXXX")
trap 'rm -rf "$LOG_DIR"' EXIT
TIMES_FILE=$LOG_DIR/times
export PIP_DISABLE_PIP_VERSION_CHECK=1
export CARGO_TERM_COLOR=${CARGO_TERM_COLOR:-never}

step "toolchain: $(cargo --version), $(rustc --version), $("$PYTHON" --version 2>&1); $TIER tier"
# The binaries the Python tests run (tests/python/conftest.py), as `cargo test` builds them
# below: `cargo run` would build them again, with the features of one package (another
# release build of every dependency).
TARGET_DIR=$(cargo metadata --format-version 1 --no-deps --locked |
    "$PYTHON" -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
export WSM_BIN=$TARGET_DIR/release/wsm
export WSM_RECORD_DEMO=$TARGET_DIR/release/examples/record_demo

# --- Python environment -----------------------------------------------------------------
if [ -x "$VENV/bin/python" ]; then
    step "reusing virtual environment $VENV"
else
    step "creating virtual environment $VENV"
    "$PYTHON" -m venv "$VENV"
fi
PY=$VENV/bin/python
step "installing the test requirements (tests/python/requirements.txt)"
"$PY" -m pip install --quiet -r tests/python/requirements.txt

# A headless browser for the report test (tests/python/test_report.py): Debian's chromium.
if ! command -v chromium >/dev/null && ! command -v chromium-browser >/dev/null; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        step "installing chromium (Debian) for the report test"
        apt-get update -qq >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
            chromium >/dev/null || echo "warning: chromium could not be installed"
    else
        echo "warning: no chromium and no root apt-get: the report test will fail"
    fi
fi

# --- Habits: formatting and lints ---------------------------------------------------------
lint_rc=0
step "cargo fmt --all -- --check"
cargo fmt --all -- --check 2>&1 | tail -n 20 || lint_rc=1
step "cargo clippy --workspace --all-targets --release --locked -- -D warnings"
cargo clippy --workspace --all-targets --release --locked -- -D warnings 2>&1 | tail -n 40 ||
    lint_rc=1

# The wheel must reuse the dependencies `cargo test` compiles (crates/wsm-py/Cargo.toml,
# "Feature unification"): a drift costs minutes of CPU, not a wrong result, so it is a lint.
step "python scripts/check_features.py (the wheel shares the tests' dependency builds)"
"$PYTHON" scripts/check_features.py 2>&1 | tail -n 20 || lint_rc=1

# --- Rust -------------------------------------------------------------------------------
# --workspace covers every member; wsm-py has no Rust test target (see its Cargo.toml):
# it is built by maturin below and tested from Python.
rust_rc=0
RUST_TEST_ARGS=()
[ "$FULL" = 1 ] && RUST_TEST_ARGS=(-- --include-ignored)
step "cargo test --workspace --release --locked --no-fail-fast ${RUST_TEST_ARGS[*]}"
cargo test --workspace --release --locked --no-fail-fast "${RUST_TEST_ARGS[@]}" 2>&1 |
    tee "$LOG_DIR/cargo.log" || rust_rc=$?

# --- Python -----------------------------------------------------------------------------
py_rc=0
# Lints of the package sources (settings: [tool.ruff] and [tool.mypy] in pyproject.toml).
step "python -m ruff check python/"
"$PY" -m ruff check python/ 2>&1 | tail -n 40 || py_rc=1
step "python -m mypy python/wsm"
"$PY" -m mypy python/wsm 2>&1 | tail -n 40 || py_rc=1
step "building and installing the wheel (pip install .)"
# --locked: the wheel is built from the committed Cargo.lock, like the Rust tests.
if MATURIN_PEP517_ARGS="--locked" "$PY" -m pip install --quiet --force-reinstall --no-deps . \
    2>&1 | tee "$LOG_DIR/wheel.log"; then
    PYTEST_ARGS=(tests/python -q --durations=10)
    [ "$FULL" = 1 ] && PYTEST_ARGS+=(--full)
    step "python -m pytest ${PYTEST_ARGS[*]}"
    # (pytest's exit status 5, "no tests ran", is a failure here like any other non-zero)
    "$PY" -m pytest "${PYTEST_ARGS[@]}" 2>&1 | tee "$LOG_DIR/pytest.log" || py_rc=$?
else
    py_rc=1
    echo "wheel build failed: Python tests not run" | tee "$LOG_DIR/pytest.log"
fi

# --- Summary ----------------------------------------------------------------------------
end_step
printf '\n==> [%4ds] summary (%s tier)\n' "$(($(date +%s) - T0))" "$TIER"
echo "Time of each step (wall, and CPU: user + system):"
for i in "${!STEP_NAMES[@]}"; do
    printf '  %5d s  %6d s CPU  %s\n' "${STEP_SECONDS[$i]}" "${STEP_CPU[$i]}" "${STEP_NAMES[$i]}"
done
read_cpu
printf '  %5d s  %6d s CPU  in all\n' "$(($(date +%s) - T0))" "$CPU_NOW"
echo "Rust (cargo test), one line per test binary (longest first):"
# "Running tests/it/main.rs (target/...)" or "Doc-tests dhm", then its "test result:" line.
awk '/^ *Running /{name = $2; if (name == "unittests") {
         name = $NF; gsub(/^.*\/|-[0-9a-f]+\)$/, "", name); name = name " (unit tests)" } }
     /^ *Doc-tests /{name = $2 " (doc tests)"}
     /^test result:/{t = $NF; sub(/s$/, "", t); r = $0; sub(/; 0 measured.*/, "", r)
         sub(/^test result: /, "", r); printf "  %8.1f s  %-34s %s\n", t, name, r}' \
    "$LOG_DIR/cargo.log" | sort -rn || true
grep -E '^error(\[|:)' "$LOG_DIR/cargo.log" | sed 's/^/  /' || true
n_pass=$(grep -oE '[0-9]+ passed' "$LOG_DIR/cargo.log" | awk '{s += $1} END {print s + 0}')
n_fail=$(grep -oE '[0-9]+ failed' "$LOG_DIR/cargo.log" | awk '{s += $1} END {print s + 0}')
echo "  total: $n_pass passed, $n_fail failed (exit status $rust_rc)"
echo "Python (pytest):"
tail -n 1 "$LOG_DIR/pytest.log" | sed 's/^/  /'
echo "  (exit status $py_rc)"
echo "Lints (fmt, clippy): exit status $lint_rc"
elapsed=$(($(date +%s) - T0))
if [ "$rust_rc" -ne 0 ] || [ "$py_rc" -ne 0 ] || [ "$lint_rc" -ne 0 ]; then
    echo "scripts/test.sh: FAILED ($TIER tier, $elapsed s)"
    exit 1
fi
echo "scripts/test.sh: OK ($TIER tier, $elapsed s)"
