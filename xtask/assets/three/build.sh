#!/usr/bin/env bash
# Rebuilds three-view.min.js: three.js r187 and its OrbitControls addon as one minified IIFE
# defining the global THREE (see README.md). Needs npm; writes nothing outside this folder but
# the temporary build folder.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
npm init -y >/dev/null
npm install --no-audit --no-fund --silent three@0.187.0 esbuild@0.28.2
cp "$here/entry.js" .
npx esbuild entry.js --bundle --minify --format=iife --global-name=THREE --legal-comments=none \
  --outfile=three-view.min.js
cp three-view.min.js "$here/three-view.min.js"
# The committed bundle's hash for these pins.
want=4868dbc918d885273522004853fde9fcae0fad564f13fd066267196b7b0377ae
got="$(sha256sum "$here/three-view.min.js" | cut -d' ' -f1)"
[ "$got" = "$want" ] && echo "three-view.min.js rebuilt, identical ($got)" || echo "three-view.min.js differs: $got (committed: $want)"
