#!/usr/bin/env bash
# Fails (exit 1) when a C++ source of the project differs from what clang-format makes of it with the
# checked-in .clang-format; lists the files. Usage: scripts/check-format.sh [--fix]
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "check-format: clang-format not found" >&2; exit 2; }
mapfile -t files < <(find core ompl_ext timing demos tests benchmarks \( -name '*.cpp' -o -name '*.h' \) | sort)
if [ "${1:-}" = "--fix" ]; then
    clang-format -i "${files[@]}"
    exit 0
fi
# One clang-format process for all files; its messages name each offending file.
if ! out=$(clang-format --dry-run --Werror "${files[@]}" 2>&1); then
    echo "check-format: not formatted (run scripts/check-format.sh --fix):" >&2
    grep -oE '^[^:]+\.(cpp|h):' <<<"$out" | sort -u | sed 's/:$//; s/^/  /' >&2
    exit 1
fi
echo "check-format: ${#files[@]} files formatted"
