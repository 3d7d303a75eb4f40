#!/usr/bin/env bash
# Opens an sfx report.html in headless Chromium and checks that it renders:
#   - no console message at all (the page logs nothing when all is well; Vega warnings and
#     JavaScript errors are console messages), no failed resource load (the page must never
#     reach the network; every host name resolves to nothing here);
#   - the page's own status (body data-sfx-rendered == data-sfx-charts, no data-sfx-problems);
#   - every chart container holds a rendered <svg> or <canvas>.
# Usage: scripts/check_report.sh PAGE.html [SCREENSHOT.png]
# Exit: 0 rendered, 1 a check failed, 2 usage / unreadable page, 77 Chromium is not installed
# (ctest reports it as skipped). SFX_SCREENSHOT_SIZE=WxH sets the screenshot (default 1400x5200).
set -euo pipefail

if [[ $# -lt 1 || $# -gt 2 ]]; then
  echo "usage: $0 PAGE.html [SCREENSHOT.png]" >&2
  exit 2
fi
page=$1
shot=${2:-}
if [[ ! -r "$page" ]]; then
  echo "check_report: $page: no such readable file" >&2
  exit 2
fi
browser=""
for candidate in chromium chromium-browser google-chrome; do
  if command -v "$candidate" >/dev/null 2>&1; then browser=$candidate; break; fi
done
if [[ -z "$browser" ]]; then
  echo "check_report: SKIP: Chromium is not installed (Debian: apt-get install -y chromium)"
  exit 77
fi

url="file://$(cd "$(dirname "$page")" && pwd)/$(basename "$page")"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
flags=(--headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update
       --disable-sync --no-first-run --user-data-dir="$work/profile" --enable-logging=stderr --v=0
       --virtual-time-budget=5000 "--host-resolver-rules=MAP * ~NOTFOUND")

if ! timeout 150 "$browser" "${flags[@]}" --dump-dom "$url" >"$work/dom.html" 2>"$work/log.txt"; then
  echo "check_report: $browser failed on $page; its log:" >&2
  tail -20 "$work/log.txt" >&2
  exit 1
fi

fail=0
problem() { echo "check_report: $page: $*" >&2; fail=1; }

# Console messages and failed loads (Chromium's own dbus/gpu chatter is not about the page).
if grep -E ':CONSOLE[:(]|Failed to load resource|net::ERR_' "$work/log.txt" >"$work/console.txt"; then
  problem "console output while rendering:"
  sed 's/^/    /' "$work/console.txt" >&2
fi

dom=$(tr '\n' ' ' <"$work/dom.html")
body=$(grep -o '<body[^>]*>' <<<"$dom" | head -1 || true)
rendered=$(grep -o 'data-sfx-rendered="[0-9]*"' <<<"$body" | grep -o '[0-9]\+' || true)
charts=$(grep -o 'data-sfx-charts="[0-9]*"' <<<"$body" | grep -o '[0-9]\+' || true)
if [[ -z "$rendered" || -z "$charts" ]]; then
  problem "the page never finished drawing (no data-sfx-rendered on <body>: $body)"
elif [[ "$rendered" != "$charts" ]]; then
  problem "only $rendered of $charts charts were drawn"
fi
if grep -q 'data-sfx-problems=' <<<"$body"; then
  problem "the page reported problems: $(grep -o '<pre id="sfx-problems"[^<]*' <<<"$dom" | sed 's/<pre[^>]*>//')"
fi

# Every chart container of the source page must now start with the view vega-embed drew.
mapfile -t ids < <(grep -o '<div class="chart" id="[^"]*"' "$page" | sed 's/.*id="\([^"]*\)"/\1/')
if [[ ${#ids[@]} -eq 0 ]]; then
  problem "no chart container (<div class=\"chart\" id=...>) in the page"
fi
drawn=0
for id in "${ids[@]}"; do
  open=$(grep -o "<div [^>]*id=\"$id\"[^>]*>.\{0,300\}" <<<"$dom" | head -1 || true)
  if [[ -z "$open" ]]; then
    problem "chart $id is missing from the rendered DOM"
  elif ! grep -q 'data-rendered="true"' <<<"${open%%>*}" || ! grep -Eq '<(svg|canvas)[ >]' <<<"$open"; then
    problem "chart $id holds no rendered <svg>/<canvas>: ${open:0:200}"
  else
    drawn=$((drawn + 1))
  fi
done

if [[ -n "$shot" ]]; then
  size=${SFX_SCREENSHOT_SIZE:-1400x5200}
  timeout 150 "$browser" "${flags[@]}" --hide-scrollbars --window-size="${size/x/,}" --screenshot="$shot" "$url" \
    >/dev/null 2>"$work/shot.txt" || problem "the screenshot failed: $(tail -3 "$work/shot.txt")"
  [[ -s "$shot" ]] || problem "no screenshot was written to $shot"
fi

if [[ $fail -ne 0 ]]; then exit 1; fi
echo "check_report: $page: $drawn of ${#ids[@]} charts rendered, no console message"
