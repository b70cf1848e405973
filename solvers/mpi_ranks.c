/* mpi_ranks.c - the MPI job's processes (mpi_ranks.h): Open MPI through its C
 * API, or a job of one process when built without it (RD_HAVE_MPI unset). */
#define _POSIX_C_SOURCE 200809L
#include "solvers/mpi_ranks.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

#ifdef RD_HAVE_MPI
#include <mpi.h>

static bool joined;
static int my_rank, my_size = 1;

/* Whether a launcher (Open MPI's mpirun, PMIx or PMI-2 as srun uses) started
 * this process: then MPI_Init joins its job instead of starting a singleton
 * runtime for a plain command. */
static bool launched(void)
{
    const char *off = getenv("RD_MPI");
    if (off && strcmp(off, "0") == 0)
        return false;
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_RANK");
}

bool rd_ranks_built(void)
{
    return true;
}

int rd_ranks_init(void)
{
    if (joined || !launched())
        return RD_OK;
    int done = 0;
    MPI_Initialized(&done);
    if (!done && MPI_Init(NULL, NULL) != MPI_SUCCESS)
        return RD_EIO;
    MPI_Comm_rank(MPI_COMM_WORLD, &my_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &my_size);
    joined = true;
    return RD_OK;
}

void rd_ranks_finalize(void)
{
    if (!joined)
        return;
    joined = false;
    my_rank = 0;
    my_size = 1;
    MPI_Finalize();
}

void rd_ranks_forget(void)
{
    joined = false;
    my_rank = 0;
    my_size = 1;
}

int rd_ranks_rank(void)
{
    return my_rank;
}

int rd_ranks_size(void)
{
    return my_size;
}

int rd_ranks_send(int dest, int tag, const void *buf, size_t len)
{
    if (!joined)
        return RD_EIO;
    if (dest < 0 || dest >= my_size || tag < 0 || len > INT_MAX)
        return RD_EINVAL;
    int rc = MPI_Send(buf, (int)len, MPI_BYTE, dest, tag, MPI_COMM_WORLD);
    return rc == MPI_SUCCESS ? RD_OK : RD_EIO;
}

bool rd_ranks_poll(int *src, int *tag, size_t *len)
{
    if (!joined)
        return false;
    int flag = 0, n = 0;
    MPI_Status st;
    if (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st) != MPI_SUCCESS || !flag)
        return false;
    MPI_Get_count(&st, MPI_BYTE, &n);
    *src = st.MPI_SOURCE;
    *tag = st.MPI_TAG;
    *len = n > 0 ? (size_t)n : 0;
    return true;
}

int rd_ranks_recv(int src, int tag, void *buf, size_t len)
{
    if (!joined)
        return RD_EIO;
    if (len > INT_MAX)
        return RD_EINVAL;
    MPI_Status st;
    int n = 0;
    char dummy;
    if (MPI_Recv(len ? buf : &dummy, (int)len, MPI_BYTE, src, tag, MPI_COMM_WORLD, &st) !=
        MPI_SUCCESS)
        return RD_EIO;
    MPI_Get_count(&st, MPI_BYTE, &n);
    return (size_t)n == len ? RD_OK : RD_EINVAL;
}

void rd_ranks_abort(int code)
{
    if (joined)
        MPI_Abort(MPI_COMM_WORLD, code);
}

#else /* a job of one process */

bool rd_ranks_built(void)
{
    return false;
}

/* Launched as one of several processes of a job that this build cannot
 * join: each would run the whole netlist and write the same files. */
int rd_ranks_init(void)
{
    static const char *const sizes[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", NULL};
    const char *off = getenv("RD_MPI");
    for (size_t i = 0; sizes[i] && !(off && strcmp(off, "0") == 0); i++) {
        const char *v = getenv(sizes[i]);
        if (v && atoi(v) > 1)
            return RD_EUNSUP;
    }
    return RD_OK;
}

void rd_ranks_finalize(void)
{
}

void rd_ranks_forget(void)
{
}

int rd_ranks_rank(void)
{
    return 0;
}

int rd_ranks_size(void)
{
    return 1;
}

int rd_ranks_send(int dest, int tag, const void *buf, size_t len)
{
    (void)dest;
    (void)tag;
    (void)buf;
    (void)len;
    return RD_EIO;
}

bool rd_ranks_poll(int *src, int *tag, size_t *len)
{
    (void)src;
    (void)tag;
    (void)len;
    return false;
}

int rd_ranks_recv(int src, int tag, void *buf, size_t len)
{
    (void)src;
    (void)tag;
    (void)buf;
    (void)len;
    return RD_EIO;
}

void rd_ranks_abort(int code)
{
    (void)code;
}

#endif
