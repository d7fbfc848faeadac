# granpack: the two commands of the README, and their parts.
#   make demo    install missing Debian packages, build, run the demo
#   make check   install, build, run every test, then the unit tests
#                again under AddressSanitizer + UndefinedBehaviorSanitizer,
#                then a short fuzz pass over every input reader
#   make fuzz    the input readers' libFuzzer targets, FUZZ_SECONDS each
BUILD      ?= build
ASAN_BUILD ?= build-asan
JOBS       ?= 2
DEMO_OUT   ?= out/demo
FUZZ_BUILD ?= build-fuzzers
FUZZ_SECONDS       ?= 60
FUZZ_CHECK_SECONDS ?= 5

.PHONY: all deps build check test sanitize fuzz-build fuzz fuzz-check demo bench clean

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

# clang + libFuzzer + ASan + UBSan build of the readers only (fuzz/).
fuzz-build: deps
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
	  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DGRANPACK_FUZZ=ON -DGRANPACK_NATIVE=OFF -DGRANPACK_TESTS=OFF > /dev/null
	@cmake --build $(FUZZ_BUILD) -j$(JOBS) --target fuzzers

fuzz: fuzz-build
	@bash scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

fuzz-check: fuzz-build
	@bash scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_CHECK_SECONDS)

check: test sanitize fuzz-check
	@echo "make check: all tests passed (Release build, unit tests under ASan + UBSan, $(FUZZ_CHECK_SECONDS) s of fuzzing per reader)."

demo: build
	@bash scripts/demo.sh $(BUILD)/granpack $(DEMO_OUT)

bench: build
	@bench/peers/lammps --granpack $(BUILD)/granpack

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD)
