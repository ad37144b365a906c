#include "core/ReferenceIntegrator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "core/Integrator.hpp"

namespace gp {

namespace {

struct Problem {
  System* s;
  ForceKernel* contacts;
  BondKernel* bonds;
  long rhs = 0;
};

// y = [x (3n), v (3n), w (3n)]; ydot = [v, f/m, t/I] with forces from the kernels at state y.
int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  Problem& P = *static_cast<Problem*>(user);
  System& s = *P.s;
  const std::size_t n = s.p.size();
  const double* Y = N_VGetArrayPointer(y);
  double* D = N_VGetArrayPointer(ydot);
  for (std::size_t i = 0; i < n; ++i) {
    s.p.x[i] = {Y[3 * i], Y[3 * i + 1], Y[3 * i + 2]};
    s.p.v[i] = {Y[3 * n + 3 * i], Y[3 * n + 3 * i + 1], Y[3 * n + 3 * i + 2]};
    s.p.w[i] = {Y[6 * n + 3 * i], Y[6 * n + 3 * i + 1], Y[6 * n + 3 * i + 2]};
  }
  s.time = t;
  P.contacts->compute(s);
  if (P.bonds) P.bonds->compute(s);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      D[3 * i + c] = s.p.v[i][c];
      D[3 * n + 3 * i + c] = s.p.f[i][c] * s.p.inv_m[i];
      D[6 * n + 3 * i + c] = s.p.t[i][c] * s.p.inv_inertia[i];
    }
  ++P.rhs;
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE: ") + what + " failed (flag " + std::to_string(flag) + ")");
}

}  // namespace

ReferenceReport integrate_reference(System& s, ForceKernel& contacts, BondKernel* bonds, double t_end, double rtol) {
  const std::size_t n = s.p.size();
  const double dt_saved = s.dt;
  s.dt = 0;  // no history increments inside the right-hand side
  rebuild_neighbors(s);
  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  N_Vector y = N_VNew_Serial(sunindextype(9 * n), ctx);
  N_Vector atol = N_VNew_Serial(sunindextype(9 * n), ctx);
  double* Y = N_VGetArrayPointer(y);
  double* A = N_VGetArrayPointer(atol);
  // Absolute tolerances scaled to each block: positions by the smallest radius, velocities by the
  // largest speed (or 1 mm/s), angular velocities by that over the smallest radius.
  double rmin = 1e300, vmax = 1e-3;
  for (std::size_t i = 0; i < n; ++i) rmin = std::min(rmin, s.p.r[i]), vmax = std::max(vmax, norm(s.p.v[i]));
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      Y[3 * i + c] = s.p.x[i][c];
      Y[3 * n + 3 * i + c] = s.p.v[i][c];
      Y[6 * n + 3 * i + c] = s.p.w[i][c];
      A[3 * i + c] = rtol * rmin;
      A[3 * n + 3 * i + c] = rtol * vmax;
      A[6 * n + 3 * i + c] = rtol * vmax / rmin;
    }
  Problem P{&s, &contacts, bonds};
  void* mem = CVodeCreate(CV_ADAMS, ctx);
  SUNNonlinearSolver nls = nullptr;
  ReferenceReport rep;
  try {
    if (!mem) throw std::runtime_error("CVODE: CVodeCreate failed");
    check(CVodeInit(mem, rhs, s.time, y), "CVodeInit");
    check(CVodeSVtolerances(mem, rtol, atol), "CVodeSVtolerances");
    check(CVodeSetUserData(mem, &P), "CVodeSetUserData");
    check(CVodeSetMaxNumSteps(mem, 10000000), "CVodeSetMaxNumSteps");
    // Non-stiff: Adams with fixed-point iteration, no Jacobian needed.
    nls = SUNNonlinSol_FixedPoint(y, 0, ctx);
    check(CVodeSetNonlinearSolver(mem, nls), "CVodeSetNonlinearSolver");
    check(CVodeSetStopTime(mem, t_end), "CVodeSetStopTime");
    sunrealtype t = s.time;
    check(CVode(mem, t_end, y, &t, CV_NORMAL), "CVode");
    long nst = 0;
    CVodeGetNumSteps(mem, &nst);
    rep.steps = nst;
    rep.rhs_evaluations = P.rhs;
    rhs(t, y, atol, &P);  // leaves s at the final state, with its forces
    s.time = t;
  } catch (...) {
    if (mem) CVodeFree(&mem);
    if (nls) SUNNonlinSolFree(nls);
    N_VDestroy(y);
    N_VDestroy(atol);
    SUNContext_Free(&ctx);
    s.dt = dt_saved;
    throw;
  }
  CVodeFree(&mem);
  SUNNonlinSolFree(nls);
  N_VDestroy(y);
  N_VDestroy(atol);
  SUNContext_Free(&ctx);
  s.dt = dt_saved;
  return rep;
}

}  // namespace gp
