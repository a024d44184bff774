#!/usr/bin/env bash
# The project's bench command (issue 13; docs/performance.md is what it writes). One run on
# this machine measures: raw DDS one-hop latency (Cyclone ddsperf, the project's Fast DDS
# ping-pong), the launched graph's latency per hop at 120/250/500/1000 Hz, loop steadiness at
# 500 Hz and 1 kHz, Google Benchmark compute figures, the eval's real-time factor on one and on
# all cores, CPU and memory per component, the real-time settings applied, the transport.
#   deploy/bench.sh            full run (minutes): prints every figure and writes docs/performance.md
#   deploy/bench.sh --short    every stage once with tiny counts (well under a minute): checks that
#                              the bench still works, not its figures; docs/ untouched (CTest: bench_short)
# Options: --bin DIR     binaries (default build/default/bin)
#          --work DIR    where the raw results go (default: a new directory under /tmp, kept)
#          --out FILE    the generated Markdown (default: docs/performance.md in the full run, none in --short)
# DDS never leaves loopback: the bench re-runs itself in a private network namespace with only
# `lo` up and a private /dev/shm (as deploy/test.sh), falling back to plain loopback.
set -euo pipefail
self="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")"
root="$(cd "$(dirname "$self")/.." && pwd)"
cd "$root"
args=("$@")

short=0
bin=build/default/bin
work=""
out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --short) short=1 ;;
    --bin) bin="$2"; shift ;;
    --work) work="$2"; shift ;;
    --out) out="$2"; shift ;;
    -h|--help) sed -n '2,16p' "$self"; exit 0 ;;
    *) echo "bench: unknown argument '$1' (deploy/bench.sh --help)" >&2; exit 2 ;;
  esac
  shift
done

if [[ -z "${ANTISWING_BENCH_NETNS:-}" ]]; then
  if unshare -n -m --propagation private bash -c 'mount -t tmpfs none /dev/shm' 2>/dev/null; then
    export ANTISWING_BENCH_NETNS="a private network namespace (loopback only) with a private /dev/shm"
    exec unshare -n -m --propagation private \
      bash -c 'mount -t tmpfs none /dev/shm && ip link set lo up && exec "$@"' _ "$self" "${args[@]}"
  elif unshare -n true 2>/dev/null; then
    export ANTISWING_BENCH_NETNS="a private network namespace (loopback only); /dev/shm shared"
    exec unshare -n bash -c 'ip link set lo up && exec "$@"' _ "$self" "${args[@]}"
  else
    export ANTISWING_BENCH_NETNS="plain loopback (no network namespaces here)"
  fi
fi

bin="$(cd "$bin" && pwd)"
for b in antiswing antiswing-launch antiswing-bench controller_bench estimator_core_bench simulator_core_bench stack_bench; do
  [[ -x "$bin/$b" ]] || { echo "bench: $bin/$b missing: build it (cmake --build build/default)" >&2; exit 2; }
done
command -v ddsperf >/dev/null || { echo "bench: ddsperf missing (deploy/setup.sh installs cyclonedds-tools)" >&2; exit 2; }
if [[ -z "$work" ]]; then work="$(mktemp -d /tmp/antiswing-bench.XXXXXX)"; fi
mkdir -p "$work"
work="$(cd "$work" && pwd)"
if [[ -z "$out" && $short -eq 0 ]]; then out="$root/docs/performance.md"; fi
if [[ -z "$out" ]]; then out="$work/performance.md"; fi
: > "$work/meta.jsonl"
report_py="$root/components/tools/bench/report/bench_report.py"
export CYCLONEDDS_URI="${CYCLONEDDS_URI:-file://$root/config/dds/cyclonedds_loopback.xml}"
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$root/config/dds/fastdds_loopback.xml}"
t_start=$(date +%s)
failures=()

say() { echo "bench: $*"; }
meta() { echo "$1" >> "$work/meta.jsonl"; }
fail() { failures+=("$1"); echo "bench: FAILED: $1" >&2; }
# Loopback counters of this network namespace (/proc/net/dev is per namespace; /sys/class/net is not remounted).
lo_rx() { awk '$1 == "lo:" {print $3; f = 1} END {if (!f) print 0}' /proc/net/dev; }
lo_bytes() { awk '$1 == "lo:" {print $2; f = 1} END {if (!f) print 0}' /proc/net/dev; }
mode_label() { if [[ "$1" == 0 ]]; then echo back-to-back; else echo "periodic $1 Hz"; fi; }

