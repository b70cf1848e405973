/* mpi_ranks.h - the processes of an MPI job (Open MPI, `mpirun -n N` or a
 * scheduler's `srun`), behind a small message interface so that no other
 * layer includes <mpi.h> (docs/studies.md, tools/check_layers.sh rule 5).
 *
 * Built without MPI (-DRD_MPI=OFF, or Open MPI not found) the same calls
 * describe a job of one process: rank 0 of size 1, nothing to send.
 * Built with MPI, rd_ranks_init joins the job only when a launcher started
 * the process (it set OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_RANK), so a
 * plain `rotordyn run` never starts the MPI runtime; RD_MPI=0 in the
 * environment keeps a launched process out of MPI as well.
 *
 * Messages are byte strings with a small integer tag. Waiting is the
 * caller's: rd_ranks_poll never blocks, so a rank that waits for work can
 * sleep between polls instead of spinning in MPI_Recv (which busy-polls in
 * Open MPI and would take the core of the point it waits for).
 * Not thread-safe: call from the main thread only (MPI_THREAD_SINGLE). */
#ifndef RD_MPI_RANKS_H
#define RD_MPI_RANKS_H

#include <stdbool.h>
#include <stddef.h>

/* rd_ranks_built - true when this binary was built with MPI. */
bool rd_ranks_built(void);

/* rd_ranks_init - join the MPI job when launched by one (see above); a second
 * call is a no-op. RD_OK (also when not launched: a job of one), RD_EIO when
 * MPI_Init failed, or RD_EUNSUP in a build without MPI launched as one of
 * several processes (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_SIZE above 1). */
int rd_ranks_init(void);

/* rd_ranks_finalize - leave the MPI job (MPI_Finalize); no-op when not joined.
 * Every rank must call it before exiting normally. */
void rd_ranks_finalize(void);

/* rd_ranks_forget - in a process forked from a rank: not in the job (rank 0
 * of size 1 from now on, MPI never called again, no MPI_Finalize), so that
 * a point that itself runs points does so on its own machine. */
void rd_ranks_forget(void);

/* rd_ranks_rank - this process's rank, 0 when not in a job. */
int rd_ranks_rank(void);

/* rd_ranks_size - number of processes of the job, 1 when not in a job. */
int rd_ranks_size(void);

/* rd_ranks_send - send the len bytes at buf to rank dest with tag (>= 0).
 * Returns once buf may be reused. RD_OK, RD_EINVAL (bad rank, tag or len
 * above INT_MAX) or RD_EIO (MPI error; also when not in a job). */
int rd_ranks_send(int dest, int tag, const void *buf, size_t len);

/* rd_ranks_poll - whether a message from any rank is waiting, without
 * blocking: true with its source, tag and length in *src, *tag, *len. */
bool rd_ranks_poll(int *src, int *tag, size_t *len);

/* rd_ranks_recv - receive the waiting message of src and tag (as reported by
 * rd_ranks_poll) into buf of len bytes. RD_OK, RD_EINVAL (wrong length) or
 * RD_EIO. */
int rd_ranks_recv(int src, int tag, void *buf, size_t len);

/* rd_ranks_abort - end every process of the job (MPI_Abort) with code; when
 * not in a job, returns without doing anything. */
void rd_ranks_abort(int code);

#endif
