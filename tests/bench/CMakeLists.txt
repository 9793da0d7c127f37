# tests/bench/<module>/*.cpp → one Google Benchmark binary bench_<module>, linked to focusdepth_<module>.
# Run by `make bench`, never by the tests.
fd_module_binaries(bench benchmark::benchmark benchmark::benchmark_main)
# bench_focus_breathing.cpp compares the breathing resample with the VWC measure in the same run.
target_link_libraries(bench_depth PRIVATE focusdepth_focus)
# bench_depth_fit_core.cpp's scene benchmark renders a sweep and measures its focus as the pipeline does.
target_link_libraries(bench_depth_fit PRIVATE focusdepth_sim focusdepth_focus)
