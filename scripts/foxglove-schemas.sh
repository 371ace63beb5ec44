#!/usr/bin/env bash
# The official Foxglove JSON Schemas, one file per message (SceneUpdate.json, FrameTransforms.json,
# ...) in DIR: npm's @foxglove/schemas, which foxglove-sdk generates. The Python tests validate
# every foxglove.* message of our logs against them (bindings/python/tests/test_mcap_schemas.py).
#   ./scripts/foxglove-schemas.sh DIR
set -euo pipefail
DIR="${1:?usage: scripts/foxglove-schemas.sh DIR}"
VERSION=2.1.0
if ! command -v npm >/dev/null || ! command -v node >/dev/null; then
  if command -v apt-get >/dev/null && [ "$(id -u)" = 0 ]; then
    echo "installing nodejs and npm for the official Foxglove schemas"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq nodejs npm >/dev/null
  else
    echo "node and npm are missing and cannot be installed here: install them (e.g. sudo apt-get install nodejs npm)" >&2
    exit 1
  fi
fi
mkdir -p "$DIR"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
(cd "$TMP" && npm pack --silent "@foxglove/schemas@$VERSION" >/dev/null)
tar xzf "$TMP/foxglove-schemas-$VERSION.tgz" -C "$TMP"
node -e '
const [index, dir] = process.argv.slice(1);
const fs = require("fs"), path = require("path");
let n = 0;
for (const [name, schema] of Object.entries(require(index))) {
  if (typeof schema === "object" && String(schema.title || "").startsWith("foxglove.")) {
    fs.writeFileSync(path.join(dir, name + ".json"), JSON.stringify(schema, null, 1));
    n += 1;
  }
}
if (n === 0) { console.error("no foxglove.* schema in " + index); process.exit(1); }
console.log("official Foxglove JSON Schemas: " + n + " written to " + dir);
' "$TMP/package/dist/jsonschema/index.js" "$DIR"
