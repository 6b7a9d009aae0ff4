# quatnav — `make demo` and `make test` work on a fresh machine with Python 3 and a C compiler.
PYTHON ?= python3
# a test's failure is not hidden by the pipe that shortens its output (| tail -1)
SHELL := /bin/bash
.SHELLFLAGS := -o pipefail -c
CC ?= cc
VENV := .venv
PY := $(VENV)/bin/python
# the build requirements of pyproject.toml, for the editable install and make dist; and
# the tools that make dist runs (python -m build, auditwheel with patchelf)
BUILD_DEPS := "meson-python>=0.15" "meson>=1.1" ninja "numpy>=2.0"
DIST_TOOLS := "build>=1.0" "auditwheel>=6.0" "patchelf>=0.17"
# what make bench compares against besides scipy (the [bench] extra of pyproject.toml)
BENCH_DEPS := "numpy-quaternion>=2022" "quaternionic>=1.0" "rowan>=1.3"

CSTRICT := -std=c99 -Wall -Wextra -Werror -pedantic
CSAN := -g -O1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
BUILD := build/c
CORE_SRC := $(wildcard c/src/attitude/*.c)
CORE_HDR := $(wildcard c/include/quatnav.h c/src/attitude/*.h c/src/simd/*.h)
# the VectorNav protocol (c/src/vn/), which needs nothing else of the core
VN_SRC := $(wildcard c/src/vn/*.c)
VN_DEPS := $(VN_SRC) $(wildcard c/include/quatnav_vn.h c/src/vn/*.h)

# Real VectorNav captures (never copied into the repo); tests skip, saying so, without them.
QUATNAV_VECTORNAV_DATA ?= $(abspath ../shared/data/vectornav)
export QUATNAV_VECTORNAV_DATA
# meson-python's editable install calls meson and ninja from the environment
export PATH := $(abspath $(VENV))/bin:$(PATH)

.PHONY: all venv dist demo docs test test-c test-neon test-windows test-py fuzz fuzz-long fuzz-merge fuzz-coverage lint bench reference clean

all: venv

venv: $(VENV)/.installed

# the development environment: the build tools, then quatnav installed editable (it
# rebuilds itself on import after a change of its C)
$(VENV)/.tools: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q $(BUILD_DEPS) $(DIST_TOOLS)
	touch $@

$(VENV)/.installed: $(VENV)/.tools meson.build
	$(PY) -m pip install -q --no-build-isolation -e '.[test]'
	touch $@

# make dist: the sdist (of the last commit: meson-python takes it from git) and the wheel
# (of the working tree, so that make test tests what is there), by python -m build; the
# wheel repaired by auditwheel to the manylinux tag its symbols allow. (Without make's
# flags: ninja would try make's job slots, whose pipe a plain recipe does not get.)
DIST := build/dist
WHEEL_SOURCES := $(shell git ls-files c python meson.build pyproject.toml README.md 2>/dev/null)
$(DIST)/.built: $(VENV)/.tools $(WHEEL_SOURCES)
	rm -rf $(DIST)
	env -u MAKEFLAGS $(PY) -m build --no-isolation --sdist --wheel --outdir $(DIST)/built .
	$(PY) -m auditwheel repair --wheel-dir $(DIST) $(DIST)/built/*.whl
	mv $(DIST)/built/*.tar.gz $(DIST)/ && rm -rf $(DIST)/built
	touch $@

dist: $(DIST)/.built
	@ls $(DIST)

# The main job on the sample that ships with the project (made by `quatnav simulate`,
# see tests/test_simulate.py), then the worked example of AN002.
SAMPLE := examples/data/sample-vn100-ymr.log
DEMO_OUT := build/demo
demo: venv
	@mkdir -p $(DEMO_OUT)
	$(VENV)/bin/quatnav info $(SAMPLE)
	$(VENV)/bin/quatnav convert $(SAMPLE) -o $(DEMO_OUT)/attitude.csv --to ypr,quat,rate
	$(VENV)/bin/quatnav plot $(SAMPLE) -o $(DEMO_OUT)/attitude.png --rate 50
	$(VENV)/bin/quatnav view $(SAMPLE) -o $(DEMO_OUT)/view.html --rate 50
	@head -4 $(DEMO_OUT)/attitude.csv
	$(PY) examples/an002_demo.py

# The four parts two at a time (their jobs share make's two slots; each part's output is
# printed whole when it ends): the C tests' runs, the fuzzing and the downloads of the test
# environment leave a core idle if run one after another.
test:
	@$(MAKE) --no-print-directory -j2 --output-sync=target test-c fuzz test-py docs

# two jobs at a time, or the slots of the make that called this one
J2 = $(if $(findstring jobserver,$(MAKEFLAGS)),,-j2)

# The C core alone, strict C99, under AddressSanitizer and UndefinedBehaviorSanitizer: the
# core compiled once for each build of the tests (with every vector backend of the build; with
# AVX2 alone, for the same tests where the CPU has AVX-512 too (QN_NO_AVX512); the portable
# loops alone (QN_NO_SIMD); under TSan), each linked into the tests that use it.
CORE_DEPS := $(CORE_SRC) $(CORE_HDR)
$(BUILD)/attitude.o: $(CORE_DEPS)
	@mkdir -p $(BUILD)
	$(CC) $(CSTRICT) $(CSAN) -Ic/include -c c/src/attitude/attitude.c -o $@

$(BUILD)/attitude_avx2.o: $(CORE_DEPS)
	@mkdir -p $(BUILD)
	$(CC) $(CSTRICT) $(CSAN) -DQN_NO_AVX512 -Ic/include -c c/src/attitude/attitude.c -o $@

$(BUILD)/attitude_scalar.o: $(CORE_DEPS)
	@mkdir -p $(BUILD)
	$(CC) $(CSTRICT) $(CSAN) -DQN_NO_SIMD -Ic/include -c c/src/attitude/attitude.c -o $@

$(BUILD)/attitude_tsan.o: $(CORE_DEPS)
	@mkdir -p $(BUILD)
	$(CC) $(CSTRICT) -g -O1 -fsanitize=thread -Ic/include -c c/src/attitude/attitude.c -o $@

# the tests compiled once, linked with each build of the core
ATTITUDE_TEST := c/tests/attitude/test_attitude.c $(wildcard c/tests/*.h c/tests/attitude/*.h)
$(BUILD)/test_attitude_main.o: $(ATTITUDE_TEST) c/include/quatnav.h
	@mkdir -p $(BUILD)
	$(CC) $(CSTRICT) $(CSAN) -Ic/include -c $< -o $@

$(BUILD)/test_attitude: $(BUILD)/test_attitude_main.o $(BUILD)/attitude.o
	$(CC) $(CSAN) $^ -lm -o $@

$(BUILD)/test_attitude_%: $(BUILD)/test_attitude_main.o $(BUILD)/attitude_%.o
	$(CC) $(CSAN) $^ -lm -o $@

# the protocol's tests, also on the portable line scan (QN_NO_SIMD)
VN_TEST := c/tests/vn/test_vn.c $(wildcard c/tests/*.h c/tests/vn/*.h) $(VN_DEPS)
$(BUILD)/test_vn: $(VN_TEST) $(BUILD)/attitude.o
	$(CC) $(CSTRICT) $(CSAN) -Ic/include $< $(VN_SRC) $(BUILD)/attitude.o -lm -o $@

$(BUILD)/test_vn_portable: $(VN_TEST) $(BUILD)/attitude_scalar.o
	$(CC) $(CSTRICT) $(CSAN) -DQN_NO_SIMD -Ic/include $< $(VN_SRC) $(BUILD)/attitude_scalar.o -lm -o $@

# the core on several threads at once, under ASan/UBSan and under TSan (which cannot be
# combined with ASan): the core has no global state, so TSan must find no race
THREADS_TEST := c/tests/threads/test_threads.c c/tests/check.h $(VN_DEPS)
$(BUILD)/test_threads: $(THREADS_TEST) $(BUILD)/attitude.o
	$(CC) $(CSTRICT) $(CSAN) -Ic/include $< $(VN_SRC) $(BUILD)/attitude.o -lm -pthread -o $@

$(BUILD)/test_threads_tsan: $(THREADS_TEST) $(BUILD)/attitude_tsan.o
	$(CC) $(CSTRICT) -g -O1 -fsanitize=thread -Ic/include $< $(VN_SRC) $(BUILD)/attitude_tsan.o \
	    -lm -pthread -o $@

# at -O0: it includes the whole core (to reach its static functions), which the sanitizers
# make 2.5 minutes of a core to compile at -O1 and 1 at -O0; the test itself runs 5 s
$(BUILD)/test_elementary: c/tests/simd/test_elementary.c $(wildcard c/tests/*.h c/tests/*/*.h) $(CORE_SRC) $(CORE_HDR)
	@mkdir -p $(BUILD)
	$(CC) $(CSTRICT) $(CSAN:-O1=-O0) -Ic/include c/tests/simd/test_elementary.c -lm -o $@

