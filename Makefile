# The two set-up commands of the README:
#   make demo   installs what is missing, builds (Release) and runs the embedded demo mission
#   make test   installs what is missing, builds and runs the whole test suite
# Other targets: build, asan-test, format, format-check, clean.

PRESET ?= release
JOBS ?= $(shell nproc)

.PHONY: demo test build deps asan-test format format-check clean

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

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

# Fails (and names the files) when any tracked source differs from .clang-format's layout.
format-check:
	clang-format --dry-run -Werror $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build
