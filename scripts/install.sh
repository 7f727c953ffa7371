#!/usr/bin/env bash
# Installs pointingd on the payload's Pi (run as root after scripts/build.sh, natively or from an
# arm64 build): binaries, config, the WMM coefficients, the systemd unit, its user and the udev rule
# that sets the FTDI (U2D2) latency timer to 1 ms. PREFIX defaults to /usr/local; DESTDIR stages.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
prefix="${PREFIX:-/usr/local}"
dest="${DESTDIR:-}"
build="${POINTING_BUILD_DIR:-$here/build}"
for b in pointingd pointingctl; do
  [ -x "$build/bin/$b" ] || { echo "install: $build/bin/$b missing: run scripts/build.sh first" >&2; exit 1; }
done
install -d "$dest$prefix/bin" "$dest$prefix/share/pointingd" "$dest$prefix/share/doc/pointingd" \
           "$dest/etc/pointingd" "$dest/etc/systemd/system" "$dest/usr/lib/sysusers.d" "$dest/etc/udev/rules.d"
install -m 0755 "$build/bin/pointingd" "$build/bin/pointingctl" "$dest$prefix/bin/"
install -m 0644 "$here/daemon/sky/data/WMM2025.COF" "$dest$prefix/share/pointingd/"
install -m 0644 "$here/README.md" "$dest$prefix/share/doc/pointingd/"
# Never overwrite a payload's tuned config.
[ -e "$dest/etc/pointingd/pointingd.toml" ] || install -m 0644 "$here/config/pointingd.toml" "$dest/etc/pointingd/"
install -m 0644 "$here/systemd/pointingd.service" "$dest/etc/systemd/system/"
install -m 0644 "$here/systemd/pointingd.sysusers" "$dest/usr/lib/sysusers.d/pointingd.conf"
install -m 0644 "$here/systemd/99-pointingd-ftdi-latency.rules" "$dest/etc/udev/rules.d/"
if [ -z "$dest" ] && [ -d /run/systemd/system ]; then
  systemd-sysusers
  udevadm control --reload-rules && udevadm trigger --subsystem-match=usb-serial || true
  systemctl daemon-reload
  echo "install: done; start with: systemctl enable --now pointingd"
else
  echo "install: staged into ${dest:-/} (no systemd running: enable the unit on the target)"
fi
