#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# CTest's entry to the viewer's browser tests: Node's test runner over
# tests/viewer/viewer_page.test.js. Skips (exit 77, CTest's SKIP_RETURN_CODE) when
# node, the npm packages (`npm ci` in tests/viewer) or chromium are missing.
# Usage: run_tests.sh WARDTONE_BINARY SAMPLE.hdr OUTPUT_FOLDER
set -euo pipefail
here="$(cd "${0%/*}" && pwd)"
if ! command -v node > /dev/null; then echo "node is not installed: skipped"; exit 77; fi
if [ ! -d "$here/node_modules/puppeteer-core" ]; then echo "run npm ci in $here first: skipped"; exit 77; fi
chromium="${WARDTONE_CHROMIUM:-$(command -v chromium || true)}"
if [ -z "$chromium" ]; then echo "chromium is not installed: skipped"; exit 77; fi
rm -rf "$3" && mkdir -p "$3"
export WARDTONE_BIN="$1" WARDTONE_SAMPLE="$2" WARDTONE_TEST_OUT="$3" WARDTONE_CHROMIUM="$chromium"
exec node --test --test-concurrency=1 "$here/viewer_page.test.js"
