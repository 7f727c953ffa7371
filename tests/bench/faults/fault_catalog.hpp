#pragma once
// Every fault the campaign flies, each with its documented degraded mode (docs/FAULTS.md), how it
// is injected at the device boundary (or to the daemon's process, its disk, its CPU) and cleared,
// and the status fields that show it and its recovery.

#include <vector>

#include "tests/bench/faults/fault_flight.hpp"

namespace pointing::bench::faults {

struct CatalogOptions {
  // Full-length GPS outages (5 min without a fix at start, 10 min lost at float) instead of the
  // CI campaign's scaled-down ones.
  bool long_outages = false;
};

std::vector<FaultSpec> fault_catalog(const CatalogOptions& options);

}  // namespace pointing::bench::faults
