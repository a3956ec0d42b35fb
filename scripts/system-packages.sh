#!/usr/bin/env bash
# The Debian packages the tests drive for real, installed when missing (`make test` runs this):
#   chromium    the docs page in a real browser (tests/e2e/test_docs_browser_e2e.py; Playwright
#               drives /usr/bin/chromium, no browser download)
#   postgresql  a real PostgreSQL server for the robot profiles (the tests start their own)
# and with --bench (`make bench`) also
#   wrk         the HTTP load generator of bench/bench_perf.py (its two-worker rows)
# Needs root or password-less sudo; otherwise it says what to install and the tests that need
# a package fail naming it.
set -euo pipefail

missing=()
[ -x /usr/bin/chromium ] || missing+=(chromium)
compgen -G "/usr/lib/postgresql/*/bin/initdb" >/dev/null || missing+=(postgresql)
if [ "${1:-}" = "--bench" ]; then
    command -v wrk >/dev/null || missing+=(wrk)
fi
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -eq 0 ]; then
    sudo=()
elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then
    sudo=(sudo -n)
else
    echo "system-packages: missing ${missing[*]}; install them (apt-get install ${missing[*]})" >&2
    exit 0
fi
if ! command -v apt-get >/dev/null; then
    echo "system-packages: missing ${missing[*]}, and this is no Debian/Ubuntu machine" >&2
    exit 0
fi
echo "system-packages: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
