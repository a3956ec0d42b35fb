#!/bin/sh
# Vendor uPlot (https://github.com/leeoniya/uPlot, MIT) into the console's assets, from the
# npm registry's package: its ESM build, its CSS and its licence, byte for byte as published.
#
#   sh scripts/vendor-uplot.sh           fetch UPLOT_VERSION with `npm pack`, check, copy
#
# The sha256 lines below are what that version's package ships; the script refuses files
# that differ, and tests/api/test_console_api.py checks the vendored copies against them.
# To move to another release: set UPLOT_VERSION, run with UPDATE=1 (prints the new sums and
# copies the files), paste the sums here, re-run without UPDATE to check.
set -eu

UPLOT_VERSION=1.6.32
SHA256_ESM=5dd9b3281aa64b461b42d9945f6adb2649d346502b12281a9ae0d46599a80eba    # dist/uPlot.esm.js
SHA256_CSS=df630c6a8d6f8eeaff264b50f73ce5b114f646ffd9a0bb74f049b0a00135fa04    # dist/uPlot.min.css
SHA256_LICENSE=8f989229699b4fe2f1a0432d0e9edc338a8a911e250e2d1b01ecd770a5f5b1bd  # LICENSE

here=$(cd "$(dirname "$0")/.." && pwd)
dest="$here/app/console/assets/vendor/uplot"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

(cd "$tmp" && npm pack --silent "uplot@$UPLOT_VERSION" >/dev/null && tar xzf "uplot-$UPLOT_VERSION.tgz")
pkg="$tmp/package"

check() {  # file expected-sha256
    sum=$(sha256sum "$1" | cut -d' ' -f1)
    echo "$sum  ${1#"$pkg/"}"
    if [ "${UPDATE:-0}" != 1 ] && [ "$sum" != "$2" ]; then
        echo "sha256 of $1 is $sum, expected $2" >&2
        exit 1
    fi
}
check "$pkg/dist/uPlot.esm.js" "$SHA256_ESM"
check "$pkg/dist/uPlot.min.css" "$SHA256_CSS"
check "$pkg/LICENSE" "$SHA256_LICENSE"

mkdir -p "$dest"
cp "$pkg/dist/uPlot.esm.js" "$pkg/dist/uPlot.min.css" "$pkg/LICENSE" "$dest/"
printf 'uplot %s (npm), files as published: dist/uPlot.esm.js, dist/uPlot.min.css, LICENSE\n' \
    "$UPLOT_VERSION" >"$dest/VERSION"
echo "vendored uplot $UPLOT_VERSION into ${dest#"$here/"}"
