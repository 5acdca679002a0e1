# Sourced by the scripts that drive shoal from a Node client (tests/mcap/check.sh,
# tests/foxglove/check.sh, scripts/bench-foxglove.sh): a scratch folder $work and a server's pid
# $server (set it once started), both cleaned up on exit however the script ends, and
# `install_node_client DIR` for the client's pinned packages (npm ci from its lock file).
work="$(mktemp -d)"
server=""
cleanup() {
  [ -n "$server" ] && kill "$server" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
install_node_client() {
  (cd "$1" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
}
