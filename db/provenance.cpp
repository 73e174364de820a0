#include "db/provenance.hpp"

#include "core/text.hpp"

namespace reachdb::db {

Result<ModelRecord> read_model(Library& library, int64_t model_id) {
    REACHDB_ASSIGN_OR_RETURN(Statement * find,
                             library.cached("SELECT name, file_sha256, training_config, "
                                            "validation_metrics FROM models WHERE id = ?1"));
    Statement& s = *find;
    s.bind(1, model_id);
    REACHDB_ASSIGN_OR_RETURN(const bool row, s.step());
    if (!row) {
        s.reset();
        return Error{cat("model ", model_id, " does not exist")};
    }
    ModelRecord m{s.column_text(0), s.column_text(1), s.column_text(2), s.column_text(3)};
    s.reset();
    return m;
}

Result<SweepRecord> read_sweep(Library& library, int64_t sweep_id) {
    REACHDB_ASSIGN_OR_RETURN(
        Statement * find,
        library.cached("SELECT name, description, config FROM sweeps WHERE id = ?1"));
    Statement& s = *find;
    s.bind(1, sweep_id);
    REACHDB_ASSIGN_OR_RETURN(const bool row, s.step());
    if (!row) {
        s.reset();
        return Error{cat("sweep ", sweep_id, " does not exist")};
    }
    SweepRecord r{s.column_text(0), s.column_text(1), s.column_text(2)};
    s.reset();
    return r;
}

}  // namespace reachdb::db
