#include "daemon/app/alignment_service.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "daemon/common/angles.hpp"

namespace pointing::app {
namespace {

constexpr const char* kFileName = "pointing_model.json";
constexpr const char* kFormat = "pointingd pointing model";
constexpr int kVersion = 1;

nlohmann::json record_json(const SyncRecord& r) {
  const auto& q = r.sync.q_raw_elev_to_ned;
  return {{"name", r.name},
          {"utc_ns", r.utc_ns},
          {"q_raw_elev_to_ned_wxyz", {q.w(), q.x(), q.y(), q.z()}},
          {"true_az_deg", r.sync.true_azel.az_rad * kRadToDeg},
          {"true_el_deg", r.sync.true_azel.el_rad * kRadToDeg}};
}

double number_field(const nlohmann::json& j, const char* key, std::size_t index) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number() || !std::isfinite(it->get<double>())) {
    throw std::runtime_error(fmt::format("sync {}: \"{}\" must be a finite number", index + 1, key));
  }
  return it->get<double>();
}

}  // namespace

StoredAlignment parse_alignment(const std::string& text) {
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw std::runtime_error("not a JSON object");
  if (j.value("format", "") != kFormat || j.value("version", 0) != kVersion) {
    throw std::runtime_error(fmt::format("not a \"{}\" file of version {}", kFormat, kVersion));
  }
  StoredAlignment out;
  const std::string terms = j.value("terms", "auto");
  if (terms != "auto") {
    control::ModelTerms t;
    if (!control::parse_model_terms(terms, t)) {
      throw std::runtime_error("\"terms\" must be auto, heading, offsets or full, not \"" + terms + "\"");
    }
    out.terms = t;
  }
  const auto syncs = j.find("syncs");
  if (syncs == j.end() || !syncs->is_array()) throw std::runtime_error("\"syncs\" must be an array");
  for (std::size_t i = 0; i < syncs->size(); ++i) {
    const auto& s = (*syncs)[i];
    if (!s.is_object()) throw std::runtime_error(fmt::format("sync {} is not an object", i + 1));
    const auto q = s.find("q_raw_elev_to_ned_wxyz");
    if (q == s.end() || !q->is_array() || q->size() != 4) {
      throw std::runtime_error(fmt::format("sync {}: \"q_raw_elev_to_ned_wxyz\" must be 4 numbers", i + 1));
    }
    double c[4];
    for (std::size_t k = 0; k < 4; ++k) {
      if (!(*q)[k].is_number()) {
        throw std::runtime_error(fmt::format("sync {}: \"q_raw_elev_to_ned_wxyz\" must be 4 numbers", i + 1));
      }
      c[k] = (*q)[k].get<double>();
    }
    SyncRecord r;
    r.sync.q_raw_elev_to_ned = Eigen::Quaterniond(c[0], c[1], c[2], c[3]);
    r.sync.true_azel = {number_field(s, "true_az_deg", i) * kDegToRad,
                        number_field(s, "true_el_deg", i) * kDegToRad};
    r.name = s.value("name", "");
    r.utc_ns = s.value("utc_ns", std::int64_t{0});
    out.records.push_back(std::move(r));
  }
  return out;
}

std::string AlignmentService::path() const { return state_.path(kFileName); }

Result<control::PointingFit, std::string> AlignmentService::refit(
    const std::vector<SyncRecord>& records, std::optional<control::ModelTerms> terms) const {
  std::vector<control::PointingSync> syncs;
  for (const auto& r : records) syncs.push_back(r.sync);
  return terms ? control::fit_pointing_model(syncs, *terms) : control::fit_pointing_model_auto(syncs);
}

