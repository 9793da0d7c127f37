# The camera-vanish watcher of test_acquisition_camera_vanish and test_continuous_camera_vanish (started by
# acq_camera_vanish in acquisition_setup.sh): kills the camera, times what acquisition says from the files, keeps the
# camera away 2 s counting whole sweeps, asks the shell to start it again ("restart" on stdout; the shell answers
# with the file TMP/restarted) and times the reopen and the next whole sweep.
# argv: PID TMP LOST_REGEX SWEEP_REGEX [FILE REGEX: a line that must also follow the loss]
import os
import signal
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from watch_lib import Logs

pid, tmp, lost, sweep = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4]
logs = Logs(tmp)
whole = lambda: logs.count("acquisition.out", sweep)
t0 = time.monotonic()
os.kill(pid, signal.SIGKILL)
t_lost = logs.wait("acquisition.err", lost, 30)
if len(sys.argv) > 6:
    logs.wait(sys.argv[5], sys.argv[6], 10)
at_loss = whole()
time.sleep(2.0)
during = whole() - at_loss
out_lines = len(logs.lines("acquisition.out"))
print("restart", flush=True)
while not os.path.exists(f"{tmp}/restarted"):
    time.sleep(0.001)
t1 = time.monotonic()
t_back = logs.wait("acquisition.err", r"camera back after", 60)
t_sweep = logs.wait("acquisition.out", sweep, 60, after=out_lines)
print(f"lost_ms={(t_lost - t0) * 1e3:.0f} whole_sweeps_while_away={during} "
      f"reopened_ms={(t_back - t1) * 1e3:.0f} first_whole_sweep_ms={(t_sweep - t1) * 1e3:.0f}", flush=True)
