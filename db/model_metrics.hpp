#pragma once
// The validation metrics of a registered model (models.validation_metrics,
// JSON), read and replaced, e.g. by `reachdb eval` adding its figures to
// the per-network losses that training registered.
#include <cstdint>
#include <optional>
#include <string>

#include "core/result.hpp"
#include "db/library.hpp"

namespace reachdb::db {

// The id of the (first) models row with this file checksum; nullopt when none.
Result<std::optional<int64_t>> find_model_by_sha256(Library& library,
                                                    const std::string& sha256_hex);

Result<std::string> model_validation_metrics(Library& library, int64_t model_id);
// Fails when there is no such model or the text is not a JSON object.
Status set_model_validation_metrics(Library& library, int64_t model_id, const std::string& json);

}  // namespace reachdb::db
