// A fill's friction (settle.friction): switched off while a bed settles and back to the scene's for
// the test. Checked on the law itself: a sliding impact on a plane keeps its tangential speed with
// friction off, and loses mu Jn+/m of it once the scene's friction is back, step for step as a
// kernel that never had it switched.
#include <catch2/catch.hpp>

#include <fstream>
#include <numbers>

#include "core/engine/Integrator.hpp"
#include "core/io/JsonReader.hpp"
#include "core/run/SceneSpec.hpp"
#include "scenes/SceneTypes.hpp"
#include "core/run/SettleFriction.hpp"
#include "tests/TestSystems.hpp"

using namespace gp;
using namespace gp::test;

namespace {

constexpr double kMu = 0.4, kR = 0.1, kVx = 2.29;

System sliding_impact() {
  Interaction ia;
  ia.restitution = 0.5;
  ia.sliding_friction = kMu;
  ia.rolling_friction = 0.05;
  return sphere_over_rigid_floor(Material{"aluminium", 2700.0, 7.0e10, 0.33}, ia, kR, {kVx, 0, -0.2});
}

struct Outcome {
  Vec3 v, w;
  double jn_plus = 0;  // the compressive normal impulse [N s]
};

// Runs the impact to separation; `before` acts on the system once the kernel exists.
template <class F>
Outcome impact(System& s, F before) {
  auto k = kernel(s);
  s.dt = k->min_contact_time(s, 0.2) / 200;
  before(s);
  start(s, *k, 0.5 * kR);
  Outcome o;
  for (int n = 0; n < 600; ++n) {
    step(s, *k);
    o.jn_plus += std::max(s.p.f[0].z, 0.0) * s.dt;
  }
  REQUIRE(s.p.x[0].z > kR);  // separated
  o.v = s.p.v[0];
  o.w = s.p.w[0];
  return o;
}

}  // namespace

TEST_CASE("A fill's friction: off while settling (no tangential impulse), the scene's again afterwards", "[settle][friction]") {
  SettleSpec fill;
  fill.friction = 0.0;
  fill.rolling_friction = 0.0;

  System off = sliding_impact();
  SettleFriction f_off(fill);
  const Outcome a = impact(off, [&](System& s) { f_off.sync(s, true); });
  CHECK(a.v.x == kVx);  // no friction: the sphere keeps its tangential speed and does not spin up
  CHECK(a.w.y == 0.0);
  CHECK(off.interactions.get(0, 0).sliding_friction == 0.0);

  // Switched off and back before the impact: the kernel rebuilds from the restored table and gives
  // the same run, to the last bit, as a system whose friction was never touched.
  System back = sliding_impact();
  SettleFriction f_back(fill);
  const Outcome b = impact(back, [&](System& s) {
    f_back.sync(s, true);
    f_back.sync(s, false);
  });
  System plain = sliding_impact();
  const Outcome c = impact(plain, [](System&) {});
  CHECK(b.v.x == c.v.x);
  CHECK(b.v.z == c.v.z);
  CHECK(b.w.y == c.w.y);
  CHECK(back.interactions.get(0, 1).rolling_friction == 0.05);
  // ... and that run obeys Coulomb in gross sliding: the tangential impulse is mu Jn+.
  const double m = 2700 * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
  CHECK(b.v.x == Approx(kVx - kMu * b.jn_plus / m).epsilon(1e-3));
  CHECK(b.v.x < kVx - 0.01);
}

TEST_CASE("A fill's friction out of range is refused, naming the file and the field", "[settle][friction][validation]") {
  std::ifstream in("scenes/rapeseed/confined_w9.json");
  REQUIRE(in);
  json j = json::parse(in);
  j["confined_compression"]["settle"]["friction"] = -0.1;
  try {
    read_scene_text(j.dump(), "fill.json");
    FAIL("a negative fill friction was accepted");
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    INFO(msg);
    CHECK(msg.find("fill.json: /confined_compression/settle/friction: found -0.1, allowed: a number >= 0") != std::string::npos);
  }
}
