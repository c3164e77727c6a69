#!/usr/bin/env bash
# Runs each libFuzzer harness of build/fuzz (the `fuzz` preset; `make fuzz` builds it) for
# FUZZ_SECONDS (or FUZZ_CPU_SECONDS of CPU time), one at a time, on its seed corpus (folders of tests/data and examples, read
# in place) and a scratch corpus build/fuzz/corpus/<name> that keeps what it found.
# Crash reproducers go to build/fuzz/artifacts/<name>/. Exits non-zero when any harness
# reports a finding (crash, sanitizer report, leak, timeout, out-of-memory).
#   FUZZ_SECONDS=30   time per harness
#   FUZZ_CPU_SECONDS= CPU time per harness instead (the fuzzer is stopped with SIGINT when
#                     its user+system time reaches it): on a loaded machine wall time says
#                     little about how much was fuzzed
#   FUZZ_TARGETS="…"  a subset of the names below
#   FUZZ_NICE=10      niceness of the runs (the fuzzers share the machine with builds)
set -uo pipefail
export LC_ALL=C  # byte lengths (Content-Length of the seeds)

root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build/fuzz"
seconds=${FUZZ_SECONDS:-30}
cpu_seconds=${FUZZ_CPU_SECONDS:-}
budget=${cpu_seconds:+$cpu_seconds CPU-s}
budget=${budget:-${seconds}s}
nice_level=${FUZZ_NICE:-10}

# name -> seed folders (relative to the repository)
declare -A seeds=(
  [mission_json]="tests/data/good tests/data/bad tests/data/env"
  [load_mission]="tests/data/good tests/data/bad tests/data/env"
  [route_json]="tests/data/good"
  [state_json]="fuzz/seeds/state"
  [event_json]="fuzz/seeds/event"
  [oplib]="tests/data/good tests/data/oplib-bad"
  [tsiligirides]="examples/tsiligirides"
  [netcdf]="examples/ocean"
  [service]="build/fuzz/seeds/service"
  [http]="build/fuzz/seeds/http"
)
order=(mission_json load_mission route_json state_json event_json oplib tsiligirides netcdf
       service http)
targets=(${FUZZ_TARGETS:-${order[@]}})

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

# The service harnesses' seeds are requests made from the repository's inputs: for
# service_fuzz "METHOD PATH\nBODY" (fuzz/service_fuzz.cpp), for http_fuzz the bytes of
# whole HTTP/1.1 requests. Mission 1 exists in both (fuzz/service_scratch.hpp).
make_service_seeds() {
  local svc="$build/seeds/service" http="$build/seeds/http" f n=0
  rm -rf "$svc" "$http"
  mkdir -p "$svc" "$http"
  request() {  # method path body-file name
    local body=""
    [ -n "$3" ] && body=$(cat "$3")
    printf '%s %s\n%s' "$1" "$2" "$body" >"$svc/$4"
    if [ -n "$3" ]; then
      printf '%s %s HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: %d\r\n\r\n%s' \
        "$1" "$2" "${#body}" "$body" >"$http/$4"
      printf '%s %s HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n%x\r\n%s\r\n0\r\n\r\n' \
        "$1" "$2" "${#body}" "$body" >"$http/chunked-$4"
    else
      printf '%s %s HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n' "$1" "$2" >"$http/$4"
    fi
  }
  for f in "$root"/tests/data/good/*.json; do
    case "$f" in *.route.json) continue ;; esac
    request POST /missions "$f" "mission-$(basename "$f")"
  done
  for f in "$root"/fuzz/seeds/event/*.json; do
    request POST /missions/1/events "$f" "event-$(basename "$f")"
  done
  for f in "$root"/fuzz/seeds/plan/*.json; do
    request POST /missions/1/plan "$f" "plan-$(basename "$f")"
  done
  for p in /health /missions /missions/1 /missions/1/plan /missions/1/history /missions/1/events; do
    n=$((n + 1))
    request GET "$p" "" "get-$n"
  done
  request OPTIONS /missions/1/plan "" options
  request HEAD /missions/1 "" head
  # Two requests on one connection.
  cat "$http/get-1" "$http/event-e1.json" >"$http/pipelined"
}
if [[ " ${targets[*]} " == *" service "* || " ${targets[*]} " == *" http "* ]]; then
  make_service_seeds
fi

# Runs the fuzzer: for `seconds` of wall time, or until its CPU time reaches `cpu_seconds`
# (SIGINT: libFuzzer then prints its final statistics and exits).
run_fuzzer() {
  local log=$1
  shift
  if [ -z "$cpu_seconds" ]; then
    nice -n "$nice_level" "$@" -max_total_time="$seconds" >"$log" 2>&1
    return
  fi
  nice -n "$nice_level" "$@" >"$log" 2>&1 &
  local pid=$! ticks=0 hz
  hz=$(getconf CLK_TCK)
  while kill -0 "$pid" 2>/dev/null; do
    ticks=$(awk '{print $14 + $15}' "/proc/$pid/stat" 2>/dev/null || echo 0)
    if [ "${ticks:-0}" -ge $((cpu_seconds * hz)) ]; then
      kill -INT "$pid"
      break
    fi
    sleep 2
  done
  wait "$pid"
  local rc=$?
  echo "fuzz: cpu seconds $((ticks / hz))" >>"$log"
  # An interrupt is how the run ends; a finding leaves its reproducer and an ERROR line.
  if [ "$rc" -eq 72 ] || [ "$rc" -eq 130 ]; then
    if ! grep -qE '^==[0-9]+==ERROR|^SUMMARY:|Test unit written' "$log"; then rc=0; fi
  fi
  return "$rc"
}

failed=()
summary=()
for name in "${targets[@]}"; do
  bin="$build/fuzz/${name}_fuzz"
  if [ -z "${seeds[$name]+x}" ]; then
    echo "fuzz: unknown target $name (known: ${order[*]})" >&2
    exit 2
  fi
  if [ ! -x "$bin" ]; then
    echo "fuzz: $bin missing: build the fuzz preset first (make fuzz)" >&2
    exit 2
  fi
  corpus="$build/corpus/$name"
  artifacts="$build/artifacts/$name"
  log="$build/logs/$name.log"
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  seed_dirs=()
  for d in ${seeds[$name]}; do seed_dirs+=("$root/$d"); done
  echo "fuzz: $name for $budget (log $log)"
  run_fuzzer "$log" "$bin" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$corpus" "${seed_dirs[@]}"
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  cov=$(grep -oE '(DONE|#[0-9]+).*cov: [0-9]+ ft: [0-9]+' "$log" | tail -1 | grep -oE 'cov: [0-9]+ ft: [0-9]+')
  cpu=$(grep -o 'fuzz: cpu seconds [0-9]*' "$log" | grep -o '[0-9]*$')
  line="$name: ${execs:-?} executions${cpu:+ in $cpu CPU-s}, ${cov:-no coverage line}, corpus $(ls "$corpus" | wc -l) files"
  if [ $rc -ne 0 ]; then
    line="$line, FINDING (exit $rc; see $log and $artifacts)"
    failed+=("$name")
  fi
  summary+=("$line")
done

echo "fuzz: summary ($budget each)"
printf '  %s\n' "${summary[@]}"
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: findings in ${failed[*]}" >&2
  exit 1
fi
