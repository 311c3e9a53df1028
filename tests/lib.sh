# Shared helpers for the loopback integration tests. Sourced, not run.
set -euo pipefail
BIN="${EDL_BIN:?EDL_BIN must point at build/bin}"
SRC="${EDL_SOURCE:?EDL_SOURCE must point at the source tree}"
WORK="$(mktemp -d /tmp/edl-test.XXXXXX)"
trap '[[ -n "${KEEP:-}" ]] || rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
pass() { echo "ok: $*"; }
# json FILE EXPR: evaluates a Python expression on the parsed summary j.
json() { python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print($2)" "$1"; }
