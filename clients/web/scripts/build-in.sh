#!/usr/bin/env bash
# Builds the dashboard outside the source tree (what CMake and ctest run):
#   scripts/build-in.sh SOURCE_DIR BUILD_DIR PROTO_ROOT
# Copies the app's sources to BUILD_DIR/app, runs `npm ci` there when
# package-lock.json changed (once), generates the gRPC-web client from
# PROTO_ROOT, type-checks, and bundles with Vite into BUILD_DIR/dist.
# Exit 77 (ctest: skipped) when node/npm are missing or npm ci cannot reach
# the registry and no earlier install exists.
set -euo pipefail
src=$1 build=$2 proto=$3
app="$build/app"
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "clients/web: node and npm are not installed: dashboard not built (skipped)"
  exit 77
fi
mkdir -p "$app"
# The sources, not node_modules or outputs of a build in the source tree.
for item in package.json package-lock.json tsconfig.json vite.config.ts index.html src scripts e2e; do
  rm -rf "${app:?}/$item"
  cp -R "$src/$item" "$app/$item"
done
rm -rf "$app/src/gen" "$app/dist"
stamp="$app/node_modules/.asbuilt-lock.sha256"
want=$(sha256sum "$src/package-lock.json" | cut -d' ' -f1)
if [[ ! -f "$stamp" || "$(cat "$stamp")" != "$want" ]]; then
  echo "clients/web: npm ci in $app"
  if ! (cd "$app" && npm ci --no-audit --no-fund --loglevel=error > "$build/npm-ci.log" 2>&1); then
    cat "$build/npm-ci.log"
    if [[ ! -d "$app/node_modules/vite" ]]; then
      echo "clients/web: npm ci failed (offline?): dashboard not built (skipped); see $build/npm-ci.log"
      exit 77
    fi
    exit 1
  fi
  echo "$want" > "$stamp"
fi
cd "$app"
node scripts/generate-proto.mjs --proto-root "$proto" --out "$app/src/gen"
npx tsc --noEmit -p .
ASBUILT_WEB_OUT="$build/dist" npx vite build --logLevel warn
echo "clients/web: dashboard built into $build/dist (serve it: asbuiltd --static-dir $build/dist)"
