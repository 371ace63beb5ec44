#!/usr/bin/env bash
# Every check CI runs, in one command: ./scripts/test.sh
# fmt, clippy, the whole test suite (Rust and Python), 10^5 hostile-input property cases (10^4 for
# the three whole-press ones), the
# thumbv7em build of the no_std core, the sdp feature, the benchmark compile, and the Python
# wheel with its tests against Pinocchio, Foxglove's published messages, JSON Schema and stubtest.
#
# One optimised profile (`ci`) builds every artifact: tests, property tests, benchmarks, the
# CLI and the wheel share its dependency builds, so nothing is compiled twice.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s (%ss)\n' "$*" "$SECONDS"; }

step "toolchain"
command -v cargo >/dev/null || { echo "cargo not found: install Rust with rustup" >&2; exit 1; }
if command -v rustup >/dev/null; then
  rustup component list --installed 2>/dev/null | grep -q '^rustfmt' || rustup component add rustfmt
  rustup component list --installed 2>/dev/null | grep -q '^clippy' || rustup component add clippy
  rustup target list --installed | grep -q '^thumbv7em-none-eabihf$' || rustup target add thumbv7em-none-eabihf
fi
cargo --version
# The physically consistent identification (feature `sdp`) links the system OpenBLAS.
if ! ldconfig -p 2>/dev/null | grep -q 'libopenblas\.so '; then
  if command -v apt-get >/dev/null && [ "$(id -u)" = 0 ]; then
    echo "installing libopenblas-dev for the sdp feature"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libopenblas-dev >/dev/null
  else
    echo "libopenblas-dev is missing and cannot be installed here: install it (e.g. sudo apt-get install libopenblas-dev)" >&2
    exit 1
  fi
fi

step "cargo fmt --check"
cargo fmt --all -- --check
(cd embedded && cargo fmt -- --check)

step "no module circles (each crate's modules depend one way)"
python3 scripts/module-cycles.py crates/mortar/src crates/profile/src crates/fpc/src crates/robot/src \
  crates/sim/src crates/cli/src bindings/c/src bindings/python/src embedded/src

step "cargo clippy for the configurations no build below makes (warnings are errors)"
# The code compiled only without the sdp feature (robot's `MissingFeature` path: no other crate
# has code under `not(feature = "sdp")`), the simulator library without its optional logging
# and plotting, and the core crates without their `std` feature (no benches in the selection).
cargo clippy -p trowel-robot --all-targets --locked -- -D warnings
cargo clippy -p trowel-sim --lib --no-default-features --locked -- -D warnings
cargo clippy -p trowel-mortar -p trowel-profile -p trowel-fpc --all-targets --locked -- -D warnings

# Every other configuration is linted while it builds: clippy-driver compiles the workspace's
# crates (not their dependencies) for the test, property, sdp, benchmark, smoke and wheel builds
# below, with warnings as errors. That is what `cargo clippy` does in check mode, without
# checking all 286 dependencies a second time: it saved about 8 minutes of CI's 2 cores. The
# builds together cover all targets and all features (sdp in the robot step and the wheel);
# `no-panic` (the C ABI) adds only an attribute check.
CLIPPY_DRIVER="$(rustc --print sysroot)/bin/clippy-driver"
if [ -x "$CLIPPY_DRIVER" ]; then
  export RUSTC_WORKSPACE_WRAPPER="$CLIPPY_DRIVER"
  export CLIPPY_ARGS="-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__"
else
  echo "clippy-driver not found next to rustc: linting in check mode instead"
  cargo clippy --workspace --all-targets --all-features --locked -- -D warnings
fi
# The firmware and the thumbv7em build are linted by their own clippy runs, without the wrapper.
unwrapped() { env -u RUSTC_WORKSPACE_WRAPPER -u CLIPPY_ARGS "$@"; }

step "cargo test --workspace (ci profile, linted by clippy as it builds)"
cargo test --workspace --profile ci --locked

