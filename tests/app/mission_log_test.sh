#!/usr/bin/env bash
# mission.mcap end to end: a mission's log is read by Foxglove's reader (@mcap/core) and
# exported to the same files `run` writes; a mission killed with SIGKILL leaves a log that
# both readers read up to the kill and that exports.
# The full pipeline's log holds the pairs' stills and depth, and exports a COLMAP model that
# COLMAP itself reads and undistorts for its dense stereo.
#   mission_log_test.sh PARALLAX NODE READ_MCAP_MJS OUT [COLMAP|none]
set -euo pipefail
parallax=$1 node=$2 reader=$3 out=$4 colmap=${5:-none}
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

# A fleet's log: every drone's files, and the merged log naming each line's source.
"$parallax" run --scene industrial --uavs 3 --max-sim-time 40 --out "$out/fleet" >/dev/null
"$parallax" export "$out/fleet/mission.mcap" --out "$out/fleet_export" >/dev/null || fail "export of a fleet's log failed"
for f in log.txt estimate.tum estimate_uav1.tum estimate_uav2.tum planning_uav2.csv summary.json; do
  cmp -s "$out/fleet/$f" "$out/fleet_export/$f" || fail "the fleet's exported $f differs from run's"
done

# A log that cannot grow (a 1 MiB file-size limit, which unexplored.ply exceeds too): the log
# stops and says so, the mission flies on to its time limit, every file that fits is written
# whole (no .part left), the run exits 1, and the stopped log exports.
set +e
(ulimit -f 1024; "$parallax" run --scene industrial --max-sim-time 40 --depth pairs --odometry vio --out "$out/limited" \
  >"$out/limited.txt" 2>&1)
code=$?
set -e
[[ $code -eq 1 ]] || fail "a mission whose log could not be written exited $code"
grep -q "the mission's log stopped at t = .*mission.mcap" "$out/limited.txt" || fail "no message on the stopped log: $(tail -2 "$out/limited.txt")"
last=$(tail -1 "$out/limited/groundtruth.tum" | cut -d' ' -f1)
awk -v t="$last" 'BEGIN { exit !(t >= 39.9) }' || fail "the mission stopped at $last s with its log"
ls "$out/limited" | grep -q '\.part$' && fail "a half-written file was left"
"$parallax" export "$out/limited/mission.mcap" --out "$out/limited_export" >/dev/null || fail "the stopped log does not export"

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
grep -q "the log ends before the final map" "$out/killed_export.txt" || fail "a killed log exported no map"
[[ $(sed -n 's/^element vertex //p' "$out/killed_export/map.ply") -ge 1000 ]] || fail "the killed log's map has too few voxels"
# 3. The full pipeline: the pairs' views as JPEG, their depth as point clouds, and COLMAP's model.
"$parallax" run --scene industrial --max-sim-time 40 --depth pairs --odometry vio --out "$out/pairs" >/dev/null
"$node" "$reader" "$out/pairs/mission.mcap" --jpeg 10 \
  --topic /uav0/pair/still --topic /uav0/pair/request --topic /uav0/pair/depth --topic /uav0/pair/points \
  || fail "@mcap/core does not read the pairs in the log"
"$parallax" export "$out/pairs/mission.mcap" --out "$out/pairs_export" >"$out/pairs_export.txt" || fail "export of the pairs failed"
model=$out/pairs_export/colmap
images=$(ls "$model/images" | wc -l)
[[ $images -ge 10 ]] || fail "only $images views exported for COLMAP"
[[ $(grep -vc '^#' "$model/sparse/images.txt") -eq $((2 * images)) ]] || fail "images.txt does not hold two lines per image"
[[ $(tail -n +2 "$out/pairs_export/pairs.csv" | grep -c ',ok,') -ge 3 ]] || fail "fewer than 3 pairs with depth in pairs.csv"
sed -n 2p "$out/pairs_export/pairs.csv" | grep -q '^0,1,take-off pair,-1,' || fail "the first request is not the take-off pair: $(sed -n 2p "$out/pairs_export/pairs.csv")"
grep -q '^0,[0-9]*,look-around pair,-1,' "$out/pairs_export/pairs.csv" || fail "no look-around pair in pairs.csv"
head -1 "$out/pairs_export/telemetry.csv" | grep -q '^sim_time_s,phase,task,link,odometry,paused,' || fail "telemetry.csv has no header"
[[ $(tail -n +2 "$out/pairs_export/telemetry.csv" | wc -l) -ge 40 ]] || fail "less than a telemetry row a second"
if [[ $colmap != none ]]; then
  export QT_QPA_PLATFORM=offscreen
  "$colmap" model_analyzer --path "$model/sparse" >"$out/colmap_analyzer.txt" 2>&1 || fail "COLMAP cannot read the model: $(tail -3 "$out/colmap_analyzer.txt")"
  grep -q "Images: $images\$" "$out/colmap_analyzer.txt" || fail "COLMAP found another number of images than $images"
  points=$(sed -n 's/.*Points: \([0-9]*\)$/\1/p' "$out/colmap_analyzer.txt")
  [[ ${points:-0} -ge 500 ]] || fail "COLMAP found ${points:-no} points"
  grep -q "Mean track length: 2" "$out/colmap_analyzer.txt" || fail "the points are not each seen by the two views of their pair"
  "$colmap" image_undistorter --image_path "$model/images" --input_path "$model/sparse" --output_path "$out/dense" \
    >"$out/colmap_undistorter.txt" 2>&1 || fail "COLMAP cannot prepare its dense stereo: $(tail -3 "$out/colmap_undistorter.txt")"
  [[ $(ls "$out/dense/images" | wc -l) -eq $images ]] || fail "COLMAP's dense workspace misses images"
else
  echo "mission_log_test: COLMAP not installed (scripts/setup installs it): its reading of the model not checked"
fi

echo "mission_log_test: ok ($(head -1 "$out/killed_export.txt"))"
