#!/usr/bin/env bash
# Loads a compare report in headless Chromium and checks that it renders and that its images decode.
# Usage: browser_check.sh REPORT.html OUT_FOLDER EXPECTED_IMAGES
#  - installs the Debian package chromium when missing (scripts/deps.sh browser);
#  - OUT_FOLDER/dom.html: the DOM after the page's load event (--dump-dom); the page's own script
#    writes into #image-check how many images decoded and their natural sizes;
#  - OUT_FOLDER/screenshot.png: a screenshot of the top of the page.
# Exit status 0 when the page rendered, every image decoded with a non-zero size, and the count is
# EXPECTED_IMAGES; 1 otherwise (with the reason on stderr); 77 when chromium cannot be installed.
set -euo pipefail
report=$1 out=$2 expected=$3
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
mkdir -p "$out"
if ! command -v chromium >/dev/null 2>&1; then
  "$root/scripts/deps.sh" browser || { echo "browser_check: cannot install chromium" >&2; exit 77; }
fi
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
# Flags from notes/dependencies.md: without the background-networking ones Chromium keeps trying
# to reach hosts that are not there.
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --disable-extensions --user-data-dir="$profile"
       --virtual-time-budget=10000)
url="file://$(cd "$(dirname "$report")" && pwd)/$(basename "$report")"
timeout 120 chromium "${flags[@]}" --dump-dom "$url" >"$out/dom.html" 2>"$out/chromium-dom.log" || true
timeout 120 chromium "${flags[@]}" --window-size=1280,2400 --hide-scrollbars --screenshot="$out/screenshot.png" "$url" \
  >"$out/chromium-shot.log" 2>&1 || true

fail() { echo "browser_check: $*" >&2; exit 1; }
[ -s "$out/dom.html" ] || fail "no DOM dumped (see $out/chromium-dom.log)"
grep -q 'id="conclusion-text"' "$out/dom.html" || fail "the page did not render its conclusion"
line=$(grep -o '<p[^>]*id="image-check"[^>]*>[^<]*' "$out/dom.html" || true)
[ -n "$line" ] || fail "no #image-check element in the DOM"
images=$(sed -n 's/.*data-images="\([0-9]*\)".*/\1/p' <<<"$line")
decoded=$(sed -n 's/.*data-decoded="\([0-9]*\)".*/\1/p' <<<"$line")
[ -n "$images" ] || fail "the page's script did not run: $line"
[ "$images" = "$expected" ] || fail "expected $expected images, the page has $images"
[ "$decoded" = "$images" ] || fail "only $decoded of $images images decoded: $line"
if grep -o '=[0-9]*x[0-9]*' <<<"$line" | grep -qE '=0x|x0$'; then fail "an image has a zero size: $line"; fi
[ -s "$out/screenshot.png" ] || fail "no screenshot (see $out/chromium-shot.log)"
head -c 8 "$out/screenshot.png" | od -An -tx1 | tr -d ' \n' | grep -q '^89504e470d0a1a0a$' || fail "the screenshot is not a PNG"
echo "$line" | sed 's/.*>//'