# the extension's platform layers (python/quatnav/_ext: threads.c, Win32 or POSIX threads;
# vn_rows.c, the row buffers) in C alone, under ASan/UBSan and TSan
EXT := python/quatnav/_ext
EXT_LAYERS := $(EXT)/threads.c $(EXT)/vn_rows.c
EXT_LAYERS_TEST := c/tests/ext/test_ext_layers.c c/tests/check.h $(EXT_LAYERS) $(EXT)/threads.h \
    $(EXT)/vn_rows.h
$(BUILD)/test_ext_layers: $(EXT_LAYERS_TEST)
	@mkdir -p $(BUILD)
	$(CC) $(CSTRICT) $(CSAN) -I$(EXT) $< $(EXT_LAYERS) -pthread -o $@

$(BUILD)/test_ext_layers_tsan: $(EXT_LAYERS_TEST)
	@mkdir -p $(BUILD)
	$(CC) $(CSTRICT) -g -O1 -fsanitize=thread -I$(EXT) $< $(EXT_LAYERS) -pthread -o $@

# Cross builds of the C tests (strict C99, -O2), each into a folder of its own and run by an
# emulator: NEON (AArch64, static) under qemu-user in $(BUILD)/neon/, Windows (MinGW-w64) under
# Wine in $(BUILD)/windows/. Emulation is slow: the batch functions are compared on
# CROSS_RANDOM random inputs of each kind (still a chunk of every Euler sequence; a million
# natively), and sin, cos and atan2 on CROSS_SWEEP of each round of their sweeps (65536).
AARCH64_CC ?= aarch64-linux-gnu-gcc
QEMU_AARCH64 ?= qemu-aarch64-static
MINGW_CC ?= x86_64-w64-mingw32-gcc
# Debian's wine64 package alone (no wine wrapper) has its loader here
WINE ?= $(firstword $(shell command -v wine wine64 2>/dev/null) /usr/lib/wine/wine64)
CROSS_RANDOM ?= 20000
CROSS_SWEEP ?= 8192
CROSS_TESTS := test_attitude test_elementary test_vn test_ext_layers

