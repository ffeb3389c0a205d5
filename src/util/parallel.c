/* Parallel runs on threads: gs_run_parallel (common.h). */
#include "grecosim/common.h"

#include <pthread.h>
#include <stddef.h>

void gs_run_parallel(int n, void *(*fn)(void *), void *items, size_t item_size)
{
    pthread_t tid[GS_PAR_MAX];
    int started[GS_PAR_MAX], k, nt = n < GS_PAR_MAX ? n : GS_PAR_MAX;
    char *base = items;
    for (k = 1; k < nt; k++)
        started[k] = pthread_create(&tid[k], NULL, fn, base + (size_t)k * item_size) == 0;
    if (n > 0)
        fn(base);
    for (k = nt; k < n; k++) /* beyond GS_PAR_MAX: here, one after another */
        fn(base + (size_t)k * item_size);
    for (k = 1; k < nt; k++) {
        if (started[k])
            pthread_join(tid[k], NULL);
        else
            fn(base + (size_t)k * item_size);
    }
}
