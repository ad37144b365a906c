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
#include "core/engine/System.hpp"

namespace gp {

class SceneController {
 public:
  virtual ~SceneController() = default;
  virtual std::vector<std::string> columns() const = 0;       // series names (SI units in the name)
  virtual void start(System& s) = 0;                          // after particles and walls exist
  virtual void row(const System& s, std::vector<double>& out) const = 0;
  virtual bool after_step(System& s) = 0;                     // true when the scene is finished
  virtual double progress(const System& s) const = 0;         // 0..1
  virtual std::string phase() const = 0;
  virtual double expected_duration() const = 0;               // simulated seconds (estimate)
  virtual double expected_impact_speed(const System& s) const = 0;  // [m/s]
  virtual void summary(const System& s, std::map<std::string, double>& values, std::ostream& out) const = 0;
  // Checkpoints: the scene's own state (phase, readings so far) as numbers, read back in the same
  // order by load_state on a controller started on the same scene.
  virtual void save_state(std::vector<double>& out) const = 0;
  virtual void load_state(const std::vector<double>& in) = 0;
  // After a resume, with the state read back: put into the System what the phase implies and the
  // checkpoint does not hold (the settle phase's friction, SettleFriction).
  virtual void resumed(System& s) { (void)s; }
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

// Reads numbers back in the order save_state wrote them; throws when the list is short.
class StateReader {
 public:
  explicit StateReader(const std::vector<double>& v) : v_(v) {}
  double operator()() {
    if (k_ >= v_.size()) throw std::runtime_error("checkpoint: the scene state is shorter than this scene type writes");
    return v_[k_++];
  }
  bool left() const { return k_ < v_.size(); }
 private:
  const std::vector<double>& v_;
  std::size_t k_ = 0;
};

}  // namespace gp
