// WallMotion: a wall's prescribed motion as a list of stages, each "move at v until <condition>",
// "hold for t", "move back to the start at speed s", or "servo": move along the wall normal so as to
// hold a normal force (a shear cell's lid), on top of a constant velocity. Conditions: time in stage, normal force on
// the wall, travel in the stage, or a coordinate reached.
#pragma once
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/math/Vec3.hpp"

namespace gp {

struct MotionStage {
  enum class Kind { Move, Hold, MoveBack, Servo };
  enum class Until { Forever, Time, Force, Travel, Coordinate };
  Kind kind = Kind::Hold;
  Vec3 velocity;          // Move: [m/s]
  double speed = 0;       // MoveBack: [m/s]; Servo: the largest servo speed [m/s]
  double force = 0;       // Servo: the normal force to hold [N]
  double integral_time = 0;  // Servo: integral action's time [s] (0: proportional only)
  double integral = 0;       // Servo: the integral of the proportional speed / (integral_time speed) (state)
  // Servo: the fraction of the force error the wall's own contact springs would remove in one step
  // (speed = gain (F_target - F) / (k_wall dt), PFC's servo); 0: speed = speed (F_target - F) / F_target.
  double gain = 0;
  Until until = Until::Forever;
  double value = 0;       // seconds, newtons, metres
  int axis = 2;           // Coordinate: 0 x, 1 y, 2 z
  std::string label;      // for logs and output ("press", "withdraw", ...)
};

struct WallMotion {
  std::vector<MotionStage> stages;
  int current = 0;            // index of the active stage; == stages.size() when done (wall at rest)
  double stage_time = 0;      // time spent in the current stage [s]
  Vec3 stage_start;           // wall point when the stage began
  double travelled_since_rebuild = 0;  // path length since the last neighbour rebuild [m]

  bool done() const { return current >= int(stages.size()); }
  bool is_static() const { return stages.empty(); }
  const MotionStage* active() const { return done() ? nullptr : &stages[current]; }
  // Ends the active stage where the wall stands (its end condition met, or a scene's own rule).
  void end_stage(const Vec3& point) {
    current++;
    stage_time = 0;
    stage_start = point;
  }
};

}  // namespace gp
