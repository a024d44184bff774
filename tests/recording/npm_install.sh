#!/usr/bin/env bash
# Installs the independent-reader test packages (package.json + package-lock.json of this
# directory, exact versions and integrity hashes) into DEST with `npm ci`. Run by the build
# (target antiswing_recording_npm), outside the tests' network namespace. Fails loudly when
# the npm registry cannot be reached: those tests then cannot run, and must not pass.
#   tests/recording/npm_install.sh SRC_DIR DEST_DIR STAMP
set -euo pipefail
src="$1" dest="$2" stamp="$3"
mkdir -p "$dest"
cp "$src/package.json" "$src/package-lock.json" "$dest/"
cd "$dest"
if ! command -v npm >/dev/null 2>&1; then
  echo "npm_install: npm not found: install nodejs and npm (deploy/setup.sh does), or configure with -DANTISWING_NPM_TESTS=OFF" >&2
  exit 1
fi
if ! npm ci --no-audit --no-fund --fetch-retries=1 --fetch-timeout=30000 --loglevel=error; then
  echo "npm_install: 'npm ci' failed in $dest: the npm registry is unreachable or a package is missing." >&2
  echo "npm_install: the independent MCAP / Foxglove tests cannot run without @mcap/core and @foxglove/ws-protocol;" >&2
  echo "npm_install: fix the network, or configure with -DANTISWING_NPM_TESTS=OFF to build without those tests." >&2
  exit 1
fi
for m in @mcap/core @foxglove/ws-protocol @foxglove/cdr fzstd ws; do
  [[ -f "node_modules/$m/package.json" ]] || { echo "npm_install: $m missing after npm ci" >&2; exit 1; }
done
touch "$stamp"