step "property tests: 100000 hostile-input cases per property (10000 per whole-press property)"
# hostile: limits; continuity: the command never jumps (first ticks, glitches, faults);
# load_cell: a dead, saturated, unzeroed or lost load cell ends in its named fault.
# The three whole-press properties simulate a full press (2000-4000 ticks, several strategies)
# per case, so they run 10^4 cases (over 2·10^7 ticks each) and take three fifths of the step's
# time even so; every other property runs 10^5. (PROPTEST_CASES overrides a test's own count.)
WHOLE_PRESS=(whole_presses_stay_within_the_limits tracking_inside_the_tolerance_changes_nothing
  healthy_presses_are_unchanged)
PROPTEST_CASES="${PROPTEST_CASES:-100000}" cargo test --profile ci --locked -p trowel-fpc \
  --test hostile --test continuity --test load_cell -- "${WHOLE_PRESS[@]/#/--skip=}"
PROPTEST_CASES="${PROPTEST_WHOLE_PRESS_CASES:-10000}" cargo test --profile ci --locked -p trowel-fpc \
  --test hostile --test continuity --test load_cell -- "${WHOLE_PRESS[@]}"

step "robot with the sdp feature (physically consistent identification, clarabel + OpenBLAS)"
cargo test --profile ci --locked -p trowel-robot --features sdp --test identification

step "no_std core for thumbv7em-none-eabihf"
unwrapped cargo build --release --locked --target thumbv7em-none-eabihf -p trowel-mortar -p trowel-profile -p trowel-fpc
# >>> issue 11: the core as Cortex-M4F firmware under QEMU (run, counted, bit-compared with the
# host) and the C ABI with its C example. Replaces the link-only build of embedded/.
unwrapped ./scripts/test-firmware.sh
# <<< issue 11

step "benchmarks compile (they are run by hand: see docs/BENCHMARKS.md)"
cargo bench --workspace --locked --no-run --profile ci

step "main job smoke run with its MCAP log and plot (its table is pinned by tests/golden.rs)"
cargo run --profile ci --locked -q -p trowel-fpc --example fig9 >/dev/null
./target/ci/trowel campaign --runs 2 --mcap target/smoke-campaign.mcap --plot target/smoke-campaign.png >/dev/null
test -s target/smoke-campaign.mcap && test -s target/smoke-campaign.png

step "python: the wheel in a virtual environment, then pytest, doctests, stubtest and the relaxation account"
PY="${PYTHON:-python3}"
VENV="$PWD/target/venv"
[ -x "$VENV/bin/python" ] || "$PY" -m venv "$VENV"
"$VENV/bin/python" -m pip install -q --upgrade pip
# Test oracles from PyPI that share no code with trowel: Pinocchio (dynamics), the official mcap
# reader with its protobuf support, Foxglove's published protobuf messages and jsonschema (logs),
# websockets (the live view), mypy's stubtest (stubs); Dask for trowel.distributed, pyarrow (the
# per-press Parquet table, read back) and pandas.
"$VENV/bin/python" -m pip install -q maturin pytest hypothesis numpy matplotlib mypy jsonschema \
  mcap mcap-protobuf-support foxglove-schemas-protobuf protobuf websockets \
  pin example-robot-data dask distributed pyarrow pandas
# One wheel, built with the opt-in `sdp` feature (physically consistent identification through
# OpenBLAS), for every Python check: the default wheel differs from it only by that feature, whose
# absence is tested in Rust (trowel-robot without `sdp`), and a second wheel would compile the
# simulator once more. The wheel builds with cargo; sharing the workspace target directory
# reuses the ci build of the robot crate with `sdp` from the step above.
CARGO_TARGET_DIR="$PWD/target" MATURIN_PEP517_ARGS="--profile ci --features sdp" "$VENV/bin/python" -m pip install -q --force-reinstall --no-deps ./bindings/python
(cd bindings/python && TROWEL_BIN="$PWD/../../target/ci/trowel" "$VENV/bin/python" -m pytest -q tests)
"$VENV/bin/python" -m pytest -q --doctest-modules --pyargs trowel
(cd target && "$VENV/bin/python" -m mypy.stubtest trowel._trowel)
# docs/ENVELOPE.md's account of why relaxation per brick misses at 8-9 N, recomputed in numpy alone.
"$VENV/bin/python" scripts/relaxation-identifiability.py --check >/dev/null

printf '\nall checks passed in %ss\n' "$SECONDS"