python3 "$report_py" machine "$work/machine.json"
build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "$bin/../CMakeCache.txt" 2>/dev/null || true)
commit=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo "?")
if ! git -C "$root" diff --quiet 2>/dev/null; then commit="$commit (with uncommitted changes)"; fi
meta "{\"bin\": \"${bin#"$root"/}\", \"build\": \"${build_type:-?}\", \"commit\": \"$commit\", \"netns\": \"$ANTISWING_BENCH_NETNS\", \"short\": $short}"
say "machine: nproc $(nproc), $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1), kernel $(uname -r)"
say "load average at start: $(cut -d' ' -f1-3 /proc/loadavg); network: $ANTISWING_BENCH_NETNS; work directory $work"

if [[ $short -eq 1 ]]; then
  warm=20; b2b_count=200; per_s=1; dds_s=2; rates=(250); gb_min=(--benchmark_min_time=0.01); eval_seeds=1; eval_dur=2
else
  warm=50; b2b_count=20000; per_s=10; dds_s=10; rates=(120 250 500 1000); gb_min=(); eval_seeds=4; eval_dur=""
fi
meta "{\"warmup\": $warm}"

# ---------------------------------------------------------------- 1. raw hops
fastdds_ping() {  # tag rate count [--reliable]
  local tag=$1 rate=$2 count=$3
  shift 3
  local cmd="antiswing-bench pong --domain 130 $* & antiswing-bench ping --domain 130 --rate $rate --count $count --warmup $warm $*"
  "$bin/antiswing-bench" pong --domain 130 --idle-timeout 20 "$@" &
  local pp=$!
  local p0
  p0=$(lo_rx)
  if ! "$bin/antiswing-bench" ping --domain 130 --rate "$rate" --count "$count" --warmup "$warm" "$@" > "$work/raw_$tag.json"; then
    kill "$pp" 2>/dev/null || true
    wait "$pp" 2>/dev/null || true
    fail "Fast DDS ping-pong $tag"
    return 0
  fi
  local p1
  p1=$(lo_rx)
  wait "$pp" || true
  meta "{\"raw\": {\"vendor\": \"fastdds\", \"mode\": \"$(mode_label "$rate")\", \"file\": \"raw_$tag.json\", \"cmd\": \"$cmd\", \"lo_packets\": $((p1 - p0))}}"
  say "raw Fast DDS $tag: $(python3 -c "import json,sys; j=json.load(open(sys.argv[1])); o=j['one_way']; print(f\"one hop median {o['median_us']:.1f} us p99 {o['p99_us']:.1f} us p99.9 {o['p999_us']:.1f} us max {o['max_us']:.1f} us ({o['count']} legs, {j['lost']} lost)\")" "$work/raw_$tag.json")"
}

cyclone_ping() {  # tag rate(0: back-to-back) seconds size
  local tag=$1 rate=$2 secs=$3 size=$4
  local spec=(ping)
  if [[ "$rate" != 0 ]]; then spec+=("${rate}Hz"); fi
  spec+=(size "$size")
  local cmd="ddsperf -i 131 -u pong & ddsperf -i 131 -u -D $secs ${spec[*]}"
  ddsperf -i 131 -u pong > "$work/ddsperf_pong_$tag.log" 2>&1 &
  local pp=$!
  local p0 p1
  p0=$(lo_rx)
  ddsperf -i 131 -u -D "$secs" "${spec[@]}" > "$work/ddsperf_$tag.log" 2>&1 || true
  p1=$(lo_rx)
  kill "$pp" 2>/dev/null || true
  wait "$pp" 2>/dev/null || true
  python3 "$report_py" ddsperf "$work/ddsperf_$tag.log" "$work/raw_cyc_$tag.json"
  if ! python3 -c "import json,sys; sys.exit(0 if json.load(open(sys.argv[1])).get('windows', 0) > 0 else 1)" "$work/raw_cyc_$tag.json"; then
    fail "ddsperf $tag (no round trip measured: $work/ddsperf_$tag.log)"
  fi
  meta "{\"raw\": {\"vendor\": \"cyclone\", \"mode\": \"$(mode_label "$rate")\", \"qos\": \"best_effort\", \"file\": \"raw_cyc_$tag.json\", \"cmd\": \"$cmd\", \"lo_packets\": $((p1 - p0))}}"
}

