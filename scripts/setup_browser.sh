#!/usr/bin/env bash
# Installs what the browser test of the report needs (make test-browser):
# Debian's headless Chromium, its WebDriver and the Python Selenium client.
# Kept out of scripts/setup.sh: Chromium is large and only this test uses it.
# Idempotent: installs only what is missing, never recommends.
set -euo pipefail
packages=(chromium chromium-driver python3-selenium)
exec "$(dirname "$0")/install_missing.sh" setup_browser "${packages[@]}"