# $(call cross_rules,FOLDER,COMPILER,LIBS,SUFFIX): the rules of one cross build (SUFFIX .exe
# for Windows, which MinGW's gcc appends anyway)
define cross_rules
$(BUILD)/$(1)/attitude.o: $(CORE_DEPS)
	@mkdir -p $$(@D)
	$(2) $(CSTRICT) -O2 -Ic/include -c c/src/attitude/attitude.c -o $$@

$(BUILD)/$(1)/test_attitude$(4): $(ATTITUDE_TEST) $(BUILD)/$(1)/attitude.o
	$(2) $(CSTRICT) -O2 -Ic/include $$< $(BUILD)/$(1)/attitude.o -lm -o $$@

$(BUILD)/$(1)/test_vn$(4): $(VN_TEST) $(BUILD)/$(1)/attitude.o
	$(2) $(CSTRICT) -O2 -Ic/include $$< $(VN_SRC) $(BUILD)/$(1)/attitude.o -lm -o $$@

$(BUILD)/$(1)/test_elementary$(4): c/tests/simd/test_elementary.c $(wildcard c/tests/*.h c/tests/*/*.h) $(CORE_DEPS)
	@mkdir -p $$(@D)
	$(2) $(CSTRICT) -O2 -Ic/include $$< -lm -o $$@

$(BUILD)/$(1)/test_ext_layers$(4): $(EXT_LAYERS_TEST)
	@mkdir -p $$(@D)
	$(2) $(CSTRICT) -O2 -I$(EXT) $$< $(EXT_LAYERS) $(3) -o $$@
endef
$(eval $(call cross_rules,neon,$(AARCH64_CC) -static,-pthread,))
$(eval $(call cross_rules,windows,$(MINGW_CC),,.exe))

