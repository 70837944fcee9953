#!/usr/bin/env bash
# Runs every command of the README's command-line examples (the lines starting with `$V `, with
# their continuation lines) in order from the repository root, and fails on the first that fails.
# They run in a fresh scratch folder that links configs/, build/ and tests/, so runs/ and models/ of the
# checkout are left alone. Takes a few minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
scripts/setup.sh > /dev/null
WORK=$(mktemp -d "${TMPDIR:-/tmp}/voxgrasp_readme.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
ln -s "$ROOT/configs" "$WORK/configs"
ln -s "$ROOT/build" "$WORK/build"
ln -s "$ROOT/tests" "$WORK/tests"   # the real captures of tests/data/real_depth
cp "$ROOT/README.md" "$WORK/README.md"
cd "$WORK"
V=build/bin/voxgrasp
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
mapfile -t commands < <(awk '
  /^\$V / { cmd = $0; while (cmd ~ /\\$/) { sub(/\\$/, "", cmd); getline nxt; cmd = cmd nxt } print cmd }
' README.md)
[ ${#commands[@]} -gt 0 ] || { echo "check_readme: no \$V commands found in README.md" >&2; exit 1; }
n=0
for c in "${commands[@]}"; do
  n=$((n + 1))
  c=${c%%  #*}   # drop trailing comments
  echo "check_readme [$n/${#commands[@]}]: $c"
  if ! eval "${c/\$V/$V}" > "$WORK/log.txt" 2>&1; then
    echo "check_readme: FAILED: $c" >&2
    tail -5 "$WORK/log.txt" >&2
    rm -f "$WORK/log.txt"
    exit 1
  fi
done
rm -f "$WORK/log.txt"
echo "check_readme: all ${#commands[@]} README commands ran"
