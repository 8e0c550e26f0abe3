#!/usr/bin/env bash
# Install everything the consumer tests (tests/consumers) need, on a fresh Debian 12
# machine with Node.js/npm and Python already present. Idempotent: safe to run again.
#   - Debian: view3dscene (brings tovrmlx3d) and xvfb (xvfb-run) for the Castle checks;
#             blender (3.4, headless) with python3-numpy for its glTF importer;
#             chromium for the `vhc view` page tests;
#             libxml2-utils (xmllint) to validate X3D XML against the schemas in
#             tests/backends/schemas
#   - npm:    x_ite + x_ite-node (X3D/VRML), gltf-validator + three (glTF) from the
#             committed package-lock.json, scripts disabled; vhdsl/viewer's X_ITE
#             (vhdsl/viewer/install.sh) for `vhc view`
#             (.npmrc ignore-scripts=true: skia-canvas's postinstall downloads a binary
#             from outside the registries; xite_preload.js stands in for it)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

need_apt=0
for exe in view3dscene tovrmlx3d xvfb-run xauth blender chromium xmllint; do
  command -v "$exe" >/dev/null 2>&1 || need_apt=1
done
[ -d /usr/lib/python3/dist-packages/numpy ] || need_apt=1
if [ "$need_apt" -eq 1 ]; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  # chromium: the headless browser of the `vhc view` page tests (tests/viewer), driven
  # by Playwright for Python (the `test` extra) at /usr/bin/chromium
  $SUDO apt-get install -y -q view3dscene xvfb xauth blender python3-numpy chromium libxml2-utils
fi

for exe in node npm; do
  command -v "$exe" >/dev/null 2>&1 || { echo "install.sh: '$exe' is required (Node.js 20)" >&2; exit 1; }
done

cd "$here"
# npm ci (about 3 s) reinstalls exactly what package-lock.json pins.
npm ci --ignore-scripts --no-audit --no-fund

# The X_ITE copy that `vhc view` serves (vhdsl/viewer/node_modules, pinned by its lock).
bash "$here/../../vhdsl/viewer/install.sh"

# Smoke check: the tools answer.
tovrmlx3d --version >/dev/null
xmllint --version >/dev/null 2>&1
node -e 'require("./xite_preload.js"); require("x_ite-node"); process.exit(0)'
node --input-type=module -e 'import "gltf-validator"; import "three/examples/jsm/loaders/GLTFLoader.js";'
blender -b --factory-startup --python-exit-code 1 --python-expr 'import numpy' >/dev/null 2>&1 || { echo "install.sh: blender cannot import numpy" >&2; exit 1; }
echo "consumer tools installed: $(blender --version 2>/dev/null | head -1); $(tovrmlx3d --version 2>&1 | head -1); x_ite $(node -p 'JSON.parse(require("fs").readFileSync("node_modules/x_ite/package.json")).version'); x_ite-node $(node -p 'JSON.parse(require("fs").readFileSync("node_modules/x_ite-node/package.json")).version')"
