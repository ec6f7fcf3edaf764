#!/usr/bin/env bash
# The rig's deployment configuration, checked with the tools that will read it:
# - every unit of systemd/ with `systemd-analyze verify` (any warning fails), and every service's
#   `systemd-analyze security --offline=true` exposure at most 4.0;
# - the ptp4l@lidar0 drop-in over Debian's ptp4l@.service;
# - the networkd files with tests/integration/check_networkd.py (systemd 252 has no offline
#   verifier for them);
# - the ptp4l configuration parsed by Debian's ptp4l (linuxptp 3.1.1), and a 4.x key refused.
# Usage: deploy_config_test.sh LIVGM SOURCE_DIR WORK_DIR
set -uo pipefail
livgm=$1 src=$2 work=$3
source "$src/tests/integration/check_lib.sh"
rm -rf "$work" && mkdir -p "$work/units"

if ! command -v systemd-analyze >/dev/null; then
    echo "SKIP: no systemd-analyze on this machine: the units are not checked"
else
    # The units name the installed binary; point them at the one just built.
    for unit in "$src"/systemd/*.service "$src"/systemd/*.target; do
        sed "s|/usr/bin/livgm|$livgm|" "$unit" >"$work/units/$(basename "$unit")"
    done
    for unit in "$work"/units/*; do
        name=$(basename "$unit")
        out=$(systemd-analyze verify --man=no "$unit" 2>&1)
        check "systemd-analyze verify $name is silent${out:+: $out}" test -z "$out"
    done
    for unit in "$work"/units/*.service; do
        name=$(basename "$unit")
        exposure=$(systemd-analyze security --offline=true "$unit" 2>&1 | sed -n 's/.*Overall exposure level for .*: \([0-9.]*\).*/\1/p')
        echo "$name: exposure $exposure"
        check "$name exposure ${exposure:-?} is at most 4.0" holds "${exposure:-99} <= 4.0"
    done
    if [[ -f /lib/systemd/system/ptp4l@.service ]]; then
        mkdir -p "$work/ptp/ptp4l@lidar0.service.d"
        cp /lib/systemd/system/ptp4l@.service "$work/ptp/"
        cp "$src/systemd/ptp4l@lidar0.service.d/livgm.conf" "$work/ptp/ptp4l@lidar0.service.d/"
        out=$(SYSTEMD_UNIT_PATH="$work/ptp:" systemd-analyze verify --man=no ptp4l@lidar0.service 2>&1)
        check "the ptp4l@lidar0 drop-in over Debian's unit verifies${out:+: $out}" test -z "$out"
    else
        echo "SKIP: no ptp4l@.service (linuxptp not installed): the drop-in is not checked"
    fi
fi

python3 "$src/tests/integration/check_networkd.py" "$src"/systemd/network/* >"$work/networkd.out"
rc=$?
check "the networkd files parse ($(tr '\n' ' ' <"$work/networkd.out"))" test $rc -eq 0
printf '[Match]\nName=can0\n[CAN]\nBitrate=1M\n' >"$work/typo.network"
check "the networkd checker catches a misspelt key" test "$(python3 "$src/tests/integration/check_networkd.py" "$work/typo.network")" != ""
check "the CAN link runs at the rig file's 1 Mbit/s" grep -q "^BitRate=1M" "$src/systemd/network/10-livgm-can.network"
rig_bitrate=$(sed -n 's/^ *bitrate: *\([0-9]*\).*/\1/p' "$src/hw/rigs/avia.yaml" | head -1)
check "hw/rigs/avia.yaml's CAN bitrate matches the network file ($rig_bitrate)" test "$rig_bitrate" = 1000000

# udev: `udevadm verify` where this systemd has it (253+), else the checker of keys and operators.
if command -v udevadm >/dev/null && udevadm verify --help >/dev/null 2>&1; then
    out=$(udevadm verify "$src"/udev/*.rules 2>&1)
    rc=$?
    check "udevadm verify takes the rules${out:+: $out}" test $rc -eq 0
else
    echo "udev: no \`udevadm verify\` here; checking keys and operators with check_udev_rules.py"
fi
out=$(python3 "$src/tests/integration/check_udev_rules.py" "$src"/udev/*.rules)
check "the udev rules parse${out:+: $out}" test -z "$out"
printf 'SUBSYSTEM=="gpio", GROUP=="gpio"\n' >"$work/typo.rules"
check "the udev checker catches a match on an assignment key" test -n "$(python3 "$src/tests/integration/check_udev_rules.py" "$work/typo.rules")"
# Every group the rules hand devices to is one the recorder's unit joins, and the other way round.
rule_groups=$(grep -o 'GROUP="[a-z]*"' "$src"/udev/*.rules | sed 's/.*GROUP="\(.*\)"/\1/' | sort -u | tr '\n' ' ')
unit_groups=$(sed -n 's/^SupplementaryGroups=//p' "$src/systemd/livgm-record.service" | tr ' ' '\n' | sort -u | tr '\n' ' ')
check "the rules' groups ($rule_groups) are the recorder's groups ($unit_groups)" test "$rule_groups" = "$unit_groups"
for name in l515-depth l515-color; do
    check "the L515's $name node has a stable name" grep -q "SYMLINK+=\"$name\"" "$src/udev/99-livgm.rules"
done

# hw/wiring.md, the real rig file, the udev rules and the network files name the same wires.
rig="$src/hw/rigs/avia.yaml"
for key in camera_trigger pps; do
    line=$(sed -n "s/^ *$key: {line: \([0-9]*\).*/\1/p" "$rig")
    check "the wiring names $key's line $line of the rig file" grep -q "\`sync.$key.line\` ($line)" "$src/hw/wiring.md"
done
port=$(sed -n 's/^ *gprmc: {port: \([^,]*\),.*/\1/p' "$rig")
check "the GPRMC port $port of the rig file is the udev rules' name" grep -q "SYMLINK+=\"${port#/dev/}\"" "$src/udev/99-livgm.rules"
check "the CAN interface of the rig file is the one udev names and networkd sets up" \
    bash -c 'grep -q "^      interface: can0" "$1" && grep -q "NAME=\"can0\"" "$2" && grep -q "^Name=can0" "$3"' _ \
    "$rig" "$src/udev/99-livgm.rules" "$src/systemd/network/10-livgm-can.network"

if command -v ptp4l >/dev/null; then
    # Parsed and run for a moment on the loopback (software stamps: lo has no PHC), with its
    # management socket out of the way of any real ptp4l.
    ptp() { timeout 2 ptp4l -f "$1" -i lo -S -m --uds_address "$work/ptp4l.sock" 2>&1; }
    out=$(ptp "$src/systemd/linuxptp/ptp4l-lidar.conf")
    check "ptp4l 3.1.1 takes the LiDAR port's configuration ($(echo "$out" | head -1))" grep -q "INITIALIZING to LISTENING" <<<"$out"
    sed 's/^masterOnly.*/serverOnly 1/' "$src/systemd/linuxptp/ptp4l-lidar.conf" >"$work/v4.conf"
    out=$(ptp "$work/v4.conf")
    check "ptp4l 3.1.1 refuses a 4.x key, so the check can fail ($(echo "$out" | head -1))" bash -c "! grep -q 'INITIALIZING to LISTENING' <<<\"\$1\"" _ "$out"
else
    echo "SKIP: no ptp4l (linuxptp): the ptp4l configuration is not checked"
fi
finish
