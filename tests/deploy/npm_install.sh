#!/usr/bin/env bash
# Installs the npm packages of the manifest checks (tests/deploy/npm: kubernetes-models and
# js-yaml at pinned versions, with their integrity hashes in package-lock.json) into DEST,
# with `npm ci --prefer-offline`. Does nothing when DEST already holds this exact lock file's
# install, so only the first run (or a changed lock) needs the registry or npm's cache.
#
#   npm_install.sh SOURCE_DIR DEST_DIR
set -euo pipefail

src="$1" dest="$2"
command -v npm >/dev/null || { echo "npm_install: npm missing: run deploy/install-deps.sh" >&2; exit 2; }
mkdir -p "$dest"
if [ -d "$dest/node_modules/kubernetes-models" ] && cmp -s "$src/package-lock.json" "$dest/.installed-lock.json"; then
  echo "npm_install: $dest is up to date"
  exit 0
fi
cp "$src/package.json" "$src/package-lock.json" "$dest/"
cd "$dest"
npm ci --prefer-offline --no-audit --no-fund --loglevel=error
cp package-lock.json .installed-lock.json
echo "npm_install: installed $(ls node_modules | wc -l) packages into $dest/node_modules"
