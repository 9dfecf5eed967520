#!/usr/bin/env bash
# ctest api_docs: runs doxygen with docs/Doxyfile into a temporary directory
# and fails, listing the warnings, when a public declaration of
# modules/*/include is undocumented (or a comment is malformed).
# Usage: check_api_docs.sh <repository root>
set -euo pipefail
root="${1:?usage: check_api_docs.sh <repository root>}"
if ! command -v doxygen >/dev/null 2>&1; then
  echo "api_docs: doxygen is not installed: run scripts/install-deps" >&2
  exit 1
fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
TOPOPOSE_DOCS_OUT="$tmp" "$root/scripts/docs" --check
