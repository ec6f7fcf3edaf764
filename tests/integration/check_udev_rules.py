#!/usr/bin/env python3
"""Syntax check of udev rules where `udevadm verify` (systemd 253+) is not available: every rule
line is comma-separated KEY OP "VALUE" items; keys are ones udev(7) documents, match keys take
== or != and assignment keys =, += or :=; MODE is octal; every rule that assigns something
matches on something first. Usage: check_udev_rules.py FILE...   (exit 1, a line per problem)"""
import re
import sys

MATCH = {"ACTION", "DEVPATH", "KERNEL", "KERNELS", "NAME", "SYMLINK", "SUBSYSTEM", "SUBSYSTEMS",
         "DRIVER", "DRIVERS", "ATTR", "ATTRS", "SYSCTL", "ENV", "CONST", "TAG", "TAGS", "TEST",
         "PROGRAM", "RESULT"}
ASSIGN = {"NAME", "SYMLINK", "OWNER", "GROUP", "MODE", "SECLABEL", "ATTR", "SYSCTL", "ENV", "TAG",
          "RUN", "LABEL", "GOTO", "IMPORT", "OPTIONS"}
ITEM = re.compile(r'\s*([A-Z]+)(\{[^}]+\})?\s*(==|!=|\+=|-=|:=|=)\s*"((?:[^"\\]|\\.)*)"\s*(,|$)')

problems = []
for path in sys.argv[1:]:
    text = open(path).read().replace("\\\n", "")
    for number, line in enumerate(text.splitlines(), 1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        where = f"{path}:{number}"
        at, matched, items = 0, False, 0
        while at < len(line):
            m = ITEM.match(line, at)
            if not m:
                problems.append(f"{where}: cannot read a KEY OP \"VALUE\" item at: {line[at:at + 40]!r}")
                break
            key, attr, op, value, _ = m.groups()
            at = m.end()
            items += 1
            needs_attr = key in {"ATTR", "ATTRS", "ENV", "SYSCTL", "TEST", "IMPORT", "CONST", "SECLABEL"}
            if needs_attr and not attr and key not in {"TEST", "IMPORT"}:
                problems.append(f"{where}: {key} needs {{name}}")
            if op in ("==", "!="):
                if key not in MATCH:
                    problems.append(f"{where}: {key} cannot be matched with {op}")
                matched = True
            else:
                if key not in ASSIGN:
                    problems.append(f"{where}: {key} cannot be assigned with {op}")
                if key == "MODE" and not re.fullmatch(r"0?[0-7]{3,4}", value):
                    problems.append(f"{where}: MODE=\"{value}\" is not an octal mode")
                if not matched:
                    problems.append(f"{where}: {key}{op} comes before any match: it would apply to every device")
        if items == 0:
            problems.append(f"{where}: no rule items")
for p in problems:
    print(p)
sys.exit(1 if problems else 0)
