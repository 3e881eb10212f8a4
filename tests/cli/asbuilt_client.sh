#!/usr/bin/env bash
# End-to-end check of the `asbuilt` client against a real `asbuiltd` on an
# ephemeral loopback port: upload -> datasets -> submit (--set) -> watch ->
# fetch (SHA-256 of every artifact), cancel, bad input and its exit codes,
# an upload interrupted by killing the client and resumed, an upload that
# survives a server kill -9 + restart, tokens, and `asbuilt run` with no
# server. Usage: asbuilt_client.sh ASBUILT ASBUILTD ASBUILT_SYNTH
set -euo pipefail
asbuilt="$1"
asbuiltd="$2"
synth="$3"
work="$(mktemp -d)"
server_pid=""
client_pid=""
cleanup() {
  [[ -n "$client_pid" ]] && kill -9 "$client_pid" 2>/dev/null || true
  [[ -n "$server_pid" ]] && kill -9 "$server_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  [[ -f "$work/server.err" ]] && { echo "--- server log (tail):" >&2; tail -20 "$work/server.err" >&2; }
  exit 1
}
unset ASBUILT_SERVER ASBUILT_TOKEN
export XDG_CACHE_HOME="$work/cache"  # resume records stay inside the test
export TMPDIR="$work/tmp"            # so `asbuilt run` leaving a data folder behind is visible
mkdir -p "$TMPDIR"

# Starts asbuiltd on $1 (default 127.0.0.1:0) over $work/data and exports
# ASBUILT_SERVER from its "listening on HOST:PORT" line.
start_server() {
  local listen="${1:-127.0.0.1:0}"
  shift || true
  : >"$work/server.out"
  "$asbuiltd" --listen "$listen" --data-dir "$work/data" --log-level warn "$@" >"$work/server.out" 2>>"$work/server.err" &
  server_pid=$!
  for _ in $(seq 1 300); do
    if grep -q "^listening on " "$work/server.out"; then
      export ASBUILT_SERVER="$(sed -n 's/^listening on //p' "$work/server.out" | head -1)"
      return 0
    fi
    kill -0 "$server_pid" 2>/dev/null || fail "asbuiltd exited at start: $(cat "$work/server.err")"
    sleep 0.1
  done
  fail "asbuiltd did not report its port"
}
stop_server() {
  kill -TERM "$server_pid"
  wait "$server_pid" || true
  server_pid=""
}
sha() { sha256sum "$1" | cut -d' ' -f1; }
# expect CODE CMD...: runs CMD, fails unless its exit status is CODE; stderr in $work/err.txt.
expect() {
  local want="$1"
  shift
  local got=0
  "$@" >"$work/out.txt" 2>"$work/err.txt" || got=$?
  [[ "$got" == "$want" ]] || fail "exit $got (want $want): $* -- $(cat "$work/err.txt")"
}
json_field() { grep -o "\"$1\": *\"[^\"]*\"" | head -1 | sed 's/.*: *"\(.*\)"/\1/'; }

# Inputs: a georeferenced scene (~10 MB, also used for interrupted uploads),
# and a ~100 MB one whose preprocessing runs long enough to be cancelled.
"$synth" --scene precast --scanner uav --seed 3 --density 300 --origin 500000,4000000,100 --out "$work/yard.ply" >/dev/null
"$synth" --scene precast --scanner uav --seed 4 --density 3000 --origin 500000,4000000,100 --out "$work/big.ply" >/dev/null
[[ $(stat -c %s "$work/yard.ply") -gt 4000000 ]] || fail "yard.ply is only $(stat -c %s "$work/yard.ply") bytes"

# --- usage and no server ------------------------------------------------------------------------
expect 0 "$asbuilt" --help
grep -q "Exit status" "$work/out.txt" || fail "--help lacks the exit codes"
expect 2 "$asbuilt" submit nonsense --in ds_x
expect 2 "$asbuilt" upload "$work/yard.ply"  # --kind missing
expect 6 "$asbuilt" --server 127.0.0.1:1 datasets
grep -q "^asbuilt: UNAVAILABLE: " "$work/err.txt" || fail "unavailable message: $(cat "$work/err.txt")"
expect 0 "$asbuilt" serve --help  # asbuiltd's own help
grep -q -- "--data-dir" "$work/out.txt" || fail "serve --help is not asbuiltd's help"

start_server

