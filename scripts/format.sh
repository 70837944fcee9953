#!/usr/bin/env bash
# Formats every tracked C++ file (*.h, *.cpp) with .clang-format (clang-format 14).
#   scripts/format.sh           # rewrite the files in place
#   scripts/format.sh --check   # change nothing; list the files that are not formatted, exit 1 if any
#   scripts/format.sh FILE...   # only these files
set -euo pipefail
cd "$(dirname "$0")/.."

CHECK=0
if [ "${1:-}" = "--check" ]; then CHECK=1; shift; fi
CLANG_FORMAT=${CLANG_FORMAT:-$(command -v clang-format-14 || command -v clang-format || true)}
if [ -z "$CLANG_FORMAT" ]; then
  echo "format: clang-format is not installed (apt-get install clang-format)" >&2
  exit 2
fi
if [ $# -gt 0 ]; then
  files=("$@")
elif command -v git >/dev/null && git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.h' '*.cpp')
else  # a copy without git: the source folders
  mapfile -t files < <(find core nn data train plan tools tests \( -name '*.h' -o -name '*.cpp' \) | sort)
fi
if [ ${#files[@]} -eq 0 ]; then
  echo "format: no C++ files found under $PWD" >&2
  exit 2
fi

if [ $CHECK -eq 0 ]; then
  "$CLANG_FORMAT" -i --style=file "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  "$CLANG_FORMAT" --style=file --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "format: ${#bad[@]} file(s) differ from .clang-format (run scripts/format.sh):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "format: all ${#files[@]} C++ files follow .clang-format"
