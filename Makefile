# nmsgait build.  `make walk` and `make test` first install what is missing (see deps).
CC      ?= cc
CFLAGS  ?= -O2 -g
override CFLAGS += -std=gnu11 -Wall -Wextra -Wno-unused-parameter -Isrc -I/usr/include/cairo -fPIC $(EXTRA_CFLAGS)
LDLIBS   = -lmujoco -lcjson -lcairo -lm -lpthread
BUILD   := build
ANATOMY ?= data/anatomy

LIB_SRC := $(wildcard src/*.c src/io/*.c src/search/*.c src/report/*.c)
LIB_OBJ := $(LIB_SRC:%.c=$(BUILD)/%.o)
TEST_SRC := $(wildcard tests/test_*.c)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)

DEB_PKGS := libmujoco-dev libcjson-dev libcmocka-dev libcairo2-dev python3 pkg-config

.PHONY: all deps deps-test walk acquire test model check-model clean
all: $(BUILD)/nmsgait $(TEST_BIN)

# Install the Debian packages that are missing (as root), or print the command to run.
deps:
	@missing=""; for p in $(DEB_PKGS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing:$$missing"; apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else echo "missing packages; run: sudo apt-get install -y$$missing"; exit 1; fi; \
	fi

$(BUILD)/%.o: %.c $(wildcard src/*.h src/io/*.h src/search/*.h src/report/*.h cli/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/libnmsgait.a: $(LIB_OBJ)
	ar rcs $@ $^

CLI_OBJ := $(patsubst %.c,$(BUILD)/%.o,$(wildcard cli/*.c))
$(BUILD)/nmsgait: $(CLI_OBJ) $(BUILD)/libnmsgait.a
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS)
	@ln -sf $(BUILD)/nmsgait nmsgait

$(BUILD)/tests/%: tests/%.c $(wildcard tests/*.h) $(BUILD)/libnmsgait.a
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -Itests $< $(BUILD)/libnmsgait.a -o $@ $(LDLIBS) -lcmocka

walk: deps
	$(MAKE) $(BUILD)/nmsgait
	./$(BUILD)/nmsgait simulate --duration 10 --report --out out

# The acquisition of walking from scratch (tools/acquire.sh; resumable).
acquire: deps
	$(MAKE) all
	./tools/acquire.sh

# The browser test of the 3-D playback needs Chromium, and the MPI equality test OpenMPI (each
# is skipped, and says so, without them).
TEST_PKGS := chromium libopenmpi-dev openmpi-bin
deps-test: deps
	@missing=""; for p in $(TEST_PKGS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then echo "installing:$$missing"; DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else echo "missing packages (the browser test will be skipped); run: sudo apt-get install -y$$missing"; fi; fi

test: deps-test
	$(MAKE) all
	$(MAKE) mpi
	@./tests/run_tests.sh $(BUILD)

# Regenerate the model from the anatomy data; check-model verifies the committed file.
# The variant with the limits' tissue damping (docs/model.md, "Limit damping") carries its
# relaxation time in each joint's user[8] (5 ms: the shipped file; another time goes to another
# file, python3 tools/gen_model.py --limit-tau S data/anatomy OUT.xml).
LIMIT_TAU := 0.005
model:
	python3 tools/gen_model.py $(ANATOMY) models/hase2002.xml
	python3 tools/gen_model.py --limit-tau $(LIMIT_TAU) $(ANATOMY) models/hase2002-limit-damping.xml

check-model:
	python3 tools/gen_model.py $(ANATOMY) $(BUILD)/hase2002.check.xml
	cmp $(BUILD)/hase2002.check.xml models/hase2002.xml && echo "models/hase2002.xml is up to date"
	python3 tools/gen_model.py --limit-tau $(LIMIT_TAU) $(ANATOMY) $(BUILD)/hase2002-limit-damping.check.xml
	cmp $(BUILD)/hase2002-limit-damping.check.xml models/hase2002-limit-damping.xml && \
	  echo "models/hase2002-limit-damping.xml is up to date"

clean:
	rm -rf $(BUILD) out nmsgait

# ---- reliability: sanitizers and fuzzing (clang, libFuzzer) -------------------------------
ASAN_BUILD := build-asan
FUZZ_SECONDS ?= 60
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer.
SAN_PKGS := clang libclang-rt-14-dev
deps-san: deps
	@missing=""; for p in $(SAN_PKGS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else echo "missing packages; run: sudo apt-get install -y$$missing"; exit 1; fi; fi
test-asan: deps-san
	$(MAKE) BUILD=$(ASAN_BUILD) CC=clang CFLAGS="-O1 -g" EXTRA_CFLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" all
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 NMSGAIT_BIN=$(ASAN_BUILD)/nmsgait ./tests/run_tests.sh $(ASAN_BUILD)

FUZZ_TARGETS := params push checkpoint
FUZZ_LIB_SRC := $(filter-out src/bench.c,$(LIB_SRC))
fuzz: deps-san
	@mkdir -p $(BUILD)/fuzz
	@for t in $(FUZZ_TARGETS); do \
	  clang -std=gnu11 -O1 -g -fsanitize=fuzzer,address,undefined -Isrc -I/usr/include/cairo tests/fuzz/fuzz_$$t.c $(FUZZ_LIB_SRC) -o $(BUILD)/fuzz/fuzz_$$t $(LDLIBS) || exit 1; \
	  mkdir -p $(BUILD)/fuzz/corpus_$$t; \
	  echo "fuzzing $$t for $(FUZZ_SECONDS) s"; \
	  $(BUILD)/fuzz/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1 -artifact_prefix=$(BUILD)/fuzz/ \
	    $(BUILD)/fuzz/corpus_$$t tests/fuzz/corpus/$$t > $(BUILD)/fuzz/$$t.log 2>&1 || { tail -30 $(BUILD)/fuzz/$$t.log; exit 1; }; \
	  tail -3 $(BUILD)/fuzz/$$t.log; \
	done
.PHONY: test-asan fuzz deps-san

# ---- tools --------------------------------------------------------------------------------
$(BUILD)/reference_init: tools/reference_init.c $(BUILD)/libnmsgait.a
	$(CC) $(CFLAGS) $< $(BUILD)/libnmsgait.a -o $@ $(LDLIBS)
all: $(BUILD)/reference_init

# Optional MPI build (docs/search.md): build/nmsgait-mpi, for `mpirun -np N build/nmsgait-mpi
# optimize ...`.  Installs libopenmpi-dev and openmpi-bin when missing; `make test` never needs it.
MPICC   ?= mpicc
MPI_OBJ := $(LIB_SRC:%.c=$(BUILD)/mpi/%.o) $(patsubst %.c,$(BUILD)/mpi/%.o,$(wildcard cli/*.c))
.PHONY: mpi
mpi: DEB_PKGS += libopenmpi-dev openmpi-bin
mpi: deps
	@if command -v $(MPICC) >/dev/null 2>&1; then $(MAKE) $(BUILD)/nmsgait-mpi; \
	else echo "mpi: $(MPICC) not found; build/nmsgait-mpi not built (needs libopenmpi-dev openmpi-bin)"; fi

$(BUILD)/mpi/%.o: %.c $(wildcard src/*.h src/io/*.h src/search/*.h src/report/*.h)
	@mkdir -p $(dir $@)
	$(MPICC) $(CFLAGS) -DNMS_MPI -c $< -o $@

$(BUILD)/nmsgait-mpi: $(MPI_OBJ)
	$(MPICC) $(CFLAGS) $^ -o $@ $(LDLIBS)
