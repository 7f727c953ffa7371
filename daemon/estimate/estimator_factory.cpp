#include "daemon/estimate/estimator_factory.hpp"

namespace pointing::estimate {

bool parse_estimator_kind(std::string_view name, EstimatorKind* out) {
  if (name == "paper") {
    *out = EstimatorKind::paper;
    return true;
  }
  if (name == "ours") {
    *out = EstimatorKind::ours;
    return true;
  }
  return false;
}

std::unique_ptr<AttitudeEstimator> make_estimator(EstimatorKind kind, const MekfConfig& ours,
                                                  const PaperEstimatorConfig& paper) {
  if (kind == EstimatorKind::paper) {
    return std::make_unique<PaperEstimator>(paper);
  }
  return std::make_unique<Mekf>(ours);
}

}  // namespace pointing::estimate