# $(call run_cross,FOLDER,RUNNER,SUFFIX): the cross-built tests of FOLDER run by RUNNER, each
# test's last line shown (its whole end when it fails), its exit status kept
define run_cross
$(MAKE) --no-print-directory -s $(J2) $(patsubst %,$(BUILD)/$(1)/%$(3),$(CROSS_TESTS)) && \
run() { t=$$1; shift; "$$@" > $(BUILD)/$(1)/$$t.log 2>&1; rc=$$?; \
    if [ $$rc -ne 0 ]; then tail -30 $(BUILD)/$(1)/$$t.log; fi; \
    echo "$(1)/$$t: $$(tail -1 $(BUILD)/$(1)/$$t.log)"; return $$rc; } && \
run test_attitude $(2) $(BUILD)/$(1)/test_attitude$(3) tests/reference/data $(CROSS_RANDOM) && \
run test_elementary $(2) $(BUILD)/$(1)/test_elementary$(3) tests/reference/data $(CROSS_SWEEP) && \
if [ -d "$(QUATNAV_VECTORNAV_DATA)" ]; then \
    run test_vn $(2) $(BUILD)/$(1)/test_vn$(3) "$(QUATNAV_VECTORNAV_DATA)"; \
else echo "QUATNAV_VECTORNAV_DATA=$(QUATNAV_VECTORNAV_DATA) is not a folder: VN-100 capture tests skipped" && \
    run test_vn $(2) $(BUILD)/$(1)/test_vn$(3); fi && \
run test_ext_layers $(2) $(BUILD)/$(1)/test_ext_layers$(3)
endef

# (The "+" of these two recipes gives the make inside run_cross the job slots: make sees
# no $(MAKE) in a recipe that has it only through $(call).)
# NEON where the cross compiler and qemu are installed (Debian packages gcc-aarch64-linux-gnu
# and qemu-user-static); skipped, saying so, otherwise.
test-neon:
	@+if command -v $(AARCH64_CC) >/dev/null 2>&1 && command -v $(QEMU_AARCH64) >/dev/null 2>&1; then \
	    $(call run_cross,neon,$(QEMU_AARCH64)); \
	else echo "test-neon: $(AARCH64_CC) or $(QEMU_AARCH64) not found; the NEON kernels are not run"; fi

# Windows where MinGW-w64 and Wine are installed (Debian packages gcc-mingw-w64-x86-64-win32
# and wine64), in a Wine prefix of its own under $(BUILD) (made by the first test that runs:
# about 15 s and 700 MB); skipped, saying so, otherwise.
WINE_RUN = env WINEPREFIX=$(abspath $(BUILD))/wine WINEDEBUG=-all WINEDLLOVERRIDES='mscoree,mshtml=' $(WINE)
test-windows:
	@+if command -v $(MINGW_CC) >/dev/null 2>&1 && [ -x "$$(command -v $(WINE))" ]; then \
	    $(call run_cross,windows,$(WINE_RUN),.exe); \
	else echo "test-windows: $(MINGW_CC) or $(WINE) not found; the Windows build is not run"; fi

# built two at a time: under the sanitizers the core with its vector kernels takes two
# minutes of a core to compile. The AVX2-only build is one of them; it differs from the
# full build only on a CPU with AVX-512, so it is built and run only there.
HAS_AVX512 := $(shell grep -qw avx512f /proc/cpuinfo 2>/dev/null && echo yes)
C_TESTS := $(addprefix $(BUILD)/,test_attitude test_attitude_scalar \
    test_elementary test_vn test_vn_portable test_threads test_threads_tsan test_ext_layers \
    test_ext_layers_tsan \
    $(if $(HAS_AVX512),test_attitude_avx2))
test-c:
	@$(MAKE) --no-print-directory $(J2) $(C_TESTS)
	@$(MAKE) --no-print-directory test-neon
	@$(MAKE) --no-print-directory test-windows
	$(BUILD)/test_attitude tests/reference/data
	$(BUILD)/test_threads
	$(BUILD)/test_threads_tsan | tail -1
	$(BUILD)/test_ext_layers | tail -1
	$(BUILD)/test_ext_layers_tsan | tail -1
	@$(if $(HAS_AVX512),$(BUILD)/test_attitude_avx2 tests/reference/data | tail -1, \
	    echo "test_attitude_avx2: not built, as this CPU has no AVX-512 (test_attitude ran AVX2)")
	$(BUILD)/test_attitude_scalar tests/reference/data | tail -1
	$(BUILD)/test_elementary tests/reference/data
	@if [ -d "$(QUATNAV_VECTORNAV_DATA)" ]; then $(BUILD)/test_vn "$(QUATNAV_VECTORNAV_DATA)" && \
	$(BUILD)/test_vn_portable "$(QUATNAV_VECTORNAV_DATA)" | tail -1; \
	else echo "QUATNAV_VECTORNAV_DATA=$(QUATNAV_VECTORNAV_DATA) is not a folder: VN-100 capture tests skipped"; \
	$(BUILD)/test_vn && $(BUILD)/test_vn_portable | tail -1; fi

