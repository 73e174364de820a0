#pragma once
// Where motions came from, read back for exports: the model and sweep rows
// a motion refers to (db/catalog.hpp writes them).
#include <cstdint>

#include "core/result.hpp"
#include "db/catalog.hpp"
#include "db/library.hpp"

namespace reachdb::db {

// The model row of this id; an unknown id is an error.
Result<ModelRecord> read_model(Library& library, int64_t model_id);
// The sweep row of this id; an unknown id is an error.
Result<SweepRecord> read_sweep(Library& library, int64_t sweep_id);

}  // namespace reachdb::db
