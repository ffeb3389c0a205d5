# grecosim build.  `make` builds build/grecosim and build/libgrecosim.a; `make test` runs every
# test; `make run` runs the default job; `make bench` the benchmarks; `make fuzz [FUZZ_S=N]` the fuzzers
# (tests/fuzz/, docs/limits.md; needs clang).
#
# `make install PREFIX=/usr/local DESTDIR=` / `make uninstall` (docs/getting-started.md).
# Knobs:  WITH_PNG, WITH_OSMESA, WITH_OPENEXR, WITH_GLFW, WITH_OPENCL, WITH_EMBREE,
#         WITH_FFTW, WITH_HDF5, WITH_NLOPT, WITH_MPI = yes|no|auto   NODEPS=1 (skip tools/install-deps.sh)
#         SANITIZE=address,undefined (separate build tree build/san-*)   DEVELOPER=1 or CI set: -Werror

CC      ?= gcc
ifeq ($(origin CC),default)
CC      := gcc
endif
PKG_CONFIG ?= pkg-config

ifneq ($(SANITIZE),)
BUILD   ?= build/san-$(subst $(comma),-,$(SANITIZE))
else
BUILD   ?= build
endif
comma   := ,

OPT     ?= -O2
WARN    := -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes
ifneq ($(CI)$(DEVELOPER),)
WARN    += -Werror
endif
CFLAGS  ?= $(OPT) -g
# -fPIC: the same objects make libgrecosim.a and libgrecosim.so
ALL_CFLAGS = -std=c11 -D_XOPEN_SOURCE=700 -pthread -fPIC $(WARN) $(CFLAGS) -Iinclude -I$(BUILD)/gen -MMD -MP
LDLIBS  := -lm -pthread -ldl
# Sanitizer test runs: ASan keeps no alternate signal stack of its own.  A cold OpenCL build runs
# PoCL's LLVM in-process, which gives each compiling thread its own sigaltstack from malloc
# (64 KiB + MINSIGSTKSZ = 79,040 bytes here); ASan would munmap that stack at the thread's end and
# abort with "unable to unmap" (test_compute_cli on an empty kernel cache).
SAN_TEST_ENV :=
ifneq ($(SANITIZE),)
# A cold build also leaves PoCL's and LLVM's own allocations behind: tests/lsan.supp names those
# two libraries, and leaks anywhere else still fail.
SAN_TEST_ENV := ASAN_OPTIONS="use_sigaltstack=0$${ASAN_OPTIONS:+:$$ASAN_OPTIONS}" \
                LSAN_OPTIONS="suppressions=$(CURDIR)/tests/lsan.supp$${LSAN_OPTIONS:+:$$LSAN_OPTIONS}"
endif
ifneq ($(SANITIZE),)
ALL_CFLAGS += -fsanitize=$(SANITIZE) -fno-omit-frame-pointer -fno-sanitize-recover=all
LDFLAGS    += -fsanitize=$(SANITIZE)
endif

