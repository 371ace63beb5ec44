#!/usr/bin/env bash
# One command for the control core on a microcontroller: builds the Cortex-M4F firmware
# (embedded/), runs it under QEMU's netduinoplus2 board (STM32F405, 168 MHz) with -icount, and
# prints one JSON object: the Fig. 9 press on the target and on the host (f32, bit for bit),
# instructions per step and input class, the worst case over 10^4 hostile inputs, cycles and
# microseconds at 168 MHz, flash and stack. Extra arguments go to the host program
# (`--check` makes it fail when the two runs differ or a goal is missed).
#   ./scripts/firmware.sh            # the JSON
#   ./scripts/firmware.sh --check    # the JSON, and a non-zero exit on any failed check
# FIRMWARE_FEATURES, if set, replaces the default features of the firmware and the host
# reference alike (so both run the same strategies); FIRMWARE_FEATURES=none builds the paper's
# three strategies without the adaptive one, and the JSON's "adaptive" section is then null.
set -euo pipefail
cd "$(dirname "$0")/.."

die() { echo "firmware.sh: $*" >&2; exit 1; }

# -icount shift=10: QEMU's virtual clock advances 2^10 ns per instruction, so SysTick at
# 168 MHz ticks 172.032 times per instruction (embedded/README.md).
SHIFT=10
TIMEOUT="${FIRMWARE_TIMEOUT:-120}"
FEATURES=()
case "${FIRMWARE_FEATURES:-}" in
  "") ;;
  none) FEATURES=(--no-default-features) ;;
  *) FEATURES=(--no-default-features --features "$FIRMWARE_FEATURES") ;;
esac

command -v qemu-system-arm >/dev/null ||
  die "qemu-system-arm not found: install it (Debian: apt-get install qemu-system-arm)"
command -v cargo >/dev/null || die "cargo not found: install Rust with rustup"
if command -v rustup >/dev/null && ! rustup target list --installed | grep -q '^thumbv7em-none-eabihf$'; then
  rustup target add thumbv7em-none-eabihf >/dev/null 2>&1 || die "cannot add the thumbv7em-none-eabihf target"
fi
HOST="$(rustc -vV | sed -n 's/^host: //p')"
TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/embedded/target}"
ELF="$TARGET_DIR/thumbv7em-none-eabihf/release/trowel-firmware"
PRESS="$TARGET_DIR/thumbv7em-none-eabihf/release/trowel-press"
HOST_BIN="$TARGET_DIR/$HOST/release/examples/host"

LOG="$(mktemp)"
REPORT="$(mktemp)"
trap 'rm -f "$LOG" "$REPORT"' EXIT
(cd embedded && cargo build --release --locked "${FEATURES[@]}") >"$LOG" 2>&1 ||
  { cat "$LOG" >&2; die "the firmware did not build (see above)"; }
(cd embedded && cargo build --release --locked "${FEATURES[@]}" --example host --target "$HOST") >"$LOG" 2>&1 ||
  { cat "$LOG" >&2; die "the host reference did not build (see above)"; }

qemu() {
  timeout "$TIMEOUT" qemu-system-arm -M netduinoplus2 -display none -monitor none -serial null \
    -semihosting-config enable=on,target=native \
    -icount "shift=$SHIFT,align=off,sleep=off" -kernel "$1"
}
rc=0
qemu "$ELF" >"$REPORT" || rc=$?
[ "$rc" -ne 124 ] || die "QEMU timed out after ${TIMEOUT}s running $ELF"
[ "$rc" -eq 0 ] || die "the firmware exited with status $rc: $(tail -n 1 "$REPORT")"
rc=0
qemu "$PRESS" >/dev/null || rc=$?
[ "$rc" -ne 124 ] || die "QEMU timed out after ${TIMEOUT}s running $PRESS"
[ "$rc" -eq 0 ] || die "the control image's presses did not all end in Done (status $rc)"

"$HOST_BIN" --report "$REPORT" --elf "$ELF" --elf-press "$PRESS" --icount-shift "$SHIFT" "$@"
