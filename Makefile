# The two set-up commands of the README:
#   make demo   installs what is missing, builds (Release) and runs the embedded demo mission
#   make test   installs what is missing, builds and runs the whole test suite
#   make fuzz   installs clang and libFuzzer if missing, builds the harnesses in fuzz/ and runs
#               each for FUZZ_SECONDS (default 30); non-zero on any finding
# Other targets: build, asan-test, format, format-check, clean.

PRESET ?= release
JOBS ?= $(shell nproc)
FUZZ_SECONDS ?= 30

.PHONY: demo test build deps asan-test fuzz format format-check clean

deps:
	@bash scripts/install-deps.sh

build: deps
	cmake --preset $(PRESET) >/dev/null
	cmake --build --preset $(PRESET) -j $(JOBS)

demo: build
	./build/$(PRESET)/auvplan demo

test: build
	ctest --preset $(PRESET)

asan-test:
	$(MAKE) test PRESET=asan

fuzz:
	@bash scripts/install-deps.sh --fuzz
	cmake --preset fuzz >/dev/null
	cmake --build --preset fuzz -j $(JOBS)
	FUZZ_SECONDS=$(FUZZ_SECONDS) bash scripts/fuzz.sh

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

# Fails (and names the files) when any tracked source differs from .clang-format's layout.
format-check:
	clang-format --dry-run -Werror $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build