say "1. raw DDS hops"
for r in "${rates[@]}"; do fastdds_ping "periodic_$r" "$r" $((r * per_s)); done
fastdds_ping b2b 0 "$b2b_count"
if [[ $short -eq 0 ]]; then
  fastdds_ping b2b_reliable 0 "$b2b_count" --reliable
  fastdds_ping periodic_250_reliable 250 $((250 * per_s)) --reliable
fi
payload=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['payload_bytes'])" "$work/raw_b2b.json" 2>/dev/null || echo 284)
meta "{\"payload_bytes\": $payload}"
# ddsperf's size includes its own fixed part; the CDR payload without the 4-byte encapsulation.
for r in "${rates[@]}"; do cyclone_ping "periodic_$r" "$r" "$dds_s" $((payload - 4)); done
cyclone_ping b2b 0 "$dds_s" $((payload - 4))

# ---------------------------------------------------------------- 2/3/5/6/7. the graph
# A copy of deploy/graphs/sim.yaml whose estimator, controller and mixer run at RATE (copies
# of their configs with rate_hz replaced, in the work directory; config/ stays untouched),
# optionally without its realtime: settings.
make_graph() {  # dir rate realtime(keep|strip)
  local d=$1 rate=$2 rt=$3
  mkdir -p "$d/cfg"
  sed "s/^rate_hz: .*/rate_hz: $rate/" config/controller_node.yaml > "$d/cfg/controller_node.yaml"
  sed "s/^rate_hz: .*/rate_hz: $rate/" config/estimator.yaml > "$d/cfg/estimator.yaml"
  sed -e "s/^rate_hz: .*/rate_hz: $rate/" -e "s|^vehicle_file: .*|vehicle_file: config/vehicle/q450.yaml|" \
    config/mixer.yaml > "$d/cfg/mixer.yaml"
  for f in controller_node estimator mixer; do
    grep -q "^rate_hz: $rate\$" "$d/cfg/$f.yaml" || { echo "bench: rate_hz not set in $d/cfg/$f.yaml" >&2; return 1; }
  done
  sed -e "s|config: config/controller_node.yaml|config: $d/cfg/controller_node.yaml|" \
    -e "s|config: config/estimator.yaml|config: $d/cfg/estimator.yaml|" \
    -e "s|config: config/mixer.yaml|config: $d/cfg/mixer.yaml|" deploy/graphs/sim.yaml > "$d/graph.yaml"
  if [[ "$rt" == strip ]]; then sed -i '/^ *realtime:/d' "$d/graph.yaml"; fi
  [[ $(grep -c "config: $d/cfg/" "$d/graph.yaml") -eq 3 ]] || { echo "bench: graph copy $d/graph.yaml not rewritten" >&2; return 1; }
}

# A flight that did not stay NOMINAL (the launcher's summary says so) is flown once more in the
# full run; the report shows the first attempt's summary too (nothing is dropped silently).
graph_run() {  # tag rate duration scenario realtime(keep|strip) steadiness(0|1) proc(0|1)
  graph_fly "$@"
  if [[ $short -eq 0 ]] && ! grep -q '^flight:.*worst safety state NOMINAL' "$work/$1/launch.log"; then
    local first
    first=$({ grep -m1 '^flight:' "$work/$1/launch.log" || echo "flight: no summary"; } | tr -d '"')
    say "graph $1: the flight left NOMINAL ($first): flying it once more"
    rm -rf "$work/$1.attempt1"
    mv "$work/$1" "$work/$1.attempt1"
    graph_fly "$@"
    meta "$(python3 -c "import json,sys; print(json.dumps({'retried': {sys.argv[1]: sys.argv[2]}}))" "$1" "$first")"
  fi
  graph_report "$@"
}

