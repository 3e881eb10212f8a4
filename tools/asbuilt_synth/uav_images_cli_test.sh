#!/usr/bin/env bash
# `asbuilt-synth uav-images` as a user runs it: a tiny photo set with its
# truth files, then bad options (exit 2) and an unwritable folder (exit 1).
# Usage: uav_images_cli_test.sh ASBUILT_SYNTH
set -euo pipefail
synth="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$synth" uav-images --plan combined --images 3 --width 96 --height 72 --spp 1 --clutter 2 --seed 4 \
  --out "$work/set" >"$work/out.txt"
grep -q "plan combined: [0-9]* photos of 96x72" "$work/out.txt" || fail "summary lacks the plan: $(cat "$work/out.txt")"
[ -s "$work/set/images/IMG_0001.jpg" ] || fail "no first photo"
[ "$(head -c 4 "$work/set/images/IMG_0001.jpg" | od -An -tx1 | tr -d ' \n')" = "ffd8ffe1" ] ||
  fail "photo does not start with SOI + APP1 (EXIF)"
grep -q '"asbuilt.synth.uav_cameras"' "$work/set/cameras.json" || fail "cameras.json lacks its schema"
grep -q '"uav_images"' "$work/set/truth.json" || fail "truth.json lacks the acquisition kind"
photos=$(ls "$work/set/images" | wc -l)
[ "$photos" -gt 3 ] || fail "combined plan wrote only $photos photos"

set +e
"$synth" uav-images --plan spiral --out "$work/x" 2>"$work/err.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] || fail "bad --plan exited $rc, not 2"
grep -q -- "--plan" "$work/err.txt" || fail "bad --plan message does not name the option"
touch "$work/file"
set +e
"$synth" uav-images --images 1 --width 32 --height 24 --spp 1 --out "$work/file" 2>"$work/err.txt"; rc=$?
set -e
[ "$rc" -eq 1 ] || fail "unwritable folder exited $rc, not 1"
grep -q "$work/file" "$work/err.txt" || fail "io error does not name the folder"
echo "uav-images CLI: ok ($photos photos)"
