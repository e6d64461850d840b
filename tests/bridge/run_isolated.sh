#!/bin/sh
# Runs a command in a network namespace of its own when root can create one (DDS discovery
# and the bridge's port then see no other engineer's traffic), else as is. The namespace is
# removed on every exit; the command's processes are the command's to clean up (the Node
# tests kill the stack's process group).
#   run_isolated.sh NAME COMMAND...
set -u
name="uuv_$1_$$"
shift
if [ "$(id -u)" = 0 ] && ip netns add "$name" 2>/dev/null; then
  trap 'ip netns pids "$name" 2>/dev/null | xargs -r kill -9 2>/dev/null; ip netns del "$name"' EXIT INT TERM
  ip netns exec "$name" ip link set lo up
  ip netns exec "$name" "$@"
  exit $?
fi
exec "$@"
