#!/usr/bin/env bash
# The module boundaries of DESIGN.md §2, checked on the sources: which module's headers each
# module may include. CMake's link graph enforces the same for headers reached through
# include paths; this also catches relative paths that climb into another module.
# Usage: module_boundaries.sh SOURCE_DIR
set -uo pipefail
cd "$1"
declare -A allowed=(
    [core]="core"
    [drivers]="core drivers sim"
    [sync]="core sync"
    [recorder]="core recorder"
    [sim]="core sim"
    [mapping]="core mapping"
)
failures=0 checked=0
for module in "${!allowed[@]}"; do
    [[ -d $module ]] || continue
    while IFS= read -r line; do
        file=${line%%:*}
        included=$(sed -E 's/.*#include "livgm\/([a-z_]+)\/.*/\1/' <<<"$line")
        checked=$((checked + 1))
        # mapping/log is the one part of mapping that reads logs through the recorder.
        if [[ $module == mapping && $included == recorder && $file == mapping/log/* ]]; then continue; fi
        if ! grep -qw "$included" <<<"${allowed[$module]}"; then
            echo "FAIL: $line: $module may not include $included (DESIGN.md §2)"
            failures=$((failures + 1))
        fi
    done < <(grep -rnE '#include "livgm/[a-z_]+/' "$module" --include='*.hpp' --include='*.cpp')
    while IFS= read -r line; do
        echo "FAIL: $line: a relative include leaves the module"
        failures=$((failures + 1))
    done < <(grep -rnE '#include "(\.\./){2,}' "$module" --include='*.hpp' --include='*.cpp')
done
echo "$checked includes checked: $((checked - failures)) passed, $failures failed"
[[ $failures -eq 0 ]]
