#!/usr/bin/env bash
# mission.mcap end to end: a mission's log is read by Foxglove's reader (@mcap/core) and
# exported to the same files `run` writes; a mission killed with SIGKILL leaves a log that
# both readers read up to the kill and that exports.
#   mission_log_test.sh PARALLAX NODE READ_MCAP_MJS OUT
set -euo pipefail
parallax=$1 node=$2 reader=$3 out=$4
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }

# 1. A short mission, closed properly.
"$parallax" run --scene industrial --max-sim-time 60 --out "$out/run" >/dev/null
"$node" "$reader" "$out/run/mission.mcap" --attachments 4 --metadata 1 \
  --topic /uav0/pose/estimate --topic /uav0/pose/truth --topic /uav0/log --topic /uav0/planning --topic /mission/explored \
  || fail "@mcap/core does not read the mission's log"
"$parallax" export "$out/run/mission.mcap" --out "$out/export" >"$out/export.txt" || fail "export of a complete log failed"
grep -q ", complete" "$out/export.txt" || fail "export did not call the log complete: $(cat "$out/export.txt")"
for f in summary.json map.bt planning.csv explored.csv log.txt estimate.tum; do
  cmp -s "$out/run/$f" "$out/export/$f" || fail "exported $f differs from run's"
done
[[ $(grep -vc '^#' "$out/export/groundtruth.tum") -ge 1000 ]] || fail "too few ground-truth poses exported"

# 2. Killed with SIGKILL in the middle: what reached the disk reads and exports.
"$parallax" run --scene industrial --max-sim-time 3000 --out "$out/killed" >/dev/null &
pid=$!
# Bounded wait for the log to hold a few chunks (a chunk a second of wall time).
for _ in $(seq 1 600); do
  size=$(stat -c %s "$out/killed/mission.mcap" 2>/dev/null || echo 0)
  [[ $size -gt 1000000 ]] && break
  kill -0 "$pid" 2>/dev/null || fail "the mission ended before it could be killed"
  sleep 0.1
done
kill -9 "$pid"
wait "$pid" 2>/dev/null && fail "the killed mission exited 0"
[[ -f $out/killed/summary.json ]] && fail "a killed mission wrote a summary"
"$node" "$reader" "$out/killed/mission.mcap" --cut 1 || fail "@mcap/core cannot read the killed mission's log"
"$parallax" export "$out/killed/mission.mcap" --out "$out/killed_export" >"$out/killed_export.txt" \
  || fail "export of a killed log failed: $(cat "$out/killed_export.txt")"
grep -q "the log is incomplete" "$out/killed_export.txt" || fail "export did not say the log was cut"
[[ $(grep -vc '^#' "$out/killed_export/groundtruth.tum") -ge 500 ]] || fail "too few poses before the kill"
[[ -s $out/killed_export/config.yaml ]] || fail "the configuration was not in the killed log"
echo "mission_log_test: ok ($(head -1 "$out/killed_export.txt"))"
