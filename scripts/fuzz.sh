#!/usr/bin/env bash
# Runs the libFuzzer harnesses of tests/fuzz (one per loader of outside input) with
# AddressSanitizer and UndefinedBehaviorSanitizer, built with clang in build-fuzz/ (only the
# harness asked for and the libraries it links). Needs clang and libfuzzer-14-dev (installed when
# missing) besides scripts/setup.sh's packages.
#   scripts/fuzz.sh config 300        # fuzz_config for 300 s
#   scripts/fuzz.sh all 300           # every harness, 300 s each
#   RUNS=1000000 scripts/fuzz.sh camera 1800   # stop at 10^6 executions or 30 minutes
#   FUZZ_ARGS="-fork=1 -ignore_crashes=1" scripts/fuzz.sh grasps 300   # go on past crashes (each kept)
# Seeds: the hand-made inputs of tests/fuzz/corpus/<name>/, the shipped configs (config), and small
# files the project's own writers make into build-fuzz/seeds.<pid>/<name>/ (tests/fuzz/write_corpus.cpp;
# generated for each run and removed after it, never tracked). Several runs may go at once (one per
# harness): the build is locked, the seeds are each run's own. New inputs go to build-fuzz/corpus/<name>/ and a
# crashing input to build-fuzz/findings/<name>/ (the run then fails). Leaks count as findings, but
# for third-party code's own (scripts/lsan.supp).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -ne 2 ]; then
  echo "usage: scripts/fuzz.sh NAME|all SECONDS   (names: $(ls tests/fuzz/fuzz_*.cpp | sed -E 's/.*fuzz_(.*)\.cpp/\1/' | tr '\n' ' '))" >&2
  exit 2
fi
NAME=$1 SECONDS_EACH=$2
DIR=${BUILD_DIR:-build-fuzz}

missing=()
for p in clang-14 libfuzzer-14-dev libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "fuzz: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ "$NAME" = all ]; then
  names=$(ls tests/fuzz/fuzz_*.cpp | sed -E 's/.*fuzz_(.*)\.cpp/\1/')
else
  [ -f "tests/fuzz/fuzz_$NAME.cpp" ] || { echo "fuzz: no harness tests/fuzz/fuzz_$NAME.cpp" >&2; exit 2; }
  names=$NAME
fi

FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g"
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache} CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
mkdir -p "$DIR"
SEEDS=$DIR/seeds.$$
trap 'rm -rf "$SEEDS"' EXIT
(
  flock 9  # one configure and build at a time
  if [ ! -f "$DIR/build.ninja" ]; then
    CC=clang CXX=clang++ cmake -S . -B "$DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVOXGRASP_FUZZ=ON \
      -DVOXGRASP_BUILD_TESTS=OFF -DVOXGRASP_BUILD_BENCH=OFF -DVOXGRASP_PYTHON=OFF \
      -DCMAKE_C_FLAGS="$FLAGS" -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_EXE_LINKER_FLAGS="$FLAGS"
  fi
  targets=(--target fuzz_write_corpus)
  for n in $names; do targets+=(--target "fuzz_$n"); done
  cmake --build "$DIR" -j "${JOBS:-$(nproc)}" "${targets[@]}"
) 9>"$DIR/.build.lock"
# The generated seeds, and the shipped configs as the config harness's (names flattened).
"$DIR/bin/fuzz_write_corpus" "$SEEDS"
mkdir -p "$SEEDS/config"
find configs -name '*.yaml' | while read -r f; do cp "$f" "$SEEDS/config/$(tr / _ <<<"${f#configs/}")"; done
# The shipped hand as the hand harness's seed: its URDF, the separator line, its YAML.
mkdir -p "$SEEDS/hand"
{ cat configs/hands/allegro_right.urdf; printf '\n#--hand-yaml\n'; cat configs/hands/allegro.yaml; } >"$SEEDS/hand/allegro"

# allocator_may_return_null: HDF5 asks malloc for terabytes on some corrupt headers and handles the
# NULL, as with glibc's malloc; our own too-large requests still fail (libFuzzer's malloc limit, or
# std::bad_alloc escaping). scripts/lsan.supp: third-party leaks (each explained there).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
status=0
for n in $names; do
  corpus=$DIR/corpus/$n findings=$DIR/findings/$n
  mkdir -p "$corpus" "$findings"
  seeds=()
  for d in "$SEEDS/$n" "tests/fuzz/corpus/$n"; do [ -d "$d" ] && seeds+=("$d"); done
  log=$DIR/fuzz_$n.log
  echo "fuzz: fuzz_$n for ${SECONDS_EACH}s${RUNS:+ or $RUNS executions} (log: $log)"
  # -timeout: an input taking over 10 s is a hang; -rss_limit_mb: over 2 GiB is a finding too.
  if "$DIR/bin/fuzz_$n" -max_total_time="$SECONDS_EACH" ${RUNS:+-runs="$RUNS"} -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$findings/" ${FUZZ_ARGS:-} "$corpus" "${seeds[@]}" >"$log" 2>&1; then
    result="no finding"
  else
    result="FINDING (see $log and $findings/)"
    status=1
  fi
  # The final stats; a fork-mode run (FUZZ_ARGS=-fork=...) prints its running total as "#N:" lines.
  runs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' ||
    grep -oE '^#[0-9]+:' "$log" | tail -1 | tr -d '#:' || echo "?")
  secs=$(grep -oE 'Done [0-9]+ runs in [0-9]+ second' "$log" | grep -oE 'in [0-9]+' | grep -oE '[0-9]+' ||
    grep -oE 'exiting: [0-9]+ time: [0-9]+' "$log" | grep -oE '[0-9]+$' || echo "?")
  [ "$secs" = "?" ] && secs=$(grep -oE 'time: [0-9]+s' "$log" | tail -1 | grep -oE '[0-9]+' || echo "?")
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1 || true)
  # Fork mode exits 0 past crashes: what it kept in findings/ tells.
  if [ "$result" = "no finding" ] && [ -n "$(ls -A "$findings")" ]; then
    result="FINDING ($(ls "$findings" | wc -l) inputs in $findings/)"
    status=1
  fi
  echo "fuzz: fuzz_$n: $runs executions in ${secs}s, $cov, corpus $(ls "$corpus" | wc -l) inputs: $result"
done
exit $status
