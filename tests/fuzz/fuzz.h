/*
 * Fuzz harnesses (tests/fuzz/fuzz_*.c), one per parser or loader.  Each defines
 *   static int fuzz_NAME(const uint8_t *data, size_t size)
 * which feeds the bytes to the loader and releases what it made; the loader must return a status
 * (never crash, hang, leak or trip a sanitizer).  Built two ways:
 *   - `make fuzz`: each file alone with clang -fsanitize=fuzzer,address,undefined (GS_LIBFUZZER
 *     defines LLVMFuzzerTestOneInput), run for FUZZ_S seconds on a seed corpus;
 *   - tests/test_fuzz_replay.c (gcc, and under SANITIZE=address,undefined in CI) includes every
 *     harness and replays the seeds, deterministic mutations of them and every crash file kept
 *     under tests/data/fuzz/NAME/.
 * Loaders that read a path get the bytes through a per-process temporary file.
 */
#ifndef GS_FUZZ_H
#define GS_FUZZ_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#if defined(__GNUC__)
#define GS_FUZZ_UNUSED __attribute__((unused))
#else
#define GS_FUZZ_UNUSED
#endif

/* The bytes as a file named .../fuzz-PID.EXT (in /dev/shm where there is one); the path, in a
 * static buffer per extension slot, or NULL if it cannot be written. */
static GS_FUZZ_UNUSED const char *fuzz_file(const uint8_t *data, size_t size, const char *ext)
{
    static char path[512];
    const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    FILE *f;
    snprintf(path, sizeof path, "%s/gs-fuzz-%ld%s", dir, (long)getpid(), ext);
    if (!(f = fopen(path, "wb")))
        return NULL;
    if (size && fwrite(data, 1, size, f) != size) {
        fclose(f);
        remove(path);
        return NULL;
    }
    if (fclose(f) != 0) {
        remove(path);
        return NULL;
    }
    return path;
}

/* The bytes as a NUL-terminated string (cut at the first NUL, at most cap - 1 bytes). */
static GS_FUZZ_UNUSED char *fuzz_string(const uint8_t *data, size_t size, size_t cap)
{
    size_t n = size < cap - 1 ? size : cap - 1;
    char *s = malloc(n + 1);
    if (!s)
        return NULL;
    memcpy(s, data, n);
    s[n] = 0;
    return s;
}

#ifdef GS_LIBFUZZER
#define GS_FUZZ_ENTRY(fn)                                                                                    \
    int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);                                            \
    int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return fn(data, size); }
#else
#define GS_FUZZ_ENTRY(fn)
#endif

#endif
