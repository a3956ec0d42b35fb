#!/bin/sh
# Debian's PostgreSQL server binaries for the robot store tests (make test, make check, CI).
# The tests start and stop their own server (initdb + pg_ctl in a temporary directory, a
# Unix socket, no TCP port); this only makes sure initdb is there. Installs with apt-get
# when it is missing and we are root; otherwise says so and goes on: the PostgreSQL tests
# then skip with that reason (and fail under CI, which must run them).
set -eu

have_initdb() {
    command -v initdb >/dev/null 2>&1 && return 0
    for f in /usr/lib/postgresql/*/bin/initdb; do
        [ -x "$f" ] && return 0
    done
    return 1
}

if have_initdb; then
    exit 0
fi
if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
    echo "installing Debian's postgresql for the robot store tests"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends postgresql >/dev/null
    have_initdb && exit 0
    echo "postgresql installed, but no initdb found" >&2
    exit 1
fi
echo "note: PostgreSQL (initdb) is not installed and this is not a root Debian shell;" \
     "the PostgreSQL store tests will be skipped (sudo apt-get install postgresql)" >&2
exit 0
