#!/usr/bin/env bash
# The microcontroller and C checks of scripts/test.sh (issue 11), callable alone:
#   ./scripts/test-firmware.sh
# 1. the firmware (embedded/): fmt, clippy for thumbv7em and for the host reference, the
#    unit tests of the portable library and of the host reference, then scripts/firmware.sh
#    --check under QEMU with a timeout (firmware and host f32 presses bit for bit, timer
#    calibration, worst step <= 1500 instructions, flash < 32 KiB, stack < 2 KiB), the adaptive
#    strategy's press bit for bit too (and again in the image told of a power-shaped
#    stiffening, the dearest configuration), and the safety cases (first-tick stop, encoder glitch,
#    four faulty load cells, 1000 hostile sequences) checked on the board for every strategy,
#    their commands bit for bit the host's, and the firmware figures of embedded/README.md and
#    README.md checked against the JSON (scripts/firmware-readme.py --check);
# 2. the C ABI (bindings/c): the staticlib built with `no-panic` (the link of the C example
#    fails if any entry point can unwind), the C example compiled with the system cc and
#    compared byte for byte with the Rust run of the same press, and the C safety cases
#    (examples/safety.c), which check themselves and are compared byte for byte with Rust.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "firmware: qemu-system-arm"
if ! command -v qemu-system-arm >/dev/null; then
  if command -v apt-get >/dev/null && [ "$(id -u)" = 0 ]; then
    echo "installing qemu-system-arm for the Cortex-M4F firmware"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq qemu-system-arm >/dev/null
  else
    echo "qemu-system-arm is missing and cannot be installed here: install it (e.g. sudo apt-get install qemu-system-arm)" >&2
    exit 1
  fi
fi
qemu-system-arm --version | head -n 1
command -v rustup >/dev/null && { rustup target list --installed | grep -q '^thumbv7em-none-eabihf$' || rustup target add thumbv7em-none-eabihf; }
HOST="$(rustc -vV | sed -n 's/^host: //p')"

step "firmware: fmt, clippy (thumbv7em and host), library and host reference tests"
(cd embedded && cargo fmt -- --check)
(cd embedded && cargo clippy --release --locked --target thumbv7em-none-eabihf -- -D warnings)
(cd embedded && cargo clippy --release --locked --target "$HOST" --lib --examples --tests -- -D warnings)
# The image of the paper's three strategies alone (no adaptive) must still build and lint.
(cd embedded && cargo clippy --release --locked --no-default-features --target thumbv7em-none-eabihf -- -D warnings)
(cd embedded && cargo test --release --locked --target "$HOST" --lib --example host)

step "firmware: run under QEMU (netduinoplus2, -icount) and check against the host f32 run"
mkdir -p target
./scripts/firmware.sh --check >target/firmware.json
cat target/firmware.json
# The adaptive press, firmware against host, bit for bit. (--check already fails on any
# strategy's difference; this names the adaptive result on its own, and fails if it is missing.)
python3 -c 'import json, sys
a = json.load(open(sys.argv[1])).get("adaptive")
sys.exit("adaptive: missing from the firmware run" if a is None else
         None if a.get("bit_identical") is True else "adaptive: firmware and host f32 differ")' target/firmware.json
echo "adaptive: firmware and host f32 agree bit for bit"
python3 -c 'import json, sys
s = json.load(open(sys.argv[1])).get("safety") or {}
bad = [n for n in ("constant", "feedforward", "feedback", "adaptive")
       if not (s.get(n, {}).get("bit_identical") and s[n].get("broken") == 0)]
sys.exit("safety cases failed or missing on the firmware: " + ", ".join(bad) if bad else None)' target/firmware.json
echo "safety cases: every guarantee held on the firmware, commands bit for bit the host's"

step "firmware: the image whose adaptive strategy is told of a power-shaped stiffening, checked too"
# Its shaped path (the power law's weight per predicted phase) is the dearest configuration of
# the adaptive tick; the same --check holds it to the same goals (every press tick included).
FIRMWARE_FEATURES="adaptive shaped" ./scripts/firmware.sh --check >target/firmware-shaped.json
python3 - target/firmware-shaped.json <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
a, s = j["adaptive"], j["strategies"]["adaptive"]
print(f"shaped: dearest press tick {s['tick_max']}, worst hostile {a['instructions_worst']}, "
      f"flash {j['flash_bytes']} B, stack {j['stack_bytes']} B")
PY

step "C ABI: staticlib with no-panic, the C example (cc -Wall -Wextra -Werror -std=c11) against Rust"
cargo build --release --locked -p trowel-c --features no-panic --lib --bin fig9_reference
TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"
cc -Wall -Wextra -Werror -std=c11 -O2 -Ibindings/c/include bindings/c/examples/fig9_press.c \
  "$TARGET_DIR/release/libtrowel_c.a" -Wl,--gc-sections -lm -lpthread -ldl -o target/fig9_press
target/fig9_press >target/fig9_press.c.txt
"$TARGET_DIR/release/fig9_reference" >target/fig9_press.rust.txt
diff target/fig9_press.c.txt target/fig9_press.rust.txt ||
  { echo "the C example and the Rust run of the Fig. 9 press differ" >&2; exit 1; }
cat target/fig9_press.c.txt
echo "C example and Rust agree bit for bit"

step "C ABI: the safety cases (first-tick stop, encoder glitch, four faulty load cells) against Rust"
cargo build --release --locked -p trowel-c --bin safety_reference
cc -Wall -Wextra -Werror -std=c11 -O2 -Ibindings/c/include bindings/c/examples/safety.c \
  "$TARGET_DIR/release/libtrowel_c.a" -Wl,--gc-sections -lm -lpthread -ldl -o target/safety
target/safety >target/safety.c.txt
"$TARGET_DIR/release/safety_reference" >target/safety.rust.txt
diff target/safety.c.txt target/safety.rust.txt ||
  { echo "the C safety cases and their Rust run differ" >&2; exit 1; }
cat target/safety.c.txt
echo "C safety cases hold and agree with Rust bit for bit"

step "README figures against target/firmware.json (scripts/firmware-readme.py --check)"
# A stale figure fails here with a diff. To update the READMEs after a firmware change:
#   python3 scripts/firmware-readme.py target/firmware.json embedded/README.md README.md
python3 scripts/firmware-readme.py --check target/firmware.json embedded/README.md README.md
echo "embedded/README.md and README.md state the figures of target/firmware.json"
