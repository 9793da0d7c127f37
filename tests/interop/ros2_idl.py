#!/usr/bin/env python3
"""ros2_idl.py IN.idl OUT.idl: the ROS 2-mangled copy of focusdepth.idl, for a DDS peer that uses ROS 2 names.

ROS 2 (rosidl) names the DDS type of message focusdepth_msgs... as <package>::msg::dds_::<Type>_; focusdepth's
ros2 naming registers focusdepth::msg::<Type> as focusdepth::msg::dds_::<Type>_. The copy nests the structs in a
module dds_ inside focusdepth::msg and appends '_' to every struct name (and to every use of it as a member type),
so idlc's type names are the ROS 2 ones. Fields, order and types are untouched: the wire is the same. Written
into the build tree only: the repository keeps one IDL.
"""
import os
import re
import sys


def mangle(text: str) -> str:
    opening = re.compile(r"^module msg \{$", re.M)
    closing = re.compile(r"^\};\s*// module msg$", re.M)
    if len(opening.findall(text)) != 1 or len(closing.findall(text)) != 1:
        raise ValueError("expected exactly one 'module msg {' ... '};  // module msg'")
    text = opening.sub("module msg {\nmodule dds_ {", text)
    text = closing.sub("};  // module dds_\n};  // module msg", text)
    structs = re.findall(r"^struct (\w+) \{", text, re.M)
    if not structs:
        raise ValueError("no struct found")
    for name in structs:
        text = re.sub(rf"\b{name}\b", f"{name}_", text)
    return text


def main() -> int:
    if len(sys.argv) != 3:
        print("usage: ros2_idl.py IN.idl OUT.idl", file=sys.stderr)
        return 2
    try:
        with open(sys.argv[1], encoding="utf-8") as f:
            text = mangle(f.read())
    except (OSError, ValueError) as e:
        print(f"ros2_idl.py: {sys.argv[1]}: {e}", file=sys.stderr)
        return 2
    with open(sys.argv[2] + ".tmp", "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(sys.argv[2] + ".tmp", sys.argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main())
