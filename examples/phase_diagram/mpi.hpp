#pragma once
// The MPI ranks a sweep's runs are split over (one rank, and no MPI calls, when built without it).
#ifdef PHASE_DIAGRAM_MPI
#include <mpi.h>
#endif

namespace phase_diagram {

struct ranks {
    int rank = 0, size = 1;
    void barrier() const {
#ifdef PHASE_DIAGRAM_MPI
        if (size > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
    }
    /// Every rank's worst exit code (so that all ranks agree to stop).
    int agree(int code) const {
#ifdef PHASE_DIAGRAM_MPI
        if (size > 1) {
            int worst = 0;
            MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
            return worst;
        }
#endif
        return code;
    }
};

inline ranks start_mpi([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
    ranks world;
#ifdef PHASE_DIAGRAM_MPI
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &world.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &world.size);
#endif
    return world;
}

/// After an unexpected error on one rank: the others would wait for it forever.
inline void abort_other_ranks([[maybe_unused]] const ranks& world) {
#ifdef PHASE_DIAGRAM_MPI
    if (world.size > 1) MPI_Abort(MPI_COMM_WORLD, 1);
#endif
}

inline void finish_mpi() {
#ifdef PHASE_DIAGRAM_MPI
    MPI_Finalize();
#endif
}

}  // namespace phase_diagram
