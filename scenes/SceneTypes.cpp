#include "scenes/SceneTypes.hpp"

#include "scenes/DiePressingScene.hpp"

namespace gp {
std::unique_ptr<SceneController> make_scene_controller(const SceneSpec& spec) {
  if (spec.type == "die_pressing") return std::make_unique<DiePressingScene>(*spec.die_pressing);
  return std::make_unique<GenericScene>(spec.stop_time);
}
}  // namespace gp