graph_fly() {  # tag rate duration scenario realtime(keep|strip) steadiness(0|1) proc(0|1)
  local tag=$1 rate=$2 dur=$3 scn=$4 rt=$5 steady=$6 procs=$7
  local d="$work/$tag"
  local rtl="as in the graph"
  if [[ "$rt" == strip ]]; then rtl="none (realtime: removed)"; fi
  make_graph "$d" "$rate" "$rt" || { fail "graph $tag: config copies"; return 0; }
  local cmd="antiswing-launch <graph at $rate Hz> --arm --scenario $scn --duration $dur --domain 132"
  say "2. graph $tag: $rate Hz, $dur s armed, realtime $rtl"
  local p0 b0 p1 b1 t0 t1
  "$bin/antiswing-launch" "$d/graph.yaml" --arm --scenario "$scn" --duration "$dur" --run-dir "$d/run" \
    --root "$root" --domain 132 --arm-timeout 60 > "$d/launch.log" 2>&1 &
  local lp=$!
  local waited=0
  while ! grep -q "armed; flying" "$d/launch.log" 2>/dev/null; do
    if ! kill -0 "$lp" 2>/dev/null || [[ $waited -ge 900 ]]; then break; fi
    sleep 0.1
    waited=$((waited + 1))
  done
  p0=$(lo_rx); b0=$(lo_bytes); t0=$(date +%s.%N)
  sleep 1
  if [[ $procs -eq 1 ]] && kill -0 "$lp" 2>/dev/null; then
    local iv
    # Well inside the flight: under SCHED_FIFO load this (SCHED_OTHER) sampler may wake late.
    iv=$(python3 -c "print(max(0.5, min($dur - 3, 0.6 * $dur)))")
    python3 "$report_py" proc "$d/launch.log" "$iv" "$d/proc.json" || true
    ls -l /dev/shm > "$d/dev_shm.txt" 2>&1 || true
    ss -uanp > "$d/udp_sockets.txt" 2>&1 || true
  fi
  local rc=0
  wait "$lp" || rc=$?
  p1=$(lo_rx); b1=$(lo_bytes); t1=$(date +%s.%N)
  { grep "antiswing-launch: realtime:" "$d/launch.log" || true; } | sed 's/.*\(antiswing-launch: realtime:.*\)/\1/' | sort -u |
    while read -r line; do
      meta "$(python3 -c "import json,sys; print(json.dumps({'realtime_lines': sys.argv[1] + ' (' + sys.argv[2] + ')'}))" "$line" "$tag")"
    done
  echo "$rc" > "$d/launch.rc"
  if [[ $procs -eq 1 && "$rate" == 250 || $short -eq 1 ]]; then
    local nshm bshm
    nshm=$(grep -c '^-' "$d/dev_shm.txt" 2>/dev/null || true)
    bshm=$(awk '/^-/ {s += $5} END {print s + 0}' "$d/dev_shm.txt" 2>/dev/null || echo 0)
    meta "$(python3 -c "import sys; p,b,t=int(sys.argv[1]),int(sys.argv[2]),float(sys.argv[3]); print('{\"transport\": {\"shm_files\": %s, \"shm_bytes\": %s, \"lo_packets_per_s\": %.1f, \"lo_bytes_per_s\": %.1f}}' % (sys.argv[4], sys.argv[5], p/t, b/t))" \
      $((p1 - p0)) $((b1 - b0)) "$(python3 -c "print($t1 - $t0)")" "${nshm:-0}" "${bshm:-0}")"
  fi
}

