#!/usr/bin/env bash
# Helpers of the interop tests (a Cyclone DDS peer beside the Fast DDS pipeline), on top of lib.sh (source it first).
# The pipeline runs on deploy/dds/loopback.xml: Fast DDS over UDP on 127.0.0.1 (its shared-memory transport is
# Fast DDS's own); the Cyclone peer is held to lo by tests/interop/cyclonedds_loopback.xml.

# fd_interop_init: sets PEER (the Cyclone peer binary) and the environment of both vendors.
fd_interop_init() {
  PEER=$FD_BUILD/tests/interop/focusdepth_cyclone_peer
  [[ -x $PEER ]] || fd_fail "$PEER not built: Cyclone DDS missing (run deploy/install-deps.sh, then reconfigure)"
  export FOCUSDEPTH_DDS_PROFILE=$FD_SOURCE/deploy/dds/loopback.xml
  export CYCLONEDDS_URI=file://$FD_SOURCE/tests/interop/cyclonedds_loopback.xml
}

# fd_peer_field LINE KEY: the value of KEY=value in one of the peer's lines.
fd_peer_field() { sed -nE "s/.* $2=([^ ]*).*/\1/p" <<<"$1"; }

# fd_check_peer_map PEER_LINE TIFF: the map the Cyclone peer received equals the one Fast DDS delivered to replay
# (saved by --save-depth; Debian's python3 has cv2): same size, the same cells NaN / +inf / finite, the same sum
# of the finite metres.
fd_check_peer_map() {
  /usr/bin/python3 - "$1" "$2" <<'EOF' || fd_fail "Cyclone's DepthMap differs from Fast DDS's: $1"
import math, sys
import cv2
import numpy as np
line, tiff = sys.argv[1], sys.argv[2]
peer = dict(f.split("=", 1) for f in line.split()[1:] if "=" in f)
d = cv2.imread(tiff, cv2.IMREAD_UNCHANGED)
if d is None or d.dtype != np.float32:
    sys.exit(f"{tiff}: not a float depth map")
want = {"width": d.shape[1], "height": d.shape[0], "cells": d.size, "nan": int(np.isnan(d).sum()),
        "posinf": int(np.isposinf(d).sum()), "finite": int(np.isfinite(d).sum())}
got = {k: int(peer[k]) for k in want}
if got != want:
    sys.exit(f"peer {got} != saved {want}")
total = float(d[np.isfinite(d)].astype(np.float64).sum())
if not math.isclose(float(peer["sum"]), total, rel_tol=1e-7):
    sys.exit(f"sum of finite depths: peer {peer['sum']} != saved {total}")
EOF
}
