#!/usr/bin/env python3
"""check_ros2_msgs.py [--self-test] IDL MSG_DIR: the ROS 2 .msg files say on the wire what the IDL says.

A plain IDL struct and the ROS 2 message generated from a .msg serialize alike when their fields match in order and
type: so every IDL struct has MSG_DIR/<Struct>.msg with the same field names, in the same order, with these types:
  unsigned long long -> uint64, unsigned long -> uint32, long long -> int64, long -> int32, double -> float64,
  float -> float32, boolean -> bool, octet -> uint8 (or byte), string<N> -> string<=N,
  sequence<T, N> -> T[<=N], a struct S -> S, an enum -> uint32 (an IDL enum is 4 octets in CDR).
An enum member also needs its enumerators as uint32 constants with the IDL's values; any other constant must be an
IDL enumerator with its value (e.g. FocalFrame's uint8 PixelEncoding constants). @key has no .msg counterpart.
Exit 0 if all match; 1 with one line per difference. --self-test: shows that the check fails on drift (a field
added to one side only, two fields swapped, an enumerator's value changed); exit 0 if every drift is caught.
"""
import os
import re
import sys

PRIMITIVES = {"unsigned long long": "uint64", "unsigned long": "uint32", "long long": "int64", "long": "int32",
              "double": "float64", "float": "float32", "boolean": "bool", "octet": "uint8"}
ALIASES = {"byte": "uint8"}


def parse_idl(text):
    text = re.sub(r"//[^\n]*", "", text)
    enums = {}
    for name, body in re.findall(r"\benum\s+(\w+)\s*\{(.*?)\}", text, re.S):
        enums[name] = [e.strip() for e in body.split(",") if e.strip()]
    structs = {}
    for name, body in re.findall(r"\bstruct\s+(\w+)\s*\{(.*?)\};", text, re.S):
        fields = []
        for member in body.split(";"):
            member = " ".join(member.replace("@key", "").split())
            if not member:
                continue
            m = re.fullmatch(r"(.+?)\s*(\w+)", member)
            if not m:
                raise ValueError(f"struct {name}: cannot read member '{member}'")
            fields.append((m.group(2), " ".join(m.group(1).replace("< ", "<").split())))
        structs[name] = fields
    return enums, structs


def msg_type(idl_type, enums):
    m = re.fullmatch(r"sequence<(.+),\s*(\d+)>", idl_type)
    if m:
        return f"{msg_type(m.group(1).strip(), enums)}[<={m.group(2)}]"
    m = re.fullmatch(r"string<(\d+)>", idl_type)
    if m:
        return f"string<={m.group(1)}"
    if idl_type in PRIMITIVES:
        return PRIMITIVES[idl_type]
    if idl_type in enums:
        return "uint32"
    return idl_type  # a struct: the message of the same name


def parse_msg(text):
    fields, constants = [], {}
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        m = re.fullmatch(r"(\S+)\s+([A-Z][A-Z0-9_]*)\s*=\s*(\S+)", line)
        if m:
            constants[m.group(2)] = (ALIASES.get(m.group(1), m.group(1)), int(m.group(3), 0))
            continue
        m = re.fullmatch(r"(\S+)\s+([a-z]\w*)", line)
        if not m:
            raise ValueError(f"cannot read line '{raw}'")
        t = m.group(1)
        for alias, canonical in ALIASES.items():
            t = re.sub(rf"^{alias}\b", canonical, t)
        fields.append((m.group(2), t))
    return fields, constants


def differences(idl_text, msgs):
    """msgs: {struct name: .msg text}. Returns the list of differences (empty = equivalent on the wire)."""
    enums, structs = parse_idl(idl_text)
    enumerators = {e: (name, i) for name, values in enums.items() for i, e in enumerate(values)}
    out = []
    for name in sorted(set(structs) - set(msgs)):
        out.append(f"{name}: IDL struct without {name}.msg")
    for name in sorted(set(msgs) - set(structs)):
        out.append(f"{name}.msg: no IDL struct {name}")
    for name in sorted(set(structs) & set(msgs)):
        try:
            fields, constants = parse_msg(msgs[name])
        except ValueError as e:
            out.append(f"{name}.msg: {e}")
            continue
        want = [(f, msg_type(t, enums)) for f, t in structs[name]]
        for i in range(max(len(want), len(fields))):
            w = want[i] if i < len(want) else None
            g = fields[i] if i < len(fields) else None
            if w != g:
                out.append(f"{name}.msg field {i + 1}: IDL has {' '.join(reversed(w)) if w else 'nothing'}, "
                           f".msg has {' '.join(reversed(g)) if g else 'nothing'}")
        for _, t in structs[name]:
            for e in enums.get(t, []):
                if constants.get(e, (None, None)) != ("uint32", enumerators[e][1]):
                    out.append(f"{name}.msg: needs constant uint32 {e}={enumerators[e][1]} (enum {t})")
        for c, (t, v) in constants.items():
            if c not in enumerators or enumerators[c][1] != v:
                out.append(f"{name}.msg: constant {t} {c}={v} is no enumerator of the IDL with that value")
    return out


def load(idl_path, msg_dir):
    with open(idl_path, encoding="utf-8") as f:
        idl = f.read()
    msgs = {}
    for file in sorted(os.listdir(msg_dir)):
        if file.endswith(".msg"):
            with open(os.path.join(msg_dir, file), encoding="utf-8") as f:
                msgs[file[:-4]] = f.read()
    return idl, msgs


def self_test(idl, msgs):
    """Each drift must be reported, and the unchanged files must not be."""
    if differences(idl, msgs):
        print("self-test: the files differ before any drift", file=sys.stderr)
        return 1
    drifts = {
        "a field added to the .msg only": (idl, {**msgs, "DepthMap": msgs["DepthMap"] + "uint32 extra_field\n"}),
        "a field added to the IDL only": (idl.replace("struct DepthMap {", "struct DepthMap {\n  unsigned long extra;"),
                                          msgs),
        "two .msg fields swapped": (idl, {**msgs, "VehicleState": msgs["VehicleState"].replace(
            "float64 speed_mps", "@@").replace("float64 accel_mps2", "float64 speed_mps").replace(
            "@@", "float64 accel_mps2")}),
        "an enumerator's value changed": (idl, {**msgs, "BrakeDecision": msgs["BrakeDecision"].replace(
            "uint32 BRAKE=2", "uint32 BRAKE=3")}),
        "an IDL enum member as uint8": (idl, {**msgs, "BrakeDecision": msgs["BrakeDecision"].replace(
            "uint32 state", "uint8 state")}),
    }
    failed = 0
    for what, (i, m) in drifts.items():
        found = differences(i, m)
        print(f"self-test: {what}: {'caught: ' + found[0] if found else 'NOT CAUGHT'}")
        failed += not found
    return 1 if failed else 0


def main(argv):
    args = [a for a in argv if a != "--self-test"]
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        idl, msgs = load(*args)
        if "--self-test" in argv:
            return self_test(idl, msgs)
        found = differences(idl, msgs)
    except (OSError, ValueError) as e:
        print(f"check_ros2_msgs.py: {e}", file=sys.stderr)
        return 2
    for d in found:
        print(d)
    print(f"{len(msgs)} .msg files against {args[0]}: {'equivalent' if not found else f'{len(found)} differences'}")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
