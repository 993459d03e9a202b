# galm's two entry points (see README.md):
#   make demo   install what is missing, build, mesh the samples into out/ with a report
#   make test   install what is missing, build, run every test through ctest
BUILD ?= build
JOBS ?= 2
GALM = $(BUILD)/apps/galm

.PHONY: all deps configure build test demo clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

demo: build
	@mkdir -p out
	$(GALM) mesh samples/bracket.step -o out/bracket.msh --report out/bracket.report.json
	$(GALM) mesh samples/bracket.step -o out/bracket.vtu -q
	$(GALM) check out/bracket.msh
	$(GALM) mesh samples/bracket.step --attrib samples/bracket.yaml --elements hybrid -o out/bracket_hybrid.cgns -q
	$(GALM) mesh samples/washer.step --size 2 -o out/washer.msh -q
	$(GALM) thicken out/washer.msh --model samples/washer.step --through 4 -o out/washer4.msh --report out/washer4.report.json

clean:
	rm -rf $(BUILD) out
