#pragma once
// Selects the estimator named in the config (`[estimate] baseline = "paper" | "ours"`).
#include <memory>
#include <string_view>

#include "daemon/estimate/mekf.hpp"
#include "daemon/estimate/paper_estimator.hpp"

namespace pointing::estimate {

enum class EstimatorKind : std::uint8_t { paper, ours };

// "paper" or "ours"; anything else → nullopt-like false.
bool parse_estimator_kind(std::string_view name, EstimatorKind* out);

// Start-up only (allocates once).
std::unique_ptr<AttitudeEstimator> make_estimator(EstimatorKind kind, const MekfConfig& ours,
                                                  const PaperEstimatorConfig& paper);

}  // namespace pointing::estimate
