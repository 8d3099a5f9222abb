#!/usr/bin/env bash
# The HTML reports in a real browser (issue 11): renders every kind of report that
# `urdfcal ... --html` writes (calibrate with lm + sweeps and with the paper's axis+kf,
# compare, study, demo) in headless Debian chromium and fails unless every chart drew,
# nothing was requested beyond the file and the console stayed clean (check.mjs).
#
#   bash tests/browser/run.sh [OUT_DIR [SCREENSHOT.png]]
#
# OUT_DIR (default target/browser) gets the reports; the screenshot of the calibration
# report goes to SCREENSHOT.png (default OUT_DIR/report.png). The README's picture is
#   bash tests/browser/run.sh target/browser docs/report.png
# Installs chromium (apt, as root) and playwright-core (npm ci) when they are missing.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
out="$(mkdir -p "${1:-$root/target/browser}" && cd "${1:-$root/target/browser}" && pwd)"
shot="$(realpath -m "${2:-$out/report.png}")"
bin="${URDFCAL:-$root/target/debug/urdfcal}"
if [ ! -x /usr/bin/chromium ]; then
  echo "installing Debian's chromium (apt-get)"
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) >/dev/null
fi
if [ ! -x "$bin" ]; then
  (cd "$root" && cargo build -q -p urdfcal-cli)
fi
(cd "$root/tests/browser" && npm ci --no-audit --no-fund --silent)
cd "$out"
# Each command's stderr goes to a log, shown when the command fails.
run() {
  local log="$1"
  shift
  if ! "$@" >/dev/null 2>"$log"; then
    cat "$log" >&2
    echo "FAIL: $*" >&2
    exit 1
  fi
}
rm -rf demo && mkdir demo
run demo.log "$bin" --quiet demo --out demo --n-identify 60 --n-validate 60 --html demo.html
# The chain flags of the demo's commands (base, tip, tool), as commands.sh has them.
chain="$(sed -n 's/^urdfcal calibrate --urdf [^ ]* \(.*\) --poses .*/\1/p' demo/commands.sh | head -1)"
data="--urdf demo/nominal.urdf $chain --poses demo/identify.csv --validate demo/validate.csv --sweeps demo/sweeps.csv"
# shellcheck disable=SC2086
run calibrate.log "$bin" --quiet calibrate $data --out lm.urdf --report lm.json --html calibrate.html
# shellcheck disable=SC2086
run calibrate-axis-kf.log "$bin" --quiet calibrate $data --method axis+kf --out kf.urdf --html calibrate-axis-kf.html
# shellcheck disable=SC2086
run compare.log "$bin" --quiet compare $data --html compare.html
run study.log "$bin" --quiet study --trials 3 --n-identify 30 --n-validate 30 --html study.html
node "$root/tests/browser/check.mjs" --screenshot "$shot" --shot-height 2000 \
  calibrate.html calibrate-axis-kf.html compare.html study.html demo.html