std::optional<control::PointingModel> AlignmentService::load_stored() {
  const auto text = state_.read(kFileName);
  if (!text) {
    spdlog::info("no stored pointing model at {}: no sky alignment until a sync (pointingctl sync)", path());
    return std::nullopt;
  }
  try {
    StoredAlignment stored = parse_alignment(*text);
    auto fit = refit(stored.records, stored.terms);
    if (!fit) throw std::runtime_error(fit.error());
    records_ = std::move(stored.records);
    requested_terms_ = stored.terms;
    fit_ = *fit;
    last_result_ = fmt::format("loaded {} sync(s)", records_.size());
    spdlog::info(
        "pointing model loaded from {}: {} sync(s), {} terms, az {:+.3f} el {:+.3f} collimation {:+.3f} "
        "deg, RMS residual {:.3f} deg",
        path(), records_.size(), control::to_string(fit_->terms), fit_->model.az_offset_rad * kRadToDeg,
        fit_->model.el_offset_rad * kRadToDeg, fit_->model.collimation_rad * kRadToDeg,
        fit_->rms_rad * kRadToDeg);
    return fit_->model;
  } catch (const std::exception& e) {
    spdlog::error("pointing model {} unusable: {} (ignored; `pointingctl sync --clear` removes it)", path(),
                  e.what());
    last_result_ = std::string("stored model ignored: ") + e.what();
    return std::nullopt;
  }
}

Result<control::PointingFit, std::string> AlignmentService::fit_with(
    const SyncRecord& record, std::optional<control::ModelTerms> terms) const {
  std::vector<SyncRecord> all = records_;
  all.push_back(record);
  return refit(all, terms ? terms : requested_terms_);
}

std::string AlignmentService::accept(const SyncRecord& record, const control::PointingFit& fit,
                                     std::optional<control::ModelTerms> terms) {
  records_.push_back(record);
  if (terms) requested_terms_ = terms;
  fit_ = fit;
  last_result_ = fmt::format("synced on {}: {} sync(s), {} terms", record.name, records_.size(),
                             control::to_string(fit.terms));
  return state_.store(kFileName, serialise());
}

std::string AlignmentService::clear() {
  records_.clear();
  requested_terms_.reset();
  fit_.reset();
  last_result_ = "cleared";
  return state_.remove(kFileName);
}

std::string AlignmentService::serialise() const {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["terms"] = requested_terms_ ? control::to_string(*requested_terms_) : "auto";
  j["syncs"] = nlohmann::json::array();
  for (const auto& r : records_) j["syncs"].push_back(record_json(r));
  // The fit, for a reader; the daemon refits from the syncs when it loads the file.
  j["fit"] = status()["model"];
  return j.dump(2) + "\n";
}

nlohmann::json AlignmentService::status() const {
  nlohmann::json j;
  j["file"] = path();
  j["syncs"] = records_.size();
  j["terms_requested"] = requested_terms_ ? control::to_string(*requested_terms_) : "auto";
  j["last_result"] = last_result_.empty() ? nlohmann::json() : nlohmann::json(last_result_);
  if (!fit_) {
    j["model"] = nullptr;
    return j;
  }
  const auto& m = fit_->model;
  const auto gain = [](double g) { return std::isfinite(g) ? nlohmann::json(g) : nlohmann::json(); };
  nlohmann::json residuals = nlohmann::json::array();
  for (std::size_t i = 0; i < fit_->residuals.size() && i < records_.size(); ++i) {
    residuals.push_back({{"name", records_[i].name},
                         {"cross_el_deg", fit_->residuals[i].cross_el_rad * kRadToDeg},
                         {"el_deg", fit_->residuals[i].el_rad * kRadToDeg}});
  }
  j["model"] = {{"terms", control::to_string(fit_->terms)},
                {"az_offset_deg", m.az_offset_rad * kRadToDeg},
                {"el_offset_deg", m.el_offset_rad * kRadToDeg},
                {"collimation_deg", m.collimation_rad * kRadToDeg},
                {"rms_residual_deg", fit_->rms_rad * kRadToDeg},
                {"noise_gain",
                 {{"az_offset", gain(fit_->noise_gain[0])},
                  {"el_offset", gain(fit_->noise_gain[1])},
                  {"collimation", gain(fit_->noise_gain[2])}}},
                {"residuals", residuals}};
  return j;
}

}  // namespace pointing::app
