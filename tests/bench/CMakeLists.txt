# tests/bench/<module>/*.cpp → one Google Benchmark binary bench_<module>, linked to focusdepth_<module>.
# Run by `make bench`, never by the tests.
fd_module_binaries(bench benchmark::benchmark benchmark::benchmark_main)
