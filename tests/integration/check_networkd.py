#!/usr/bin/env python3
"""Syntax check of systemd-networkd .network and .link files, for machines where networkd
cannot be asked (no offline verifier in systemd 252): every line is a comment, a [Section] or
Key=Value; sections and keys are ones systemd.network(5) / systemd.link(5) of systemd 252
document, and the values we use have the documented shape.
Usage: check_networkd.py FILE...   (exit 1 and a line per problem)"""
import re
import sys

KEYS = {
    ".network": {
        "Match": {"Name", "MACAddress", "PermanentMACAddress", "Path", "Driver", "Type", "Kind"},
        "Link": {"MTUBytes", "RequiredForOnline", "ARP", "Multicast", "MACAddress", "ActivationPolicy"},
        "Network": {"Address", "Gateway", "DHCP", "DNS", "LinkLocalAddressing", "IPv6AcceptRA",
                    "ConfigureWithoutCarrier", "IgnoreCarrierLoss", "LLDP", "EmitLLDP"},
        "CAN": {"BitRate", "SamplePoint", "RestartSec", "TripleSampling", "BusErrorReporting",
                "ListenOnly", "Termination", "FDMode", "DataBitRate"},
    },
    ".link": {
        "Match": {"MACAddress", "PermanentMACAddress", "OriginalName", "Path", "Driver", "Type"},
        "Link": {"Name", "NamePolicy", "MACAddressPolicy", "MTUBytes", "Description"},
    },
}
VALUES = {
    "BitRate": r"\d+[KMG]?",
    "RestartSec": r"\d+(ms|s|min)?|infinity",
    "MTUBytes": r"\d+",
    "Address": r"\d+\.\d+\.\d+\.\d+/\d+",
    "MACAddress": r"([0-9A-Fa-f]{2}:){5}[0-9A-Fa-f]{2}",
    "DHCP": r"yes|no|ipv4|ipv6",
    "RequiredForOnline": r"yes|no",
    "LinkLocalAddressing": r"yes|no|ipv4|ipv6",
    "IPv6AcceptRA": r"yes|no",
    "ConfigureWithoutCarrier": r"yes|no",
    "Name": r"[A-Za-z0-9_.*-]{1,15}",
}

problems = []
for path in sys.argv[1:]:
    kind = next((k for k in KEYS if path.endswith(k)), None)
    if kind is None:
        problems.append(f"{path}: not a .network or .link file")
        continue
    section = None
    seen = set()
    for number, line in enumerate(open(path), 1):
        line = line.strip()
        if not line or line[0] in "#;":
            continue
        where = f"{path}:{number}"
        if m := re.fullmatch(r"\[(\w+)\]", line):
            section = m.group(1)
            seen.add(section)
            if section not in KEYS[kind]:
                problems.append(f"{where}: unknown section [{section}]")
            continue
        if "=" not in line:
            problems.append(f"{where}: not Key=Value: {line!r}")
            continue
        key, value = (p.strip() for p in line.split("=", 1))
        if section is None:
            problems.append(f"{where}: {key}= before any [Section]")
        elif key not in KEYS[kind].get(section, set()):
            problems.append(f"{where}: {key}= is not a key of [{section}]")
        elif key in VALUES and not re.fullmatch(VALUES[key], value):
            problems.append(f"{where}: {key}={value} does not look like a {key} value")
    if "Match" not in seen:
        problems.append(f"{path}: no [Match] section: it would apply to every link")
for p in problems:
    print(p)
sys.exit(1 if problems else 0)
