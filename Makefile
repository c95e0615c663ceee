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

.PHONY: all deps build demo test lint bench clean

all: build

deps:
	@sh scripts/setup_debian.sh

$(WS)/src/fuzzy_visual_servo:
	@mkdir -p $(WS)/src
	@ln -sfn ../.. $(WS)/src/fuzzy_visual_servo

build: deps $(WS)/src/fuzzy_visual_servo
	@echo "building in $(WS) (log: $(WS)/build.log)"
	@$(CATKIN) > $(WS)/build.log 2>&1 || { grep -E -A5 'error|Error' $(WS)/build.log | head -60; exit 1; }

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
	@catkin_lint -W2 --strict $(WS)/src/fuzzy_visual_servo && echo "catkin_lint: no problems"

test: build lint
	@rm -rf $(WS)/build/test_results
	@$(CATKIN) run_tests -j1 > $(WS)/run_tests.log 2>&1 || { tail -50 $(WS)/run_tests.log; exit 1; }
	@/usr/bin/python3 scripts/summarize_test_results.py $(WS)/build/test_results
	@catkin_test_results $(WS)/build/test_results > $(WS)/test_results.txt || \
	  { cat $(WS)/test_results.txt; echo "tests failed; full output in $(WS)/run_tests.log"; exit 1; }

bench: build
	@$(SETUP) && for b in $(WS)/devel/lib/fuzzy_visual_servo/bench_*; do \
	  echo "== $$(basename $$b)"; $$b --benchmark_repetitions=5 --benchmark_report_aggregates_only=true; done

clean:
	rm -rf $(WS)
