#include "animation/temporal_keys.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace impasto {

TemporalTrack::TemporalTrack(std::vector<TemporalKey> keys, int value_count,
                             const InterpolationParameters& parameters)
    : keys_(std::move(keys)), value_count_(value_count), gamma_(parameters.gamma) {
  if (value_count < 0) throw std::invalid_argument("temporal keys: negative value_count");
  for (size_t k = 0; k < keys_.size(); ++k) {
    if (!std::isfinite(keys_[k].frame))
      throw std::invalid_argument("temporal keys: key " + std::to_string(k) + " has a non-finite frame");
    if (!keys_[k].is_sentinel && (keys_[k].value_index < 0 || keys_[k].value_index >= value_count))
      throw std::invalid_argument("temporal keys: key " + std::to_string(k) + " names value slot " +
                                  std::to_string(keys_[k].value_index) + " of " +
                                  std::to_string(value_count));
  }
  std::stable_sort(keys_.begin(), keys_.end(),
                   [](const TemporalKey& a, const TemporalKey& b) { return a.frame < b.frame; });
  for (size_t k = 1; k < keys_.size(); ++k)
    if (keys_[k].frame == keys_[k - 1].frame)
      throw std::invalid_argument("temporal keys: two keys on frame " + std::to_string(keys_[k].frame));

  run_of_key_.assign(keys_.size(), -1);
  for (int k = 0; k < int(keys_.size());) {
    if (keys_[size_t(k)].is_sentinel) {
      ++k;
      continue;
    }
    Run run;
    run.first = k;
    while (k < int(keys_.size()) && !keys_[size_t(k)].is_sentinel) {
      run_of_key_[size_t(k)] = int(runs_.size());
      ++k;
    }
    run.count = k - run.first;
    Eigen::MatrixXd frames(run.count, 1);
    for (int i = 0; i < run.count; ++i) frames(i, 0) = keys_[size_t(run.first + i)].frame;
    run.interpolator =
        std::make_shared<ConfigurationInterpolator>(frames, Eigen::VectorXd(), parameters);
    runs_.push_back(run);
  }
}

void TemporalTrack::add_run_weights(int key, double frame, TemporalBlend& out) const {
  const Run& run = runs_[size_t(run_of_key_[size_t(key)])];
  const Eigen::VectorXd w = run.interpolator->weights(Eigen::VectorXd::Constant(1, frame));
  for (int i = 0; i < run.count; ++i)
    if (w(i) != 0.0) out.temporal_weights.emplace_back(keys_[size_t(run.first + i)].value_index, w(i));
}

TemporalBlend TemporalTrack::evaluate(double frame) const {
  if (!std::isfinite(frame)) throw std::invalid_argument("temporal keys: frame is not finite");
  TemporalBlend out;
  if (keys_.empty()) return out;
  // next = first key after `frame`, previous = the one before it (at or before `frame`).
  const int next = int(std::upper_bound(keys_.begin(), keys_.end(), frame,
                                        [](double f, const TemporalKey& k) { return f < k.frame; }) -
                       keys_.begin());
  const int previous = next - 1;
  const bool has_previous = previous >= 0, has_next = next < int(keys_.size());
  const bool previous_normal = has_previous && !keys_[size_t(previous)].is_sentinel;
  const bool next_normal = has_next && !keys_[size_t(next)].is_sentinel;

  if (previous_normal && (next_normal || !has_next || keys_[size_t(previous)].frame == frame)) {
    // Inside a run of normal keys, on one of them, or after the last key.
    out.temporal_share = 1.0;
    add_run_weights(previous, frame, out);
  } else if (next_normal && !has_previous) {
    out.temporal_share = 1.0;  // before the first key, a normal one
    add_run_weights(next, frame, out);
  } else if (previous_normal || next_normal) {
    // Between a sentinel and a normal key: blend towards that key's value.
    const double start = keys_[size_t(previous)].frame, end = keys_[size_t(next)].frame;
    const double t = (frame - start) / (end - start);
    const int key = previous_normal ? previous : next;
    out.temporal_share = smooth_step(previous_normal ? 1.0 - t : t, gamma_);
    if (out.temporal_share > 0.0) out.temporal_weights.emplace_back(keys_[size_t(key)].value_index, 1.0);
  }
  // Otherwise between two sentinels, or a sentinel and the start or end: inactive.
  return out;
}

Eigen::VectorXd TemporalTrack::blend(double frame, const Eigen::VectorXd& configuration_weights) const {
  if (configuration_weights.size() != value_count_)
    throw std::invalid_argument("temporal keys: " + std::to_string(configuration_weights.size()) +
                                " configuration weights for " + std::to_string(value_count_) +
                                " value slots");
  const TemporalBlend b = evaluate(frame);
  Eigen::VectorXd out = (1.0 - b.temporal_share) * configuration_weights;
  for (const auto& [slot, weight] : b.temporal_weights) out(slot) += b.temporal_share * weight;
  return out;
}

Eigen::VectorXd slot_weights(const Eigen::VectorXd& key_weights, const std::vector<int>& key_slot,
                             int slot_count) {
  if (size_t(key_weights.size()) != key_slot.size())
    throw std::invalid_argument("slot weights: " + std::to_string(key_weights.size()) +
                                " weights for " + std::to_string(key_slot.size()) + " keys");
  Eigen::VectorXd out = Eigen::VectorXd::Zero(slot_count);
  for (size_t k = 0; k < key_slot.size(); ++k) {
    if (key_slot[k] < 0 || key_slot[k] >= slot_count)
      throw std::invalid_argument("slot weights: key " + std::to_string(k) + " names slot " +
                                  std::to_string(key_slot[k]) + " of " + std::to_string(slot_count));
    out(key_slot[k]) += key_weights(Eigen::Index(k));
  }
  return out;
}

}  // namespace impasto
