#pragma once
// Temporal keyframes with sentinel keys (thesis §4.5, Fig. 4.8), for one layer.
//
// A layer's keyed quantity (its opacity, or the positions of all its stroke points) takes one
// of the layer's *value slots* at every key: configuration-space keys and temporal keys both
// name a slot, and every result is a weight per slot, so opacity and positions reuse one
// weight vector (see configuration_interpolation.h).
//
// On the timeline (keys sorted by frame):
//   - between two normal temporal keys: the temporal keys alone, interpolated in 1-D by the
//     method of §4.4.3 over the run of normal keys between two sentinels (the text: "we used
//     the method described in the previous sections"); beyond the ends of a run that no
//     sentinel bounds, that interpolation levels off at the end key (requirement 4), so the
//     temporal keys stay in force up to the start or end of the animation;
//   - between two sentinels, or a sentinel and the start/end of the animation, or with no
//     temporal keys: the configuration-space result alone;
//   - between a sentinel and its neighbouring normal key: (1 − λ)·configuration + λ·that key's
//     value, λ rising from 0 at the sentinel to 1 at the key by the step S_γ of Eq. 4.3 (the
//     text asks only for a smooth transition; S_γ makes the blend C¹ at both ends).
// Sentinels carry no value. The result is continuous in time everywhere.
#include "animation/configuration_interpolation.h"

#include <Eigen/Core>

#include <memory>
#include <utility>
#include <vector>

namespace impasto {

struct TemporalKey {
  double frame = 0.0;      // time on the animation timeline, frames (any unit, used as is)
  int value_index = -1;    // the layer's value slot this key sets; ignored for sentinels
  bool is_sentinel = false;
};

// The temporal keys' say at one time: result = (1 − temporal_share)·configuration +
// temporal_share·Σ weight·slot.
struct TemporalBlend {
  double temporal_share = 0.0;                         // λ in [0, 1]
  std::vector<std::pair<int, double>> temporal_weights;  // (value slot, weight), sum 1 if λ > 0
};

class TemporalTrack {
 public:
  // keys: in any order. value_count: the number of value slots of the layer. Throws
  // std::invalid_argument on a non-finite frame, two keys on the same frame, or a normal key
  // whose value_index is outside [0, value_count).
  TemporalTrack(std::vector<TemporalKey> keys, int value_count,
                const InterpolationParameters& parameters = {});

  // The keys sorted by frame.
  const std::vector<TemporalKey>& keys() const { return keys_; }
  int value_count() const { return value_count_; }

  // λ and the temporal keys' slot weights at `frame` (finite, else std::invalid_argument).
  TemporalBlend evaluate(double frame) const;

  // The layer's final slot weights at `frame`: configuration_weights (value_count entries,
  // the configuration-space result per slot) blended with the temporal keys as above. Throws
  // std::invalid_argument when configuration_weights has the wrong size.
  Eigen::VectorXd blend(double frame, const Eigen::VectorXd& configuration_weights) const;

 private:
  struct Run {  // consecutive normal keys, keys_[first .. first + count)
    int first = 0;
    int count = 0;
    std::shared_ptr<const ConfigurationInterpolator> interpolator;  // over their frames
  };
  void add_run_weights(int key, double frame, TemporalBlend& out) const;

  std::vector<TemporalKey> keys_;
  std::vector<int> run_of_key_;  // index into runs_ for normal keys, −1 for sentinels
  std::vector<Run> runs_;
  int value_count_ = 0;
  double gamma_ = 0.2;
};

// Slot weights from per-key weights: out[key_slot[k]] += key_weights[k] (several keys may share
// a slot). Throws std::invalid_argument on mismatched sizes or a slot outside [0, slot_count).
Eigen::VectorXd slot_weights(const Eigen::VectorXd& key_weights, const std::vector<int>& key_slot,
                             int slot_count);

}  // namespace impasto