graph_report() {  # tag rate duration scenario realtime(keep|strip) steadiness(0|1) proc(0|1)
  local tag=$1 rate=$2 dur=$3 scn=$4 rt=$5 steady=$6 procs=$7
  local d="$work/$tag"
  local rtl="as in the graph"
  if [[ "$rt" == strip ]]; then rtl="none (realtime: removed)"; fi
  local cmd="antiswing-launch <graph at $rate Hz> --arm --scenario $scn --duration $dur --domain 132"
  local rc
  rc=$(cat "$d/launch.rc" 2>/dev/null || echo 1)
  if [[ $rc -ne 0 ]]; then fail "graph $tag: antiswing-launch exit $rc ($d/launch.log)"; fi
  if ! "$bin/antiswing-bench" latency "$d/run/run.mcap" --rate "$rate" > "$d/latency.json" 2> "$d/latency.err"; then
    fail "graph $tag: latency analysis ($(cat "$d/latency.err"))"
  fi
  # The launcher's own summary of the flight (docs/graph.md "The flight's figures"): its first line
  # and every safety transition after arming.
  local flight
  flight=$({ grep -m1 '^flight:' "$d/launch.log" || true; awk '$1 == "safety:" && $2 + 0 >= 0' "$d/launch.log"; } | tr '\n' '\t')
  meta "$(python3 -c "import json,sys; print(json.dumps({'graphs': {'tag': sys.argv[1], 'rate': int(sys.argv[2]), 'duration': float(sys.argv[3]), 'realtime': sys.argv[4], 'steadiness': int(sys.argv[5]), 'proc': int(sys.argv[6]), 'rc': int(sys.argv[7]), 'cmd': sys.argv[8], 'flight': [x for x in sys.argv[9].split(chr(9)) if x]}}))" \
    "$tag" "$rate" "$dur" "$rtl" "$steady" "$procs" "$rc" "$cmd" "$flight")"
  [[ -s "$d/latency.json" ]] && say "graph $tag: $(python3 -c "import json,sys; c=json.load(open(sys.argv[1]))['chain']; t=c['imu_pub_to_motors']; m=c['pose_to_motors']; print(f\"IMU published -> motors median {t['median_us']/1e3:.2f} ms p99 {t['p99_us']/1e3:.2f} ms ({c['imu_chains']} chains); mocap -> motors median {m['median_us']/1e3:.2f} ms\")" "$d/latency.json")"
  return 0
}

if [[ $short -eq 1 ]]; then
  graph_run graph_250 250 4 config/scenarios/hover_push_wind.yaml keep 1 1
else
  graph_run graph_120 120 20 config/scenarios/hover_push_wind.yaml keep 0 0
  graph_run graph_250 250 20 config/scenarios/hover_push_wind.yaml keep 0 1
  graph_run graph_500 500 60 config/bench/hover_push_wind_60s.yaml keep 1 0
  graph_run graph_1000 1000 60 config/bench/hover_push_wind_60s.yaml keep 1 1
  graph_run graph_1000_nort 1000 60 config/bench/hover_push_wind_60s.yaml strip 1 1
fi

# ---------------------------------------------------------------- 4. compute
say "4. compute (Google Benchmark)"
gbench() {  # tag exe filter
  local tag=$1 exe=$2 filter=$3
  local cmd="$exe --benchmark_out=FILE --benchmark_out_format=json --benchmark_filter=$filter ${gb_min[*]}"
  # --benchmark_out: the eval flight logs on stdout, the JSON goes to its own file.
  if "$bin/$exe" "--benchmark_out=$work/gb_$tag.json" --benchmark_out_format=json "--benchmark_filter=$filter" \
    "${gb_min[@]}" > "$work/gb_$tag.out" 2>&1; then
    meta "{\"gbench\": {\"exe\": \"$exe\", \"file\": \"gb_$tag.json\", \"cmd\": \"$cmd\"}}"
  else
    fail "benchmark $exe"
  fi
}
gbench controller controller_bench 'BM_ControlStep'
gbench estimator estimator_core_bench '.'
gbench simulator simulator_core_bench '.'
gbench stack stack_bench '.'
gbench eval controller_bench 'BM_EvalRun20s'

