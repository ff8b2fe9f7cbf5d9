# Thin wrapper: set-up script + CMake. CMake is the build.
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: setup build run test test-sanitize test-browser test-cluster reference-data bench clean
setup:
	./scripts/setup.sh

build: setup
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DGRANFLOW_TESTS=ON
	cmake --build $(BUILD) -j $(JOBS)

# `run` builds the granflow binary only: the tests are `make test`'s. Its
# configure names no option, so it keeps what `make test` set in the same
# folder (GRANFLOW_TESTS, GRANFLOW_WERROR) and neither undoes the other.
run: setup
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j $(JOBS) --target granflow
	./$(BUILD)/granflow md --overwrite -o $(BUILD)/default_run.h5 --summary-json $(BUILD)/default_run.json

# The tests build with -Werror, so a new warning fails the test command.
test: setup
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DGRANFLOW_TESTS=ON -DGRANFLOW_WERROR=ON
	cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE browser

# The unit tests, the CLI tests and the fuzz corpus again, built with
# AddressSanitizer and UBSan (any report fails the test). Left out: the long
# runs (the default run, the study, the signal and SIGKILL tests, about 10x
# slower here), the regression reference (its hashes are those of the
# optimised build's bits) and the Python module's tests (an instrumented
# module cannot load into the uninstrumented /usr/bin/python3: ASan's
# runtime must come first; make test runs them).
SANITIZE_FLAGS = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
SANITIZE_SKIP = cli_test_default_run|cli_test_study|cli_test_checkpoint|cli_test_kill|regression_reference|python_module|python_example
test-sanitize: setup
	cmake -S . -B $(BUILD)-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRANFLOW_TESTS=ON \
	  -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" -DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_FLAGS)"
	cmake --build $(BUILD)-sanitize -j $(JOBS)
	cd $(BUILD)-sanitize && ASAN_OPTIONS=detect_leaks=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitize/lsan.supp:print_suppressions=0 \
	  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) --timeout 900 -E "$(SANITIZE_SKIP)"

# The report in headless Chromium (tests/browser): Debian's chromium,
# chromium-driver and python3-selenium (scripts/setup_browser.sh), too heavy
# for `test`. Keeps a screenshot and the printed PDF in $(BUILD)/artefacts.
test-browser: setup
	./scripts/setup_browser.sh
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DGRANFLOW_TESTS=ON -DGRANFLOW_WERROR=ON -DGRANFLOW_BROWSER_TESTS=ON
	cmake --build $(BUILD) -j $(JOBS) --target granflow
	cd $(BUILD) && ctest --output-on-failure -L browser

# A one-node Slurm cluster started by the script (needs root, slurmctld,
# slurmd, slurm-client, munge): the small study through sbatch. Not in `test`.
test-cluster: build
	./scripts/test_cluster.sh $(BUILD)/granflow

# Remakes the regression reference set (tests/data/reference) with this
# build: only for an intended change of physics (tests/data/README.md).
reference-data: build
	./scripts/regenerate_reference.sh $(BUILD)/granflow

bench: setup
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DGRANFLOW_BENCH=ON
	cmake --build $(BUILD) -j $(JOBS)
	./bench/run_md_vs_lammps.sh

clean:
	rm -rf $(BUILD)
