#include "scenes/SceneTypes.hpp"

#include "scenes/ConfinedCompressionScene.hpp"
#include "scenes/DiePressingScene.hpp"
#include "scenes/DirectShearScene.hpp"
#include "scenes/GranuleCrushScene.hpp"
#include "scenes/SiloDischargeScene.hpp"

namespace gp {
std::unique_ptr<SceneController> make_scene_controller(const SceneSpec& spec) {
  if (spec.type == "die_pressing") return std::make_unique<DiePressingScene>(*spec.die_pressing);
  if (spec.type == "confined_compression") return std::make_unique<ConfinedCompressionScene>(*spec.confined);
  if (spec.type == "direct_shear") return std::make_unique<DirectShearScene>(*spec.direct_shear);
  if (spec.type == "silo_discharge") return std::make_unique<SiloDischargeScene>(*spec.silo);
  if (spec.type == "crush") return std::make_unique<GranuleCrushScene>(*spec.crush);
  return std::make_unique<GenericScene>(spec.stop_time);
}
}  // namespace gp
