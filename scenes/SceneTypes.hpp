// SceneTypes: the registry of scene types, one row each (scenes/SceneTypes.cpp), and the scene
// reader with the registry filled in. A new scene type is its own files in scenes/ (spec, reader,
// controller) plus one row there.
#pragma once
#include <memory>
#include <string>

#include "core/run/SceneController.hpp"
#include "core/run/SceneSpec.hpp"
#include "core/run/SceneType.hpp"

namespace gp {

// Every scene type, in the order "scene" lists them in messages.
SceneTypes scene_types();

// read_scene and read_scene_text (core/run/SceneSpec.hpp) with every registered type.
SceneSpec read_scene(const std::string& path);
SceneSpec read_scene_text(const std::string& text, const std::string& name);

// The controller of the spec's scene type.
std::unique_ptr<SceneController> make_scene_controller(const SceneSpec& spec);

}  // namespace gp
