#!/usr/bin/env bash
# The C++ sources follow .clang-format: lists every file clang-format would
# change and fails if there is one. Fix with: clang-format -i FILE...
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "format_check: clang-format is not installed (scripts/setup.sh installs it)"; exit 1; }
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' 2>/dev/null || find src dynamics minimisation avalanche python tests bench -name '*.[ch]pp')
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  printf 'format_check: not formatted by .clang-format: %s\n' "${bad[@]}"
  echo "format_check: run clang-format -i on them"
  exit 1
fi
echo "format_check: ${#files[@]} files follow .clang-format"
