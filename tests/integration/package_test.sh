#!/usr/bin/env bash
# The Debian package (issue 16, point 4): CPack builds livgm_<version>_<arch>.deb from this build
# tree; its control fields and file list are checked, it is unpacked into a scratch root, its
# postinst run there (DPKG_ROOT, as `dpkg --root` does) to create the livgm user and data
# directory, and the installed livgm runs. lintian where it is installed.
# Usage: package_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -uo pipefail
build=$1 src=$2 work=$3
source "$src/tests/integration/check_lib.sh"
rm -rf "$work" && mkdir -p "$work"
if ! command -v dpkg-deb >/dev/null; then
    echo "SKIP: no dpkg-deb: not a Debian system"
    exit 0
fi
(cd "$build" && cpack -G DEB -B "$work/out" >"$work/cpack.log" 2>&1)
rc=$?
check "cpack makes the package ($(tail -1 "$work/cpack.log"))" test $rc -eq 0
version=$(sed -n 's/^project(livgm VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
arch=$(dpkg --print-architecture)
deb="$work/out/livgm_${version}_${arch}.deb"
check "the package is named livgm_<version>_<arch>.deb ($(ls "$work/out"/*.deb 2>/dev/null))" test -f "$deb"

field() { dpkg-deb -f "$deb" "$1"; }
check "Package: livgm" test "$(field Package)" = livgm
check "Version: $version" test "$(field Version)" = "$version"
check "Architecture: $arch" test "$(field Architecture)" = "$arch"
check "Depends names the shared libraries it links (Aravis, OpenCV, libgpiod)" \
    bash -c '[[ "$1" == *libaravis* && "$1" == *libopencv-core* && "$1" == *libgpiod* ]]' _ "$(field Depends)"
dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|' >"$work/files"
for f in /usr/bin/livgm /usr/lib/systemd/system/livgm-record.service /usr/lib/systemd/system/livgm-syncd.service \
    /usr/lib/systemd/system/livgm-rig.target "/usr/lib/systemd/system/ptp4l@lidar0.service.d/livgm.conf" \
    /usr/lib/udev/rules.d/99-livgm.rules /usr/lib/sysusers.d/livgm.conf /usr/lib/tmpfiles.d/livgm.conf \
    /usr/share/livgm/rigs/avia.yaml /usr/share/livgm/network/10-livgm-can.network \
    /usr/share/livgm/linuxptp/ptp4l-lidar.conf /usr/share/livgm/scenes/room.yaml /usr/share/doc/livgm/README.md; do
    check "the package holds $f" grep -qx "$f" "$work/files"
done
check "nothing goes to /usr/local or /etc directly" bash -c '! grep -qE "^/(usr/local|etc)/" "$1"' _ "$work/files"
size=$(field Installed-Size)
check "the binary is stripped (Installed-Size $size KiB)" holds "$size < 60000"

root="$work/root"
mkdir -p "$root"
dpkg-deb -x "$deb" "$root" && dpkg-deb -e "$deb" "$work/control"
check "the unit starts the packaged binary" grep -q "^ExecStart=/usr/bin/livgm record" "$root/usr/lib/systemd/system/livgm-record.service"
DPKG_ROOT="$root" sh "$work/control/postinst" configure >"$work/postinst.log" 2>&1
rc=$?
check "postinst runs in a scratch root ($(tail -1 "$work/postinst.log"))" test $rc -eq 0
check "postinst created the livgm user, its home the data directory" grep -q '^livgm:.*:/var/lib/livgm:' "$root/etc/passwd"
uid=$(awk -F: '$1 == "livgm" {print $3}' "$root/etc/passwd")
check "the livgm user is in the device groups" bash -c 'for g in plugdev video gpio dialout; do grep -q "^$g:.*livgm" "$1" || exit 1; done' _ "$root/etc/group"
check "the sessions directory belongs to livgm" test "$(stat -c %u "$root/var/lib/livgm/sessions" 2>/dev/null)" = "$uid"
check "postinst put the ptp4l file where the drop-in reads it" test -s "$root/etc/livgm/ptp4l-lidar.conf"
check "postinst enabled nothing" test ! -e "$root/etc/systemd/system/multi-user.target.wants/livgm-rig.target"

out=$("$root/usr/bin/livgm" --help 2>&1)
check "the installed livgm runs (--help)" grep -q "record" <<<"$out"
out=$("$root/usr/bin/livgm" sim world --help 2>&1)
check "the installed livgm finds its scenes in /usr/share/livgm" grep -q "box_room, corridor, courtyard, room, street" <<<"$out"

# The arm64 toolchain file without its tree: the error says how to make it (the cross build
# itself, scripts/cross-build arm64, takes 11 minutes and is its own command).
cmake -S "$src" -B "$work/cross" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$src/cmake/toolchains/aarch64-linux-gnu.cmake" \
    -DLIVGM_ARM64_SYSROOT="$work/no-tree" >"$work/cross.log" 2>&1
rc=$?
check "the arm64 toolchain without its tree fails (exit $rc)" test $rc -ne 0
check "... and names scripts/cross-build arm64" \
    grep -q "no arm64 tree at $work/no-tree: run scripts/cross-build arm64" <(tr -s ' \n' ' ' <"$work/cross.log")

if command -v lintian >/dev/null; then
    lintian --no-tag-display-limit "$deb" >"$work/lintian.out" 2>&1
    echo "lintian: $(grep -c '^E:' "$work/lintian.out") errors, $(grep -c '^W:' "$work/lintian.out") warnings"
    check "lintian finds no errors ($(grep '^E:' "$work/lintian.out" | head -3 | tr '\n' ' '))" bash -c '! grep -q "^E:" "$1"' _ "$work/lintian.out"
else
    echo "lintian is not installed here: the package is not linted"
fi
finish