# libFuzzer under ASan+UBSan, one target per file of c/fuzz/ (the stream on raw bytes, on the
# portable line scan (QN_NO_SIMD) too; binary packets and ASCII sentences built valid with
# mutated contents; the other entry points), each FUZZ_SECONDS from its committed corpus
# c/fuzz/corpus/<target>/ (the portable build from fuzz_vn's) and what it grew so far in
# $(BUILD)/fuzz-corpus/; needs clang (Debian package clang), which .ci/run installs.
# make fuzz-long: an hour each; make fuzz-merge: of what the runs grew, the inputs that reach
# coverage the committed corpus does not (libFuzzer -merge=1), into it.
FUZZ_SECONDS ?= 12
CLANG ?= clang
FUZZ_FLAGS = -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Ic/include
FUZZ_TARGETS := fuzz_vn fuzz_vn_portable fuzz_vn_binary fuzz_vn_ascii fuzz_vn_entry
FUZZ_RUN = -max_len=4096 -timeout=10 -artifact_prefix=$(BUILD)/

$(BUILD)/fuzz_vn_portable: c/fuzz/fuzz_vn.c c/fuzz/fuzz_vn_checks.h $(VN_DEPS)
	@mkdir -p $(BUILD)
	$(CLANG) $(FUZZ_FLAGS) -DQN_NO_SIMD $< $(VN_SRC) -o $@

$(BUILD)/fuzz_%: c/fuzz/fuzz_%.c c/fuzz/fuzz_vn_checks.h $(VN_DEPS)
	@mkdir -p $(BUILD)
	$(CLANG) $(FUZZ_FLAGS) $< $(VN_SRC) -o $@

# two targets at a time, one a core
FUZZ_RUNS := $(addprefix fuzz-run-,$(FUZZ_TARGETS))
fuzz:
	@if command -v $(CLANG) >/dev/null 2>&1; then $(MAKE) --no-print-directory $(J2) $(FUZZ_RUNS); \
	else echo "fuzz: $(CLANG) not found (Debian package clang); the fuzzing step is skipped"; fi

fuzz-run-%: $(BUILD)/%
	@mkdir -p $(BUILD)/fuzz-corpus/$*
	@$(BUILD)/$* -max_total_time=$(FUZZ_SECONDS) $(FUZZ_RUN) $(BUILD)/fuzz-corpus/$* \
	    c/fuzz/corpus/$(patsubst %_portable,%,$*) > $(BUILD)/$*.log 2>&1 || \
	    { tail -40 $(BUILD)/$*.log; exit 1; }
	@echo "$*: $$(grep -E 'DONE|^Done' $(BUILD)/$*.log | tr -s ' ' | tr '\n' ' ')"

fuzz-long:
	$(MAKE) fuzz FUZZ_SECONDS=3600

# make fuzz-coverage: the lines and branches of c/src/vn/ that each target's corpus (committed
# and grown) reaches, by clang's source-based coverage (llvm-profdata, llvm-cov: with clang)
FUZZ_COVERAGE := $(filter-out fuzz_vn_portable,$(FUZZ_TARGETS))
$(BUILD)/cov_%: c/fuzz/fuzz_%.c c/fuzz/fuzz_vn_checks.h $(VN_DEPS)
	@mkdir -p $(BUILD)
	$(CLANG) -g -O1 -fsanitize=fuzzer -fprofile-instr-generate -fcoverage-mapping -Ic/include \
	    $< $(VN_SRC) -o $@

