#!/usr/bin/env bash
# Install headless Chromium and its WebDriver (Debian packages `chromium` and
# `chromium-driver`) when either is missing. Used by .ci/run before the browser
# tests of tests/test_viz.py; safe to run again (does nothing when both exist).
#
# Usage: bash tools/install_chromium.sh
# Exit status: 0 when /usr/bin/chromium and /usr/bin/chromedriver are usable
# afterwards, non-zero otherwise.
set -euo pipefail

have() { command -v "$1" >/dev/null 2>&1; }

if have chromium && have chromedriver; then
    echo "install_chromium: chromium and chromedriver already installed"
    exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
    if have sudo; then
        SUDO="sudo -n"
    else
        echo "install_chromium: not root and no sudo; cannot install chromium" >&2
        exit 1
    fi
fi

export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends chromium chromium-driver fonts-dejavu-core >/dev/null

if have chromium && have chromedriver; then
    echo "install_chromium: installed $(chromium --version 2>/dev/null || echo chromium)"
else
    echo "install_chromium: chromium or chromedriver still missing after apt-get install" >&2
    exit 1
fi
