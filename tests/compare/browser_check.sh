#!/usr/bin/env bash
# Loads a compare report in headless Chromium and checks that it renders and that its images decode.
# Usage: browser_check.sh REPORT.html OUT_FOLDER EXPECTED_IMAGES
#  - installs the Debian package chromium when missing (scripts/deps.sh browser);
#  - OUT_FOLDER/dom.html: the report's DOM after its load event (--dump-dom). The report runs no
#    script (its Content-Security-Policy says script-src 'none'), so this checks that it rendered,
#    that it holds EXPECTED_IMAGES images and that it has no <script> at all;
#  - OUT_FOLDER/harness.html: the test's own page, holding the report's images (copied from its
#    data: URIs) and a script that records how many decoded and their natural sizes in #image-check;
#    OUT_FOLDER/harness-dom.html is its DOM after load;
#  - OUT_FOLDER/screenshot.png: a screenshot of the top of the report.
# Exit status 0 when the report rendered, every image decoded with a non-zero size, and the count is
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
# Without the background-networking flags Chromium keeps trying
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
if grep -qi '<script' "$report"; then fail "the report carries a script"; fi
grep -q "script-src 'none'" "$report" || fail "the report's Content-Security-Policy does not forbid scripts"
in_dom=$(grep -o '<img ' "$out/dom.html" | wc -l)
[ "$in_dom" = "$expected" ] || fail "expected $expected images, the rendered report has $in_dom"

# The harness: the same images, decoded by a page of the test's own.
/usr/bin/python3 - "$report" "$out/harness.html" <<'PY'
import re, sys
html = open(sys.argv[1], encoding="utf-8").read()
imgs = re.findall(r'<img id="([^"]*)"[^>]*src="(data:image/[^"]*)"', html)
tags = "\n".join(f'<img id="{i}" src="{src}">' for i, src in imgs)
open(sys.argv[2], "w", encoding="utf-8").write(f"""<!DOCTYPE html><html><head><meta charset="utf-8"></head><body>
{tags}
<p id="image-check" data-images="" data-decoded=""></p>
<script>
window.addEventListener('load', function () {{
  var imgs = document.images, ok = 0, sizes = [];
  for (var i = 0; i < imgs.length; i++) {{
    var im = imgs[i];
    if (im.complete && im.naturalWidth > 0 && im.naturalHeight > 0) ok++;
    sizes.push(im.id + '=' + im.naturalWidth + 'x' + im.naturalHeight);
  }}
  var s = document.getElementById('image-check');
  s.setAttribute('data-images', String(imgs.length));
  s.setAttribute('data-decoded', String(ok));
  s.textContent = 'images decoded: ' + ok + ' of ' + imgs.length + ' (' + sizes.join(' ') + ')';
}});
</script></body></html>""")
PY
harness="file://$(cd "$out" && pwd)/harness.html"
timeout 120 chromium "${flags[@]}" --dump-dom "$harness" >"$out/harness-dom.html" 2>"$out/chromium-harness.log" || true
line=$(grep -o '<p[^>]*id="image-check"[^>]*>[^<]*' "$out/harness-dom.html" || true)
[ -n "$line" ] || fail "no #image-check element in the harness DOM (see $out/chromium-harness.log)"
images=$(sed -n 's/.*data-images="\([0-9]*\)".*/\1/p' <<<"$line")
decoded=$(sed -n 's/.*data-decoded="\([0-9]*\)".*/\1/p' <<<"$line")
[ -n "$images" ] || fail "the harness script did not run: $line"
[ "$images" = "$expected" ] || fail "expected $expected images, the report has $images data: images"
[ "$decoded" = "$images" ] || fail "only $decoded of $images images decoded: $line"
if grep -o '=[0-9]*x[0-9]*' <<<"$line" | grep -qE '=0x|x0$'; then fail "an image has a zero size: $line"; fi
[ -s "$out/screenshot.png" ] || fail "no screenshot (see $out/chromium-shot.log)"
head -c 8 "$out/screenshot.png" | od -An -tx1 | tr -d ' \n' | grep -q '^89504e470d0a1a0a$' || fail "the screenshot is not a PNG"
echo "$line" | sed 's/.*>//'
