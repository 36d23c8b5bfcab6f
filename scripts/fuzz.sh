#!/usr/bin/env bash
# Fuzz the case loader with libFuzzer (fuzz/): builds the harnesses with clang, ASan and UBSan in
# build-fuzz/, seeds them with examples/*.yaml (the overrides harness with those cases followed
# by --set lines from fuzz/seeds/overrides.txt), runs each for MINUTES and reports executions,
# coverage and any crash, which libFuzzer writes to build-fuzz/findings/<harness>/.
#
#   scripts/fuzz.sh [MINUTES_PER_HARNESS=2] [harness ...]   (make fuzz FUZZ_MINUTES=5)
#
# A crash file replays with: build-fuzz/fuzz/<harness> FILE. Each finding should become a
# regression test in tests/unit/test_case_loader.cpp (CaseLoaderFuzzFindings) before it is fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
minutes="${1:-2}"
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(fuzz_case_file fuzz_case_overrides)
build="${FUZZ_BUILD:-build-fuzz}"
jobs="${JOBS:-$(nproc)}"

command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (apt-get install clang libomp-dev)" >&2; exit 1; }
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DHYWAVE_BUILD_FUZZ=ON -DHYWAVE_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j "$jobs" --target "${harnesses[@]}"

# Dictionary: every key name of docs/case-format.md (which a unit test keeps equal to the
# loader's keys), the option names, and YAML punctuation.
dict="$build/case.dict"
{
  sed -n 's/^| `\([^`]*\)`.*/\1/p' docs/case-format.md | tr '.[]' '\n\n\n' | grep -v '^$' | sort -u |
    sed 's/.*/"&:"/'
  for w in true false null .inf .nan "~" "- " ": " "[" "]" "{" "}" ", " "&a " "*a" "!!str " \
           "\"" "'" "#" "|" ">" "---" "..." "--set" "=" "rectangle" "polygon" plunger piston flap \
           free fixed forced pressure elevation front auto implicit explicit symmetric minimum \
           corrected_minimum fickian clamp allow 1e308 -1e308 1e-308 0x10 -0 9223372036854775807; do
    printf '"%s"\n' "$(printf '%s' "$w" | sed 's/\\/\\\\/g; s/"/\\"/g')"
  done
} >"$dict"

status=0
for h in "${harnesses[@]}"; do
  corpus="$build/corpus/$h"
  findings="$build/findings/$h"
  mkdir -p "$corpus" "$findings"
  seeds="$build/seeds/$h"
  rm -rf "$seeds"
  mkdir -p "$seeds"
  for f in examples/*.yaml; do
    if [ "$h" = fuzz_case_overrides ]; then
      n=0
      while IFS= read -r line; do
        n=$((n + 1))
        { cat "$f"; printf -- '--set\n%s\n' "$line"; } >"$seeds/$(basename "$f" .yaml)_$n"
      done <fuzz/seeds/overrides.txt
    else
      cp "$f" "$seeds/"
    fi
  done
  log="$build/findings/$h.log"
  echo "== $h: $minutes min (log $log)"
  set +e
  # -fork would survive crashes but hides the count; a crash stops this harness's run.
  nice "$build/fuzz/$h" "$corpus" "$seeds" -dict="$dict" -max_total_time=$((minutes * 60)) \
       -timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
       -artifact_prefix="$findings/" >"$log" 2>&1
  rc=$?
  set -e
  grep -E '^#[0-9]+ +DONE|stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb' "$log" || true
  grep -E 'cov: [0-9]+' "$log" | tail -1 || true
  if [ $rc -ne 0 ]; then
    status=1
    echo "!! $h stopped with a finding (exit $rc):"
    grep -E 'ERROR: |SUMMARY: |hywave fuzz: |Test unit written to|runtime error' "$log" | head -20
  else
    echo "   no crash, hang or leak found"
  fi
done
exit $status
