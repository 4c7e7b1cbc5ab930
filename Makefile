# The two commands of the README, and a few helpers. Each installs missing Debian packages
# (scripts/install_deps.sh, a no-op when all is there) and builds the workspace when needed.
.PHONY: demo test deps build format benchmarks clean

ARGS ?=

demo: deps
	@scripts/build.sh
	@scripts/demo.sh $(ARGS)

test: deps
	@scripts/build.sh
	@scripts/test.sh

deps:
	@scripts/install_deps.sh

build: deps
	@scripts/build.sh

format:
	@scripts/check_format.sh --fix

benchmarks: deps
	@scripts/build.sh
	@scripts/benchmarks.sh $(ARGS)

clean:
	rm -rf catkin_ws/build catkin_ws/devel catkin_ws/install
