#include "scenes/SceneTypes.hpp"

#include <array>
#include <stdexcept>

#include "scenes/ConfinedCompressionScene.hpp"
#include "scenes/DiePressingScene.hpp"
#include "scenes/DirectShearScene.hpp"
#include "scenes/GenericScene.hpp"
#include "scenes/GranuleCrushScene.hpp"
#include "scenes/SiloDischargeScene.hpp"

namespace gp {

namespace {

// A controller from its spec: the type's constructor takes its own section.
template <class Controller, class Spec>
std::unique_ptr<SceneController> make(const SceneSpec& s) {
  return std::make_unique<Controller>(s.section_as<Spec>());
}

// The registry: name in the scene file, its section, its record in the settings, reader, controller.
const std::array<SceneType, 6> kSceneTypes{{
    {"die_pressing", "die_pressing", "die_pressing", read_die_pressing, make<DiePressingScene, DiePressingSpec>},
    {"crush", "crush", "granule_crush", read_crush, make<GranuleCrushScene, CrushSpec>},
    {"confined_compression", "confined_compression", "confined_compression", read_confined,
     make<ConfinedCompressionScene, ConfinedCompressionSpec>},
    {"direct_shear", "direct_shear", "direct_shear", read_direct_shear, make<DirectShearScene, DirectShearSpec>},
    {"silo_discharge", "silo_discharge", "silo_discharge", read_silo, make<SiloDischargeScene, SiloDischargeSpec>},
    {"generic", "stop", nullptr, read_generic_stop, make<GenericScene, GenericSpec>},
}};

}  // namespace

SceneTypes scene_types() { return kSceneTypes; }

SceneSpec read_scene(const std::string& path) { return read_scene(path, scene_types()); }
SceneSpec read_scene_text(const std::string& text, const std::string& name) { return read_scene_text(text, name, scene_types()); }

std::unique_ptr<SceneController> make_scene_controller(const SceneSpec& spec) {
  if (!spec.scene_type || !spec.scene_type->make)
    throw std::logic_error("make_scene_controller: scene \"" + spec.type + "\" has no registry row");
  return spec.scene_type->make(spec);
}

}  // namespace gp
