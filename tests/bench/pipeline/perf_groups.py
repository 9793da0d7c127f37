#!/usr/bin/env python3
"""perf_groups.py PERF.data...: where the sampled CPU time of a pipeline run went, per process and per function group.

Reads `perf script` of recordings made with call graphs (run_throughput.sh PERF_DIR=...; dwarf call graphs, since the
release build has no frame pointers). Each sample goes to the group of the innermost frame of its call chain that
names one (a memcpy inside Fast DDS's deserialisation is a copy, one inside cv::Mat::clone too; copies and allocation
(page faults included) are broken down by the first caller outside libc, the kernel and OpenCV's Mat). Only time on a CPU is sampled: a process's waiting for work shows as its CPU
time per frame, not here (run_throughput.sh prints that)."""
import collections
import re
import subprocess
import sys

# Innermost match wins; order matters only within one frame.
GROUPS = [
    ("allocation", r"\b(malloc|_int_malloc|_int_free|cfree|__libc_free|free|operator new|operator delete|sysmalloc|"
                   r"systrim|__madvise|madvise|munmap|__mmap|mmap64|brk|exc_page_fault|clear_page\w*|"
                   r"_int_realloc|realloc|unmap_page_range)\b"),
    ("copies", r"(memmove|memcpy|memset|cv::Mat::copyTo|cv::Mat::clone)"),
    ("waiting/sync", r"(futex|nanosleep|__schedule|schedule\b|__lll_lock|pthread_cond|pthread_mutex|sem_wait|"
                     r"sem_timedwait|epoll|poll\b|select\b|sched_yield|condition_variable)"),
    ("VWC focus measure", r"focusdepth::.*(Dwt2|VarianceOfWavelet|ClippedBoxSum|GridResampler|column_avx2|row_avx2|"
                          r"slide_avx2|squares_|variance_|split_|fixed_|check_finite|check_focus|decode_frame|"
                          r"FocusWorkerCore)"),
    ("depth accumulate/finish", r"(HeisenbergAccumulator|ModelFitAccumulator|LogParabolaAccumulator|DepthEstimator|"
                                r"FocusBreathing|FocusCurve|ceres|Eigen)"),
    ("transport/serialisation", r"(eprosima|fastcdr|FastBuffer|Cdr::|serialize|deserialize|PubSubType|"
                                r"SharedMemTransport|RTPS|udp|tcp|sendmsg|recvmsg|sendto|recvfrom)"),
    ("node bookkeeping", r"focusdepth::"),
]
COMPILED = [(name, re.compile(rx)) for name, rx in GROUPS]


def samples(path):
    out = subprocess.run(["perf", "script", "-i", path, "-F", "comm,ip,sym,dso"], capture_output=True, text=True,
                         check=True).stdout
    comm, frames = None, []
    for line in out.splitlines():
        if not line.strip():
            if comm is not None:
                yield comm, frames
            comm, frames = None, []
        elif not line.startswith((" ", "\t")):
            comm = line.split()[0]
        else:
            parts = line.strip().split(None, 1)
            frames.append(parts[1] if len(parts) > 1 else parts[0])
    if comm is not None:
        yield comm, frames


def classify(frames):
    for f in frames:
        for name, rx in COMPILED:
            if rx.search(f):
                return name, f
    return "other", frames[0] if frames else "?"


def caller_of_copy(frames):
    for f in frames[1:]:
        if re.search(r"libc\.so|kernel\.kallsyms|libstdc\+\+|memmove|memcpy|memset|cv::Mat::|\[unknown\]|libopencv|"
                     r"operator new|std::vector", f):
            continue
        return re.sub(r"\+0x[0-9a-f]+|\s*\(.*\)$", "", f)[:90]
    return "?"


def main(paths):
    by_comm = collections.defaultdict(collections.Counter)
    copies = collections.defaultdict(collections.Counter)
    total = 0
    for path in paths:
        for comm, frames in samples(path):
            group, _ = classify(frames)
            by_comm[comm][group] += 1
            if group in ("copies", "allocation"):
                copies[comm, group][caller_of_copy(frames)] += 1
            total += 1
    if total == 0:
        sys.exit("perf_groups.py: no samples in " + " ".join(paths))
    print(f"{total} samples")
    for comm, groups in sorted(by_comm.items(), key=lambda kv: -sum(kv[1].values())):
        n = sum(groups.values())
        print(f"{comm}: {n} samples, {100.0 * n / total:.1f}% of all")
        for group, k in groups.most_common():
            print(f"  {group:26s} {100.0 * k / n:5.1f}%")
            if group in ("copies", "allocation"):
                for caller, c in copies[comm, group].most_common(4):
                    print(f"    {100.0 * c / n:5.1f}%  from {caller}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
