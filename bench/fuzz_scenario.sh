#!/usr/bin/env bash
# Fuzzes the scenario loader (hpp::ParseScenario) with libFuzzer for a bounded time (issue #7).
#
#   bench/fuzz_scenario.sh [SECONDS]      # default 60
#
# Builds tests/fuzz/scenario_fuzzer with clang++ -fsanitize=fuzzer,address,undefined in its own
# build dir (build-fuzz, option HPP_FUZZ=ON; only the target and the libraries it links are
# built), seeds the corpus with the shipped launch/*.yaml and launch/studies/*.yaml, adds a
# dictionary of the keys found in them, runs, and prints executions, coverage and the result.
# The corpus in build-fuzz/fuzz/corpus grows from run to run; crashing inputs land in
# build-fuzz/fuzz/artifacts/. Exit status: 0 no bug found, 1 a bug was found, 2 setup failed.
# Every outcome other than a parse or a located hpp::ConfigError is a bug; none is tolerated.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
[[ $seconds =~ ^[0-9]+$ && $seconds -gt 0 ]] || { echo "usage: $0 [SECONDS > 0]" >&2; exit 2; }
build=build-fuzz
work=$build/fuzz

if ! command -v clang++ >/dev/null; then
  echo "fuzz_scenario: installing clang"
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q clang
fi

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# Instrument every object of the build (coverage + sanitizers); the fuzzer target itself adds
# -fsanitize=fuzzer (libFuzzer's main). Warnings are not errors here: clang warns about things
# g++ does not in code this script does not own, and this build is not the project's gate.
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DHPP_FUZZ=ON -DHPP_WERROR=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  "${launcher[@]}" >"$build.configure.log" 2>&1 || { tail -20 "$build.configure.log"; exit 2; }
cmake --build "$build" -j2 --target scenario_fuzzer >"$build.build.log" 2>&1 || { grep -E "error" "$build.build.log" | head -20; exit 2; }

mkdir -p "$work/seeds" "$work/corpus" "$work/artifacts"
cp launch/*.yaml "$work/seeds/"
[[ -d launch/studies ]] && cp launch/studies/*.yaml "$work/seeds/" 2>/dev/null || true
# Dictionary: every "key:" of the seeds, the enum words, and YAML punctuation.
{
  grep -ohE '[A-Za-z_][A-Za-z0-9_>-]*:' "$work"/seeds/*.yaml | sort -u | sed 's/.*/"&"/'
  grep -ohE '\b(load_step|agc_on|agc_off|frr_set|unit_trip|frob|open_loop|model_based|none|ESS|WPP|SPP|lockstep|realtime|centralized|distributed|tustin|zoh)\b' \
    "$work"/seeds/*.yaml | sort -u | sed 's/.*/"&"/'
  printf '%s\n' '"- "' '": "' '"{"' '"}"' '"["' '"]"' '", "' '"&a "' '"*a"' '"!!str "' '".nan"' '".inf"' '"-.inf"' \
    '"1e308"' '"~"' '"\x0a  "'
} >"$work/scenario.dict"

echo "fuzz_scenario: $(ls "$work/seeds" | wc -l) seeds, corpus $(ls "$work/corpus" | wc -l) inputs, ${seconds} s"
log=$work/last_run.log
set +e
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  "$build/bin/scenario_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
  -dict="$work/scenario.dict" -artifact_prefix="$work/artifacts/" -print_final_stats=1 \
  "$work/corpus" "$work/seeds" >"$log" 2>&1
rc=$?
set -e

execs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' | tail -1)
rate=$(grep -oE 'stat::average_exec_per_sec: *[0-9]+' "$log" | grep -oE '[0-9]+$' | tail -1)
last=$(grep -E '^#[0-9]+' "$log" | tail -1)
cov=$(grep -oE 'cov: [0-9]+' <<<"$last" | grep -oE '[0-9]+' || true)
ft=$(grep -oE 'ft: [0-9]+' <<<"$last" | grep -oE '[0-9]+' || true)
corp=$(grep -oE 'corp: [0-9]+/[0-9]+[a-zA-Z]*' <<<"$last" | cut -d' ' -f2 || true)
echo "fuzz_scenario: time ${seconds} s, executions ${execs:-?} (${rate:-?}/s), coverage ${cov:-?} edges, ${ft:-?} features, corpus ${corp:-?}"
if [[ $rc -eq 0 ]]; then
  echo "fuzz_scenario: result: no crash, hang, leak, sanitizer report or unexpected exception"
  exit 0
fi
echo "fuzz_scenario: result: BUG FOUND (libFuzzer exit $rc); log $log"
grep -E 'BUG:|ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|Test unit written' "$log" | head -10
grep -A25 -E 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error|BUG:' "$log" | grep -E '^ *#[0-9]+ ' | head -25
exit 1
