/* teanoise_mpi.h - teanoise in a user's own MPI program: each rank's key and each rank's share
 * of one stream, header-only (nothing to link beyond libteanoise and MPI).
 *
 *   tn_key key;
 *   uint64_t first, count;
 *   tn_mpi_rank_key(MPI_COMM_WORLD, seed, &key);        // mode (a): a stream per rank
 *   tn_mpi_share(n, rank, size, &first, &count);        // mode (b): one stream, split
 *
 * Mode (a): rank r's key is tn_device_key(r, seed), the key `teagen raw --key derived
 * --device r --seed S` uses, so a rank's numbers depend on its rank and the seed only: not on
 * the host it lands on, nor on the rank count. Mode (b): items [first, first + count) of n,
 * contiguous, in rank order; the first n % size ranks get one more than the others (a rank may
 * get none when n < size). Values i of a stream depend on i alone, so results assembled in item
 * order are the same for any number of ranks (examples/mpi_pi.c; teagen-mpi writes one file
 * this way). */
#ifndef TEANOISE_MPI_H
#define TEANOISE_MPI_H

#include <mpi.h>
#include <stdint.h>

#include "teanoise.h"

/* Items [*first, *first + *count) of total for rank `rank` of `size` (size >= 1, 0 <= rank <
 * size; otherwise both are 0). */
static inline void tn_mpi_share(uint64_t total, int rank, int size, uint64_t *first,
                                uint64_t *count)
{
    uint64_t r, s, base, extra;
    if (size < 1 || rank < 0 || rank >= size) {
        *first = 0;
        *count = 0;
        return;
    }
    r = (uint64_t)rank;
    s = (uint64_t)size;
    base = total / s;
    extra = total % s;
    *first = r * base + (r < extra ? r : extra);
    *count = base + (r < extra ? 1u : 0u);
}

/* This rank's key in comm: tn_device_key(rank, seed). Returns MPI_SUCCESS, or MPI_Comm_rank's
 * error code (the key is then left unchanged). */
static inline int tn_mpi_rank_key(MPI_Comm comm, uint32_t seed, tn_key *key)
{
    int rank = 0, err = MPI_Comm_rank(comm, &rank);
    if (err != MPI_SUCCESS)
        return err;
    *key = tn_device_key((uint32_t)rank, seed);
    return MPI_SUCCESS;
}

#endif
