#!/usr/bin/env bash
# Install the browser files `vhc view` serves: X_ITE 15.0.1 (MIT) from the npm registry,
# pinned by package-lock.json, into vhdsl/viewer/node_modules. Run once (idempotent);
# nothing is fetched at run time. Scripts off, as for the consumer tests.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
command -v npm >/dev/null 2>&1 || { echo "install.sh: npm (Node.js) is required" >&2; exit 1; }
npm ci --ignore-scripts --no-audit --no-fund
test -f node_modules/x_ite/dist/x_ite.min.js
echo "vhc view assets installed: x_ite $(node -p 'require("./node_modules/x_ite/package.json").version')"
