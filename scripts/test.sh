#!/usr/bin/env bash
# Every check CI runs, in one command: ./scripts/test.sh
# fmt, clippy, the whole test suite, 10^5 hostile-input property cases, the thumbv7em build of
# the no_std core (no allocator, no reachable panic), and a compile of every benchmark.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "toolchain"
command -v cargo >/dev/null || { echo "cargo not found: install Rust with rustup" >&2; exit 1; }
if command -v rustup >/dev/null; then
  rustup component list --installed 2>/dev/null | grep -q '^rustfmt' || rustup component add rustfmt
  rustup component list --installed 2>/dev/null | grep -q '^clippy' || rustup component add clippy
  rustup target list --installed | grep -q '^thumbv7em-none-eabihf$' || rustup target add thumbv7em-none-eabihf
fi
cargo --version

step "cargo fmt --check"
cargo fmt --all -- --check
(cd embedded && cargo fmt -- --check)

step "cargo clippy (all targets and feature combinations, warnings are errors)"
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo clippy --workspace --all-targets --all-features --locked -- -D warnings
# Without the benches in the selection, the core crates build without their `std` feature.
cargo clippy -p trowel-mortar -p trowel-profile -p trowel-fpc --all-targets --locked -- -D warnings

step "cargo test --workspace"
cargo test --workspace --locked

step "property tests: 100000 hostile-input cases per property (release)"
PROPTEST_CASES="${PROPTEST_CASES:-100000}" cargo test --release --locked -p trowel-fpc --test hostile

step "no_std core for thumbv7em-none-eabihf"
cargo build --release --locked --target thumbv7em-none-eabihf -p trowel-mortar -p trowel-profile -p trowel-fpc
(cd embedded && cargo build --release --locked --target thumbv7em-none-eabihf)
(cd embedded && cargo clippy --release --locked --target thumbv7em-none-eabihf -- -D warnings)

step "benchmarks compile (they are run by hand: see docs/BENCHMARKS.md)"
cargo bench --workspace --locked --no-run

step "main job smoke run"
cargo run --release --locked -q -p trowel-fpc --example fig9

printf '\nall checks passed\n'
