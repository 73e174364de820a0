#include "db/model_metrics.hpp"

#include <nlohmann/json.hpp>

#include "core/text.hpp"

namespace reachdb::db {

Result<std::optional<int64_t>> find_model_by_sha256(Library& library,
                                                    const std::string& sha256_hex) {
    REACHDB_ASSIGN_OR_RETURN(
        Statement * stmt,
        library.cached("SELECT id FROM models WHERE file_sha256 = ?1 ORDER BY id LIMIT 1"));
    stmt->bind(1, sha256_hex);
    return stmt->first_int();
}

Result<std::string> model_validation_metrics(Library& library, int64_t model_id) {
    auto stmt = library.cached("SELECT validation_metrics FROM models WHERE id = ?1");
    REACHDB_TRY(stmt);
    (*stmt)->bind(1, model_id);
    auto row = (*stmt)->step();
    std::string text;
    if (row && *row) text = (*stmt)->column_text(0);
    const bool found = row && *row;
    (*stmt)->reset();
    REACHDB_TRY(row);
    if (!found) return Error{cat("model ", model_id, " is not in ", library.path())};
    return text;
}

Status set_model_validation_metrics(Library& library, int64_t model_id, const std::string& json) {
    if (!nlohmann::json::accept(json) || !nlohmann::json::parse(json).is_object())
        return Error{cat("validation metrics of model ", model_id, " are not a JSON object")};
    auto stmt = library.cached("UPDATE models SET validation_metrics = ?2 WHERE id = ?1");
    REACHDB_TRY(stmt);
    (*stmt)->bind(1, model_id);
    (*stmt)->bind(2, json);
    REACHDB_TRY((*stmt)->run());
    if (sqlite3_changes(library.connection().handle()) != 1)
        return Error{cat("model ", model_id, " is not in ", library.path())};
    return {};
}

}  // namespace reachdb::db