# ---- optional libraries (pkg-config), recorded in $(BUILD)/features ----
WITH_PNG ?= auto
ifeq ($(WITH_PNG),auto)
HAVE_PNG := $(shell $(PKG_CONFIG) --exists libpng 2>/dev/null && echo yes || echo no)
else
HAVE_PNG := $(WITH_PNG)
endif
ifeq ($(HAVE_PNG),yes)
ALL_CFLAGS += -DGS_HAVE_PNG=1 $(shell $(PKG_CONFIG) --cflags libpng 2>/dev/null)
LDLIBS     += $(shell $(PKG_CONFIG) --libs libpng 2>/dev/null || echo -lpng)
endif
# OSMesa (reference renderer), OpenEXR (OpenEXRCore's C API), GLFW + GL (preview window)
WITH_OSMESA ?= auto
ifeq ($(WITH_OSMESA),auto)
HAVE_OSMESA := $(shell $(PKG_CONFIG) --exists osmesa 2>/dev/null && echo yes || echo no)
else
HAVE_OSMESA := $(WITH_OSMESA)
endif
ifeq ($(HAVE_OSMESA),yes)
ALL_CFLAGS += -DGS_HAVE_OSMESA=1 $(shell $(PKG_CONFIG) --cflags osmesa 2>/dev/null)
LDLIBS     += $(shell $(PKG_CONFIG) --libs osmesa 2>/dev/null || echo -lOSMesa)
endif
# OpenCL (the PO sum on a device: src/greco/po_cl.c; kernel src/greco/po.cl embedded at build time)
WITH_OPENCL ?= auto
ifeq ($(WITH_OPENCL),auto)
HAVE_OPENCL := $(shell $(PKG_CONFIG) --exists OpenCL 2>/dev/null && echo yes || echo no)
else
HAVE_OPENCL := $(WITH_OPENCL)
endif
ifeq ($(HAVE_OPENCL),yes)
ALL_CFLAGS += -DGS_HAVE_OPENCL=1 $(shell $(PKG_CONFIG) --cflags OpenCL 2>/dev/null)
LDLIBS     += $(shell $(PKG_CONFIG) --libs OpenCL 2>/dev/null || echo -lOpenCL)
endif
WITH_OPENEXR ?= auto
ifeq ($(WITH_OPENEXR),auto)
HAVE_OPENEXR := $(shell $(PKG_CONFIG) --exists OpenEXR 2>/dev/null && echo yes || echo no)
else
HAVE_OPENEXR := $(WITH_OPENEXR)
endif
ifeq ($(HAVE_OPENEXR),yes)
# only the C library OpenEXRCore, not the C++ ones
ALL_CFLAGS += -DGS_HAVE_OPENEXR=1 $(shell $(PKG_CONFIG) --cflags-only-I OpenEXR 2>/dev/null)
LDLIBS     += $(filter -L% -lOpenEXRCore%,$(shell $(PKG_CONFIG) --libs OpenEXR 2>/dev/null))
endif
WITH_GLFW ?= auto
ifeq ($(WITH_GLFW),auto)
HAVE_GLFW := $(shell $(PKG_CONFIG) --exists glfw3 gl 2>/dev/null && echo yes || echo no)
else
HAVE_GLFW := $(WITH_GLFW)
endif
ifeq ($(HAVE_GLFW),yes)
ALL_CFLAGS += -DGS_HAVE_GLFW=1 $(shell $(PKG_CONFIG) --cflags glfw3 gl 2>/dev/null)
LDLIBS     += $(shell $(PKG_CONFIG) --libs glfw3 gl 2>/dev/null || echo -lglfw -lGL)
endif
# ---- Embree 3 (the tracer of the multiple reflections, src/greco/bvh_embree.c) ----
# Debian's libembree-dev ships no pkg-config file: pkg-config embree3 where there is one, else a
# test link against -lembree3.
WITH_EMBREE ?= auto
ifeq ($(WITH_EMBREE),auto)
HAVE_EMBREE := $(shell $(PKG_CONFIG) --exists embree3 2>/dev/null && echo yes || \
    (printf '\043include <embree3/rtcore.h>\nint main(void){return rtcNewDevice(0)==0;}\n' | \
     $(CC) -x c -o /dev/null - -lembree3 >/dev/null 2>&1 && echo yes || echo no))
