#!/usr/bin/env bash
# Until the DDS demo lands, `make demo` runs the offline one.
exec "$(dirname "$0")/demo_offline.sh" "$@"
