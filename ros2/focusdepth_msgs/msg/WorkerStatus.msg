# focusdepth::msg::WorkerStatus of idl/focusdepth.idl: the same fields in the same order (the wire is the same).
# focus_measure -> acquisition: load of one worker, for balancing.

uint32 worker_id  # key of the IDL type (a .msg has none).
uint64 stamp_ns
uint32 backlog  # frames received and not yet processed
uint64 processed
uint64 errors
