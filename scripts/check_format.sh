#!/usr/bin/env bash
# clang-format check of every C++ file of the project (the .clang-format at the repo root).
# Exits 1 and lists the files that are not formatted. With --fix, formats them in place.
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$MONITOR_ROOT"
mapfile -t files < <(git ls-files -co --exclude-standard -- 'src/*.cc' 'src/*.h' 'src/*.cpp' 'src/*.hpp' | sort -u)
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  [ -f "$f" ] || continue
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "check_format: ${#bad[@]} file(s) not clang-formatted (run scripts/check_format.sh --fix):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "check_format: ${#files[@]} C++ files formatted"
