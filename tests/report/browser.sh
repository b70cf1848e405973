#!/bin/sh
# browser.sh BIN SRC OUT - REPORT.html in a real browser (headless Chromium).
# Runs tests/report/rotor.yaml with --report, then loads REPORT.html in Chromium:
#   * every <img> decoded (complete, naturalWidth > 0) and every source a data: URI
#     (the page is self-contained), no script error on the console;
#   * with uPlot installed (.ci/deps.sh): every chart drawn (a canvas in each .chart);
#     without it: the page says the charts are missing;
#   * the screenshot is not blank: larger than 4x the screenshot of an empty page of the
#     same size (a blank page compresses to a few kB; text and figures do not).
# Exit 77 (skipped) when Chromium (PKGS_TEST_BROWSER) is not installed or rotordyn was
# built without libcmark-gfm.
set -eu
BIN=$1; SRC=$2; OUT=$3
CHROMIUM=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$CHROMIUM" ]; then
    echo "chromium is not installed (.ci/deps.sh test installs PKGS_TEST_BROWSER): skipped"
    exit 77
fi
rm -rf "$OUT"
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
"$BIN" run "$SRC/tests/report/rotor.yaml" -o "$OUT/run" \
    --report "$SRC/tests/report/REPORT.template.md" --quiet
test -s "$OUT/run/REPORT.md"
if [ ! -f "$OUT/run/REPORT.html" ]; then
    echo "rotordyn was built without libcmark-gfm (no REPORT.html): skipped"
    exit 77
fi
HTML=$OUT/run/REPORT.html
fail() { echo "FAIL: $*"; exit 1; }
# self-contained: every src is a data: URI
if grep -o '<img src="[^"]*"' "$HTML" | grep -v 'src="data:' | grep -q .; then
    fail "an image is not inlined: $(grep -o '<img src="[^"]*"' "$HTML" | grep -v 'src="data:' | head -1)"
fi
# markdown rendered by the library: the template's pipe table is an HTML table
grep -q '<th>quantity</th>' "$HTML" || fail "the template's pipe table was not rendered"
chrome() { # chrome OUTFILE ARGS... (a profile of its own per call; root needs --no-sandbox)
    f=$1; shift
    timeout 120 "$CHROMIUM" --headless --no-sandbox --disable-gpu --no-first-run \
        --user-data-dir="$OUT/profile" --enable-logging=stderr --v=0 \
        --virtual-time-budget=10000 "$@" > "$f" 2> "$f.log" || true
}
# the check script appended to a copy of the page: the report itself is not changed
sed 's#</body>#<script>window.addEventListener("load",function(){var im=[].slice.call(document.images);var bad=im.filter(function(i){return !(i.complete\&\&i.naturalWidth>0);}).length;var ch=document.querySelectorAll(".chart").length;var dr=document.querySelectorAll(".chart canvas").length>=ch?ch:0;document.title="CHECK images="+im.length+" broken="+bad+" charts="+ch+" drawn="+dr+" nocharts="+(document.getElementById("no-charts")?1:0);});</script></body>#' \
    "$HTML" > "$OUT/check.html"
chrome "$OUT/dom.html" --dump-dom "file://$OUT/check.html"
TITLE=$(grep -o '<title>CHECK[^<]*</title>' "$OUT/dom.html" || true)
[ -n "$TITLE" ] || fail "the page did not load (no CHECK title; see $OUT/dom.html.log)"
echo "$TITLE"
get() { echo "$TITLE" | sed -n "s/.* $1=\([0-9]*\).*/\1/p"; }
NIMG=$(get images); BROKEN=$(get broken); NCH=$(get charts); DRAWN=$(get drawn); NOCH=$(get nocharts)
NPNG=$(find "$OUT/run" -name '*.png' | wc -l)
[ "$NIMG" -ge "$NPNG" ] || fail "$NIMG images on the page, $NPNG figures written"
[ "$BROKEN" -eq 0 ] || fail "$BROKEN broken images"
if grep -q 'uPlot' "$HTML"; then
    [ "$NCH" -ge 1 ] && [ "$DRAWN" -eq "$NCH" ] || fail "charts: $NCH, drawn: $DRAWN"
else
    [ "$NOCH" -eq 1 ] || fail "no uPlot and no note saying so"
fi
if grep -E 'Uncaught|:ERROR:CONSOLE|CONSOLE.*Error' "$OUT/dom.html.log"; then
    fail "script errors on the console"
fi
# not blank: against an empty page of the same size
printf '<!DOCTYPE html><html><body></body></html>\n' > "$OUT/blank.html"
chrome /dev/null --window-size=1280,2400 --screenshot="$OUT/blank.png" "file://$OUT/blank.html"
chrome /dev/null --window-size=1280,2400 --screenshot="$OUT/report.png" "file://$HTML"
B=$(wc -c < "$OUT/blank.png"); R=$(wc -c < "$OUT/report.png")
echo "screenshot $R bytes, empty page $B bytes"
[ "$R" -gt $((4 * B)) ] || fail "the screenshot looks blank ($R bytes against $B)"
echo "REPORT.html: every figure and chart loaded in Chromium"
