#!/usr/bin/env bash
# Runs each libFuzzer target of the input readers (fuzz/, built by
# `make fuzz-build`) for a bounded time, starting from the corpus kept in
# the repository (fuzz/corpus/<reader>/, read only: new inputs go to
# BUILD/fuzz-corpus/<reader>/). A crash, leak, hang (> 10 s on one input)
# or any exception other than InputError fails the script; the input that
# did it is left in BUILD/fuzz-artifacts/ (add it to fuzz/corpus/<reader>/
# and a regression test, see docs/robustness-input.md).
#   scripts/fuzz.sh BUILD SECONDS_PER_READER [READER...]
set -euo pipefail
build=${1:?usage: scripts/fuzz.sh BUILD SECONDS_PER_READER [READER...]}
seconds=${2:?seconds per reader}
shift 2
readers=("$@")
# state_file_raw (raw bytes into HDF5) only when named: it finds libhdf5's
# own memory errors within seconds (docs/robustness-input.md).
[ ${#readers[@]} -gt 0 ] || readers=(config lammps_data lammps_dump state_file)
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$build/fuzz-artifacts"
for reader in "${readers[@]}"; do
  fuzzer="$build/fuzz/${reader}_fuzzer"
  corpus="$build/fuzz-corpus/$reader"
  mkdir -p "$corpus"
  log="$build/fuzz-artifacts/$reader.log"
  # The raw packing.h5 target runs without leak detection: libhdf5 leaks on
  # some corrupt files (docs/robustness-input.md, fuzz/known-issues/).
  leaks=1
  [ "$reader" = state_file_raw ] && leaks=0
  if ! ASAN_OPTIONS=detect_leaks=$leaks UBSAN_OPTIONS=print_stacktrace=1 \
      "$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$build/fuzz-artifacts/$reader-" "$corpus" "$root/fuzz/corpus/$reader" > "$log" 2>&1; then
    tail -n 40 "$log"
    echo "fuzz: $reader FAILED after at most $seconds s (input in $build/fuzz-artifacts/, log $log)" >&2
    exit 1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  echo "fuzz: $reader: ${runs:-?} inputs in $seconds s, no failure"
done
