# unwrapflow: the two entry points of the README's Quick start.
#   make demo   install what is missing, build, run the example workflow
#   make test   install what is missing, build, run the whole test suite (what .ci/run runs)
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
ifeq ($(CI),true)
CMAKE_FLAGS += -DUF_WERROR=ON
endif

.PHONY: all deps build demo test test-asan fuzz-smoke bench clean

all: build

deps:
	@scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

# The seed's Example 1 on the bundled cell (genus 2): Steps 0-6 and the tutorial's Step 7, with
# the genus-0 shrinkwrap; ends with the uv map and the topographic mesh.
demo: build
	$(BUILD)/unwrapflow run workflows/bleb_cell.yaml
	@echo
	@echo "results:  workflows/example_results/bleb_cell/"
	@echo "uv map:   workflows/example_results/bleb_cell/Step4_uv_map/uv_H_color.png"
	@echo "topographic mesh: workflows/example_results/bleb_cell/Step6_topography_mesh/curvature_topographic_mesh_bleb_cell.obj"

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	@$(MAKE) --no-print-directory test-asan fuzz-smoke

# The suite once more under AddressSanitizer + UndefinedBehaviorSanitizer.
test-asan: deps
	@cmake -S . -B $(BUILD)-asan -DCMAKE_BUILD_TYPE=Debug -DUF_SANITIZE=ON -DUF_BENCH=OFF $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD)-asan -j $(JOBS)
	cd $(BUILD)-asan && ctest --output-on-failure -j $(JOBS) -LE nosan

# Each libFuzzer target for a few seconds (60 s in all at most).
fuzz-smoke: deps
	@CC=clang cmake -S . -B $(BUILD)-fuzz -DCMAKE_BUILD_TYPE=Debug -DUF_FUZZ=ON $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD)-fuzz -j $(JOBS) --target fuzz
	@scripts/fuzz-smoke.sh $(BUILD)-fuzz

bench: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DUF_BENCH=ON $(CMAKE_FLAGS) >/dev/null
	@bench/run.sh $(BUILD)

clean:
	rm -rf $(BUILD) $(BUILD)-asan $(BUILD)-fuzz