say "4. eval real-time factor"
eval_args=(--scenario config/scenarios/hover_push_wind.yaml --controller anti_swing --seeds "$eval_seeds" --no-plots)
sim_per_seed=20
if [[ -n "$eval_dur" ]]; then eval_args+=(--duration "$eval_dur"); sim_per_seed=$eval_dur; fi
eval_cmd="antiswing eval ${eval_args[*]}"
run_evals() {  # processes
  local n=$1 pids=() k t0 t1 ok=1
  t0=$(date +%s.%N)
  for ((k = 0; k < n; ++k)); do
    "$bin/antiswing" --root "$root" --log-level off eval "${eval_args[@]}" --out "$work/eval_${n}_$k" > "$work/eval_${n}_$k.log" 2>&1 &
    pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p" || ok=0; done
  t1=$(date +%s.%N)
  if [[ $ok -eq 0 ]]; then fail "eval with $n processes"; return 0; fi
  python3 -c "print($t1 - $t0)"
}
w1=$(run_evals 1)
ncpu=$(nproc)
wn=$(run_evals "$ncpu")
if [[ -n "$w1" && -n "$wn" ]]; then
  meta "{\"eval\": {\"one\": {\"procs\": 1, \"seeds\": $eval_seeds, \"sim_s\": $((eval_seeds * sim_per_seed)), \"wall_s\": $w1, \"cmd\": \"$eval_cmd\"}, \"two\": {\"procs\": $ncpu, \"seeds\": $eval_seeds, \"sim_s\": $((ncpu * eval_seeds * sim_per_seed)), \"wall_s\": $wn, \"cmd\": \"$ncpu x $eval_cmd, at once\"}}}"
fi

# ---------------------------------------------------------------- profiles (perf)
if command -v perf >/dev/null; then
  say "profiles (perf record --call-graph dwarf)"
  prof() {  # tag goal title cmd...
    local tag=$1 goal=$2 title=$3
    shift 3
    local rep="perf report --stdio --no-children --sort symbol -g none --percent-limit 1.5"
    if perf record -q --call-graph dwarf -o "$work/perf_$tag.data" -- "$@" > "$work/perf_$tag.out" 2>&1; then
      perf report -i "$work/perf_$tag.data" --stdio --no-children --sort symbol -g none --percent-limit 1.5 2>/dev/null |
        grep -E '^ +[0-9]' | head -20 | cut -c1-150 | sed -e 's/^ *//' -e 's/ *$//' > "$work/perf_$tag.txt" || true
      { echo "-- inclusive (perf report --children), the project's functions:"
        perf report -i "$work/perf_$tag.data" --stdio --children --sort symbol -g none 2>/dev/null |
          grep -E '^ +[0-9]' | grep 'antiswing::' | head -14 | cut -c1-150 | sed -e 's/^ *//' -e 's/ *$//'; } >> "$work/perf_$tag.txt" || true
      meta "$(python3 -c "import json,sys; print(json.dumps({'profiles': {'tag': sys.argv[1], 'goal': sys.argv[2], 'title': sys.argv[3], 'file': 'perf_' + sys.argv[1] + '.txt', 'cmd': 'perf record --call-graph dwarf -- ' + sys.argv[4], 'report': sys.argv[5]}}))" "$tag" "$goal" "$title" "${*#"$bin/"}" "$rep")"
    else
      fail "perf record $tag"
    fi
  }
  prof eval eval "The eval (one process, one seed)" "$bin/antiswing" --root "$root" --log-level off eval \
    --scenario config/scenarios/hover_push_wind.yaml --controller anti_swing --seeds 1 --no-plots ${eval_dur:+--duration $eval_dur} --out "$work/eval_perf"
  prof plant plant "The plant step (simulator_core_bench BM_PlantStep)" "$bin/simulator_core_bench" \
    --benchmark_filter=BM_PlantStep "${gb_min[@]}"
fi

echo "$(cut -d' ' -f1-3 /proc/loadavg)" > "$work/load_end.txt"
meta "{\"load_end\": \"$(cat "$work/load_end.txt")\", \"wall_s\": $(($(date +%s) - t_start))}"
say "load average at end: $(cat "$work/load_end.txt")"

cmdline="deploy/bench.sh"
if [[ $short -eq 1 ]]; then cmdline="deploy/bench.sh --short"; fi
python3 "$report_py" report "$work" "$out" "$cmdline" "$root" > "$work/report.txt"
cat "$work/report.txt"
say "wrote ${out#"$root"/}; raw results in $work"
if ((${#failures[@]})); then
  printf 'bench: FAILED: %s\n' "${failures[@]}" >&2
  exit 1
fi
grep -q '^## Goals' "$out" || { echo "bench: the report has no Goals section" >&2; exit 1; }
say "ok"
