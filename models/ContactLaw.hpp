// ContactLaw: a contact law = a normal/tangential model composed with a rolling model. The scene
// picks one combination once (ContactLawVariant, visited once per sweep, never per contact).
// ElasticModels and RollingModels below are the registry.
#pragma once
#include <string>
#include <variant>
#include <vector>

#include "models/HertzMindlin.hpp"
#include "models/LinearSpringDashpot.hpp"
#include "models/RollingFriction.hpp"
#include "models/ThorntonPlastic.hpp"
#include "models/TypeList.hpp"

namespace gp {

template <class Elastic, class Rolling>
struct ContactLaw {
  using ElasticModel = Elastic;
  using RollingModel = Rolling;
  using Params = typename Elastic::Params;
  static std::string name() { return std::string(Elastic::kName) + "+rolling:" + Rolling::kName; }
};

// The registry: each normal/tangential model and each rolling model, listed once. A new law is its
// own header plus one entry here; the variant of every combination (visited once per sweep), the
// names a scene file may use and make_contact_law all follow from these two lists.
using ElasticModels = TypeList<HertzMindlin, LinearSpringDashpot, ThorntonPlastic>;
using RollingModels = TypeList<NoRolling, ConstantTorqueRolling, ElasticPlasticRolling>;

namespace contact_law_detail {
template <class... Lists>
struct Concat;
template <class... A>
struct Concat<TypeList<A...>> {
  using type = TypeList<A...>;
};
template <class... A, class... B, class... Rest>
struct Concat<TypeList<A...>, TypeList<B...>, Rest...> {
  using type = typename Concat<TypeList<A..., B...>, Rest...>::type;
};
// One elastic model with every rolling model, then every (elastic, rolling) pair, elastic-major.
template <class E, class Rs>
struct Row;
template <class E, class... R>
struct Row<E, TypeList<R...>> {
  using type = TypeList<ContactLaw<E, R>...>;
};
template <class Es, class Rs>
struct Product;
template <class... E, class Rs>
struct Product<TypeList<E...>, Rs> {
  using type = typename Concat<typename Row<E, Rs>::type...>::type;
};
template <class L>
struct ToVariant;
template <class... A>
struct ToVariant<TypeList<A...>> {
  using type = std::variant<A...>;
};

template <class Variant, class E, class... R>
bool make_with(TypeList<R...>, const std::string& rolling, Variant& out) {
  return ((rolling == R::kName ? (out = ContactLaw<E, R>{}, true) : false) || ...);
}
template <class Variant, class... E, class Rs>
bool make_from(TypeList<E...>, Rs rs, const std::string& elastic, const std::string& rolling, Variant& out) {
  return ((elastic == E::kName ? make_with<Variant, E>(rs, rolling, out) : false) || ...);
}
}  // namespace contact_law_detail

using ContactLawVariant =
    typename contact_law_detail::ToVariant<typename contact_law_detail::Product<ElasticModels, RollingModels>::type>::type;

inline std::vector<std::string> elastic_model_names() { return kind_names(ElasticModels{}); }
inline std::vector<std::string> rolling_model_names() { return kind_names(RollingModels{}); }

// What a law asks of the scene's interactions, from its own flags (the reader compares no names):
// kSpringConstants, the springs kn_N_m and ks_N_m; kPlastic, the yield pressure yield_pressure_Pa.
struct ElasticModelNeeds {
  bool spring_constants = false, yield_pressure = false;
};
namespace contact_law_detail {
template <class... E>
ElasticModelNeeds needs_of(TypeList<E...>, const std::string& name) {
  ElasticModelNeeds n;
  (void)((name == E::kName ? (n = ElasticModelNeeds{requires { E::kSpringConstants; }, requires { E::kPlastic; }}, true) : false) || ...);
  return n;
}
}  // namespace contact_law_detail
inline ElasticModelNeeds elastic_model_needs(const std::string& elastic) {
  return contact_law_detail::needs_of(ElasticModels{}, elastic);
}

// The one place where names from scene files map to laws; false for a name not in the lists.
inline bool make_contact_law(const std::string& elastic, const std::string& rolling, ContactLawVariant& out) {
  return contact_law_detail::make_from(ElasticModels{}, RollingModels{}, elastic, rolling, out);
}

}  // namespace gp
