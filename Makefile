# Quick start (fresh Debian 12, from the repository root):
#   make demo   installs what is missing, builds, runs the headless demo, prints a summary
#   make test   installs what is missing, builds, runs catkin_lint, every gtest and rostest
# Both build in the git-ignored catkin workspace .ws/ inside this repository.
SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
# Debian's ROS needs Debian's python3, not a pyenv or venv interpreter found earlier on PATH.
export PATH := /usr/bin:/bin:$(PATH)
export ROS_HOME ?= $(CURDIR)/.ws/ros_home

WS      := $(CURDIR)/.ws
# More demo.launch arguments, e.g. make demo DEMO_ARGS="rviz:=true"
DEMO_ARGS ?=
JOBS    ?= 2
CATKIN  := catkin_make -C $(WS) -j$(JOBS) -DCMAKE_BUILD_TYPE=Release \
           -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3
SETUP   := source $(WS)/devel/setup.bash
# The tests bring their own masters (rostest, test/ros/two_hosts.sh) and name their hosts: a
# ROS_HOSTNAME, ROS_IP or ROS_MASTER_URI of the caller's shell profile must not reach them
# (ROS_HOSTNAME wins over ROS_IP, and one that does not resolve here fails every rostest).
TEST_ENV := env -u ROS_HOSTNAME -u ROS_IP -u ROS_MASTER_URI

.PHONY: all deps build demo test test-sanitize sanitize-configure fuzz lint bench bench-rosbags clean

all: build

deps:
	@sh scripts/setup_debian.sh

# The package in the workspace: a folder of links to the repository's entries, not a link to the
# repository (which holds the workspace: rosrun's find would loop), refreshed on each build.
.PHONY: $(WS)/src/fuzzy_visual_servo
$(WS)/src/fuzzy_visual_servo:
	@sh scripts/link_workspace_source.sh $(WS)

build: deps $(WS)/src/fuzzy_visual_servo
	@echo "building in $(WS) (log: $(WS)/build.log)"
	@$(CATKIN) > $(WS)/build.log 2>&1 || { grep -E -A5 'error|Error' $(WS)/build.log | head -60; exit 1; }
	@# catkin caches the test environment at the first configure, before devel/lib/python3 exists:
	@# without a second configure, tests that import this package's messages in Python fail.
	@grep -q 'PYTHONPATH=.*$(WS)/devel/lib/python3/dist-packages' $(WS)/build/catkin_generated/setup_cached.sh || \
	  $(CATKIN) --force-cmake >> $(WS)/build.log 2>&1

# roslaunch exits 0 whatever its required supervisor did, so the verdict comes from the summary.
demo: build
	@rm -f $(WS)/demo_summary.txt
	@echo "running launch/demo.launch headless (log: $(WS)/demo.log)"
	@$(SETUP) && roslaunch fuzzy_visual_servo demo.launch summary_file:=$(WS)/demo_summary.txt $(DEMO_ARGS) \
	  > $(WS)/demo.log 2>&1 || true
	@test -s $(WS)/demo_summary.txt || { tail -40 $(WS)/demo.log; echo "demo: no summary, see $(WS)/demo.log"; exit 1; }
	@cat $(WS)/demo_summary.txt
	@grep -qx 'all arrived: yes' $(WS)/demo_summary.txt

lint: deps $(WS)/src/fuzzy_visual_servo
	@/usr/bin/python3 scripts/check_debian_packages.py
	@/usr/bin/python3 scripts/check_doc_links.py
	@catkin_lint -W2 --strict $(WS)/src/fuzzy_visual_servo && echo "catkin_lint: no problems"

test: build lint
	@rm -rf $(WS)/build/test_results
	@$(TEST_ENV) $(CATKIN) run_tests -j1 > $(WS)/run_tests.log 2>&1 || { tail -50 $(WS)/run_tests.log; exit 1; }
	@/usr/bin/python3 scripts/summarize_test_results.py $(WS)/build/test_results
	@catkin_test_results $(WS)/build/test_results > $(WS)/test_results.txt || \
	  { cat $(WS)/test_results.txt; echo "tests failed; full output in $(WS)/run_tests.log"; exit 1; }

