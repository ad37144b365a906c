// SceneController: what a scene type adds to the generic run loop: its phases, its series columns,
// when it is done, and its summary. One implementation per scene type (scenes/).
#pragma once
#include <cmath>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/io/JsonReader.hpp"
#include "core/run/SceneSpec.hpp"
#include "core/run/SeriesColumns.hpp"
#include "core/run/StateArchive.hpp"
#include "core/engine/System.hpp"

namespace gp {

class SceneController {
 public:
  virtual ~SceneController() = default;
  virtual void start(System& s) = 0;                          // after particles and walls exist
  // The series: each column's name (its SI unit in the name) and value now, listed once.
  virtual void series(const System& s, SeriesColumns& out) const = 0;
  virtual bool after_step(System& s) = 0;                     // true when the scene is finished
  virtual double progress(const System& s) const = 0;         // 0..1
  virtual std::string phase() const = 0;
  virtual double expected_duration() const = 0;               // simulated seconds (estimate)
  virtual double expected_impact_speed(const System& s) const = 0;  // [m/s]
  virtual void summary(const System& s, std::map<std::string, double>& values, std::ostream& out) const = 0;
  // Checkpoints: the scene's own state (phase, readings so far), each field listed once; a writer
  // walks the list to save it, a reader (on a controller started on the same scene) to load it.
  virtual void archive(StateArchive& a) = 0;
  // After a resume, with the state read back: put into the System what the phase implies and the
  // checkpoint does not hold (the settle phase's friction, SettleFriction).
  virtual void resumed(System& s) { (void)s; }
  // A state the scene wants in the series besides the regular rows (the die press stopping on its
  // target stress: the loading curve's last point); asked once per step, true once per request.
  virtual bool take_row_request() { return false; }

  std::vector<std::string> columns(const System& s) const {
    std::vector<std::string> names;
    SeriesColumns c = SeriesColumns::names(names);
    series(s, c);
    return names;
  }
  void row(const System& s, std::vector<double>& out) const {
    SeriesColumns c = SeriesColumns::values(out);
    series(s, c);
  }
  void save_state(std::vector<double>& out) const {
    StateArchive a = StateArchive::writer(out);
    const_cast<SceneController*>(this)->archive(a);  // a writer only reads the fields
  }
  void load_state(const std::vector<double>& in) {
    StateArchive a = StateArchive::reader(in);
    archive(a);
  }
};

// Helpers the scene types share.
// The index of the wall called `name`; a SceneError naming the scene type when there is none.
inline int find_wall(const System& s, const std::string& name, const std::string& scene) {
  for (std::size_t i = 0; i < s.walls.size(); ++i)
    if (s.walls[i].name == name) return int(i);
  throw SceneError(scene + ": no wall named \"" + name + "\"\n");
}
// Height of the highest particle surface [m].
inline double particles_top(const System& s) {
  double top = -1e300;
  for (std::size_t i = 0; i < s.p.size(); ++i) top = top > s.p.x[i].z + s.p.r[i] ? top : s.p.x[i].z + s.p.r[i];
  return top;
}
// Speed of the fastest particle [m/s].
inline double fastest_speed(const System& s) {
  double v2 = 0;
  for (const auto& v : s.p.v) v2 = v2 > norm2(v) ? v2 : norm2(v);
  return std::sqrt(v2);
}
// Settling is over (checked every 20 steps after min_time): the fastest particle is slower than
// `speed`, or max_time has passed.
inline bool settling_over(const System& s, const SettleSpec& st) {
  if (s.time < st.min_time || s.step % 20 != 0) return false;
  return s.time >= st.max_time || fastest_speed(s) < st.speed;
}
// Gives a wall a new list of stages starting now, from where it is (a "move back" returns here).
inline void restart_motion(Wall& w, std::vector<MotionStage> stages) {
  w.initial_point = w.point;
  w.motion.stages = std::move(stages);
  w.motion.current = 0;
  w.motion.stage_time = 0;
  w.motion.stage_start = w.point;
}

}  // namespace gp