else
HAVE_EMBREE := $(WITH_EMBREE)
endif
ifeq ($(HAVE_EMBREE),yes)
ALL_CFLAGS += -DGS_HAVE_EMBREE=1 $(shell $(PKG_CONFIG) --cflags embree3 2>/dev/null)
LDLIBS     += $(shell $(PKG_CONFIG) --libs embree3 2>/dev/null || echo -lembree3)
endif
# ---- end Embree ----
# ---- FFTW 3 (ISAR and range profiles), HDF5 (signature databases), NLopt (optimiser methods) ----
WITH_FFTW ?= auto
ifeq ($(WITH_FFTW),auto)
HAVE_FFTW := $(shell $(PKG_CONFIG) --exists fftw3 2>/dev/null && echo yes || echo no)
else
HAVE_FFTW := $(WITH_FFTW)
endif
ifeq ($(HAVE_FFTW),yes)
ALL_CFLAGS += -DGS_HAVE_FFTW=1 $(shell $(PKG_CONFIG) --cflags fftw3 2>/dev/null)
LDLIBS     += $(shell $(PKG_CONFIG) --libs fftw3 2>/dev/null || echo -lfftw3)
endif
WITH_HDF5 ?= auto
ifeq ($(WITH_HDF5),auto)
HAVE_HDF5 := $(shell $(PKG_CONFIG) --exists hdf5 2>/dev/null && echo yes || echo no)
else
HAVE_HDF5 := $(WITH_HDF5)
endif
ifeq ($(HAVE_HDF5),yes)
ALL_CFLAGS += -DGS_HAVE_HDF5=1 $(shell $(PKG_CONFIG) --cflags hdf5 2>/dev/null)
LDLIBS     += $(shell $(PKG_CONFIG) --libs hdf5 2>/dev/null || echo -lhdf5)
endif
WITH_NLOPT ?= auto
ifeq ($(WITH_NLOPT),auto)
HAVE_NLOPT := $(shell $(PKG_CONFIG) --exists nlopt 2>/dev/null && echo yes || echo no)
else
HAVE_NLOPT := $(WITH_NLOPT)
endif
ifeq ($(HAVE_NLOPT),yes)
ALL_CFLAGS += -DGS_HAVE_NLOPT=1 $(shell $(PKG_CONFIG) --cflags nlopt 2>/dev/null)
LDLIBS     += $(shell $(PKG_CONFIG) --libs nlopt 2>/dev/null || echo -lnlopt)
endif
# ---- Open MPI (sweeps across ranks: src/run/mpi.c, the one file that uses MPI) ----
# Sanitizer builds leave it out unless WITH_MPI=yes: with Open MPI's libraries loaded (even with
# MPI never started) AddressSanitizer fails to unmap a thread's signal stack when PoCL's threads
# end (test_compute_cli), so those builds would fail for a reason not in grecosim.
WITH_MPI ?= auto
ifeq ($(WITH_MPI)$(if $(SANITIZE),san),autosan)
HAVE_MPI := no
else ifeq ($(WITH_MPI),auto)
HAVE_MPI := $(shell $(PKG_CONFIG) --exists ompi-c 2>/dev/null && echo yes || echo no)
else
HAVE_MPI := $(WITH_MPI)
endif
ifeq ($(HAVE_MPI),yes)
ALL_CFLAGS += -DGS_HAVE_MPI=1 $(shell $(PKG_CONFIG) --cflags ompi-c 2>/dev/null || mpicc --showme:compile)
LDLIBS     += $(shell $(PKG_CONFIG) --libs ompi-c 2>/dev/null || mpicc --showme:link)
endif
# ---- end Open MPI ----
FEATURES := png=$(HAVE_PNG) osmesa=$(HAVE_OSMESA) openexr=$(HAVE_OPENEXR) glfw=$(HAVE_GLFW) opencl=$(HAVE_OPENCL) embree=$(HAVE_EMBREE) fftw=$(HAVE_FFTW) hdf5=$(HAVE_HDF5) nlopt=$(HAVE_NLOPT) mpi=$(HAVE_MPI)

