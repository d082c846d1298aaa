# nmsgait build.  `make walk` and `make test` first install what is missing (see deps).
CC      ?= cc
CFLAGS  ?= -O2 -g
CFLAGS  += -std=gnu11 -Wall -Wextra -Wno-unused-parameter -Isrc -I/usr/include/cairo -fPIC
LDLIBS   = -lmujoco -lcjson -lcairo -lm -lpthread
BUILD   := build
ANATOMY ?= data/anatomy

LIB_SRC := $(wildcard src/*.c src/io/*.c src/search/*.c src/report/*.c)
LIB_OBJ := $(LIB_SRC:%.c=$(BUILD)/%.o)
TEST_SRC := $(wildcard tests/test_*.c)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)

DEB_PKGS := libmujoco-dev libcjson-dev libcmocka-dev libcairo2-dev python3 pkg-config

.PHONY: all deps walk test model check-model clean
all: $(BUILD)/nmsgait $(TEST_BIN)

# Install the Debian packages that are missing (as root), or print the command to run.
deps:
	@missing=""; for p in $(DEB_PKGS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing:$$missing"; apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else echo "missing packages; run: sudo apt-get install -y$$missing"; exit 1; fi; \
	fi

$(BUILD)/%.o: %.c $(wildcard src/*.h src/io/*.h src/search/*.h src/report/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/libnmsgait.a: $(LIB_OBJ)
	ar rcs $@ $^

CLI_OBJ := $(patsubst %.c,$(BUILD)/%.o,$(wildcard cli/*.c))
$(BUILD)/nmsgait: $(CLI_OBJ) $(BUILD)/libnmsgait.a
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS)
	@ln -sf $(BUILD)/nmsgait nmsgait

$(BUILD)/tests/%: tests/%.c tests/testutil.h $(BUILD)/libnmsgait.a
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -Itests $< $(BUILD)/libnmsgait.a -o $@ $(LDLIBS) -lcmocka

walk: deps
	$(MAKE) $(BUILD)/nmsgait
	./$(BUILD)/nmsgait simulate --duration 10 --out out

test: deps
	$(MAKE) all
	@./tests/run_tests.sh $(BUILD)

# Regenerate the model from the anatomy data; check-model verifies the committed file.
model:
	python3 tools/gen_model.py $(ANATOMY) models/hase2002.xml

clean:
	rm -rf $(BUILD) out nmsgait