# --- upload, list, get, download ----------------------------------------------------------------
expect 0 "$asbuilt" upload "$work/yard.ply" --kind point_cloud --name yard
ds="$(cat "$work/out.txt")"
[[ "$ds" == ds_* ]] || fail "upload printed '$ds'"
expect 0 "$asbuilt" --json dataset "$ds"
[[ "$(json_field sha256 <"$work/out.txt")" == "$(sha "$work/yard.ply")" ]] || fail "dataset sha256 differs from the file's"
grep -q '"pointCount"' "$work/out.txt" || fail "no point count in the metadata"
expect 0 "$asbuilt" dataset "$ds"
grep -q "points" "$work/out.txt" || fail "dataset details lack the point count"
expect 0 "$asbuilt" upload "$work/yard.ply" --kind point_cloud --name yard-again --json
ds2="$(json_field id <"$work/out.txt")"
expect 0 "$asbuilt" datasets
grep -q "$ds" "$work/out.txt" && grep -q "$ds2" "$work/out.txt" || fail "datasets lacks an upload"
expect 0 "$asbuilt" datasets --json --kind point_cloud --name-prefix yard-a
grep -q "$ds2" "$work/out.txt" && ! grep -q "\"$ds\"" "$work/out.txt" || fail "name prefix filter"
expect 0 "$asbuilt" datasets --limit 1 --json
[[ $(grep -c '"id": "ds_' "$work/out.txt") == 1 ]] || fail "--limit 1 listed $(grep -c '"id": "ds_' "$work/out.txt")"
expect 0 "$asbuilt" datasets --kind image_set --json
! grep -q '"id": "ds_' "$work/out.txt" || fail "kind filter"
expect 0 "$asbuilt" download "$ds" --out "$work/dl/yard.ply"
cmp -s "$work/yard.ply" "$work/dl/yard.ply" || fail "downloaded dataset differs"
ls -A "$work/dl" | grep -q part && fail "download left a partial file"

# --- submit with --set, watch, fetch ------------------------------------------------------------
expect 0 "$asbuilt" submit preprocess --in "$ds" --set voxel_size=0.02 --set remove_outliers=true --set outliers.k=30 \
  --set normals.mode=auto --name cleaned
job="$(cat "$work/out.txt")"
[[ "$job" == job_* ]] || fail "submit printed '$job'"
expect 0 "$asbuilt" watch "$job"
grep -q "succeeded" "$work/out.txt" || fail "watch summary: $(cat "$work/out.txt")"
grep -q "\[info\]" "$work/err.txt" || fail "watch printed no job messages"
expect 0 "$asbuilt" --json job "$job"
grep -q '"state": "JOB_STATE_SUCCEEDED"' "$work/out.txt" || fail "job state"
grep -q '"voxelSize": 0.02' "$work/out.txt" || fail "the spec lacks the --set voxel size"
grep -q '"k": 30' "$work/out.txt" || fail "the spec lacks outliers.k"
cp "$work/out.txt" "$work/job.json"
expect 0 "$asbuilt" fetch "$job" --out "$work/fetched"
n_artifacts=0
while read -r name; do
  listed="$(grep -A4 "\"name\": \"$name\"" "$work/job.json" | json_field sha256)"
  [[ "$(sha "$work/fetched/$name")" == "$listed" ]] || fail "$name: sha256 differs from the job's listing"
  n_artifacts=$((n_artifacts + 1))
done < <(grep -B1 '"mediaType"' "$work/job.json" | sed -n 's/.*"name": "\([^"]*\)".*/\1/p')
[[ $n_artifacts -ge 2 ]] || fail "only $n_artifacts artifacts"
[[ -s "$work/fetched/report.json" && -s "$work/fetched/cloud.ply" ]] || fail "preprocess artifacts missing"
ls -A "$work/fetched" | grep -q '^\.' && fail "fetch left a hidden partial file"
expect 0 "$asbuilt" fetch "$job" --out "$work/fetched" --json
grep -q '"alreadyPresent": true' "$work/out.txt" || fail "refetch downloaded again"
# A truncated artifact (an interrupted fetch) resumes and ends identical.
head -c 1000 "$work/fetched/cloud.ply" >"$work/fetched/.cloud.ply.part"
rm "$work/fetched/cloud.ply"
expect 0 "$asbuilt" -v fetch "$job" --out "$work/fetched"
grep -q "resuming" "$work/err.txt" || fail "fetch did not resume the partial file"
[[ "$(sha "$work/fetched/cloud.ply")" == "$(grep -A4 '"name": "cloud.ply"' "$work/job.json" | json_field sha256)" ]] \
  || fail "resumed artifact differs"
# A corrupt partial file is caught by the checksum: exit 8, and the partial file is gone.
printf 'garbage!' >"$work/fetched/.cloud.ply.part"
rm "$work/fetched/cloud.ply"
expect 8 "$asbuilt" fetch "$job" --out "$work/fetched"
grep -q "^asbuilt: DATA_LOSS: .*checksum mismatch" "$work/err.txt" || fail "mismatch message: $(cat "$work/err.txt")"
[[ ! -e "$work/fetched/cloud.ply" && ! -e "$work/fetched/.cloud.ply.part" ]] || fail "a corrupt download was kept"
expect 0 "$asbuilt" fetch "$job" --out "$work/fetched"  # and the next run starts that file afresh
[[ "$(sha "$work/fetched/cloud.ply")" == "$(grep -A4 '"name": "cloud.ply"' "$work/job.json" | json_field sha256)" ]] \
  || fail "refetched artifact differs"
