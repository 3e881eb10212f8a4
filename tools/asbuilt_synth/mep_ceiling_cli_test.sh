#!/usr/bin/env bash
# `asbuilt-synth mep-ceiling` as a user runs it: a small floor with its three
# files, then bad options (exit 2, naming the flag) and an unwritable folder
# (exit 1). Usage: mep_ceiling_cli_test.sh ASBUILT_SYNTH
set -euo pipefail
synth="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$synth" mep-ceiling --out "$work/floor" --seed 3 --points 30000 --components 60 --stations 2 >"$work/out.txt"
grep -q "^design: [0-9]* components" "$work/out.txt" || fail "summary lacks the design: $(cat "$work/out.txt")"
grep -q "missing 1" "$work/out.txt" || fail "summary lacks the missing segment: $(cat "$work/out.txt")"
head -c 64 "$work/floor/design.ifc" | grep -q "ISO-10303-21;" || fail "design.ifc is not STEP"
grep -q "FILE_SCHEMA(('IFC4'))" "$work/floor/design.ifc" || fail "design.ifc is not IFC4"
grep -q "IFCRELCONNECTSPORTS" "$work/floor/design.ifc" || fail "design.ifc has no port connections"
head -c 400 "$work/floor/scan.ply" | grep -q "format binary_little_endian 1.0" || fail "scan.ply is not binary PLY"
head -c 600 "$work/floor/scan.ply" | grep -q "property double x" || fail "scan.ply lacks double coordinates"
head -c 600 "$work/floor/scan.ply" | grep -q "object_id" || fail "scan.ply lacks object ids"
grep -q '"asbuilt.synth.mep_ceiling"' "$work/floor/truth.json" || fail "truth.json lacks its schema"
grep -q '"scan_to_design"' "$work/floor/truth.json" || fail "truth.json lacks the transform"

set +e
"$synth" mep-ceiling --out "$work/x" --points 5 2>"$work/err.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] || fail "bad --points exited $rc, not 2"
grep -q -- "--points" "$work/err.txt" || fail "bad --points message does not name the flag: $(cat "$work/err.txt")"
touch "$work/file"
set +e
"$synth" mep-ceiling --out "$work/file" --points 20000 --stations 1 2>"$work/err.txt"; rc=$?
set -e
[ "$rc" -eq 1 ] || fail "unwritable folder exited $rc, not 1"
grep -q "$work/file" "$work/err.txt" || fail "io error does not name the folder"
echo "mep-ceiling CLI: ok"
