/* mpi_pi.c - Monte Carlo pi over MPI ranks: the points are items of one TEA stream, each rank
 * draws its share (tn_mpi_share), and the counts add up exactly, so the printed estimate is the
 * same for any number of ranks.
 *   mpirun -n 4 build/examples/mpi_pi [POINTS [SEED]]   (default 4000000 points, seed 1) */
#include <stdio.h>
#include <stdlib.h>

#include "teanoise_mpi.h"

#define CHUNK 65536 /* points per fill */

/* Decimal digits only, at most max, into *v: 0 or -1. strtoull alone would take "-5" as
 * 2^64 - 5 points (a run without end) and "x" as 0. */
static int parse_u64(const char *t, uint64_t max, uint64_t *v)
{
    uint64_t x = 0;
    if (!*t)
        return -1;
    for (; *t; t++) {
        unsigned d = (unsigned)(*t - '0');
        if (d > 9 || x > (max - d) / 10)
            return -1;
        x = 10 * x + d;
    }
    *v = x;
    return 0;
}

int main(int argc, char **argv)
{
    static double xy[2 * CHUNK];
    uint64_t points = 4000000u, seed64 = 1u, first, count, done;
    uint64_t inside = 0, total = 0;
    uint32_t seed;
    tn_stream s;
    int rank, size, bad;

    if (MPI_Init(&argc, &argv) != MPI_SUCCESS)
        return 1;
    if (MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN) != MPI_SUCCESS ||
        MPI_Comm_rank(MPI_COMM_WORLD, &rank) != MPI_SUCCESS ||
        MPI_Comm_size(MPI_COMM_WORLD, &size) != MPI_SUCCESS) {
        fprintf(stderr, "mpi_pi: bad set-up\n");
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    /* Every rank reads the same arguments alike, so all refuse them together: one line from
     * rank 0, exit 2 everywhere. Point i takes doubles 2i and 2i + 1 of a stream of 2^64. */
    bad = argc > 3 || (argc > 1 && (parse_u64(argv[1], (uint64_t)1 << 63, &points) != 0 ||
                                    points == 0)) ||
          (argc > 2 && parse_u64(argv[2], UINT32_MAX, &seed64) != 0);
    if (bad) {
        if (rank == 0)
            fprintf(stderr, "mpi_pi: usage: mpirun [-n R] mpi_pi [POINTS [SEED]] (POINTS 1 to "
                            "2^63, SEED 0 to 2^32 - 1)\n");
        MPI_Finalize();
        return 2;
    }
    seed = (uint32_t)seed64;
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
