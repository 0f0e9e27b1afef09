#pragma once
// Which obstacle the law intervened for (MissionResult::intervention_by_obstacle): a run
// observer (src/loop/run_observer.h) that splits the control ticks counted in
// intervention_fraction (LawOutput::intervening) by the obstacle of the plane whose correction
// term was the largest that tick (LawOutput::sigma_max_plane: hua's largest sigma_i). A plane is
// the obstacle nearest (ground truth, within kMatchRadius) to the contact point perception gave
// it (PerceptionUpdate::contacts_I; the foot of the perpendicular without one), looked up once
// per plane and update, and only for planes that decided a tick. Ticks with no positive term
// are the law's limits alone (the braking envelope, the stick clamp): limits_only_ticks. Ticks
// with a plane no obstacle is near (a false lidar plane), or of a law
// whose sigma_max_plane is not a plane id (the px4 laws' bins, ac_avoid's obstacle index) are
// "unattributed". It only reads: the run is the same with it or without it.

#include <map>
#include <vector>

#include <Eigen/Core>

#include "src/loop/run_observer.h"
#include "src/validation/ground_truth.h"

namespace hoverguard {

class InterventionAttribution : public RunObserver {
 public:
  static constexpr double kMatchRadius = 0.5;  // [m] a plane's contact to its obstacle's surface

  // `plane_ids`: whether the law's sigma_max_plane is a plane id (hua, cbf, cbf_composite).
  InterventionAttribution(const GroundTruth& truth, bool plane_ids)
      : truth_(truth), plane_ids_(plane_ids) {}
  void OnPerception(const PerceptionEvent& event) override;
  void OnControl(const ControlTick& tick) override;

  // Intervening control ticks per object id (only ids with ticks), and those unattributed.
  const std::map<int, long>& ticks_by_object() const { return by_object_; }
  long unattributed_ticks() const { return unattributed_; }
  long limits_only_ticks() const { return limits_only_; }

 private:
  struct Contact {
    Eigen::Vector3d p_I = Eigen::Vector3d::Zero();
    int object_id = -1;
    bool resolved = false;
  };
  const GroundTruth& truth_;
  bool plane_ids_;
  std::map<int, Contact> contacts_;  // by plane id, from the latest update that had it
  std::map<int, long> by_object_;
  long unattributed_ = 0;
  long limits_only_ = 0;
};

}  // namespace hoverguard