expect 0 "$asbuilt" --json submit preprocess --in "$job:cloud.ply" --set output_format=las --watch
grep -q '"state": "JOB_STATE_SUCCEEDED"' "$work/out.txt" || fail "submit --watch on an artifact input"
expect 0 "$asbuilt" jobs --state succeeded --type preprocess
[[ $(grep -c "^job_" "$work/out.txt") -ge 2 ]] || fail "jobs list: $(cat "$work/out.txt")"

# --- bad input ------------------------------------------------------------------------------------
missing_ds="ds_00000000000000000000000000000000"
missing_job="job_00000000000000000000000000000000"
expect 3 "$asbuilt" dataset "$missing_ds"
grep -q "^asbuilt: NOT_FOUND: " "$work/err.txt" || fail "not-found message: $(cat "$work/err.txt")"
expect 3 "$asbuilt" job "$missing_job"
expect 3 "$asbuilt" submit preprocess --in "$missing_ds" --set voxel_size=0.02
expect 3 "$asbuilt" upload "$work/nothere.ply" --kind point_cloud
expect 3 "$asbuilt" submit preprocess --in "$ds" --params "$work/nothere.json"
expect 4 "$asbuilt" submit preprocess --in "$ds" --set voxel_size=-1
grep -q "voxel_size" "$work/err.txt" || fail "the server's error does not name the field"
expect 4 "$asbuilt" submit preprocess --in "$ds" --set voxl=1
grep -q "unknown field 'voxl'.*voxel_size" "$work/err.txt" || fail "unknown field message: $(cat "$work/err.txt")"
expect 4 "$asbuilt" submit preprocess --in "$ds" --set normals.mode=fastest
expect 4 "$asbuilt" submit preprocess --in cloud.ply --set voxel_size=0.02
expect 4 "$asbuilt" submit reconstruct --in "$ds"  # a point cloud where an image set is needed
grep -q "^asbuilt: FAILED_PRECONDITION: " "$work/err.txt" || fail "wrong kind: $(cat "$work/err.txt")"
expect 4 "$asbuilt" cancel "$job"  # already finished
printf '[{"objectId": "P1", "points": [{"x": 1,' >"$work/seeds.json"
expect 4 "$asbuilt" submit fit_pipes --in "$ds" --seeds "$work/seeds.json"
grep -q "seeds.json: byte" "$work/err.txt" || fail "seeds error: $(cat "$work/err.txt")"
expect 0 "$asbuilt" submit preprocess --list-params
grep -q "^outliers.k " "$work/out.txt" || fail "--list-params"

# --- cancel: a job waiting on a running one, then the running one -------------------------------
expect 0 "$asbuilt" upload "$work/big.ply" --kind point_cloud --no-resume
big="$(cat "$work/out.txt")"
expect 0 "$asbuilt" submit preprocess --in "$big" --set remove_duplicates=true --set remove_outliers=true \
  --set normals.mode=knn --set normals.k=60 --set morton_sort=true
slow="$(cat "$work/out.txt")"
expect 0 "$asbuilt" submit preprocess --in "$slow:cloud.ply" --set voxel_size=0.02
waiting="$(cat "$work/out.txt")"
expect 0 "$asbuilt" cancel "$waiting"
grep -q "cancelled" "$work/out.txt" || fail "cancel of a queued job: $(cat "$work/out.txt")"
expect 1 "$asbuilt" watch "$waiting"
grep -q "cancelled" "$work/err.txt" || fail "watch of a cancelled job: $(cat "$work/err.txt")"
expect 0 "$asbuilt" cancel "$slow"
expect 1 "$asbuilt" --json watch "$slow"
grep -q '"state": "JOB_STATE_CANCELLED"' "$work/out.txt" || fail "the running job was not cancelled"
expect 4 "$asbuilt" fetch "$slow" --out "$work/none"
grep -q "only a succeeded job has artifacts" "$work/err.txt" || fail "fetch of a cancelled job: $(cat "$work/err.txt")"

# --- an upload interrupted by killing the client resumes on the next run --------------------------
yard_sha="$(sha "$work/yard.ply")"
"$asbuilt" upload "$work/yard.ply" --kind point_cloud --name yard-resumed --max-rate-mbps 2 --chunk-kib 256 \
  >/dev/null 2>"$work/first.err" &
