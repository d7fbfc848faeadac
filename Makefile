# granpack: the two commands of the README, and their parts.
#   make demo    install missing Debian packages, build, run the demo
#   make check   install, build, run every test, then the unit tests
#                again under AddressSanitizer + UndefinedBehaviorSanitizer
BUILD      ?= build
ASAN_BUILD ?= build-asan
JOBS       ?= 2
DEMO_OUT   ?= out/demo

.PHONY: all deps build check test sanitize demo bench clean

all: build

deps:
	@bash scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null
	@cmake --build $(BUILD) -j$(JOBS)

test: build
	@cd $(BUILD) && ctest -j$(JOBS) --output-on-failure

sanitize: deps
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1" -DGRANPACK_SANITIZE=ON > /dev/null
	@cmake --build $(ASAN_BUILD) -j$(JOBS) --target unit_tests
	@cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest -j$(JOBS) -L unit --output-on-failure

check: test sanitize
	@echo "make check: all tests passed (Release build, then unit tests under ASan + UBSan)."

demo: build
	@bash scripts/demo.sh $(BUILD)/granpack $(DEMO_OUT)

bench: build
	@bench/peers/lammps --granpack $(BUILD)/granpack

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)
