# The two commands of the README, plus the set-up they both run first.
.PHONY: setup demo test bench clean

setup:
	bash scripts/setup.sh

demo:
	bash scripts/run_demo.sh

test:
	bash scripts/run_tests.sh

bench:
	bash scripts/run_bench.sh

clean:
	rm -rf build results
