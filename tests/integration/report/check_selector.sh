#!/usr/bin/env bash
# Picks a descriptor in the report's "add a descriptor" selector (in headless Chromium) and checks
# that the all-models PR chart is drawn again with that descriptor's curve, without a console
# message. Usage: check_selector.sh PAGE.html. Exit 0 ok, 1 failed, 77 Chromium not installed.
set -euo pipefail
page=$1
browser=""
for candidate in chromium chromium-browser google-chrome; do
  if command -v "$candidate" >/dev/null 2>&1; then browser=$candidate; break; fi
done
if [[ -z "$browser" ]]; then
  echo "check_selector: SKIP: Chromium is not installed"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The page ends "</body>\n</html>\n": the script that picks the third entry goes just before.
if [[ "$(tail -n 2 "$page" | tr '\n' ' ')" != "</body> </html> " ]]; then
  echo "check_selector: $page does not end in </body></html>" >&2
  exit 1
fi
{
  head -n -2 "$page"
  echo "<script>setTimeout(function () { var s = document.getElementById('sfx-pr-add'); s.selectedIndex = 3;"
  echo "s.dispatchEvent(new Event('change')); document.body.setAttribute('data-picked', s.value); }, 300);</script>"
  echo "</body>"
  echo "</html>"
} >"$work/page.html"
timeout 150 "$browser" --headless --no-sandbox --disable-gpu --disable-background-networking --no-first-run \
  --user-data-dir="$work/profile" --enable-logging=stderr --v=0 --virtual-time-budget=5000 \
  "--host-resolver-rules=MAP * ~NOTFOUND" --dump-dom "file://$work/page.html" >"$work/dom.html" 2>"$work/log.txt"
if grep -E ':CONSOLE[:(]|net::ERR_' "$work/log.txt" >&2; then
  echo "check_selector: console output after picking a descriptor" >&2
  exit 1
fi
dom=$(tr '\n' ' ' <"$work/dom.html")
picked=$(grep -o 'data-picked="[^"]*"' <<<"$dom" | sed 's/data-picked="\(.*\)"/\1/' || true)
if [[ -z "$picked" ]]; then
  echo "check_selector: the selector was not found or picked nothing" >&2
  exit 1
fi
chart=${dom#*id=\"chart-pr-all\"}
chart=${chart%%id=\"sfx-pr-add\"*}
if ! grep -qF ">$picked<" <<<"$chart" || ! grep -q 'stroke="#000000"' <<<"$chart"; then
  echo "check_selector: chart-pr-all was not redrawn with $picked in black" >&2
  exit 1
fi
echo "check_selector: $page: picked $picked, chart-pr-all redrawn with its curve"
