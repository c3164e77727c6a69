#!/usr/bin/env bash
# Runs each libFuzzer harness of build/fuzz (the `fuzz` preset; `make fuzz` builds it) for
# FUZZ_SECONDS, one at a time, on its seed corpus (folders of tests/data and examples, read
# in place) and a scratch corpus build/fuzz/corpus/<name> that keeps what it found.
# Crash reproducers go to build/fuzz/artifacts/<name>/. Exits non-zero when any harness
# reports a finding (crash, sanitizer report, leak, timeout, out-of-memory).
#   FUZZ_SECONDS=30   time per harness
#   FUZZ_TARGETS="…"  a subset of the names below
#   FUZZ_NICE=10      niceness of the runs (the fuzzers share the machine with builds)
set -uo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build/fuzz"
seconds=${FUZZ_SECONDS:-30}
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
)
# libnetcdf sizes a classic file's names and lists from the header before it checks them
# against the file: a 6 KB header asks calloc for gigabytes, which the kernel hands out
# untouched (solve exits 2, 25 MB resident; under ulimit -v, libnetcdf's "Memory
# allocation failure", exit 2). Under ASan such a block is touched (its shadow is poisoned)
# and libFuzzer reports an out-of-memory or a timeout. For this harness ASan refuses any
# single allocation above 256 MB (twice the largest grid read, kMaxGridCells doubles)
# with NULL instead: libnetcdf turns it into an error, and in
# our code operator new throws std::bad_alloc, which escapes as a finding.
declare -A extra_asan=([netcdf]=":allocator_may_return_null=1:max_allocation_size_mb=256")
order=(mission_json load_mission route_json state_json event_json oplib tsiligirides netcdf)
targets=(${FUZZ_TARGETS:-${order[@]}})

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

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
  echo "fuzz: $name for ${seconds}s (log $log)"
  ASAN_OPTIONS="$ASAN_OPTIONS${extra_asan[$name]:-}" \
  nice -n "$nice_level" "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" "${seed_dirs[@]}" \
    >"$log" 2>&1
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  cov=$(grep -oE '(DONE|#[0-9]+).*cov: [0-9]+ ft: [0-9]+' "$log" | tail -1 | grep -oE 'cov: [0-9]+ ft: [0-9]+')
  line="$name: ${execs:-?} executions, ${cov:-no coverage line}, corpus $(ls "$corpus" | wc -l) files"
  if [ $rc -ne 0 ]; then
    line="$line, FINDING (exit $rc; see $log and $artifacts)"
    failed+=("$name")
  fi
  summary+=("$line")
done

echo "fuzz: summary (${seconds}s each)"
printf '  %s\n' "${summary[@]}"
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: findings in ${failed[*]}" >&2
  exit 1
fi