bench: build
	@$(SETUP) && for b in $(WS)/devel/lib/fuzzy_visual_servo/bench_*; do \
	  echo "== $$(basename $$b)"; $$b --benchmark_repetitions=5 --benchmark_report_aggregates_only=true; done

# The bag-read comparison of the README: bench_retrain's readers and rosbag floors, then Python's
# rosbags package (pip, into a venv of its own, for this benchmark only) on the same recording.
ROSBAGS_VENV := $(WS)/venv-rosbags
ROSBAGS_BAG  := $(WS)/bench_retrain_recording.bag
bench-rosbags: build
	@$(ROSBAGS_VENV)/bin/python -c "import rosbags" 2>/dev/null || { /usr/bin/python3 -m venv $(ROSBAGS_VENV) || \
	  { echo "bench-rosbags: python3 -m venv failed; apt-get install python3-venv"; exit 1; }; \
	  $(ROSBAGS_VENV)/bin/pip install --quiet rosbags; }
	@rm -f $(ROSBAGS_BAG)
	@$(SETUP) && $(WS)/devel/lib/fuzzy_visual_servo/bench_retrain --write_bag=$(ROSBAGS_BAG)
	@$(SETUP) && $(WS)/devel/lib/fuzzy_visual_servo/bench_retrain --benchmark_filter='read|rosbag' \
	  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	@$(ROSBAGS_VENV)/bin/python scripts/bench_rosbags_read.py $(ROSBAGS_BAG)
	@rm -f $(ROSBAGS_BAG)

# --- make test-sanitize and make fuzz: one clang workspace with ASan + UBSan ---------------
# .ws-sanitize builds the package with clang-14 at -O1 under -fsanitize=address,undefined (any
# report is fatal), and the libFuzzer targets of fuzz/ beside it (-DFVS_FUZZ=ON, which also
# compiles the core and ROS libraries with -fsanitize=fuzzer-no-link for coverage): both targets
# share one build. docs/sanitizers_and_fuzzing.md explains what runs and the numbers.
WS_SAN      := $(CURDIR)/.ws-sanitize
SAN_REPORTS := $(WS_SAN)/sanitizer_reports
LLVM_BIN    := /usr/lib/llvm-14/bin
SAN_FLAGS   := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
CATKIN_SAN  := catkin_make -C $(WS_SAN) -j$(JOBS) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
               -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
               -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DCMAKE_CXX_FLAGS="$(SAN_FLAGS)" \
               -DCMAKE_EXE_LINKER_FLAGS="$(SAN_FLAGS)" -DCMAKE_SHARED_LINKER_FLAGS="$(SAN_FLAGS)" \
               -DFVS_FUZZ=ON -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3
# Gtests not rebuilt under the sanitizers (test-sanitize runs every other gtest, i.e. not the
# rostests): two that run no tool and no core code of their own, and test_experiments, whose
# tool runs the servo loop that test_baselines, test_free_camera and test_sim run under the
# sanitizers too, and which alone took 137 s of the sanitized run (CI budget,
# docs/sanitizers_and_fuzzing.md).
SAN_SKIP    := test_parameter_defaults test_exact_stamp_pairing test_experiments
# Cases not run under the sanitizers, for the same reason: test_benchmark's LatePlantTraining
# trains networks by servo trials (238 of the 349 s test_benchmark took sanitized), code that
# its other cases and the servo tests above run sanitized; the gcc run (make test) runs them.
SAN_GTEST_FILTER := -LatePlantTraining.*
SAN_OPTIONS := ASAN_SYMBOLIZER_PATH=$(LLVM_BIN)/llvm-symbolizer \
  LSAN_OPTIONS=suppressions=$(CURDIR)/test/sanitize/lsan.supp:print_suppressions=0
SAN_ENV     := ROS_HOME=$(WS_SAN)/ros_home $(SAN_OPTIONS) GTEST_FILTER='$(SAN_GTEST_FILTER)' \
  ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:log_path=$(SAN_REPORTS)/report:log_exe_name=1 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:log_path=$(SAN_REPORTS)/report:log_exe_name=1

