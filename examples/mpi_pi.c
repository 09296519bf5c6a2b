/* mpi_pi.c - Monte Carlo pi over MPI ranks: the points are items of one TEA stream, each rank
 * draws its share (tn_mpi_share), and the counts add up exactly, so the printed estimate is the
 * same for any number of ranks.
 *   mpirun -n 4 build/examples/mpi_pi [POINTS [SEED]]   (default 4000000 points, seed 1) */
#include <stdio.h>
#include <stdlib.h>

#include "teanoise_mpi.h"

#define CHUNK 65536 /* points per fill */

int main(int argc, char **argv)
{
    static double xy[2 * CHUNK];
    uint64_t points = argc > 1 ? strtoull(argv[1], NULL, 10) : 4000000u, first, count, done;
    uint64_t inside = 0, total = 0;
    uint32_t seed = argc > 2 ? (uint32_t)strtoul(argv[2], NULL, 10) : 1u;
    tn_stream s;
    int rank, size;

    if (MPI_Init(&argc, &argv) != MPI_SUCCESS)
        return 1;
    if (MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN) != MPI_SUCCESS ||
        MPI_Comm_rank(MPI_COMM_WORLD, &rank) != MPI_SUCCESS ||
        MPI_Comm_size(MPI_COMM_WORLD, &size) != MPI_SUCCESS || points == 0) {
        fprintf(stderr, "mpi_pi: bad set-up or no points\n");
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    /* One stream for the whole job (mode b): point i is the doubles 2i and 2i + 1. */
    s.key = tn_device_key(0, seed);
    s.rounds = TN_ROUNDS_STREAM_DEFAULT;
    s.counter = 0;
    tn_mpi_share(points, rank, size, &first, &count);
    for (done = 0; done < count;) {
        size_t n = count - done < CHUNK ? (size_t)(count - done) : CHUNK, i;
        if (tn_fill_double(&s, 2 * (first + done), xy, 2 * n, 1) != TN_OK) {
            fprintf(stderr, "mpi_pi: tn_fill_double failed\n");
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
        for (i = 0; i < n; i++)
            inside += xy[2 * i] * xy[2 * i] + xy[2 * i + 1] * xy[2 * i + 1] < 1.0;
        done += n;
    }
    /* Whole counts add up the same in any order: the estimate does not depend on the ranks. */
    if (MPI_Reduce(&inside, &total, 1, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD) != MPI_SUCCESS) {
        fprintf(stderr, "mpi_pi: MPI_Reduce failed\n");
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    if (rank == 0)
        printf("pi ~ %.10f (%llu of %llu points inside, seed %lu)\n",
               4.0 * (double)total / (double)points, (unsigned long long)total,
               (unsigned long long)points, (unsigned long)seed);
    return MPI_Finalize() == MPI_SUCCESS ? 0 : 1;
}
