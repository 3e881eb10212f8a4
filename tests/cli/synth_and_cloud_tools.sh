#!/usr/bin/env bash
# End-to-end check of the command-line tools as a user runs them:
# asbuilt-synth writes a georeferenced scene + truth, asbuilt-cloud reads it
# back, converts it and preprocesses it; bad input gives a clear error and a
# non-zero exit status. Usage: synth_and_cloud_tools.sh ASBUILT_SYNTH ASBUILT_CLOUD
set -euo pipefail
synth="$1"
cloud="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$synth" --scene precast --scanner uav --seed 3 --density 300 --origin 500000,4000000,100 \
  --out "$work/yard.ply" --truth "$work/yard.json" >"$work/synth.txt"
grep -q "precast" "$work/synth.txt" || fail "synth summary lacks the scene"
grep -q '"asbuilt.synth.truth"' "$work/yard.json" || fail "truth JSON lacks its schema tag"

"$cloud" -q info --json "$work/yard.ply" >"$work/info.json"
grep -q '"points": [1-9]' "$work/info.json" || fail "info reports no points"
# Georeferenced bounds survive the file: x near 500000, y near 4000000.
grep -A1 '"bounds_min"' "$work/info.json" | grep -q '50000[0-9]\|49999[0-9]' || fail "x lost its georeference"

"$cloud" -q convert "$work/yard.ply" "$work/yard.las"
"$cloud" -q convert "$work/yard.las" "$work/yard.xyz"
"$cloud" -q info "$work/yard.xyz" | grep -q "points" || fail "xyz not readable"
"$cloud" -q preprocess "$work/yard.las" "$work/yard_normals.pcd" --dedup --voxel 0.02 --sor --normals --sort
"$cloud" -q info "$work/yard_normals.pcd" --no-scale | grep -q "normals curvature" || fail "normals missing"

# Bad input: truncated file, unknown format, absurd parameter.
head -c 300 "$work/yard.ply" >"$work/truncated.ply"
if "$cloud" -q info "$work/truncated.ply" 2>"$work/err.txt"; then fail "truncated file accepted"; fi
grep -q "truncated.ply: byte" "$work/err.txt" || fail "error does not name file and byte: $(cat "$work/err.txt")"
printf 'ASTM-E57\0\0\0\0' >"$work/scan.e57"
if "$cloud" -q info "$work/scan.e57" 2>"$work/err.txt"; then fail "E57 accepted"; fi
grep -q "E57 is not supported yet" "$work/err.txt" || fail "E57 message: $(cat "$work/err.txt")"
if "$cloud" -q preprocess "$work/yard.las" "$work/x.ply" --voxel -1 2>"$work/err.txt"; then fail "negative voxel accepted"; fi
grep -q "voxel_size" "$work/err.txt" || fail "voxel error does not name the parameter"
if "$synth" --scene nowhere --out "$work/x.ply" 2>"$work/err.txt"; then fail "unknown scene accepted"; fi
echo "cli tools: ok"