LIB_SRC  := $(sort $(wildcard src/geom/*.c src/io/*.c src/render/*.c src/greco/*.c src/run/*.c src/antenna/*.c src/radar/*.c src/optim/*.c src/util/*.c hw/func/*.c hw/sim/*.c hw/*.c))
ifneq ($(HAVE_MPI),yes)
LIB_SRC  := $(filter-out src/run/mpi.c,$(LIB_SRC))
endif
CLI_SRC  := $(sort $(wildcard src/cli/*.c))
TEST_SRC := $(sort $(wildcard tests/test_*.c))
BENCH_SRC:= $(sort $(wildcard tools/bench*.c))
TEST_COMMON := tests/testutil.c

LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
CLI_OBJ  := $(CLI_SRC:%.c=$(BUILD)/obj/%.o)
TESTS    := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
# docs/library.md's example programs, built against the headers as installed (a copy under
# $(BUILD)/include, nothing else of the source tree) and run by tests/test_commands_agree.c
EXAMPLE_SRC := $(sort $(wildcard docs/examples/*.c))
EXAMPLES := $(EXAMPLE_SRC:docs/examples/%.c=$(BUILD)/examples/%)
HEADERS  := $(wildcard include/grecosim/*.h)
BENCHES  := $(BENCH_SRC:tools/%.c=$(BUILD)/%)
LIB      := $(BUILD)/libgrecosim.a
CLI      := $(BUILD)/grecosim
# the shared library: soname libgrecosim.so.$(SOVERSION), the public API only (a version script
# of the symbols include/grecosim/ names, tools/gen-symbols.sh)
VERSION  := 0.1.0
SOVERSION:= 0
SONAME   := libgrecosim.so.$(SOVERSION)
SHLIB    := $(BUILD)/libgrecosim.so.$(VERSION)
MANDIR_B := $(BUILD)/man
MAN_STAMP:= $(MANDIR_B)/.stamp
COMPLETION := $(BUILD)/grecosim.bash
MACHINES := $(sort $(wildcard hw/machines/*.ini))
# the sample models (README, share/grecosim/models), made at build time by tools/make_wing.c
MODELS   := $(addprefix $(BUILD)/models/,wing.igs wing.stl wing.obj wing.mat)
PYTHON   ?= python3

.PHONY: all test run bench validate precision clean deps tests print-libs install uninstall
all: $(CLI) $(LIB) $(SHLIB) $(MAN_STAMP) $(COMPLETION) $(MODELS) $(BUILD)/features

deps:
ifeq ($(NODEPS),)
	@sh tools/install-deps.sh
endif

# Re-run the make with the freshly installed packages visible to pkg-config.
test: deps
	@$(MAKE) --no-print-directory NODEPS=1 all tests
	@$(SAN_TEST_ENV) sh tests/run.sh $(BUILD)

tests: $(TESTS) $(BUILD)/tests/test_layers $(BUILD)/tests/test_install $(BUILD)/tests/test_readme $(BUILD)/tests/test_python $(EXAMPLES)

# make install into a temporary DESTDIR, then the installed tree used with the source tree out of
# reach (tests/install.sh); a shell script, run by tests/run.sh with the test programs
$(BUILD)/tests/test_install: tests/install.sh
	@mkdir -p $(dir $@)
	sed -e 's|@SRC@|$(CURDIR)|' -e 's|@SANITIZE@|$(SANITIZE)|' $< > $@
	chmod +x $@
# the Python module against the command (tests/python.sh, tests/python_test.py)
$(BUILD)/tests/test_python: tests/python.sh tests/python_test.py
	@mkdir -p $(dir $@)
	sed -e 's|@SRC@|$(CURDIR)|' -e 's|@SANITIZE@|$(SANITIZE)|' $< > $@
	chmod +x $@
# every build/grecosim command of README.md, run (tests/readme.sh)
$(BUILD)/tests/test_readme: tests/readme.sh
	@mkdir -p $(dir $@)
	sed -e 's|@SRC@|$(CURDIR)|' $< > $@
	chmod +x $@

# The layer check (tools/check-layers.sh: nm over $(BUILD)/obj), run by tests/run.sh with the
# test programs; it reads the objects of the library and the CLI, so it comes after them.
$(BUILD)/tests/test_layers: tools/check-layers.sh $(LIB) $(CLI)
	@mkdir -p $(dir $@)
	cp $< $@
	chmod +x $@

run: deps
	@$(MAKE) --no-print-directory NODEPS=1 all
	@mkdir -p $(BUILD)/run
	$(CLI) rcs --target almond --freq 9.92e9 --theta 90 --phi 0:180:1 --pol VV,HH \
	    --out $(BUILD)/run/almond.csv --plot $(BUILD)/run/almond.svg

bench: deps
	@$(MAKE) --no-print-directory NODEPS=1 all $(BENCHES)
	@for b in $(BENCHES); do $$b || exit 1; done
	@# the numpy peer of bench_facets, where a python3 with numpy is found
	@for p in python3 /usr/bin/python3; do if $$p -c 'import numpy' 2>/dev/null; then \
	    $$p tools/bench_facets_numpy.py || exit 1; break; fi; done

validate: deps
	@$(MAKE) --no-print-directory NODEPS=1 $(BUILD)/validate
	$(BUILD)/validate

$(BUILD)/validate: tools/validate.c tests/physics.h $(LIB)
	$(CC) $(ALL_CFLAGS) -Itests $(LDFLAGS) -o $@ $< $(LIB) $(LDLIBS)

precision: deps
	@$(MAKE) --no-print-directory NODEPS=1 $(BUILD)/precision
	$(BUILD)/precision

$(BUILD)/precision: tools/precision.c tests/physics.h $(LIB)
	$(CC) $(ALL_CFLAGS) -Itests $(LDFLAGS) -o $@ $< $(LIB) $(LDLIBS)

$(BUILD)/features: FORCE
	@mkdir -p $(BUILD)
	@echo '$(FEATURES)' | cmp -s - $@ || echo '$(FEATURES)' > $@
# The compiler flags as last used: a change (a merge that adds -fPIC or an include folder) rebuilds
# every object, so no object built with other flags is linked in.
$(BUILD)/cflags: FORCE
	@mkdir -p $(BUILD)
	@echo '$(CC) $(ALL_CFLAGS)' | cmp -s - $@ || echo '$(CC) $(ALL_CFLAGS)' > $@
FORCE:

$(LIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	@rm -f $@
	ar qcs $@ $^

$(CLI): $(CLI_OBJ) $(LIB)
	$(CC) $(LDFLAGS) -o $@ $(CLI_OBJ) $(LIB) $(LDLIBS)

# ---- shared library, manual pages, bash completion, install ----
$(BUILD)/gen/po_cl_src.h: src/greco/po.cl tools/embed.sh
	@mkdir -p $(dir $@)
	sh tools/embed.sh $< gs_po_cl_src > $@.tmp && mv $@.tmp $@
$(BUILD)/obj/src/greco/po_cl.o: $(BUILD)/gen/po_cl_src.h
# the source tree, for data lookup from a build-tree program (src/util/datadir.c)
$(BUILD)/obj/src/util/datadir.o: ALL_CFLAGS += -DGS_SOURCE_DIR="\"$(CURDIR)\""

$(BUILD)/make_wing: tools/make_wing.c $(LIB)
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(LIB) $(LDLIBS)
$(BUILD)/models/.stamp: $(BUILD)/make_wing
	@mkdir -p $(dir $@)
	$(BUILD)/make_wing $(BUILD)/models
	@touch $@
$(MODELS): $(BUILD)/models/.stamp

$(BUILD)/libgrecosim.map: $(LIB_OBJ) $(HEADERS) tools/gen-symbols.sh
	sh tools/gen-symbols.sh $(LIB_OBJ) > $@.tmp && mv $@.tmp $@

$(SHLIB): $(LIB_OBJ) $(BUILD)/libgrecosim.map
	$(CC) -shared $(LDFLAGS) -Wl,-soname,$(SONAME) -Wl,--version-script=$(BUILD)/libgrecosim.map -o $@ $(LIB_OBJ) $(LDLIBS)
	ln -sf libgrecosim.so.$(VERSION) $(BUILD)/$(SONAME)
	ln -sf $(SONAME) $(BUILD)/libgrecosim.so

$(MAN_STAMP): $(CLI) tools/gen-man.sh
	rm -rf $(MANDIR_B)
	sh tools/gen-man.sh $(CLI) $(MANDIR_B)
	@touch $@

$(COMPLETION): $(CLI) tools/gen-completion.sh
	sh tools/gen-completion.sh $(CLI) $(MACHINES:hw/machines/%.ini=%) > $@.tmp && mv $@.tmp $@

# pkg-config: the optional libraries found, as private requirements (Requires.private where they
# have a .pc file, Libs.private otherwise)
PC_REQ := $(if $(filter yes,$(HAVE_PNG)),libpng) $(if $(filter yes,$(HAVE_OSMESA)),osmesa) \
          $(if $(filter yes,$(HAVE_OPENCL)),OpenCL) $(if $(filter yes,$(HAVE_GLFW)),glfw3 gl) \
          $(if $(filter yes,$(HAVE_FFTW)),fftw3) $(if $(filter yes,$(HAVE_HDF5)),hdf5) $(if $(filter yes,$(HAVE_NLOPT)),nlopt)
PC_LIBS_PRIVATE := -lm -pthread -ldl $(if $(filter yes,$(HAVE_OPENEXR)),$(filter -L% -lOpenEXRCore%,$(shell $(PKG_CONFIG) --libs OpenEXR 2>/dev/null))) \
          $(if $(filter yes,$(HAVE_EMBREE)),$(shell $(PKG_CONFIG) --libs embree3 2>/dev/null || echo -lembree3))
PREFIX  ?= /usr/local
DESTDIR ?=
D       := $(DESTDIR)$(PREFIX)
PY_SITE  = $(shell $(PYTHON) -c 'import sys; print("lib/python%d.%d/site-packages" % sys.version_info[:2])' 2>/dev/null)

$(BUILD)/grecosim.pc: FORCE
	@mkdir -p $(BUILD)
	@printf '%s\n' 'prefix=$(PREFIX)' 'exec_prefix=$${prefix}' 'libdir=$${prefix}/lib' 'includedir=$${prefix}/include' '' \
	    'Name: grecosim' 'Description: radar cross section by the GRECO method on a model of a 1990s graphics accelerator' \
	    'Version: $(VERSION)' 'Cflags: -I$${includedir}' 'Libs: -L$${libdir} -lgrecosim' \
	    'Requires.private: $(strip $(PC_REQ))' 'Libs.private: $(strip $(PC_LIBS_PRIVATE))' > $@.tmp
	@cmp -s $@.tmp $@ && rm -f $@.tmp || mv $@.tmp $@

install: all $(BUILD)/grecosim.pc
	install -d $(D)/bin $(D)/lib/pkgconfig $(D)/include/grecosim $(D)/share/grecosim/machines \
	    $(D)/share/grecosim/kernels $(D)/share/man/man1 $(D)/share/bash-completion/completions
	install -m 755 $(CLI) $(D)/bin/grecosim
	install -m 644 $(LIB) $(D)/lib/libgrecosim.a
	install -m 755 $(SHLIB) $(D)/lib/libgrecosim.so.$(VERSION)
	ln -sf libgrecosim.so.$(VERSION) $(D)/lib/$(SONAME)
	ln -sf $(SONAME) $(D)/lib/libgrecosim.so
	install -m 644 $(HEADERS) $(D)/include/grecosim/
	install -m 644 $(BUILD)/grecosim.pc $(D)/lib/pkgconfig/grecosim.pc
	install -m 644 $(MACHINES) hw/machines/calibration.txt $(D)/share/grecosim/machines/
	install -m 644 src/greco/po.cl $(D)/share/grecosim/kernels/
	install -d $(D)/share/grecosim/models
	install -m 644 $(MODELS) $(D)/share/grecosim/models/
	install -m 644 $(MANDIR_B)/*.1 $(D)/share/man/man1/
	install -m 644 $(COMPLETION) $(D)/share/bash-completion/completions/grecosim
	@if [ -n "$(PY_SITE)" ]; then \
	    echo "install -d $(D)/$(PY_SITE)/grecosim"; install -d $(D)/$(PY_SITE)/grecosim && \
	    install -m 644 src/python/grecosim/*.py $(D)/$(PY_SITE)/grecosim/; \
	else echo "install: no $(PYTHON) found: the Python module (src/python/grecosim) is not installed"; fi

uninstall:
	rm -f $(D)/bin/grecosim $(D)/lib/libgrecosim.a $(D)/lib/libgrecosim.so.$(VERSION) $(D)/lib/$(SONAME) \
	    $(D)/lib/libgrecosim.so $(D)/lib/pkgconfig/grecosim.pc $(D)/share/bash-completion/completions/grecosim \
	    $(D)/share/man/man1/grecosim.1 $(D)/share/man/man1/grecosim-*.1
	rm -rf $(D)/include/grecosim $(D)/share/grecosim
	@if [ -n "$(PY_SITE)" ]; then rm -rf $(D)/$(PY_SITE)/grecosim; fi
# ---- end install ----

$(BUILD)/tests/%: tests/%.c $(BUILD)/obj/tests/testutil.o $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Itests $(LDFLAGS) -o $@ $< $(BUILD)/obj/tests/testutil.o $(LIB) $(LDLIBS)

# ---- fuzzing (tests/fuzz/, docs/limits.md): optional, needs clang with libFuzzer ----
# `make fuzz` builds build/fuzz/fuzz_NAME (libFuzzer + ASan/UBSan, the library built by clang
# in build/fuzz) and runs each for FUZZ_S seconds on build/fuzz/corpus/NAME, seeded by the
# project's writers (test_fuzz_replay --seeds) and the crash files under tests/data/fuzz/NAME.
# make test replays the same seeds and crash files with gcc (test_fuzz_replay).
FUZZ_CC  ?= clang
FUZZ_S   ?= 60
FUZZ_DIR := build/fuzz
FUZZ_SRC := $(sort $(wildcard tests/fuzz/fuzz_*.c))
FUZZ_BIN := $(FUZZ_SRC:tests/fuzz/%.c=$(FUZZ_DIR)/%)
.PHONY: fuzz fuzz-build
fuzz-build:
	@command -v $(FUZZ_CC) >/dev/null || { echo "make fuzz: needs $(FUZZ_CC) (libFuzzer)"; exit 1; }
	@$(MAKE) --no-print-directory NODEPS=1 BUILD=$(FUZZ_DIR) CC=$(FUZZ_CC) DEVELOPER= CI= \
	    SANITIZE=fuzzer-no-link,address,undefined $(FUZZ_DIR)/libgrecosim.a
	@$(MAKE) --no-print-directory NODEPS=1 $(BUILD)/tests/test_fuzz_replay
	@$(MAKE) --no-print-directory NODEPS=1 BUILD=$(FUZZ_DIR) CC=$(FUZZ_CC) DEVELOPER= CI= \
	    SANITIZE=address,undefined $(FUZZ_BIN)
$(FUZZ_DIR)/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz.h $(FUZZ_DIR)/libgrecosim.a
	$(CC) $(ALL_CFLAGS) -DGS_LIBFUZZER -fsanitize=fuzzer -o $@ $< $(FUZZ_DIR)/libgrecosim.a $(LDLIBS)
fuzz: fuzz-build
	@rm -rf $(FUZZ_DIR)/seeds && $(BUILD)/tests/test_fuzz_replay --seeds $(FUZZ_DIR)/seeds
	@for f in $(FUZZ_BIN); do n=$${f##*/fuzz_}; mkdir -p $(FUZZ_DIR)/corpus/$$n $(FUZZ_DIR)/crash/$$n; \
	    echo "== fuzz $$n: $(FUZZ_S) s"; \
	    $$f -max_total_time=$(FUZZ_S) -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
	        -artifact_prefix=$(FUZZ_DIR)/crash/$$n/ $(FUZZ_DIR)/corpus/$$n $(FUZZ_DIR)/seeds/$$n \
	        $$(ls -d tests/data/fuzz/$$n 2>/dev/null) 2>$(FUZZ_DIR)/$$n.log; rc=$$?; \
	    grep -E "^#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss|cov:" $(FUZZ_DIR)/$$n.log | tail -3; \
	    [ $$rc -eq 0 ] || { echo "fuzz $$n: failed (exit $$rc), see $(FUZZ_DIR)/$$n.log and $(FUZZ_DIR)/crash/$$n"; exit 1; }; \
	done

# test_oom fails the library's allocations one by one: every malloc, calloc, realloc and free of
# the statically linked library goes through its counters.
$(BUILD)/tests/test_oom: LDFLAGS += -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free

# The libraries a program linking build/libgrecosim.a needs (docs/library.md).
print-libs:
	@echo $(LDLIBS)

$(BUILD)/include/.stamp: $(HEADERS)
	@mkdir -p $(BUILD)/include/grecosim
	cp $(HEADERS) $(BUILD)/include/grecosim/
	@touch $@

$(BUILD)/examples/%: docs/examples/%.c $(BUILD)/include/.stamp $(LIB)
	@mkdir -p $(dir $@)
	$(CC) -std=c11 -pthread $(WARN) $(CFLAGS) -I$(BUILD)/include $(LDFLAGS) -o $@ $< $(LIB) $(LDLIBS)

$(BUILD)/bench%: tools/bench%.c $(LIB)
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(LIB) $(LDLIBS)

$(BUILD)/obj/%.o: %.c $(BUILD)/features $(BUILD)/cflags
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -c -o $@ $<

clean:
	rm -rf build

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)
