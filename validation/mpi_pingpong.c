/* The raw bandwidth and latency of one MPI send-receive between two ranks
 * (docs/distributed.md, "Projection"): message sizes 1 KB to 4 MB, both ranks
 * sending and receiving at once, as sscc's halo and load rounds do.
 *
 *   mpicc -O2 validation/mpi_pingpong.c -o pingpong
 *   mpirun --allow-run-as-root --mca mpi_yield_when_idle 1 -n 2 ./pingpong
 */
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv) {
    MPI_Init(&argc, &argv);
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    for (int size = 1024; size <= 4 * 1024 * 1024; size *= 4) {
        char *out = malloc(size), *in = malloc(size);
        for (int k = 0; k < size; k++) out[k] = (char)k;
        int rounds = 2000000 / (size / 1024 + 10) + 20, other = 1 - rank;
        MPI_Barrier(MPI_COMM_WORLD);
        double t = MPI_Wtime();
        for (int k = 0; k < rounds; k++)
            MPI_Sendrecv(out, size, MPI_BYTE, other, 0, in, size, MPI_BYTE, other, 0,
                         MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        t = MPI_Wtime() - t;
        if (rank == 0)
            printf("%8d B: %7.1f us per send-receive, %5.2f GB/s each way\n", size,
                   1e6 * t / rounds, (double)size * rounds / t / 1e9);
        free(out);
        free(in);
    }
    MPI_Finalize();
    return 0;
}
