// A RunSummary as bytes, exactly: what an MPI rank sends back for each run it
// computed, so that rank 0 summarises the very numbers a local batch would.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "flocksim/batch.hpp"

namespace flocksim {

/// Appends every field of `r` to `out` (doubles bit for bit, native byte order:
/// the ranks of one job run the same build on the same kind of machine).
void encode_run_summary(const RunSummary& r, std::string& out);
/// Reads one RunSummary from `in` at `pos` and advances `pos`; throws
/// std::runtime_error on truncated or malformed bytes.
RunSummary decode_run_summary(std::string_view in, std::size_t& pos);

}  // namespace flocksim
