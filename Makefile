# Thin wrapper: set-up script + CMake. CMake is the build.
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: setup build run test test-cluster reference-data bench clean
setup:
	./scripts/setup.sh

build: setup
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DGRANFLOW_TESTS=ON
	cmake --build $(BUILD) -j $(JOBS)

run: build
	./$(BUILD)/granflow md --overwrite -o $(BUILD)/default_run.h5 --summary-json $(BUILD)/default_run.json

# The tests build with -Werror, so a new warning fails the test command.
test: setup
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DGRANFLOW_TESTS=ON -DGRANFLOW_WERROR=ON
	cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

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