client_pid=$!
record="$XDG_CACHE_HOME/asbuilt/uploads/$yard_sha.json"
for _ in $(seq 1 200); do [[ -f "$record" ]] && break; sleep 0.05; done
[[ -f "$record" ]] || fail "no resume record while uploading"
sleep 1.5
kill -9 "$client_pid"
wait "$client_pid" 2>/dev/null || true
client_pid=""
grep -q '"upload_id": "up_' "$record" || fail "resume record lacks the upload id"
expect 0 "$asbuilt" upload "$work/yard.ply" --kind point_cloud --name yard-resumed --json
grep -q "resuming upload up_.* at [1-9]" "$work/err.txt" || fail "did not resume: $(cat "$work/err.txt")"
[[ "$(json_field sha256 <"$work/out.txt")" == "$yard_sha" ]] || fail "resumed upload has another sha256"
[[ ! -f "$record" ]] || fail "the resume record outlived the upload"

# --- an upload survives the server being killed (-9) and restarted -------------------------------
port="${ASBUILT_SERVER##*:}"
"$asbuilt" upload "$work/yard.ply" --kind point_cloud --name yard-server-killed --max-rate-mbps 2 --chunk-kib 256 \
  --json >"$work/killed.out" 2>"$work/killed.err" &
client_pid=$!
sleep 1.5
kill -9 "$server_pid"
wait "$server_pid" 2>/dev/null || true
start_server "127.0.0.1:$port"
status=0
wait "$client_pid" || status=$?
client_pid=""
[[ $status == 0 ]] || fail "upload across a server restart exited $status: $(cat "$work/killed.err")"
grep -q "retrying" "$work/killed.err" || fail "the client did not retry: $(cat "$work/killed.err")"
[[ "$(json_field sha256 <"$work/killed.out")" == "$yard_sha" ]] || fail "upload across a restart has another sha256"
# What was finished before the kill is intact.
expect 0 "$asbuilt" fetch "$job" --out "$work/after-restart"
for f in "$work"/fetched/*; do
  cmp -s "$f" "$work/after-restart/$(basename "$f")" || fail "$(basename "$f") changed across the restart"
done

# --- tokens -------------------------------------------------------------------------------------
stop_server
start_server "127.0.0.1:0" --require-token
expect 5 "$asbuilt" datasets
grep -q "^asbuilt: UNAUTHENTICATED: " "$work/err.txt" || fail "no-token message: $(cat "$work/err.txt")"
token="$("$asbuiltd" --data-dir "$work/data" tokens add cli-test 2>"$work/token.err" | tail -1)" || fail "tokens add: $(cat "$work/token.err")"
expect 5 "$asbuilt" --token abt_wrong datasets
ASBUILT_TOKEN="$token" expect 0 "$asbuilt" datasets
stop_server

# --- asbuilt serve runs asbuiltd ------------------------------------------------------------------
"$asbuilt" serve --listen 127.0.0.1:0 --data-dir "$work/serve-data" >"$work/serve.out" 2>"$work/serve.err" &
server_pid=$!
for _ in $(seq 1 300); do grep -q "^listening on " "$work/serve.out" && break; sleep 0.1; done
export ASBUILT_SERVER="$(sed -n 's/^listening on //p' "$work/serve.out" | head -1)"
[[ -n "$ASBUILT_SERVER" ]] || fail "asbuilt serve: $(cat "$work/serve.err")"
expect 0 "$asbuilt" datasets --json
stop_server
unset ASBUILT_SERVER

# --- asbuilt run: no server -----------------------------------------------------------------------
expect 0 "$asbuilt" run preprocess --in "$work/yard.ply" --out "$work/run-out" --set voxel_size=0.02
grep -q "preprocess succeeded" "$work/out.txt" || fail "run summary: $(cat "$work/out.txt")"
[[ -s "$work/run-out/cloud.ply" && -s "$work/run-out/report.json" ]] || fail "run wrote no artifacts"
[[ -z "$(ls -A "$TMPDIR")" ]] || fail "run left its temporary store: $(ls "$TMPDIR")"
expect 0 "$asbuilt" --json run preprocess --in "$work/yard.ply" --out "$work/run-kept" --keep-data \
  --set voxel_size=0.02 --set remove_outliers=true --set outliers.k=30 --set normals.mode=auto
kept="$(json_field dataDir <"$work/out.txt")"
[[ -d "$kept" ]] || fail "--keep-data: no store at '$kept'"
# The same job through the server and through run gives the same cloud.
cmp -s "$work/run-kept/cloud.ply" "$work/fetched/cloud.ply" || fail "run and server disagree on the same job"
expect 4 "$asbuilt" run preprocess --in "$work/yard.ply" --out "$work/run-bad" --set voxel_size=-1
expect 4 "$asbuilt" run preprocess --in "$work/notes.json" --out "$work/run-bad"
expect 3 "$asbuilt" run preprocess --in "$work/nothere.ply" --out "$work/run-bad"
echo "asbuilt client: ok"
