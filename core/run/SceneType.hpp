// SceneType: one row of the scene-type registry, everything a scene type adds to a scene file and a
// run: the name a file gives in "scene", the reader of its own section, its record in the settings,
// and its controller. The registry itself is scenes/SceneTypes.cpp; the run layer is handed it
// (read_scene_text, resume_run) and never includes it, so adding a type touches scenes/ only.
#pragma once
#include <memory>
#include <span>
#include <string>

#include "core/io/JsonReader.hpp"

namespace gp {

struct SceneSpec;
class SceneController;

// A scene type's own section of the scene file, validated, in SI units (DiePressingSpec, ...).
struct SceneSection {
  virtual ~SceneSection() = default;
  // What results.h5 records of the section (/run_info/settings/<record_key>).
  virtual json record() const = 0;
  // Capabilities the shared readers ask for, instead of comparing type names. The loading speed
  // the accuracy rules (data/accuracy_rules.json) are indexed by; 0: they do not apply to this type.
  virtual double accuracy_loading_speed() const { return 0; }
};

struct SceneType {
  const char* name;        // the scene file's "scene" value
  const char* section;     // its own object in the scene file, required (nullptr: it has none)
  const char* record_key;  // its object in the settings record (nullptr: none)
  // Reads the section; errors go to o's diagnostics. It may complete the scene's shared parts
  // (the walls a granule bed fills by default). Null for a type without a section.
  std::shared_ptr<const SceneSection> (*read)(JsonObject& o, SceneSpec& s);
  std::unique_ptr<SceneController> (*make)(const SceneSpec& s);
};
using SceneTypes = std::span<const SceneType>;

inline const SceneType* find_scene_type(SceneTypes types, const std::string& name) {
  for (const SceneType& t : types)
    if (name == t.name) return &t;
  return nullptr;
}

}  // namespace gp
