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
#   FUZZ_WORKERS=1    with FUZZ_CPU_SECONDS: processes per target on one corpus, their CPU
#                     time added up (on a machine where niced processes get little, more
#                     of them gather the budget sooner)
#   FUZZ_TARGETS="…"  a subset of the names below
#   FUZZ_NICE=10      niceness of the runs (the fuzzers share the machine with builds)
set -uo pipefail
export LC_ALL=C  # byte lengths (Content-Length of the seeds)

root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build/fuzz"
seconds=${FUZZ_SECONDS:-30}
cpu_seconds=${FUZZ_CPU_SECONDS:-}
workers=${FUZZ_WORKERS:-1}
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
# Seconds of wall time one input may take: the http harness itself waits up to 60 s for a
# reply (fuzz/http_fuzz.cpp) before it reports a hung server.
declare -A timeouts=([http]=90)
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

# Worker w's log: the target's log for the first, <name>.<w>.log for the others.
worker_log() { if [ "$2" -eq 0 ]; then echo "$1"; else echo "${1%.log}.$2.log"; fi; }

# Runs the fuzzer: for `seconds` of wall time, or, with `cpu_seconds`, as `workers`
# processes on one corpus (libFuzzer reloads it: each sees what the others find) until
# their CPU time together reaches `cpu_seconds`, or one of them stops by itself (a finding);
# then all get SIGINT, on which libFuzzer prints its final statistics and exits.
run_fuzzer() {
  local log=$1
  shift
  if [ -z "$cpu_seconds" ]; then
    nice -n "$nice_level" "$@" -max_total_time="$seconds" >"$log" 2>&1
    return
  fi
  local pids=() used=() w hz total=0 done_early=0 t rc=0 r wlog
  hz=$(getconf CLK_TCK)
  for ((w = 0; w < workers; w++)); do
    nice -n "$nice_level" "$@" >"$(worker_log "$log" "$w")" 2>&1 &
    pids+=($!)
    used+=(0)
  done
  while [ "$total" -lt $((cpu_seconds * hz)) ] && [ "$done_early" -eq 0 ]; do
    sleep 2
    total=0
    for ((w = 0; w < workers; w++)); do
      # A worker that has exited (a zombie until waited for, or gone) ends the run.
      t=$(awk '$3 != "Z" {print $14 + $15}' "/proc/${pids[$w]}/stat" 2>/dev/null)
      if [ -n "$t" ]; then used[$w]=$t; else done_early=1; fi
      total=$((total + used[w]))
    done
  done
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null; done
  for ((w = 0; w < workers; w++)); do
    wait "${pids[$w]}"
    r=$?
    wlog=$(worker_log "$log" "$w")
    # An interrupt is how the run ends; a finding leaves its reproducer and an ERROR line.
    if [ "$r" -eq 72 ] || [ "$r" -eq 130 ] || [ "$r" -eq 0 ]; then
      if ! grep -qE '^==[0-9]+==ERROR|^SUMMARY:|Test unit written' "$wlog"; then r=0; fi
    fi
    [ "$rc" -eq 0 ] && rc=$r
  done
  echo "fuzz: cpu seconds $((total / hz)) in $workers processes" >>"$log"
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
  run_fuzzer "$log" "$bin" -timeout="${timeouts[$name]:-10}" -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$corpus" "${seed_dirs[@]}"
  rc=$?
  nw=1
  [ -n "$cpu_seconds" ] && nw=$workers
  execs=$(for ((w = 0; w < nw; w++)); do
    grep -o 'stat::number_of_executed_units: *[0-9]*' "$(worker_log "$log" "$w")" | tail -1
  done | awk '{n += $NF} END {if (NR) print n}')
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
