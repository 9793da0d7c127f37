# focusdepth_workers: the focus workers a frame source spreads frames over, as known from their reports (the
# acquisition service and `focusdepth replay`). Pure C++, no DDS.
fd_library(workers SOURCES worker_pool.cpp)
