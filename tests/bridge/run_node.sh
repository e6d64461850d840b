#!/bin/sh
# Runs a Node test of tests/bridge/node: exit 77 (ctest: skipped) when node or the npm
# packages (`make deps`: npm ci in tests/bridge/node) are missing.
#   run_node.sh NODE SCRIPT ARGS...
set -u
node="$1"
script="$2"
shift 2
dir=$(dirname "$0")/node
if ! command -v "$node" >/dev/null 2>&1; then echo "node not found: skipped"; exit 77; fi
if [ ! -d "$dir/node_modules/@foxglove/ws-protocol" ]; then
  echo "$dir/node_modules missing: run \`make deps\` (npm ci in tests/bridge/node): skipped"
  exit 77
fi
exec "$node" "$dir/$script" "$@"
