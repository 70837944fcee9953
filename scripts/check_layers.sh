#!/usr/bin/env bash
# Checks the module arrows of docs/architecture.md: every #include "<module>/..." in a module's
# files names the module itself or one it may depend on. Prints each violation as
# file:line: <module> may not include <header>, and exits 1 if there is any.
#   scripts/check_layers.sh           # from anywhere; reads the checkout it belongs to
set -euo pipefail
cd "$(dirname "$0")/.."

# module -> the modules its files may include (besides itself). data/<sub> are modules of their own.
declare -A ALLOWED=(
  [core]=""
  [nn]="core"
  [data/geometry]="core"
  [data/render]="core data/geometry"
  [data/perception]="core data/geometry data/render"
  [data/hand]="core data/geometry"
  [data/sim]="core data/geometry data/hand"
  [data/io]="core data/geometry"
  [data/datagen]="core data/geometry data/render data/perception data/hand data/sim data/io"
  [train]="core nn data/geometry data/io"
  [plan]="core nn data/geometry data/render data/perception data/hand data/sim data/io data/datagen"
  [tools]="core nn data/geometry data/render data/perception data/hand data/sim data/io data/datagen train plan"
)

module_of() {  # header path "data/render/camera.h" -> "data/render"; "nn/mdn.h" -> "nn"
  case "$1" in
    data/*/*) echo "${1%/*}" ;;
    data/*) echo "data" ;;
    *) echo "${1%%/*}" ;;
  esac
}

status=0
for mod in "${!ALLOWED[@]}"; do
  [ -d "$mod" ] || continue
  while IFS= read -r hit; do
    file=${hit%%:*}; rest=${hit#*:}; line=${rest%%:*}
    header=$(sed -E 's/.*#include "([^"]+)".*/\1/' <<<"$rest")
    target=$(module_of "$header")
    [ "$target" = "$mod" ] && continue
    # tools' own sub-folders (tools/bench) may include tools/.
    [ "$target" = tools ] && [ "$mod" = tools ] && continue
    ok=0
    for a in ${ALLOWED[$mod]}; do [ "$a" = "$target" ] && ok=1; done
    if [ $ok -eq 0 ]; then
      echo "$file:$line: $mod may not include $header"
      status=1
    fi
  done < <(find "$mod" -maxdepth $([ "${mod%%/*}" = data ] && echo 1 || echo 2) \
             \( -name '*.h' -o -name '*.cpp' \) -print0 | xargs -0 grep -n '#include "' || true)
done
# No source file may sit directly in data/: each belongs to one of its modules.
stray=$(find data -maxdepth 1 \( -name '*.h' -o -name '*.cpp' \) | sort)
if [ -n "$stray" ]; then
  echo "files directly in data/ (each belongs in one of its modules): $stray"
  status=1
fi
[ $status -eq 0 ] && echo "check_layers: every include follows the module arrows"
exit $status
