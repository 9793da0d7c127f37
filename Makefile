# Thin wrapper: every target installs what is missing (deploy/install-deps.sh), then uses the CMake presets.
PRESET ?= release
FUZZ_S ?= 60
JOBS   ?= $(shell nproc)
BUILD  := build/$(PRESET)

.PHONY: all deps configure build test demo bench fuzz asan clean

all: build

deps:
	@bash deploy/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET) -j $(JOBS)

test: build
	@ctest --preset $(PRESET) -j 1 --repeat until-pass:3

demo: build
	@bash deploy/scripts/demo.sh $(BUILD)

bench: build
	@bash tests/bench/run.sh $(BUILD)

# Every libFuzzer target (tests/fuzz) for FUZZ_S seconds on a copy of its seed corpus; fails on any crash.
fuzz: deps
	@cmake --preset fuzz >/dev/null
	@cmake --build --preset fuzz -j $(JOBS)
	@bash tests/fuzz/run.sh build/fuzz $(FUZZ_S)

# The unit tests (not the integration scripts) under AddressSanitizer + UBSan: the asan preset, its own build tree.
asan: deps
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)
	@ctest --preset asan -j $(JOBS)

clean:
	rm -rf build out

# The Debian package (CPack) from the same build tree: build/<preset>/focusdepth_<version>_<arch>.deb.
.PHONY: package
package: build
	@cmake --build --preset $(PRESET) --target package
