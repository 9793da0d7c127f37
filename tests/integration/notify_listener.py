# systemd's end of the notify protocol for test_systemd_notify.sh: binds an AF_UNIX datagram socket (a path, or
# "@name" in the abstract namespace) and writes one line per datagram to LOG, "SECONDS MESSAGE" (seconds since the
# listener started, the message's lines joined by "|"). On a READY=1 it also looks at the service's stderr (FILE)
# at that instant and writes "ready-line-before-READY yes|no": the service is to print its ready line first.
# Prints "listening" on stdout once bound; runs until SIGTERM.
# argv: SOCKET LOG FILE READY_REGEX
import os
import re
import signal
import socket
import sys
import time

address, log_path, err_path, ready_regex = sys.argv[1:5]
sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
sock.bind("\0" + address[1:] if address.startswith("@") else address)
signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
t0 = time.monotonic()
print("listening", flush=True)
with open(log_path, "a", buffering=1) as log:
    while True:
        message = sock.recv(4096).decode("utf-8", "replace")
        log.write(f"{time.monotonic() - t0:.3f} {message.replace(chr(10), '|')}\n")
        if "READY=1" in message.split("\n"):
            seen = False
            if os.path.exists(err_path):
                with open(err_path, errors="replace") as err:
                    seen = any(re.search(ready_regex, line) for line in err)
            log.write(f"ready-line-before-READY {'yes' if seen else 'no'}\n")
