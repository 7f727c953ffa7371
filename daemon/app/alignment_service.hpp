#pragma once
// The sky alignment (daemon/app/README.md): the operator's syncs, the pointing model fitted from
// them (daemon/control/pointing_model.hpp), and its file in the state directory, so an alignment
// made on the pad survives a restart. I/O thread only: it allocates, fits and writes files; the RT
// thread receives only the fitted coefficients, through the command queue.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "daemon/app/state_store.hpp"
#include "daemon/common/result.hpp"
#include "daemon/control/pointing_model.hpp"

namespace pointing::app {

struct SyncRecord {
  control::PointingSync sync;
  std::string name;         // what the boresight pointed at ("sun", "HIP 27989", "az 123.4 el 5.0")
  std::int64_t utc_ns = 0;  // when, for the operator's record
};

class AlignmentService {
 public:
  explicit AlignmentService(StateStore& state) : state_(state) {}
  std::string path() const;  // state_dir/pointing_model.json

  // Reads the stored syncs and refits them. nullopt (and a logged reason) when there is none or
  // the file cannot be used.
  std::optional<control::PointingModel> load_stored();

  // The fit with `record` added, without keeping it; `terms` forces the terms fitted (nullopt:
  // the automatic choice, or what an earlier sync asked for).
  Result<control::PointingFit, std::string> fit_with(const SyncRecord& record,
                                                     std::optional<control::ModelTerms> terms) const;
  // Keeps `record` and its fit (from fit_with) and stores the file; the error names the file.
  std::string accept(const SyncRecord& record, const control::PointingFit& fit,
                     std::optional<control::ModelTerms> terms);
  // Drops every sync and the file; the model becomes zero.
  std::string clear();

  control::PointingModel model() const { return fit_ ? fit_->model : control::PointingModel{}; }
  nlohmann::json status() const;

 private:
  std::string serialise() const;
  Result<control::PointingFit, std::string> refit(const std::vector<SyncRecord>& records,
                                                  std::optional<control::ModelTerms> terms) const;

  StateStore& state_;
  std::vector<SyncRecord> records_;
  std::optional<control::ModelTerms> requested_terms_;
  std::optional<control::PointingFit> fit_;
  std::string last_result_;
};

// The file's text ↔ syncs; parse throws std::runtime_error naming the culprit.
struct StoredAlignment {
  std::vector<SyncRecord> records;
  std::optional<control::ModelTerms> terms;
};
StoredAlignment parse_alignment(const std::string& text);

}  // namespace pointing::app