.PHONY: $(WS_SAN)/src/fuzzy_visual_servo
$(WS_SAN)/src/fuzzy_visual_servo:
	@sh scripts/link_workspace_source.sh $(WS_SAN)

sanitize-configure: deps $(WS_SAN)/src/fuzzy_visual_servo
	@echo "configuring the clang sanitizer workspace $(WS_SAN) (log: $(WS_SAN)/build.log)"
	@$(CATKIN_SAN) cmake_check_build_system > $(WS_SAN)/build.log 2>&1 || { tail -40 $(WS_SAN)/build.log; exit 1; }

# Every sanitizer report goes to a file in $(SAN_REPORTS), also those of the tools the tests
# run (whose exit status a test may expect to be non-zero anyway); any report fails the run, and
# so does any failed test (catkin_test_results).
test-sanitize: sanitize-configure
	@$(MAKE) --no-print-directory -C $(WS_SAN)/build help | sed -n 's/^\.\.\. run_tests_fuzzy_visual_servo_gtest_//p' | \
	  grep -vxF $(foreach t,$(SAN_SKIP),-e $(t)) | sort > $(WS_SAN)/tests.txt
	@test -s $(WS_SAN)/tests.txt || { echo "test-sanitize: no gtests found"; exit 1; }
	@echo "building $$(wc -l < $(WS_SAN)/tests.txt) gtests and the tools they run with $(SAN_FLAGS)"
	@$(CATKIN_SAN) $$(cat $(WS_SAN)/tests.txt) >> $(WS_SAN)/build.log 2>&1 || \
	  { grep -E -A5 'error|Error' $(WS_SAN)/build.log | head -60; exit 1; }
	@rm -rf $(WS_SAN)/build/test_results $(SAN_REPORTS) && mkdir -p $(SAN_REPORTS) $(WS_SAN)/ros_home
	@echo "running them (log: $(WS_SAN)/run_tests.log)"
	@$(TEST_ENV) $(SAN_ENV) $(MAKE) -C $(WS_SAN)/build -j$(JOBS) $$(sed 's/^/run_tests_fuzzy_visual_servo_gtest_/' $(WS_SAN)/tests.txt) \
	  > $(WS_SAN)/run_tests.log 2>&1 || { tail -50 $(WS_SAN)/run_tests.log; exit 1; }
	@/usr/bin/python3 scripts/summarize_test_results.py $(WS_SAN)/build/test_results || true
	@if [ -n "$$(ls -A $(SAN_REPORTS))" ]; then for r in $(SAN_REPORTS)/*; do echo "== $$r"; head -60 "$$r"; done; \
	  echo "test-sanitize: sanitizer reports above (all in $(SAN_REPORTS))"; exit 1; fi
	@catkin_test_results $(WS_SAN)/build/test_results > $(WS_SAN)/test_results.txt || \
	  { cat $(WS_SAN)/test_results.txt; echo "tests failed; full output in $(WS_SAN)/run_tests.log"; exit 1; }
	@echo "test-sanitize: no sanitizer reports"

# make fuzz [FUZZ_SECONDS=N] [FUZZ_TARGETS="bag ..."]: each libFuzzer target of fuzz/ for N
# seconds, $(JOBS) at a time, from its corpus in $(FUZZ_DIR)/corpus (kept between runs) and the
# seeds made afresh from the shipped files; fails on any crash, sanitizer report, leak, timeout
# (-timeout) or out-of-memory, whose reproducer is left in $(FUZZ_DIR)/artifacts/<target>/.
FUZZ_SECONDS ?= 30
FUZZ_TARGETS ?= rule_table fmfnn trajectory_library bag quad_detector scenario
FUZZ_DIR     := $(WS_SAN)/fuzz
FUZZ_BIN     := $(WS_SAN)/devel/lib/fuzzy_visual_servo
FUZZ_FLAGS   := -timeout=25 -rss_limit_mb=2048 -print_final_stats=1 $(FUZZ_EXTRA)
# TMPDIR: where fuzz_bag writes its inputs; a crash leaves them behind, so each run clears it.
FUZZ_ENV     := $(SAN_OPTIONS) ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1 ROS_HOME=$(WS_SAN)/ros_home \
                TMPDIR=$(FUZZ_DIR)/tmp
YAML_SEEDS   := config/*.yaml config/rules/*.yaml test/data/retrain_playback/*.yaml fuzz/seeds/yaml/*.yaml
FUZZ_DICT_rule_table := fuzz/yaml.dict
FUZZ_DICT_fmfnn := fuzz/yaml.dict
FUZZ_DICT_trajectory_library := fuzz/yaml.dict
FUZZ_DICT_bag := fuzz/bag.dict
FUZZ_DICT_scenario := fuzz/yaml.dict

fuzz: sanitize-configure
	@echo "building the fuzz targets (log: $(WS_SAN)/build.log)"
	@$(CATKIN_SAN) $(addprefix fuzz_,$(FUZZ_TARGETS)) fuzz_make_seeds >> $(WS_SAN)/build.log 2>&1 || \
	  { grep -E -A5 'error|Error' $(WS_SAN)/build.log | head -60; exit 1; }
	@rm -rf $(FUZZ_DIR)/seeds $(FUZZ_DIR)/logs $(FUZZ_DIR)/artifacts $(FUZZ_DIR)/tmp && \
	  mkdir -p $(FUZZ_DIR)/logs $(FUZZ_DIR)/tmp $(WS_SAN)/ros_home
	@for t in $(FUZZ_TARGETS); do mkdir -p $(FUZZ_DIR)/seeds/$$t $(FUZZ_DIR)/corpus/$$t $(FUZZ_DIR)/artifacts/$$t; done
	@for t in $(filter rule_table fmfnn trajectory_library scenario,$(FUZZ_TARGETS)); do \
	  for f in $(YAML_SEEDS) test/ros/scenario_*.yaml; do cp $$f $(FUZZ_DIR)/seeds/$$t/$$(echo $$f | tr / _); done; done
	@if [ -d $(FUZZ_DIR)/seeds/bag ]; then cp test/data/*.bag $(FUZZ_DIR)/seeds/bag/; fi
	@mkdir -p $(FUZZ_DIR)/seeds/bag $(FUZZ_DIR)/seeds/quad_detector && $(FUZZ_ENV) $(FUZZ_BIN)/fuzz_make_seeds \
	  --images $(FUZZ_DIR)/seeds/quad_detector --bags $(FUZZ_DIR)/seeds/bag --trajectories config/rules/trajectories.yaml
	@cp fuzz/seeds/quad_detector/* $(FUZZ_DIR)/seeds/quad_detector/
	@echo "fuzzing $(FUZZ_TARGETS) for $(FUZZ_SECONDS) s each, $(JOBS) at a time (logs: $(FUZZ_DIR)/logs)"
	@$(MAKE) --no-print-directory -k -j$(JOBS) $(addprefix fuzz-run-,$(FUZZ_TARGETS)) || true
	@/usr/bin/python3 fuzz/summarize_runs.py $(FUZZ_DIR) $(FUZZ_TARGETS)

# One target's run; its exit status is kept in logs/<target>.status for the summary.
fuzz-run-%:
	@rc=0; $(FUZZ_ENV) $(FUZZ_BIN)/fuzz_$* $(FUZZ_FLAGS) -max_total_time=$(FUZZ_SECONDS) \
	  -artifact_prefix=$(FUZZ_DIR)/artifacts/$*/ $(if $(FUZZ_DICT_$*),-dict=$(FUZZ_DICT_$*)) \
	  $(FUZZ_DIR)/corpus/$* $(FUZZ_DIR)/seeds/$* > $(FUZZ_DIR)/logs/$*.log 2>&1 || rc=$$?; \
	  echo $$rc > $(FUZZ_DIR)/logs/$*.status

clean:
	rm -rf $(WS) $(WS_SAN)
