#!/usr/bin/env bash
# Installs the Debian packages the demo and the tests need, when missing:
#   mesa-vulkan-drivers  lavapipe, Mesa's Vulkan driver on the CPU
#   fonts-dejavu-core    the font of `spheres bench --sweep`'s chart
#   xvfb, xdotool, x11-apps  a virtual X server, input injection and xwd,
#                        for the window tests (only with --tests)
#   weston               a Wayland compositor with a headless backend and
#                        weston-screenshooter, for the window's Wayland test
#                        (only with --tests)
#   chromium             headless Chromium with WebGPU on SwiftShader, for
#                        the browser page's test (only with --tests)
#   python3              `python3 -m http.server`, the static host the
#                        browser test serves the exported site with (only
#                        with --tests)
#   ffmpeg               MP4 and WebM clips of `spheres record`, and their
#                        tests, which decode them (only with --tests; the
#                        demo asks for it when a clip needs it)
set -euo pipefail

packages=()
if ! ls /usr/share/vulkan/icd.d/lvp_icd*.json >/dev/null 2>&1; then
  packages+=(mesa-vulkan-drivers)
fi
[ -e /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] || packages+=(fonts-dejavu-core)
if [ "${1:-}" = "--tests" ]; then
  command -v Xvfb >/dev/null 2>&1 || packages+=(xvfb)
  command -v xdotool >/dev/null 2>&1 || packages+=(xdotool)
  command -v xwd >/dev/null 2>&1 || packages+=(x11-apps)
  command -v weston-screenshooter >/dev/null 2>&1 || packages+=(weston)
  command -v chromium >/dev/null 2>&1 || [ -n "${SPHERES_CHROMIUM:-}" ] || packages+=(chromium)
  command -v ffmpeg >/dev/null 2>&1 || packages+=(ffmpeg)
  python3 -c 'import http.server' >/dev/null 2>&1 || packages+=(python3)
fi
[ ${#packages[@]} -eq 0 ] && exit 0

echo "installing: ${packages[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null 2>&1 || { echo "need root (or sudo) to install ${packages[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
