/* Internal to src/run: the chunking the ranks share (ranks.c), used by mpi.c. */
#ifndef GS_RANKS_INT_H
#define GS_RANKS_INT_H
#include <stddef.h>
/* Aspects per chunk of the round robin over nranks ranks for n aspects: about 8 chunks per rank
 * (balance), at most max_rows rows per chunk (message size), at least 1. */
size_t gs_ranks_chunk(size_t n, int nranks, size_t rows_per_aspect, size_t max_rows);
#endif