fuzz-coverage: $(patsubst fuzz_%,$(BUILD)/cov_%,$(FUZZ_COVERAGE))
	@for t in $(FUZZ_COVERAGE); do \
	    mkdir -p $(BUILD)/fuzz-corpus/$$t && \
	    LLVM_PROFILE_FILE=$(BUILD)/$$t.profraw $(BUILD)/cov_$${t#fuzz_} -runs=0 $(FUZZ_RUN) \
	        c/fuzz/corpus/$$t $(BUILD)/fuzz-corpus/$$t > $(BUILD)/fuzz.log 2>&1 || exit 1; \
	    llvm-profdata merge -sparse $(BUILD)/$$t.profraw -o $(BUILD)/$$t.profdata && \
	    echo "$$t: $$(llvm-cov report $(BUILD)/cov_$${t#fuzz_} -instr-profile=$(BUILD)/$$t.profdata \
	        $(VN_SRC) | tail -1 | awk '{print "regions " $$4 ", lines " $$10 ", branches " $$13}')"; \
	done; \
	llvm-profdata merge -sparse $(patsubst %,$(BUILD)/%.profdata,$(FUZZ_COVERAGE)) -o $(BUILD)/fuzz.profdata && \
	echo "all targets: $$(llvm-cov report $(patsubst fuzz_%,$(BUILD)/cov_%,$(firstword $(FUZZ_COVERAGE))) \
	    $(patsubst fuzz_%,-object $(BUILD)/cov_%,$(wordlist 2,9,$(FUZZ_COVERAGE))) \
	    -instr-profile=$(BUILD)/fuzz.profdata $(VN_SRC) | tail -1 | \
	    awk '{print "regions " $$4 ", lines " $$10 ", branches " $$13}')"

fuzz-merge: $(addprefix $(BUILD)/,$(FUZZ_TARGETS))
	for t in $(filter-out fuzz_vn_portable,$(FUZZ_TARGETS)); do \
	    mkdir -p c/fuzz/corpus/$$t $(BUILD)/fuzz-corpus/$$t && \
	    $(BUILD)/$$t -merge=1 $(FUZZ_RUN) c/fuzz/corpus/$$t $(BUILD)/fuzz-corpus/$$t \
	        > $(BUILD)/fuzz.log 2>&1 || exit 1; \
	    echo "$$t: $$(ls c/fuzz/corpus/$$t | wc -l) inputs"; \
	done

# The Python tests and the docs run against the wheel of make dist, installed with its test
# and docs extras into a virtual environment of its own that has no build tools, not
# against the source tree.
TEST_VENV := build/test-venv
TPY := $(TEST_VENV)/bin/python
$(TEST_VENV)/.installed: $(DIST)/.built pyproject.toml
	@[ -x $(TPY) ] || { $(PYTHON) -m venv $(TEST_VENV) && $(TPY) -m pip install -q --upgrade pip; }
	$(TPY) -m pip install -q --force-reinstall --no-deps $(DIST)/*.whl
	$(TPY) -m pip install -q "$$(ls $(DIST)/*.whl)[test,docs]"
	touch $@

test-py: $(TEST_VENV)/.installed lint
	@cd / && $(abspath $(TPY)) -c "import quatnav; print('testing', quatnav.__file__)"
	$(TPY) -m pytest -q -n auto
	$(TPY) -m pytest -q --doctest-modules --pyargs quatnav

lint: $(TEST_VENV)/.installed
	$(TEST_VENV)/bin/ruff check python tests bench examples docs
	$(TEST_VENV)/bin/ruff format --check python tests bench examples docs

# The documentation site: Sphinx from docs/ (the markdown pages, the numpydoc docstrings of
# the installed wheel, the command line from its parser, examples run during the build) into
# build/docs/html; any warning fails it.
DOCS_OUT := build/docs
docs: $(TEST_VENV)/.installed
	$(TEST_VENV)/bin/sphinx-build -W --keep-going -q -b html -d $(DOCS_OUT)/doctrees docs $(DOCS_OUT)/html
	@echo "docs: $(DOCS_OUT)/html/index.html"

bench: venv
	$(PY) -m pip install -q $(BENCH_DEPS)
	$(PY) bench/bench_core.py
	cd bench && ../$(PY) bench_ops.py && ../$(PY) bench_vn.py && ../$(PY) bench_memory.py

# Regenerate the committed mpmath reference data (not needed to run the tests).
reference: venv
	$(PY) tests/reference/generate.py
	$(PY) tests/reference/generate_so3.py
	$(PY) tests/reference/generate_jacobians.py
	$(PY) tests/reference/generate_align.py
	$(PY) tests/reference/generate_euler_dcm.py
	$(PY) tests/reference/generate_sincos_huge.py

clean:
	rm -rf build $(VENV)
