#!/usr/bin/env bash
# Installs what the browser test of the report needs (make test-browser):
# Debian's headless Chromium, its WebDriver and the Python Selenium client.
# Kept out of scripts/setup.sh: Chromium is large and only this test uses it.
# Idempotent: installs only what is missing, never recommends.
set -euo pipefail
packages=(chromium chromium-driver python3-selenium)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup_browser: all ${#packages[@]} packages present"
  exit 0
fi
echo "setup_browser: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq || echo "setup_browser: apt-get update failed; trying the cached package lists"
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
