// PhaseTimes: the wall seconds a run spends in each phase of its step loop, so that its summary can
// say where the time went. Measured, not state: a checkpoint does not keep them (a resumed run counts
// its own session).
#pragma once
#include <omp.h>

namespace gp {

struct PhaseTimes {
  double contacts = 0;     // particle-particle and wall contacts (the force kernel)
  double bonds = 0;        // the bond kernel
  double integration = 0;  // kick, drift, walls, clumps, plane strain
  double neighbours = 0;   // neighbour rebuilds (the sort, the cell search, the bond sort)
  double output = 0;       // series rows, snapshots, flushes (the scene runner)
  double monitor = 0;      // the stability monitor's checks (the scene runner)
  double total() const { return contacts + bonds + integration + neighbours + output + monitor; }
};

// Adds the wall time of its scope to one phase.
struct PhaseTimer {
  double& phase;
  double t0 = omp_get_wtime();
  explicit PhaseTimer(double& p) : phase(p) {}
  ~PhaseTimer() { phase += omp_get_wtime() - t0; }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;
};

}  // namespace gp
