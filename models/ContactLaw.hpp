// ContactLaw: a contact law = a normal/tangential model composed with a rolling model. The scene
// picks one combination once (ContactLawVariant, visited once per sweep, never per contact).
#pragma once
#include <string>
#include <variant>

#include "models/HertzMindlin.hpp"
#include "models/LinearSpringDashpot.hpp"
#include "models/RollingFriction.hpp"

namespace gp {

template <class Elastic, class Rolling>
struct ContactLaw {
  using ElasticModel = Elastic;
  using RollingModel = Rolling;
  using Params = typename Elastic::Params;
  static std::string name() { return std::string(Elastic::kName) + "+rolling:" + Rolling::kName; }
};

using ContactLawVariant =
    std::variant<ContactLaw<HertzMindlin, NoRolling>, ContactLaw<HertzMindlin, ConstantTorqueRolling>,
                 ContactLaw<HertzMindlin, ElasticPlasticRolling>, ContactLaw<LinearSpringDashpot, NoRolling>,
                 ContactLaw<LinearSpringDashpot, ConstantTorqueRolling>,
                 ContactLaw<LinearSpringDashpot, ElasticPlasticRolling>>;

// The one place where names from scene files map to laws.
inline bool make_contact_law(const std::string& elastic, const std::string& rolling, ContactLawVariant& out) {
  const bool hm = elastic == "hertz_mindlin", lin = elastic == "linear";
  if (!hm && !lin) return false;
  if (rolling == "none") { if (hm) out = ContactLaw<HertzMindlin, NoRolling>{}; else out = ContactLaw<LinearSpringDashpot, NoRolling>{}; return true; }
  if (rolling == "constant_torque") { if (hm) out = ContactLaw<HertzMindlin, ConstantTorqueRolling>{}; else out = ContactLaw<LinearSpringDashpot, ConstantTorqueRolling>{}; return true; }
  if (rolling == "elastic_plastic") { if (hm) out = ContactLaw<HertzMindlin, ElasticPlasticRolling>{}; else out = ContactLaw<LinearSpringDashpot, ElasticPlasticRolling>{}; return true; }
  return false;
}

}  // namespace gp
