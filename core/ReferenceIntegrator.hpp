// ReferenceIntegrator: integrates a small System's equations of motion (translation and rotation
// of spheres, walls at rest) with SUNDIALS CVODE (Adams-Moulton, tolerances near round-off), using
// the same force kernels as the explicit integrator. It is the reference the velocity Verlet
// integrator is measured against: order of convergence and error at the time steps scenes use.
// The kernels are called with dt = 0, so they add no history increment: the reference is exact
// only for forces that depend on the state alone (normal contacts, as in a head-on impact; bonds
// stretched along their axis). Tangential history, stored bond moments and plasticity are outside it.
#pragma once
#include "core/BondKernel.hpp"
#include "core/ForceKernel.hpp"
#include "core/System.hpp"

namespace gp {

struct ReferenceReport {
  long steps = 0, rhs_evaluations = 0;
};

// Advances s from s.time to t_end. The neighbour list is built once with the current skin, which
// must cover every pair that comes into contact before t_end. Throws std::runtime_error when CVODE fails.
ReferenceReport integrate_reference(System& s, ForceKernel& contacts, BondKernel* bonds, double t_end,
                                    double rtol = 1e-12);

}  // namespace gp
